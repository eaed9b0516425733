#include <vistask/vs/exploration.hpp>

#include <cmath>

#include <vistask/core/error.hpp>

#include "detail.hpp"

namespace vistask::vs {

void ExplorationParams::validate() const {
  if (!(std::isfinite(step) && step > 0.0))
    throw Error("ExplorationParams::step = " + detail::num(step) + " must be finite and > 0");
  for (unsigned i = 0; i < steps.size(); ++i)
    if (!(std::isfinite(steps[i]) && steps[i] > 0.0))
      throw Error("ExplorationParams::steps[" + std::to_string(i) + "] = " + detail::num(steps[i]) +
                  " must be finite and > 0");
  if (samples == 0) throw Error("ExplorationParams::samples = 0 must be at least 1");
}

std::string to_string(ExplorationStatus s) {
  switch (s) {
    case ExplorationStatus::Ok:
      return "Ok";
    case ExplorationStatus::FeaturesLost:
      return "FeaturesLost";
    case ExplorationStatus::JointLimit:
      return "JointLimit";
    case ExplorationStatus::RobotError:
      return "RobotError";
    case ExplorationStatus::CallableThrew:
      return "CallableThrew";
  }
  return "Unknown";
}

namespace {

std::string with_cause(std::string what, const std::string& cause) {
  return cause.empty() ? what : what + ": " + cause;
}

// e averaged over `samples` observations at the same pose (independent image noise). The
// task is evaluated at the exploration's start time t0, so that a moving target is frozen
// there and its motion does not enter the columns.
ExplorationStatus observe_mean(Plant& plant, const tasks::Task& task, double t0,
                               const vpColVector& q, std::size_t samples, tasks::Views& views,
                               vpColVector& e, vpColVector& sample, StopCause& cause) {
  for (std::size_t k = 0; k < samples; ++k) {
    if (!plant.observe(views)) {
      if (!plant.observe_error().empty()) {
        cause.status = ServoStatus::CallableThrew;
        cause.callable = "the observation callable";
        cause.message = plant.observe_error();
        return ExplorationStatus::CallableThrew;
      }
      cause.status = ServoStatus::FeaturesLost;
      cause.detail = "no observation";
      return ExplorationStatus::FeaturesLost;
    }
    const tasks::EvalResult r = task.evaluate(views, t0, q, k == 0 ? e : sample);
    if (!r.ok()) {
      cause.eval = r;
      cause.cameras = views.camera_count();
      const bool threw = r.status == tasks::EvalStatus::CallableThrew;
      cause.status = threw ? ServoStatus::CallableThrew : ServoStatus::FeaturesLost;
      return threw ? ExplorationStatus::CallableThrew : ExplorationStatus::FeaturesLost;
    }
    if (k > 0) e += sample;
  }
  if (samples > 1) e /= static_cast<double>(samples);
  return ExplorationStatus::Ok;
}

// Moves and observations of one exploration, tracking the offset from the start.
class Explorer {
 public:
  Explorer(Plant& plant, const tasks::Task& task, double t0, std::size_t n, std::size_t samples,
           ExplorationResult& result)
      : plant_(plant),
        task_(task),
        t0_(t0),
        n_(n),
        samples_(samples),
        result_(result),
        v_(static_cast<unsigned>(n), 0.0),
        offset_(static_cast<unsigned>(n), 0.0) {}

  // Moves joint i by d in one step, then observes. Returns the status of the observation.
  ExplorationStatus move_and_observe(std::size_t i, double d, vpColVector& e, double& qi) {
    v_ = 0.0;
    v_[static_cast<unsigned>(i)] = d / plant_.dt();
    ++result_.moves;
    if (!plant_.command(v_)) {
      robot_error(with_cause("the robot refused the command", plant_.robot_error()));
      return ExplorationStatus::RobotError;
    }
    offset_[static_cast<unsigned>(i)] += d;
    if (!plant_.read(q_) || q_.size() != n_) {
      robot_error(with_cause("the joint readout failed", plant_.robot_error()));
      return ExplorationStatus::RobotError;
    }
    qi = q_[static_cast<unsigned>(i)];
    return observe_mean(plant_, task_, t0_, q_, samples_, views_, e, sample_, result_.cause);
  }

  // The last q read.
  const vpColVector& q() const { return q_; }

  void robot_error(std::string what) {
    result_.cause.status = ServoStatus::RobotError;
    result_.cause.detail = std::move(what);
  }

  // Drives back to the start (one step) and stops.
  void go_home() {
    bool moved = false;
    for (unsigned i = 0; i < offset_.size(); ++i) moved = moved || offset_[i] != 0.0;
    if (moved) {
      v_ = -offset_ / plant_.dt();
      ++result_.moves;
      if (plant_.command(v_)) offset_ = 0.0;
    }
    plant_.stop();
  }

 private:
  Plant& plant_;
  const tasks::Task& task_;
  double t0_;
  std::size_t n_;
  std::size_t samples_;
  ExplorationResult& result_;
  tasks::Views views_;
  vpColVector v_, offset_, q_, sample_;
};

}  // namespace

ExplorationResult explore_jacobian(Plant& plant, const tasks::Task& task,
                                   const ExplorationParams& params, const vpColVector& q_min,
                                   const vpColVector& q_max) {
  ExplorationResult result;
  auto done = [&result](ExplorationStatus s) {
    result.status = s;
    if (s != ExplorationStatus::Ok) {
      result.cause.exploration = s;
      result.reason = result.cause.describe();
    }
    return result;
  };
  auto robot_error = [&](std::string what) {
    result.cause.status = ServoStatus::RobotError;
    result.cause.detail = std::move(what);
    return done(ExplorationStatus::RobotError);
  };
  vpColVector q0;
  if (!plant.read(q0))
    return robot_error(with_cause("the joint readout failed", plant.robot_error()));
  const std::size_t n = q0.size();
  const bool limits = q_min.size() != 0 || q_max.size() != 0;
  if ((params.steps.size() != 0 && params.steps.size() != n) ||
      (limits && (q_min.size() != n || q_max.size() != n)))
    return robot_error("the robot has " + std::to_string(n) +
                       " joints, the exploration's steps or limits another size");
  tasks::Views views;
  vpColVector e0, ep, em, sample;
  const double t0 = plant.time();
  if (const ExplorationStatus s =
          observe_mean(plant, task, t0, q0, params.samples, views, e0, sample, result.cause);
      s != ExplorationStatus::Ok) {
    plant.stop();
    return done(s);
  }
  const unsigned m = e0.size();
  result.cameras = views.camera_count();
  result.J.resize(m, static_cast<unsigned>(n), true);
  Explorer ex(plant, task, t0, n, params.samples, result);
  vpColVector q_home = q0;
  auto fail = [&](ExplorationStatus s, std::size_t i) {
    // After an exception the caller's code is in an unknown state: stop where we are.
    if (s == ExplorationStatus::CallableThrew)
      plant.stop();
    else
      ex.go_home();
    result.joint = i;
    result.J.resize(0, 0);
    return done(s);
  };

  for (std::size_t i = 0; i < n; ++i) {
    const unsigned ui = static_cast<unsigned>(i);
    const double d = params.step_of(i);
    const bool can_plus = !limits || q0[ui] + d <= q_max[ui];
    const bool can_minus = !limits || q0[ui] - d >= q_min[ui];
    if (!can_plus && !can_minus) {
      StopCause& c = result.cause;
      c.status = ServoStatus::JointLimit;
      c.joint = i;
      c.joint_value = q0[ui];
      // The limit nearer the joint is the one that leaves no room.
      c.upper_limit = q_max[ui] - q0[ui] < q0[ui] - q_min[ui];
      c.joint_limit = c.upper_limit ? q_max[ui] : q_min[ui];
      c.detail = "joint " + std::to_string(i) + " at " + detail::num(q0[ui]) +
                 " rad cannot move by ±" + detail::num(d) + " rad within its limits [" +
                 detail::num(q_min[ui]) + ", " + detail::num(q_max[ui]) + "] rad";
      return fail(ExplorationStatus::JointLimit, i);
    }
    // Forward differences on the side that stays within the limits; central when both do.
    double qp = q_home[ui], qm = q_home[ui], qi = 0.0;
    vpColVector eback;
    ExplorationStatus s = ExplorationStatus::Ok;
    const vpColVector* hi = &e0;
    const vpColVector* lo = &e0;
    if (can_plus) {
      if ((s = ex.move_and_observe(i, d, ep, qp)) != ExplorationStatus::Ok) return fail(s, i);
      if ((s = ex.move_and_observe(i, -d, eback, qi)) != ExplorationStatus::Ok) return fail(s, i);
      hi = &ep;
    }
    if (can_minus && (!can_plus || params.central)) {
      if ((s = ex.move_and_observe(i, -d, em, qm)) != ExplorationStatus::Ok) return fail(s, i);
      if ((s = ex.move_and_observe(i, d, eback, qi)) != ExplorationStatus::Ok) return fail(s, i);
      lo = &em;
    }
    const double dq = qp - qm;
    if (!(std::abs(dq) > 1e-3 * d) || hi->size() != m || lo->size() != m) {
      result.cause.status = ServoStatus::RobotError;
      result.cause.joint = i;
      result.cause.detail =
          "joint " + std::to_string(i) + " did not move, or the task's rows changed";
      return fail(ExplorationStatus::RobotError, i);
    }
    for (unsigned r = 0; r < m; ++r) result.J[r][ui] = ((*hi)[r] - (*lo)[r]) / dq;
    if (!detail::all_finite(result.J.data, result.J.getRows() * result.J.getCols())) {
      result.cause.status = ServoStatus::RobotError;
      result.cause.joint = i;
      result.cause.detail = "the column of joint " + std::to_string(i) + " is not finite";
      return fail(ExplorationStatus::RobotError, i);
    }
    // The latest observation back at the start is the freshest e(q0) for forward differences.
    if (eback.size() == m) e0 = eback;
    q_home = ex.q();
  }
  plant.stop();
  result.joint = n;
  return done(ExplorationStatus::Ok);
}

}  // namespace vistask::vs
