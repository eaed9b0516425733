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
  //! A floor under each joint's stiffness [N m/rad] (empty: none; else one per joint, each
  //! finite and >= 0). The computed-torque law below is as stiff as M_jj w² on joint j,
  //! about 1 N m/rad on the WAM's wrist at 5 Hz: free motion does not care, but a wrist that
  //! turns a lid or holds a tool against a contact is deflected by radians. A joint whose
  //! M_jj w² is below its floor gets the difference as a PD of its own (damped to the same
  //! ratio), as a real arm's joint loop has fixed gains. Set max_lead to match: a blocked
  //! joint pushes with at most its stiffness times max_lead. Thesis Table 6.1's WAM gains,
  //! (900, 2500, 600, 500, 50, 50, 8) N m/rad, are such a floor.
  vpColVector min_stiffness;
  //! Throws vistask::Error naming the bad value (time_step: the plant's step [s]; dof: the
  //! arm's joints, to check min_stiffness's size when > 0).
  void validate(double time_step, unsigned dof = 0) const;
};

//! The inner loop is a computed-torque law: each step of the DynamicArm, the reference
//! q_ref advances by qdot_command dt (clamped to the joint limits) and
//!   tau = M(q) [w^2 (q_ref - q) + 2 zeta w (qdot_command - qdot)] + h(q, qdot) + D qdot
//!         + K_f (q_ref - q) + D_f (qdot_command - qdot),
//! q_ref kept within max_lead of q (anti-windup), K_f the stiffness missing under
//! min_stiffness (zero without one) and D_f = 2 zeta sqrt(K_f M_jj),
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
