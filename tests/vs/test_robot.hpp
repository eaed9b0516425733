#pragma once
//! \file test_robot.hpp
//! A tiny deterministic arm for the servo tests: joints integrate the commanded velocity
//! (q += q̇ dt), and two cameras see a robot feature "tip", a 3D point moved by a mildly
//! nonlinear map of q; its goal is a tasks::Target. The arm states joint limits of ±π (its
//! tests stay well inside), as a robot model would; clear `limits` for a robot that knows
//! none.

#include <cmath>
#include <initializer_list>
#include <string>

#include <visp3/core/vpMatrix.h>
#include <visp3/robot/vpRobotSimulator.h>

#include <vistask/tasks/joint_limits.hpp>
#include <vistask/tasks/task.hpp>
#include <vistask/vs/plant.hpp>
#include <vistask/vs/servo_loop.hpp>

namespace vistask::vs::test {

//! A vector from a list.
inline vpColVector vec(std::initializer_list<double> v) {
  vpColVector out(static_cast<unsigned>(v.size()));
  unsigned i = 0;
  for (double x : v) out[i++] = x;
  return out;
}

class IntegratingArm : public vpRobotSimulator, public tasks::JointLimitsProvider {
 public:
  IntegratingArm(const vpColVector& q0, double dt) : q_(q0) {
    delta_t_ = dt;
    nDof = q0.size();
    limits.q_min = vpColVector(q0.size(), -M_PI);
    limits.q_max = vpColVector(q0.size(), M_PI);
  }
  tasks::JointLimits joint_limits() const override { return limits; }
  void init() override {}
  void get_eJe(vpMatrix&) override {}
  void get_fJe(vpMatrix&) override {}
  void getDisplacement(const vpRobot::vpControlFrameType, vpColVector&) override {}
  void getPosition(const vpRobot::vpControlFrameType, vpColVector& q) override { q = q_; }
  void setPosition(const vpRobot::vpControlFrameType, const vpColVector& q) override { q_ = q; }
  void setVelocity(const vpRobot::vpControlFrameType frame, const vpColVector& v) override {
    last_velocity = v;
    last_frame = frame;
    ++commands;
    if (getRobotState() != vpRobot::STATE_VELOCITY_CONTROL) ++commands_outside_velocity_mode;
    for (unsigned i = 0; i < q_.size(); ++i) q_[i] += v[i] * delta_t_;
  }
  const vpColVector& q() const { return q_; }

  //! What joint_limits() states (q_min, q_max of ±π; no speed limits).
  tasks::JointLimits limits;
  vpColVector last_velocity;
  vpRobot::vpControlFrameType last_frame{vpRobot::JOINT_STATE};
  int commands{0};
  int commands_outside_velocity_mode{0};

 private:
  vpColVector q_;
};

//! The tip's 3D position [m] for joint values q (4 joints): a linear map plus a small
//! smooth nonlinearity, about 2 m in front of the cameras.
inline vpColVector tip_m(const vpColVector& q) {
  static const double A[3][4] = {
      {0.30, 0.08, -0.04, 0.02}, {-0.06, 0.25, 0.09, -0.03}, {0.05, -0.04, 0.20, 0.10}};
  vpColVector p(3);
  const double p0[3] = {0.0, -0.05, 2.0};
  for (unsigned r = 0; r < 3; ++r) {
    double s = p0[r];
    for (unsigned j = 0; j < 4; ++j) s += A[r][j] * q[j];
    s += 0.015 * std::sin(q[0] + q[1 + r]) + 0.005 * q[2] * q[3];
    p[r] = s;
  }
  return p;
}

//! Pixel position of the tip in camera c: a pinhole camera (f = 800 px, centre (320, 240))
//! at the origin looking along +z, and a second one 0.3 m to its right, turned 8 degrees
//! towards it. Both views see one 3D point, so a point-to-point task constrains 3 DOF.
inline vpImagePoint tip_px(const vpColVector& q, unsigned c) {
  vpColVector p = tip_m(q);
  if (c == 1) {
    const double a = -8.0 * M_PI / 180.0, x = p[0] - 0.3, z = p[2];
    p[0] = std::cos(a) * x - std::sin(a) * z;
    p[2] = std::sin(a) * x + std::cos(a) * z;
  }
  return vpImagePoint(240.0 + 800.0 * p[1] / p[2], 320.0 + 800.0 * p[0] / p[2]);  // (i = v, j = u)
}

//! Views of the arm at q: "tip" in two cameras.
inline void fill_views(const vpColVector& q, tasks::Views& views) {
  views = tasks::Views(2);
  for (unsigned c = 0; c < 2; ++c) views[c].set("tip", tip_px(q, c));
}

//! The tip's pixels at q_goal, as a target.
inline tasks::Target goal_target(const vpColVector& q_goal) {
  return tasks::Target::per_camera({tip_px(q_goal, 0), tip_px(q_goal, 1)});
}

//! The tip onto its pixels at q_goal.
inline tasks::Task reach(const vpColVector& q_goal) {
  return tasks::point_to_target("tip", goal_target(q_goal));
}

//! The loop's defaults with one observation per exploratory pose and no re-exploration, for
//! the tests that count observations and commands: the exploration of the 4 joints is then
//! 17 observations and 16 moves.
inline ServoParams counting_params() {
  ServoParams p;
  p.exploration.samples = 1;
  p.stall_steps = 0;
  return p;
}

//! The 4-joint test arm whose tip is seen by two cameras, from q0 towards the tip at q_goal.
struct ArmFixture {
  vpColVector q0 = vec({0.1, -0.2, 0.15, 0.05});
  vpColVector q_goal = vec({0.3, 0.1, -0.05, 0.2});
  IntegratingArm arm{q0, 0.04};
  vs::Observe observe() {
    return [this](tasks::Views& views) {
      fill_views(arm.q(), views);
      return true;
    };
  }
  tasks::Target goal() const { return goal_target(q_goal); }
  tasks::Task reach() const { return test::reach(q_goal); }
};

}  // namespace vistask::vs::test
