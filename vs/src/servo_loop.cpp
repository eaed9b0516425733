#include <vistask/vs/servo_loop.hpp>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <typeinfo>
#include <utility>

#include <visp3/robot/vpRobotSimulator.h>

#include <vistask/core/error.hpp>
#include <vistask/tasks/joint_limits.hpp>

#include "detail.hpp"

namespace vistask::vs {

void ServoParams::validate() const {
  using detail::num;
  if (!(std::isfinite(dt) && dt > 0.0))
    throw Error("ServoParams::dt = " + num(dt) + " must be finite and > 0");
  law.validate();
  broyden.validate();
  windowed.validate();
  if (!(stall_ratio > 0.0 && stall_ratio <= 1.0))
    throw Error("ServoParams::stall_ratio = " + num(stall_ratio) + " must be in (0, 1]");
  exploration.validate();
  if (mode != CommandMode::JointVelocity && mode != CommandMode::CameraTwist &&
      mode != CommandMode::Admittance)
    throw Error("ServoParams::mode = " + std::to_string(static_cast<int>(mode)) +
                " is not a CommandMode");
  if (source == JacobianSource::Model && model.empty())
    throw Error(
        "ServoParams: source is Model but the model is empty (set model.features and/or "
        "model.frames)");
  if (mode == CommandMode::Admittance) {
    if (!wrench)
      throw Error(
          "ServoParams: mode Admittance needs a wrench sensor (ServoParams::wrench is empty)");
    admittance.validate(dt);
  }
  if (q_min.size() != q_max.size())
    throw Error("ServoParams: q_min has size " + std::to_string(q_min.size()) +
                " but q_max has size " + std::to_string(q_max.size()));
  if (q_min.size() != 0 && mode != CommandMode::JointVelocity)
    throw Error(std::string("ServoParams: joint limits q_min/q_max are not allowed with mode ") +
                to_string(mode));
  for (unsigned i = 0; i < q_min.size(); ++i)
    if (!(std::isfinite(q_min[i]) && std::isfinite(q_max[i]) && q_min[i] < q_max[i]))
      throw Error("ServoParams: q_min[" + std::to_string(i) + "] = " + num(q_min[i]) +
                  " must be finite and below q_max[" + std::to_string(i) + "] = " + num(q_max[i]));
  for (unsigned i = 0; i < qdot_max.size(); ++i)
    if (!(std::isfinite(qdot_max[i]) && qdot_max[i] > 0.0))
      throw Error("ServoParams::qdot_max[" + std::to_string(i) + "] = " + num(qdot_max[i]) +
                  " must be finite and > 0");
  const unsigned n = std::max({q_min.size(), qdot_max.size(), exploration.steps.size()});
  auto check_size = [n](const vpColVector& v, const char* name) {
    if (v.size() != 0 && v.size() != n)
      throw Error(std::string("ServoParams: ") + name + " has size " + std::to_string(v.size()) +
                  ", other per-joint parameters have size " + std::to_string(n));
  };
  check_size(q_min, "q_min");
  check_size(qdot_max, "qdot_max");
  check_size(exploration.steps, "exploration.steps");
  if (mode != CommandMode::JointVelocity && n != 0 && n != 6)
    throw Error("ServoParams: per-DOF parameters have size " + std::to_string(n) +
                ", a twist has 6");
  for (unsigned i = 0; i < qdot_max.size(); ++i) {
    const double v = exploration.step_of(i) / dt;
    if (v > qdot_max[i])
      throw Error("ServoParams: exploration step of joint " + std::to_string(i) + " (" +
                  num(exploration.step_of(i)) + ") over dt needs " + num(v) + ", above qdot_max[" +
                  std::to_string(i) + "] = " + num(qdot_max[i]));
  }
}

ServoParams frame_admittance_params(WrenchSensor wrench, double dt, std::string frame) {
  ServoParams p;
  p.dt = dt;
  p.mode = CommandMode::Admittance;
  p.source = JacobianSource::Model;
  p.model.frames = commanded_frame_jacobian(std::move(frame));
  p.wrench = std::move(wrench);
  p.stall_steps = 0;
  p.exploration.step = 0.02 * dt;
  return p;
}

const char* to_string(StageExit x) {
  switch (x) {
    case StageExit::Converged:
      return "Converged";
    case StageExit::Failed:
      return "Failed";
    case StageExit::IterationLimit:
      return "IterationLimit";
    case StageExit::TimeLimit:
      return "TimeLimit";
    case StageExit::Guard:
      return "Guard";
    case StageExit::Event:
      return "Event";
  }
  return "Unknown";
}

void TraceRecorder::on_step(const StepSummary& s) {
  TraceRow row;
  row.iteration = s.iteration;
  row.stage = s.stage;
  row.time = s.time;
  row.status = s.status;
  if (s.q) row.q = *s.q;
  if (s.qdot) row.qdot = *s.qdot;
  if (s.evaluated && s.e) {
    row.e = *s.e;
    row.norm_e = s.e->frobeniusNorm();
    row.rms_px = s.rms_px;
  }
  if (s.views) row.views = *s.views;
  trace_.push_back(std::move(row));
}

// What a step needs of its stage.
struct ServoLoop::StageView {
  const tasks::Task* task{nullptr};
  tasks::PerUnit<std::optional<double>> tolerance;
  std::size_t converge_levels{1};
  const UvsLaw* law{nullptr};
  const PriorityLaw* priority{nullptr};
  JacobianSource source{JacobianSource::Broyden};
  const vpColVector* applied_wrench{nullptr};
  bool hold{false};
};

namespace {

const ServoParams& validated(const ServoParams& p) {
  p.validate();
  return p;
}

vpRobot::vpControlFrameType frame_of(CommandMode m) {
  return m == CommandMode::JointVelocity ? vpRobot::JOINT_STATE : vpRobot::CAMERA_FRAME;
}

// The loop bounds the whole command once, in shape_command (ServoParams::limits()), so its
// laws run without their own speed bound.
UvsParams loop_law(UvsParams p) {
  p.max_speed = std::numeric_limits<double>::infinity();
  return p;
}

UvsParams with_gain(UvsParams p, double gain) {
  p.lambda = gain;
  p.adaptive.reset();
  return loop_law(p);
}

// The message of the exception being handled.
std::string current_message() {
  try {
    throw;
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "an exception that is not a std::exception";
  }
}

std::string with_cause(std::string what, const std::string& cause) {
  return cause.empty() ? what : what + ": " + cause;
}

std::string sizes(const vpColVector& v) {
  return std::to_string(v.size());
}

// Takes the limits the robot states (see ServoParams::qdot_max, q_min) and refuses a
// joint-velocity robot whose joint limits nobody gives.
void adopt_robot_limits(vpRobot& robot, ServoParams& p) {
  if (p.mode == CommandMode::JointVelocity) {
    if (const auto* provider = dynamic_cast<const tasks::JointLimitsProvider*>(&robot)) {
      tasks::JointLimits lim;
      try {
        lim = provider->joint_limits();
      } catch (...) {
        throw Error("ServoLoop: the robot's joint_limits() threw: " + current_message());
      }
      const unsigned n = lim.q_min.size();
      if (lim.q_max.size() != n || (lim.qdot_max.size() != 0 && n != 0 && lim.qdot_max.size() != n))
        throw Error("ServoLoop: the robot's joint limits have sizes q_min " + sizes(lim.q_min) +
                    ", q_max " + sizes(lim.q_max) + ", qdot_max " + sizes(lim.qdot_max));
      auto merge = [](vpColVector& mine, const vpColVector& robots, const char* name, bool lower) {
        if (robots.size() == 0) return;
        if (mine.size() == 0) {
          mine = robots;
          return;
        }
        if (mine.size() != robots.size())
          throw Error(std::string("ServoParams::") + name + " has size " + sizes(mine) +
                      " but the robot's has size " + sizes(robots));
        for (unsigned i = 0; i < mine.size(); ++i)
          mine[i] = lower ? std::max(mine[i], robots[i]) : std::min(mine[i], robots[i]);
      };
      if (n != 0 && p.q_min.size() != 0 && p.q_min.size() != n)
        throw Error("ServoParams::q_min has size " + sizes(p.q_min) + " but the robot has " +
                    std::to_string(n) + " joints");
      merge(p.q_min, lim.q_min, "q_min", true);
      merge(p.q_max, lim.q_max, "q_max", false);
      merge(p.qdot_max, lim.qdot_max, "qdot_max", false);
    }
    if (p.q_min.size() == 0 && !p.allow_no_joint_limits)
      throw Error(
          "ServoLoop: no joint limits for this robot: ServoParams::q_min/q_max are empty and the "
          "robot does not give them (it is not a tasks::JointLimitsProvider). Set them, or set "
          "ServoParams::allow_no_joint_limits = true to run it without joint limits");
  } else if (p.qdot_max.size() == 0) {
    // A twist-commanded vpRobot saturates to these itself; the loop shapes by them too.
    const double v = robot.getMaxTranslationVelocity(), w = robot.getMaxRotationVelocity();
    if (std::isfinite(v) && v > 0.0 && std::isfinite(w) && w > 0.0) {
      p.qdot_max.resize(6);
      for (unsigned i = 0; i < 6; ++i) p.qdot_max[i] = i < 3 ? v : w;
    }
  }
  try {
    p.validate();
  } catch (const Error& e) {
    throw Error(std::string("ServoLoop, with the robot's limits: ") + e.what());
  }
  // Without per-DOF limits the exploratory motions must keep within law.max_speed too.
  if (p.qdot_max.size() == 0) {
    const std::size_t n = std::max<std::size_t>(p.exploration.steps.size(), 1);
    for (std::size_t i = 0; i < n; ++i) {
      const double v = p.exploration.step_of(i) / p.dt;
      if (v > p.law.max_speed)
        throw Error("ServoParams: exploration step " + detail::num(p.exploration.step_of(i)) +
                    " over dt needs " + detail::num(v) +
                    ", above law.max_speed = " + detail::num(p.law.max_speed));
    }
  }
}

// The cause of a singular Ĵ, from the law's figures.
StopCause singular(const UvsResult& law, const UvsParams& p, std::string what) {
  StopCause c;
  c.status = ServoStatus::Singular;
  c.sigma_min = law.sigma_min;
  c.sigma_max = law.sigma_max;
  c.singular_floor = p.singular_floor;
  c.detail = std::move(what);
  return c;
}

constexpr tasks::Unit kUnits[] = {tasks::Unit::Pixel, tasks::Unit::Metre, tasks::Unit::Radian,
                                  tasks::Unit::Newton};

}  // namespace

ServoLoop::ServoLoop(vpRobot& robot, Observe observe, ServoParams params)
    : params_(validated(params)),
      plant_(robot, std::move(observe), frame_of(params_.mode), params_.dt),
      broyden_(params_.broyden),
      windowed_(params_.windowed),
      law_(loop_law(params_.law)),
      unit_law_(with_gain(params_.law, 1.0)),
      priority_(loop_law(params_.law)),
      admittance_(params_.admittance),
      recorder_(std::make_shared<TraceRecorder>()) {
  if (const auto* sim = dynamic_cast<const vpRobotSimulator*>(&robot)) {
    if (std::abs(sim->getSamplingTime() - params_.dt) > 1e-12 * params_.dt)
      throw Error("ServoLoop: the simulator's sampling time " +
                  detail::num(sim->getSamplingTime()) +
                  " s differs from ServoParams::dt = " + detail::num(params_.dt) + " s");
  }
  adopt_robot_limits(robot, params_);
  if (params_.record_trace) observers_.push_back(recorder_);
}

void ServoLoop::add_observer(std::shared_ptr<Observer> observer) {
  if (!observer) throw Error("ServoLoop::add_observer: the observer is null");
  observers_.push_back(std::move(observer));
}

const Trace& ServoLoop::trace() const {
  return recorder_->trace();
}
void ServoLoop::clear_trace() {
  recorder_->clear();
}

JacobianEstimator* ServoLoop::estimator_for(JacobianSource s) {
  switch (s) {
    case JacobianSource::Broyden:
      return &broyden_;
    case JacobianSource::WindowedLeastSquares:
      return &windowed_;
    case JacobianSource::Model:
      return nullptr;
  }
  return nullptr;
}

const vpMatrix& ServoLoop::jacobian() const {
  if (params_.source == JacobianSource::Model) return J_;
  if (params_.source == JacobianSource::WindowedLeastSquares) return windowed_.jacobian();
  return broyden_.jacobian();
}

namespace {

// True for the rows whose Jacobian the loop takes from the model (task_jacobian's
// RowsToFill::Known) when an estimator gives the rest: joint rows, and Cartesian rows when
// the model knows the frames' twists.
bool model_fills(const tasks::Primitive& p, const ModelJacobian& model) {
  return p.space() == tasks::Space::Joint ||
         (p.space() == tasks::Space::Cartesian && static_cast<bool>(model.frames));
}

// The rank of the rows an estimator estimates, over every level, on `dof` degrees of
// freedom: the task's rank without the terms the model fills. Those rows are zero in the
// estimate (zero_model_rows), so its condition is that of the estimated rows alone:
// counting the model's rows there would measure sigma_1 / 0 and refuse every update that
// does not happen to improve it, and mix their units (m, rad) with the pixels.
std::size_t estimated_rank(const tasks::Task& task, std::size_t cameras, std::size_t dof,
                           const ModelJacobian& model) {
  std::size_t r = 0;
  for (std::size_t l = 0; l < task.level_count(); ++l) {
    tasks::Task estimated;
    for (const tasks::Term& term : task.level(l)) {
      if (model_fills(*term.primitive, model)) continue;
      const tasks::Task t = tasks::Task(term.primitive, term.weight).only(term.dofs);
      estimated = estimated.empty() ? t : (estimated && t);
    }
    if (!estimated.empty()) r += estimated.rank(0, cameras, dof);
  }
  return std::min(r, dof);
}

// Sets to zero the rows of `task` the model fills, in a matrix of its rows (a Jacobian,
// or an error change as one column): the estimator then leaves them at zero (Broyden's
// residual there is 0 - 0 dq) and the loop fills them from the model each step. The rows
// are walked term by term in evaluate()'s order (an image term's rows once per camera),
// without a list: it runs every step.
void zero_model_rows(const tasks::Task& task, std::size_t cameras, const ModelJacobian& model,
                     vpArray2D<double>& M) {
  unsigned row = 0;
  for (std::size_t l = 0; l < task.level_count(); ++l)
    for (const tasks::Term& term : task.level(l)) {
      const tasks::Primitive& p = *term.primitive;
      const unsigned n = static_cast<unsigned>(
          p.rows() * (p.space() == tasks::Space::Image ? cameras : std::size_t{1}));
      if (model_fills(p, model))
        for (unsigned i = row; i < row + n && i < M.getRows(); ++i)
          for (unsigned j = 0; j < M.getCols(); ++j) M[i][j] = 0.0;
      row += n;
    }
}

}  // namespace

ExplorationStatus ServoLoop::initialise(const tasks::Task& task) {
  state_.has_prev = false;
  JacobianEstimator* est = estimator_for(
      params_.source == JacobianSource::Model ? JacobianSource::Broyden : params_.source);
  const ExplorationResult r =
      explore_jacobian(plant_, task, params_.exploration, params_.q_min, params_.q_max);
  state_.exploration_reason = r.reason;
  state_.exploration_cause = r.cause;
  if (r.status == ExplorationStatus::Ok) {
    vpMatrix J = r.J;  // explore checks it finite
    zero_model_rows(task, r.cameras, params_.model, J);
    est->reset(J, estimated_rank(task, r.cameras, J.getCols(), params_.model));
    (est == &broyden_ ? broyden_layout_ : windowed_layout_) = row_layout(task, r.cameras);
  }
  return r.status;
}

std::vector<std::string> ServoLoop::row_layout(const tasks::Task& task, std::size_t camera_count) {
  std::vector<std::string> out;
  for (const tasks::RowInfo& r : task.row_info(camera_count)) {
    const tasks::Primitive& p = *task.level(r.level).at(r.term).primitive;
    std::string key = typeid(p).name();
    key += " @" + p.twist_frame() + " L" + std::to_string(r.level) + " c" +
           (r.camera == tasks::RowInfo::kNoCamera ? std::string("-") : std::to_string(r.camera)) +
           " k" + std::to_string(r.component) + " u" + std::to_string(int(r.unit));
    out.push_back(std::move(key));
  }
  return out;
}

void ServoLoop::set_jacobian(const vpMatrix& J, std::size_t rank) {
  JacobianEstimator* est = estimator_for(
      params_.source == JacobianSource::Model ? JacobianSource::Broyden : params_.source);
  est->reset(J, rank);
  (est == &broyden_ ? broyden_layout_ : windowed_layout_).clear();
  state_.has_prev = false;
}

bool ServoLoop::fits(const JacobianEstimator& est, const tasks::Task& task,
                     std::size_t camera_count, bool same_task) const {
  if (!est.initialised()) return false;
  const vpMatrix& J = est.jacobian();
  if (J.getRows() != task.rows(camera_count) || (plant_.dof() != 0 && J.getCols() != plant_.dof()))
    return false;
  if (same_task) return true;  // the layout was checked when the task came
  const std::vector<std::string>& layout = &est == &broyden_ ? broyden_layout_ : windowed_layout_;
  return layout.empty() || layout == row_layout(task, camera_count);
}

// The status of a failed evaluation: CallableThrew when a callable of the task threw,
// FeaturesLost otherwise; the reason is the evaluation's message.
ServoStatus ServoLoop::eval_failed(const tasks::EvalResult& r) {
  state_.eval = r;
  StopCause c;
  c.status = r.status == tasks::EvalStatus::CallableThrew ? ServoStatus::CallableThrew
                                                          : ServoStatus::FeaturesLost;
  c.eval = r;
  c.cameras = state_.views.camera_count();
  return stop_with(std::move(c));
}

// Calls f on every observer; the first exception is recorded in observer_failure_ (the
// others still see the event).
void ServoLoop::notify(const char* what, const std::function<void(Observer&)>& f) {
  for (const auto& o : observers_) {
    try {
      f(*o);
    } catch (...) {
      if (observer_failure_.empty()) {
        observer_failure_ = std::string("an observer's ") + what;
        observer_message_ = current_message();
      }
    }
  }
}

ServoStatus ServoLoop::stop_with(ServoStatus s, std::string detail) {
  StopCause c;
  c.status = s;
  c.detail = std::move(detail);
  return stop_with(std::move(c));
}

ServoStatus ServoLoop::stop_with(StopCause cause) {
  plant_.stop();
  if (state_.qdot.size() != plant_.dof())
    state_.qdot.resize(static_cast<unsigned>(plant_.dof()), false);
  state_.qdot = 0.0;
  state_.reason = cause.describe();
  state_.cause = std::move(cause);
  return state_.cause.status;
}

namespace {

// The cause of a callable's exception.
StopCause threw(std::string callable, std::string message) {
  StopCause c;
  c.status = ServoStatus::CallableThrew;
  c.callable = std::move(callable);
  c.message = std::move(message);
  return c;
}

}  // namespace

// The estimator's Ĵ for this step: exploration when it does not fit the task or the error
// has stalled, then the update from the motion since the start of the secant. Running when
// Ĵ is ready, else the stopping status.
ServoStatus ServoLoop::estimate(const tasks::Task& task, JacobianEstimator& est, double progress) {
  ServoState& st = state_;
  const double rms_now = progress;
  const bool same = st.has_prev && task == st.prev_task;
  // Stall watch: when the error (the progress measure, in tolerances) has not fallen below
  // stall_ratio x its best value for stall_steps steps of the same task, Ĵ no longer describes the
  // motion (Broyden cannot learn the directions it does not move along): explore again.
  bool stalled = false;
  if (params_.stall_steps > 0) {
    // Within tolerance (a hold stage) nothing is stalled.
    if (!same || rms_now < 1.0 || rms_now < params_.stall_ratio * st.best_rms) {
      st.best_rms = rms_now;
      st.steps_since_progress = 0;
    } else if (++st.steps_since_progress >= params_.stall_steps) {
      stalled = true;
      st.best_rms = rms_now;
      st.steps_since_progress = 0;
    }
  }

  if (stalled || !fits(est, task, st.views.camera_count(), same)) {
    st.explored = true;
    st.exploration = initialise(task);
    switch (st.exploration) {
      case ExplorationStatus::Ok:
        break;
      case ExplorationStatus::FeaturesLost:
        return ServoStatus::FeaturesLost;
      case ExplorationStatus::JointLimit:
        return ServoStatus::JointLimit;
      case ExplorationStatus::RobotError:
        return ServoStatus::RobotError;
      case ExplorationStatus::CallableThrew:
        return ServoStatus::CallableThrew;
    }
    // The exploration returned to (about) the q and e read above.
  }
  const unsigned n = st.q.size();

  // The update (thesis eq. 3.5, or the window) from the motion since the secant's start;
  // for a moving target, the part of Δe the target caused is taken out first.
  st.update = UpdateStatus::SkippedInvalidInput;
  if (st.has_prev && task == st.prev_task && st.e_prev.size() == st.e.size() &&
      st.q_prev.size() == n) {
    vpColVector dq(n), de(st.e.size());
    detail::map(dq) = detail::map(st.q) - detail::map(st.q_prev);
    detail::map(de) = detail::map(st.e) - detail::map(st.e_prev);
    if (params_.dynamic_update && st.target_motion.size() == st.e.size())
      detail::map(de) -= detail::map(st.target_motion);
    zero_model_rows(task, st.views.camera_count(), params_.model, de);
    st.update = est.update(dq, de);
  }
  // After a step too small to update from, the secant keeps its start: the next update
  // spans the motion since then, so pixel noise weighs less against a longer baseline.
  if (st.update != UpdateStatus::SkippedSmallStep) {
    st.q_prev = st.q;
    st.e_prev = st.e;
    if (st.target_motion.size() != 0) st.target_motion = 0.0;
  }
  st.has_prev = true;
  if (!same) st.prev_task = task;
  return ServoStatus::Running;
}

ServoStatus ServoLoop::step_impl(const StageView& sv) {
  ServoState& st = state_;
  const tasks::Task& task = *sv.task;
  st.evaluated = false;
  st.explored = false;
  st.eval = {};
  st.reason.clear();
  st.cause = {};
  st.qdot.resize(0);
  const double t = plant_.time();
  if (!plant_.read(st.q)) {
    st.q.resize(0);
    return stop_with(ServoStatus::RobotError,
                     with_cause("the joint readout failed", plant_.robot_error()));
  }
  // Nothing to servo on is never convergence.
  if (task.empty()) return stop_with(ServoStatus::EmptyTask, "the task is empty");
  const unsigned n = st.q.size();
  if ((params_.qdot_max.size() != 0 && params_.qdot_max.size() != n) ||
      (params_.q_min.size() != 0 && params_.q_min.size() != n) ||
      (params_.exploration.steps.size() != 0 && params_.exploration.steps.size() != n))
    return stop_with(ServoStatus::RobotError,
                     "the robot has " + std::to_string(n) +
                         " degrees of freedom, the per-joint parameters another size");
  if (!plant_.observe(st.views)) {
    if (!plant_.observe_error().empty())
      return stop_with(threw("the observation callable", plant_.observe_error()));
    return stop_with(ServoStatus::FeaturesLost, "no observation");
  }
  const std::size_t cameras = st.views.camera_count();
  if (cameras == 0) {
    bool image = false;
    for (std::size_t l = 0; l < task.level_count(); ++l)
      for (const tasks::Term& term : task.level(l))
        image = image || term.primitive->space() == tasks::Space::Image;
    if (image) {
      StopCause c;
      c.status = ServoStatus::NoFeatures;
      c.detail = "the observation holds no camera, and the task has image rows";
      return stop_with(std::move(c));
    }
  }
  for (std::size_t l = 0; l < task.level_count(); ++l)
    if (task.rows(l, cameras) == 0) {
      StopCause c;
      c.status = ServoStatus::FeaturesLost;
      c.cameras = cameras;
      c.detail = "priority level " + std::to_string(l) + " has no rows with " +
                 std::to_string(cameras) + " cameras";
      return stop_with(std::move(c));
    }
  st.eval = task.evaluate(st.views, t, st.q, st.e);
  if (!st.eval.ok()) return eval_failed(st.eval);
  st.evaluated = true;

  // Convergence, unit by unit over the levels that judge it.
  const std::vector<tasks::RowInfo> rows = task.row_info(cameras);
  double progress = 0.0;
  {
    st.rms = tasks::rms_per_unit(st.e, rows, sv.converge_levels);
    const tasks::PerUnit<double>& rms = st.rms;
    bool converged = true;
    std::size_t judged = 0;
    for (tasks::Unit u : kUnits) {
      bool has_rows = false;
      for (const auto& r : rows)
        if (r.unit == u && r.level < sv.converge_levels) {
          has_rows = true;
          ++judged;
        }
      if (has_rows) converged = converged && sv.tolerance[u] && rms[u] < *sv.tolerance[u];
    }
    if (judged == 0)
      return stop_with(ServoStatus::EmptyTask, "no rows in the levels that judge convergence");
    if (converged && !sv.hold) return stop_with(ServoStatus::Converged);
    // Progress for the stall watch, comparable across units: the largest RMS-to-tolerance
    // ratio of the units that judge convergence.
    for (tasks::Unit u : kUnits)
      if (sv.tolerance[u] && rms[u] > 0.0) progress = std::max(progress, rms[u] / *sv.tolerance[u]);
  }

  // Moving targets: ∂e/∂t now, and its integral since the secant's start (trapezoid).
  const bool moving = task.time_varying();
  if (moving) {
    st.eval = task.error_rate(st.views, t, st.q, st.de_dt);
    if (!st.eval.ok()) return eval_failed(st.eval);
    if (st.has_prev && st.de_dt_prev.size() == st.de_dt.size()) {
      if (st.target_motion.size() != st.de_dt.size())
        st.target_motion.resize(st.de_dt.size(), true);
      const double span = t - st.t_prev;
      detail::map(st.target_motion) +=
          0.5 * span * (detail::map(st.de_dt_prev) + detail::map(st.de_dt));
    } else {
      st.target_motion.resize(st.de_dt.size(), true);
    }
    st.de_dt_prev = st.de_dt;
    st.t_prev = t;
  } else {
    st.de_dt.resize(0);
    st.de_dt_prev.resize(0);
    st.target_motion.resize(0);
  }

  // The Jacobian.
  if (sv.source == JacobianSource::Model) {
    const tasks::EvalResult r = task_jacobian(task, st.views, t, st.q, params_.model, n, J_);
    if (!r.ok()) return eval_failed(r);
  } else {
    JacobianEstimator& est = *estimator_for(sv.source);
    const ServoStatus s = estimate(task, est, progress);
    if (s != ServoStatus::Running) {
      StopCause c = st.exploration_cause;
      c.status = s;
      c.exploration = st.exploration;
      if (!c.eval.ok()) st.eval = c.eval;
      return stop_with(std::move(c));
    }
    J_ = est.jacobian();
    bool known = false;
    for (std::size_t l = 0; l < task.level_count(); ++l)
      for (const tasks::Term& term : task.level(l))
        known = known || term.primitive->space() != tasks::Space::Image;
    if (known) {
      const tasks::EvalResult r =
          task_jacobian(task, st.views, t, st.q, params_.model, n, J_, RowsToFill::Known);
      if (!r.ok()) return eval_failed(r);
    }
  }
  if (J_.getRows() != st.e.size() || J_.getCols() != n)
    return stop_with(ServoStatus::RobotError, "the Jacobian is " + std::to_string(J_.getRows()) +
                                                  " x " + std::to_string(J_.getCols()) + " for " +
                                                  std::to_string(st.e.size()) + " rows and " +
                                                  std::to_string(n) + " degrees of freedom");

  // DOF selection: each row uses only its term's columns; the law solves on the columns
  // some row uses, and the others are commanded exactly zero.
  const vpMatrix* J = &J_;
  std::vector<unsigned> cols;
  if (task.restricts_dofs()) {
    std::vector<bool> used(n, false);
    for (unsigned i = 0; i < rows.size(); ++i) {
      const tasks::DofSelection& dofs = task.level(rows[i].level)[rows[i].term].dofs;
      for (unsigned j = 0; j < n; ++j) {
        if (!dofs.selects(j))
          J_[i][j] = 0.0;
        else
          used[j] = true;
      }
    }
    for (unsigned j = 0; j < n; ++j)
      if (used[j]) cols.push_back(j);
    if (cols.empty())
      return stop_with(ServoStatus::RobotError, "the task's DOF selection selects none of the " +
                                                    std::to_string(n) + " degrees of freedom");
    if (cols.size() < n) {
      J_sel_.resize(J_.getRows(), static_cast<unsigned>(cols.size()), false);
      for (unsigned i = 0; i < J_.getRows(); ++i)
        for (unsigned k = 0; k < cols.size(); ++k) J_sel_[i][k] = J_[i][cols[k]];
      J = &J_sel_;
    } else {
      cols.clear();
    }
  }

  // The law (thesis eq. 3.4), prioritised over levels, with the feed-forward −Ĵ⁺ ∂e/∂t.
  const bool ff = moving && params_.feed_forward;
  if (task.level_count() == 1) {
    const std::size_t rank = task.rank(0, cameras, n);
    sv.law->compute(*J, st.e, rank, st.law);
    if (st.law.singular()) return stop_with(singular(st.law, sv.law->params(), {}));
    if (!st.law.ok()) return stop_with(ServoStatus::RobotError, "the law was given invalid input");
    if (ff) {
      const UvsResult f = unit_law_.compute(*J, st.de_dt, rank);  // −Ĵ⁺ ∂e/∂t
      if (f.ok()) st.law.qdot += f.qdot;
    }
  } else {
    std::vector<LevelRows> levels(task.level_count());
    std::size_t offset = 0;
    for (std::size_t l = 0; l < levels.size(); ++l) {
      levels[l] = {offset, task.rows(l, cameras), task.rank(l, cameras, n)};
      offset += levels[l].rows;
    }
    static const vpColVector none;
    sv.priority->compute(*J, st.e, ff ? st.de_dt : none, levels, st.law);
    if (st.law.singular())
      return stop_with(
          singular(st.law, sv.priority->params(), "the Jacobian of the primary level"));
    if (!st.law.ok()) return stop_with(ServoStatus::RobotError, "the law was given invalid input");
  }
  if (!cols.empty()) {
    vpColVector full(n, 0.0);
    for (unsigned k = 0; k < cols.size(); ++k) full[cols[k]] = st.law.qdot[k];
    st.qdot = full;
  } else {
    st.qdot = st.law.qdot;
  }

  // Admittance: the twist of M a + D v + K x = w, added to the servo twist.
  if (params_.mode == CommandMode::Admittance) {
    bool ok = false;
    try {
      ok = params_.wrench(wrench_);
    } catch (...) {
      return stop_with(threw("the wrench sensor", current_message()));
    }
    if (!ok || wrench_.size() != 6 || !detail::all_finite(wrench_.data, 6))
      return stop_with(ServoStatus::SensorError, !ok ? "the wrench sensor gave no reading"
                                                     : "the wrench is not 6 finite values");
    if (sv.applied_wrench) wrench_ += *sv.applied_wrench;
    st.qdot += admittance_.step(wrench_, params_.dt);
  }

  // One shaping for every command: saturation, joint limits.
  const ShapeResult shaped = shape_command(st.qdot, st.q, params_.dt, params_.limits());
  if (shaped.status == ShapeStatus::JointLimit) {
    const unsigned j = static_cast<unsigned>(shaped.limiting_joint);
    StopCause c;
    c.status = ServoStatus::JointLimit;
    c.joint = shaped.limiting_joint;
    c.joint_value = st.q[j];
    // The joint sits on its limit: the nearer one.
    c.upper_limit = params_.q_max[j] - st.q[j] < st.q[j] - params_.q_min[j];
    c.joint_limit = c.upper_limit ? params_.q_max[j] : params_.q_min[j];
    return stop_with(std::move(c));
  }
  if (shaped.status == ShapeStatus::Invalid)
    return stop_with(ServoStatus::RobotError, "the command is not finite");
  if (!plant_.command(st.qdot))
    return stop_with(ServoStatus::RobotError,
                     with_cause("the robot refused the command", plant_.robot_error()));
  st.qdot = plant_.last_command();
  return ServoStatus::Running;
}

ServoStatus ServoLoop::step(const Stage& stage) {
  StageView sv;
  sv.task = &stage.task;
  for (tasks::Unit u : kUnits) sv.tolerance[u] = stage.tolerance(u);
  sv.converge_levels = stage.converge_levels;
  sv.hold = stage.hold;
  // The loop's laws, or laws of the stage's own gain.
  std::optional<UvsLaw> law;
  std::optional<PriorityLaw> priority;
  if (stage.settings.gain) {
    const UvsParams p = with_gain(params_.law, *stage.settings.gain);
    law.emplace(p);
    priority.emplace(p);
  }
  sv.law = law ? &*law : &law_;
  sv.priority = priority ? &*priority : &priority_;
  sv.source = stage.settings.source.value_or(params_.source);
  if (stage.settings.admittance) {
    if (params_.mode != CommandMode::Admittance)
      return stop_with(ServoStatus::RobotError,
                       "stage '" + stage.name +
                           "' sets its own admittance, which needs CommandMode::Admittance");
    try {
      stage.settings.admittance->validate(params_.dt);
    } catch (const Error& e) {
      return stop_with(ServoStatus::RobotError, "stage '" + stage.name + "': " + e.what());
    }
  }
  if (stage.settings.applied_wrench) {
    if (params_.mode != CommandMode::Admittance)
      return stop_with(
          ServoStatus::RobotError,
          "stage '" + stage.name + "' sets an applied wrench, which needs CommandMode::Admittance");
    sv.applied_wrench = &*stage.settings.applied_wrench;
  }
  if (sv.source == JacobianSource::Model && params_.model.empty())
    return stop_with(ServoStatus::RobotError,
                     "stage '" + stage.name + "' asks for the model, which is empty");

  const double t = plant_.time();
  ServoStatus s = ServoStatus::Running;
  try {
    s = step_impl(sv);
  } catch (...) {
    // What the named callables above did not catch: a user primitive's rows() or name(),
    // an allocation failure.
    s = stop_with(threw("the step", current_message()));
  }
  ++state_.stage_iteration;

  StepSummary sum;
  sum.iteration = state_.step;
  sum.stage_iteration = state_.stage_iteration;
  sum.stage = state_.stage;
  sum.stage_name = state_.stage_name;
  sum.time = t;
  sum.stage_time = t - state_.stage_start;
  sum.status = s;
  sum.cause = state_.cause;
  sum.reason = state_.reason;
  sum.eval = state_.eval;
  sum.evaluated = state_.evaluated;
  if (state_.evaluated) {
    sum.rms = state_.rms;
    sum.rms_px = sum.rms[tasks::Unit::Pixel];
  }
  sum.converged = s == ServoStatus::Converged;
  sum.q = &state_.q;
  sum.qdot = &state_.qdot;
  sum.e = &state_.e;
  sum.views = &state_.views;
  observer_failure_.clear();
  notify("on_step", [&sum](Observer& o) { o.on_step(sum); });
  if (!observer_failure_.empty()) {
    s = stop_with(threw(observer_failure_, observer_message_));
    observer_failure_.clear();
  }
  last_summary_ = sum;
  ++state_.step;
  return s;
}

ServoStatus ServoLoop::step(const tasks::Task& task, double tolerance_px) {
  Stage stage;
  stage.name = state_.stage_name;
  stage.task = task;
  stage.tolerance_px = tolerance_px;
  return step(stage);
}

void ServoLoop::begin_stage(std::size_t index, const Stage& stage) {
  // A stage's own admittance starts from rest, and so does the loop's when it comes back.
  if (stage.settings.admittance || stage_admittance_) {
    const bool valid = !stage.settings.admittance || [&] {
      try {
        stage.settings.admittance->validate(params_.dt);
        return true;
      } catch (const Error&) {
        return false;  // the stage's first step stops with the reason
      }
    }();
    if (valid) {
      admittance_ = Admittance(stage.settings.admittance.value_or(params_.admittance));
      stage_admittance_ = stage.settings.admittance.has_value();
    }
  }
  state_.stage = index;
  state_.stage_name = stage.name;
  state_.stage_iteration = 0;
  state_.stage_start = plant_.time();
  observer_failure_.clear();
  notify("on_stage_start", [&](Observer& o) { o.on_stage_start(index, stage); });
}

StageResult ServoLoop::end_stage(std::size_t index, const Stage& stage, StageResult r) {
  if (state_.evaluated) {
    r.e = state_.e;
    r.rms = state_.rms;
    r.rms_px = r.rms[tasks::Unit::Pixel];
  }
  r.eval = state_.eval;
  observer_failure_.clear();
  notify("on_stage_end", [&](Observer& o) { o.on_stage_end(index, stage, r); });
  if (!observer_failure_.empty()) {
    stop_with(threw(observer_failure_, observer_message_));
    r.status = ServoStatus::CallableThrew;
    r.exit = StageExit::Failed;
    r.cause = state_.cause;
    r.reason = state_.reason;
    observer_failure_.clear();
  }
  return r;
}

// One step of a running stage, with its exits checked in order: an event it lists, its
// iteration and time limits, the step's own status, then its guards. The result once it
// has ended (active_result_ holds the running counts).
std::optional<StageResult> ServoLoop::advance_stage(const Stage& stage) {
  StageResult& result = active_result_;
  auto finish = [&](ServoStatus s, StageExit exit, std::string name = {}) {
    result.status = s;
    result.exit = exit;
    result.exit_name = std::move(name);
    result.cause = state_.cause;
    result.reason = state_.reason;
    return std::optional<StageResult>(end_stage(state_.stage, stage, result));
  };
  // An observer that threw when the stage started ends it before it moves.
  if (!observer_failure_.empty()) {
    StopCause why = threw(observer_failure_, observer_message_);
    observer_failure_.clear();
    return finish(stop_with(std::move(why)), StageExit::Failed);
  }
  // External events reach the stage between steps; those it does not list are dropped.
  while (!events_.empty()) {
    const std::string ev = events_.front();
    events_.pop_front();
    if (std::find(stage.exit_events.begin(), stage.exit_events.end(), ev) !=
        stage.exit_events.end()) {
      StopCause c;
      c.status = ServoStatus::Stopped;
      c.event = ev;
      return finish(stop_with(std::move(c)), StageExit::Event, ev);
    }
  }
  if (result.iterations >= stage.max_iterations) {
    StopCause c;
    c.status = ServoStatus::IterationLimit;
    c.max_iterations = stage.max_iterations;
    return finish(stop_with(std::move(c)), StageExit::IterationLimit);
  }
  if (stage.max_time && plant_.time() - state_.stage_start >= *stage.max_time) {
    StopCause c;
    c.status = ServoStatus::TimeLimit;
    c.max_time = *stage.max_time;
    return finish(stop_with(std::move(c)), StageExit::TimeLimit);
  }
  const ServoStatus s = step(stage);
  ++result.iterations;
  if (s == ServoStatus::Running) ++result.commands;
  if (state_.explored) result.exploration = state_.exploration;
  if (s != ServoStatus::Running)
    return finish(s, s == ServoStatus::Converged ? StageExit::Converged : StageExit::Failed);
  for (const Guard& g : stage.guards) {
    bool held = false;
    try {
      held = g.when(last_summary_);
    } catch (...) {
      return finish(stop_with(threw("guard '" + g.name + "'", current_message())),
                    StageExit::Failed);
    }
    if (held) {
      StopCause c;
      c.status = ServoStatus::Stopped;
      c.guard = g.name;
      return finish(stop_with(std::move(c)), StageExit::Guard, g.name);
    }
  }
  return std::nullopt;
}

void ServoLoop::start(const Stage& stage, std::size_t index) {
  stage.validate();
  active_ = stage;
  active_index_ = index;
  active_result_ = StageResult{};
  begin_stage(index, *active_);
}

std::optional<StageResult> ServoLoop::advance() {
  if (!active_) return std::nullopt;
  std::optional<StageResult> r = advance_stage(*active_);
  if (r) active_.reset();
  return r;
}

bool ServoLoop::hold() {
  if (plant_.dof() == 0) {
    vpColVector q;
    if (!plant_.read(q)) return false;
  }
  return plant_.stop();
}

StageResult ServoLoop::run_stage(std::size_t index, const Stage& stage) {
  start(stage, index);
  for (;;)
    if (std::optional<StageResult> r = advance()) return *r;
}

StageResult ServoLoop::run(const Stage& stage) {
  return run_stage(0, stage);
}

SequenceResult ServoLoop::run(const Sequence& sequence) {
  SequenceResult result;
  result.status = ServoStatus::Converged;
  for (std::size_t i = 0; i < sequence.size(); ++i) {
    result.stages.push_back(run_stage(i, sequence[i]));
    if (!result.stages.back().succeeded()) {
      result.status = result.stages.back().status;
      break;
    }
  }
  return result;
}

}  // namespace vistask::vs
