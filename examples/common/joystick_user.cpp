#include "joystick_user.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <visp3/core/vpThetaUVector.h>

#include <vistask/core/error.hpp>

namespace vistask::examples {

const char* to_string(JoystickMode mode) {
  switch (mode) {
    case JoystickMode::Translation:
      return "translation";
    case JoystickMode::Wrist:
      return "wrist";
    case JoystickMode::Fingers:
      return "fingers";
  }
  return "?";
}

const char* to_string(JoystickStatus status) {
  switch (status) {
    case JoystickStatus::Moved:
      return "moved";
    case JoystickStatus::BadInput:
      return "bad input";
    case JoystickStatus::Limited:
      return "limited";
  }
  return "?";
}

namespace {

void positive(double v, const char* name) {
  if (!std::isfinite(v) || v <= 0.0)
    throw Error(std::string("JoystickUserParams::") + name + " = " + std::to_string(v) +
                ": must be finite and > 0");
}
void non_negative(double v, const char* name) {
  if (!std::isfinite(v) || v < 0.0)
    throw Error(std::string("JoystickUserParams::") + name + " = " + std::to_string(v) +
                ": must be finite and >= 0");
}

bool finite(const vpHomogeneousMatrix& M) {
  for (unsigned i = 0; i < 4; ++i)
    for (unsigned j = 0; j < 4; ++j)
      if (!std::isfinite(M[i][j])) return false;
  return true;
}

}  // namespace

void JoystickUserParams::validate() const {
  positive(linear_speed, "linear_speed");
  positive(angular_speed, "angular_speed");
  non_negative(reaction_s, "reaction_s");
  non_negative(button_s, "button_s");
  non_negative(finger_time_s, "finger_time_s");
  positive(tolerance_m, "tolerance_m");
  positive(tolerance_rad, "tolerance_rad");
  positive(max_time_s, "max_time_s");
  if (stall_steps == 0) throw Error("JoystickUserParams::stall_steps = 0: must be > 0");
}

JoystickRun& JoystickRun::operator+=(const JoystickRun& other) {
  reached = other.reached;
  inputs += other.inputs;
  mode_switches += other.mode_switches;
  robot_time_s += other.robot_time_s;
  user_time_s += other.user_time_s;
  position_error_m = other.position_error_m;
  rotation_error_rad = other.rotation_error_rad;
  status = other.status;
  return *this;
}

void pose_error(const vpHomogeneousMatrix& wMp_target, const vpHomogeneousMatrix& wMp_now,
                vpTranslationVector& e_position, vpTranslationVector& e_rotation) {
  e_position = wMp_target.getTranslationVector() - wMp_now.getTranslationVector();
  const vpRotationMatrix R = wMp_target.getRotationMatrix() * wMp_now.getRotationMatrix().inverse();
  const vpThetaUVector tu(R);
  e_rotation = vpTranslationVector(tu[0], tu[1], tu[2]);
}

// ---- the device -----------------------------------------------------------------------------

JoystickArm::JoystickArm(robots::SimulatedArm& arm, const vpTranslationVector& point_e,
                         const JoystickUserParams& params)
    : arm_(arm), params_(params) {
  params_.validate();
  for (unsigned i = 0; i < 3; ++i)
    if (!std::isfinite(point_e[i]))
      throw Error("JoystickArm: the hand's point is not finite (component " + std::to_string(i) +
                  ")");
  eMp_.insert(point_e);
  arm_.set_eMc(eMp_);
  arm_.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
}

bool JoystickArm::set_mode(JoystickMode mode) {
  const bool changed = mode != mode_;
  mode_ = mode;
  return changed;
}

vpHomogeneousMatrix JoystickArm::wMp() const {
  return arm_.wMe() * eMp_;
}

void JoystickArm::command(const vpColVector& v_w) {
  // The twist of p is commanded in p (CAMERA_FRAME, c = p): its base-frame components
  // rotated into p.
  const vpRotationMatrix pRw = wMp().getRotationMatrix().inverse();
  vpColVector v_p(6);
  for (unsigned i = 0; i < 3; ++i) {
    double lin = 0.0, ang = 0.0;
    for (unsigned j = 0; j < 3; ++j) {
      lin += pRw[i][j] * v_w[j];
      ang += pRw[i][j] * v_w[3 + j];
    }
    v_p[i] = lin;
    v_p[3 + i] = ang;
  }
  arm_.setVelocity(vpRobot::CAMERA_FRAME, v_p);
}

JoystickStatus JoystickArm::deflect(unsigned axis, double deflection) {
  const unsigned axes = mode_ == JoystickMode::Fingers ? 1 : 3;
  if (!std::isfinite(deflection) || std::abs(deflection) > 1.0 || axis >= axes) {
    hold();
    return JoystickStatus::BadInput;
  }
  vpColVector v_w(6, 0.0);
  if (mode_ == JoystickMode::Translation) v_w[axis] = deflection * params_.linear_speed;
  if (mode_ == JoystickMode::Wrist) v_w[3 + axis] = deflection * params_.angular_speed;
  command(v_w);
  return arm_.joint_limit_reached() ? JoystickStatus::Limited : JoystickStatus::Moved;
}

void JoystickArm::hold() {
  command(vpColVector(6, 0.0));
}

// ---- the user -------------------------------------------------------------------------------

JoystickUser::JoystickUser(robots::SimulatedArm& arm, const vpTranslationVector& point_e,
                           const JoystickUserParams& params)
    : stick_(arm, point_e, params) {}

void JoystickUser::switch_to(JoystickMode mode, JoystickRun& run) {
  if (!stick_.set_mode(mode)) return;
  ++run.mode_switches;
  run.user_time_s += stick_.params().reaction_s + stick_.params().button_s;
}

JoystickRun JoystickUser::drive_to(const vpHomogeneousMatrix& wMp_target) {
  const JoystickUserParams& P = stick_.params();
  const double dt = stick_.dt();
  JoystickRun run;
  vpTranslationVector ep, er;
  auto errors = [&] { pose_error(wMp_target, stick_.wMp(), ep, er); };
  auto finish = [&](const std::string& status) {
    errors();
    run.position_error_m = ep.frobeniusNorm();
    run.rotation_error_rad = er.frobeniusNorm();
    run.reached =
        run.position_error_m <= P.tolerance_m && run.rotation_error_rad <= P.tolerance_rad;
    run.status = status;
    total_ += run;
    return run;
  };
  if (!finite(wMp_target)) return finish("bad target");

  const double tol_axis[2] = {P.tolerance_m / std::sqrt(3.0), P.tolerance_rad / std::sqrt(3.0)};
  const double speed[2] = {P.linear_speed, P.angular_speed};
  const JoystickMode modes[2] = {JoystickMode::Translation, JoystickMode::Wrist};
  // The axis of mode m (0 translation, 1 wrist) with the largest error out of tolerance.
  auto worst = [&](int m, unsigned& axis) {
    const vpTranslationVector& e = m == 0 ? ep : er;
    double best = tol_axis[m];
    bool found = false;
    for (unsigned i = 0; i < 3; ++i)
      if (std::abs(e[i]) > best) best = std::abs(e[i]), axis = i, found = true;
    return found;
  };

  for (;;) {
    errors();
    unsigned axis = 0;
    int m = stick_.mode() == JoystickMode::Wrist ? 1 : 0;
    if (stick_.mode() == JoystickMode::Fingers || !worst(m, axis)) {
      // This mode is done (or is the fingers'): the other mode, if it has work.
      const int other = stick_.mode() == JoystickMode::Fingers ? 0 : 1 - m;
      if (worst(other, axis))
        m = other;
      else if (stick_.mode() == JoystickMode::Fingers && worst(1, axis))
        m = 1;
      else
        return finish("reached");
      switch_to(modes[m], run);
    }
    // One deflection along `axis`, held until the axis is on its target.
    ++run.inputs;
    run.user_time_s += P.reaction_s;
    double best = std::abs((m == 0 ? ep : er)[axis]);
    unsigned no_progress = 0;
    bool limited = false;
    while (std::abs((m == 0 ? ep : er)[axis]) > 0.05 * tol_axis[m]) {
      if (run.robot_time_s >= P.max_time_s) return finish("time limit");
      const double e = (m == 0 ? ep : er)[axis];
      // Full deflection, eased off in the last step so that it stops on the target.
      const double d = std::clamp(e / (speed[m] * dt), -1.0, 1.0);
      limited = stick_.deflect(axis, d) == JoystickStatus::Limited || limited;
      run.robot_time_s += dt;
      errors();
      const double now = std::abs((m == 0 ? ep : er)[axis]);
      if (now < best - 1e-3 * tol_axis[m]) {
        best = now;
        no_progress = 0;
      } else if (++no_progress >= P.stall_steps) {
        stick_.hold();
        return finish(std::string("stalled on ") + to_string(modes[m]) + " axis " +
                      std::to_string(axis) + (limited ? " at a joint limit" : ""));
      }
    }
    stick_.hold();
  }
}

JoystickRun JoystickUser::finger_action() {
  JoystickRun run;
  switch_to(JoystickMode::Fingers, run);
  ++run.inputs;
  run.user_time_s += stick_.params().reaction_s;
  run.robot_time_s += stick_.params().finger_time_s;
  run.reached = true;
  run.status = "fingers";
  total_ += run;
  return run;
}

}  // namespace vistask::examples
