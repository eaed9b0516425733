#pragma once
//! \file arms/simulated_arm.hpp
//! A simulated arm behind ViSP's robot interface: commanded joint velocities are
//! integrated over a fixed step, deterministically, within joint speed and position
//! limits. No threads, no clock: each setVelocity() advances the simulation by one step.

#include <memory>

#include <visp3/robot/vpRobotSimulator.h>

#include <vistask/robots/arms/joint_drive.hpp>
#include <vistask/robots/arms/kinematics.hpp>
#include <vistask/tasks/joint_limits.hpp>

namespace vistask::robots {

//! A vpRobotSimulator for any ArmKinematics. Frames: w world, f robot base (vpRobot's
//! REFERENCE_FRAME), e end-effector. It states the model's joint limits to the servo loop
//! (tasks::JointLimitsProvider).
class SimulatedArm : public vpRobotSimulator, public tasks::JointLimitsProvider {
 public:
  //! \param kinematics the arm model (must not be null, else vistask::Error).
  //! \param wMf pose of the robot base in the world.
  //! \param sampling_time the integration step [s], positive.
  //! The joints start at 0, or at the middle of their range where 0 is outside it.
  explicit SimulatedArm(std::shared_ptr<const ArmKinematics> kinematics,
                        const vpHomogeneousMatrix& wMf = vpHomogeneousMatrix(),
                        double sampling_time = 0.04);

  // ---- vpRobot interface ----
  //! Resets the joints to the initial configuration and clears the limit flag.
  void init() override;
  //! Jacobian of the end-effector twist expressed in e (6 x dof).
  void get_eJe(vpMatrix& J_ee) override;
  //! Jacobian of the end-effector twist expressed in f (6 x dof).
  void get_fJe(vpMatrix& J_fe) override;
  //! JOINT_STATE: joint displacement since the previous call. Other frames: vistask::Error.
  void getDisplacement(const vpRobot::vpControlFrameType frame, vpColVector& d) override;
  //! JOINT_STATE: q. REFERENCE_FRAME: fMe as a vpPoseVector (t, theta u). Other frames:
  //! vistask::Error.
  void getPosition(const vpRobot::vpControlFrameType frame, vpColVector& position) override;
  //! JOINT_STATE only: sets q; throws vistask::Error naming the joint when outside its
  //! limits, or on a wrong size or frame.
  void setPosition(const vpRobot::vpControlFrameType frame, const vpColVector& q) override;
  //! One simulation step, only in STATE_VELOCITY_CONTROL (otherwise ignored).
  //! JOINT_STATE: qdot (rad/s); END_EFFECTOR_FRAME: twist v_e (m/s, rad/s) in e;
  //! CAMERA_FRAME: twist v_c of the frame c set by set_eMc (a camera or a tool), in c;
  //! REFERENCE_FRAME: twist in f; all mapped by the Jacobian pseudo-inverse. The joint
  //! velocity is scaled down as a whole until every joint is within qdot_max (keeping its
  //! direction), integrated over the sampling time and clamped to the joint limits.
  //! Throws vistask::Error for another frame or a wrong size (configuration errors).
  void setVelocity(const vpRobot::vpControlFrameType frame, const vpColVector& vel) override;
  //! The frame c of CAMERA_FRAME velocities, eMc: an eye-in-hand camera, or the tool
  //! frame whose twist a compliant (admittance) command gives, as vpRobotViper850::set_eMc.
  //! Identity by default (c = e). Throws vistask::Error when eMc is not a rigid transform.
  void set_eMc(const vpHomogeneousMatrix& eMc);
  const vpHomogeneousMatrix& get_eMc() const { return eMc_; }
  //! Leaving velocity control zeroes the last applied velocity.
  vpRobot::vpRobotStateType setRobotState(const vpRobot::vpRobotStateType state) override;
  //! Sets the integration step [s]; throws vistask::Error when not positive.
  void setSamplingTime(const double& delta_t) override;

  //! The plant between the command and the joints: null (the default) integrates the
  //! saturated command exactly; a JointDrive (e.g. robots/dynamics' DynamicJointDrive, an
  //! arm with inertia under a 1 kHz torque loop) moves the joints instead, and q() and
  //! qdot() are what it measured. The drive is reset to the arm's current q.
  void set_joint_drive(std::shared_ptr<JointDrive> drive);
  //! The drive, null when none.
  const std::shared_ptr<JointDrive>& joint_drive() const { return drive_; }

  // ---- tasks::JointLimitsProvider ----
  //! The model's q_min, q_max and qdot_max.
  tasks::JointLimits joint_limits() const override;

  // ---- plain accessors ----
  //! Joint positions (dim dof, rad).
  const vpColVector& q() const { return q_; }
  //! Joint velocity at the last step (rad/s): the command after saturation, or the
  //! drive's measured velocity when there is a drive.
  const vpColVector& qdot() const { return qdot_; }
  //! True when the last step clamped at least one joint to its position limit.
  bool joint_limit_reached() const { return joint_limit_reached_; }
  //! True when the last step had to scale the commanded velocity down.
  bool velocity_saturated() const { return velocity_saturated_; }
  //! Pose of the end-effector in the world: wMf * fMe(q).
  vpHomogeneousMatrix wMe() const;
  //! Pose of the end-effector in the base frame.
  vpHomogeneousMatrix fMe() const;
  //! Pose of the robot base in the world.
  const vpHomogeneousMatrix& wMf() const { return wMf_; }
  //! The arm model.
  const ArmKinematics& kinematics() const { return *kinematics_; }
  //! The arm model, shared.
  const std::shared_ptr<const ArmKinematics>& kinematics_ptr() const { return kinematics_; }

 private:
  void step(const vpColVector& qdot_command);

  std::shared_ptr<const ArmKinematics> kinematics_;
  std::shared_ptr<JointDrive> drive_;
  vpHomogeneousMatrix wMf_;
  vpHomogeneousMatrix eMc_;
  vpColVector q_;
  vpColVector q_initial_;
  vpColVector q_last_displacement_;
  vpColVector qdot_;
  bool joint_limit_reached_{false};
  bool velocity_saturated_{false};
};

}  // namespace vistask::robots
