#pragma once
//! \file dynamics/dynamic_joint_drive.hpp
//! A DynamicArm behind SimulatedArm's joint-velocity interface (a JointDrive): each servo
//! period, an inner joint loop at the arm's rate (1 kHz) follows the commanded velocity
//! with a joint PD about the integrated command plus gravity compensation, as a real arm's
//! velocity mode does. Every vpRobot user of SimulatedArm then runs on the dynamic arm.

#include <memory>

#include <vistask/robots/arms/joint_drive.hpp>
#include <vistask/robots/dynamics/dynamic_arm.hpp>

namespace vistask::robots {

//! The inner joint loop of a DynamicJointDrive.
struct InnerLoopParams {
  //! Natural frequency of each joint's closed loop [Hz], > 0 and below a tenth of the
  //! plant's rate. 5 Hz, measured: the hexagon grasp's Monte-Carlo at 0.3 px of pixel noise
  //! (tests/integration/test_dynamic_hexagon_grasp.cpp) converged on the dynamic WAM in 19
  //! and 18 of two samples of 20 starts at 5 Hz, against 12 and 13 at 8 Hz and 9 of the
  //! first at 15 Hz (the kinematic arm: 19 and 20). A faster loop passes more of the noisy
  //! velocity commands on as torque, and the torque limits slow it more often.
  double bandwidth_hz{5.0};
  //! Damping ratio, > 0. 1: no overshoot.
  double damping_ratio{1.0};
  //! Largest lead of the reference over the joint [rad], > 0: the anti-windup bound while
  //! the torque limits hold a joint back. 0.01 rad.
  double max_lead{0.01};
  //! Throws vistask::Error naming the bad value (time_step: the plant's step [s]).
  void validate(double time_step) const;
};

//! The inner loop is a computed-torque law: each step of the DynamicArm, the reference
//! q_ref advances by qdot_command dt (clamped to the joint limits) and
//!   tau = M(q) [w^2 (q_ref - q) + 2 zeta w (qdot_command - qdot)] + h(q, qdot) + D qdot,
//! q_ref kept within max_lead of q (anti-windup),
//! D the joints' viscous friction, so that every joint follows the command as a critically
//! damped second-order system of the stated bandwidth, whatever the arm's inertia. Where a
//! torque would pass its limit, the acceleration term is scaled down as a whole (the joints
//! slow down together and stay decoupled). A period of the servo loop runs the arm until its
//! simulated time reaches the period's end (a 1/30 s period takes 33 or 34 steps of 1 ms, never
//! drifting by more than half a step). Deterministic.
class DynamicJointDrive : public JointDrive {
 public:
  //! Throws vistask::Error on invalid parameters (InnerLoopParams::validate and the
  //! DynamicArm's checks).
  explicit DynamicJointDrive(ArmDynamicsModel model, InnerLoopParams loop = {},
                             DynamicsParams params = {});

  void reset(const vpColVector& q) override;
  JointDriveState follow(const vpColVector& qdot_command, double dt) override;

  //! The plant, for its sensors and terms.
  const DynamicArm& arm() const { return arm_; }
  DynamicArm& arm() { return arm_; }
  const InnerLoopParams& loop() const { return loop_; }
  //! Inner steps whose acceleration was scaled down to fit the torque limits, since
  //! construction.
  std::size_t scaled_steps() const { return scaled_steps_; }
  //! Inner steps whose torque was still clipped (gravity and Coriolis terms alone beyond a
  //! limit), since construction.
  std::size_t saturated_steps() const { return saturated_steps_; }

 private:
  DynamicArm arm_;
  InnerLoopParams loop_;
  vpColVector q_ref_;
  double t_end_{0.0};
  std::size_t scaled_steps_{0};
  std::size_t saturated_steps_{0};
};

}  // namespace vistask::robots
