#pragma once
//! \file dynamics/dynamic_arm.hpp
//! An arm under torque control, integrated by DART: set the joint torques, step the
//! simulation at a fixed rate (1 kHz by default), read the joint state and the terms of the
//! equation of motion M(q) qdd + h(q, qd) = tau, with h = C(q, qd) qd + g(q). DART stays
//! inside the implementation; this header needs ViSP only.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/core/vpTranslationVector.h>

#include <vistask/robots/dynamics/arm_dynamics_model.hpp>
#include <vistask/robots/dynamics/dynamic_world.hpp>
#include <vistask/robots/dynamics/tool_model.hpp>
#include <vistask/robots/dynamics/wrist_sensor.hpp>

namespace vistask::robots {

//! What happened to the torque asked for in a step.
enum class TorqueStatus {
  Applied,    //!< applied as asked
  Saturated,  //!< some joints clipped to +-tau_max (DynamicArm::saturated_joints)
  Rejected,   //!< not finite: the arm holds by gravity compensation instead (see set_torque)
};
std::string to_string(TorqueStatus s);

//! What a step saw.
enum class StepStatus {
  Ok,           //!< integrated, every joint inside its range
  JointLimit,   //!< integrated, a joint at a limit (DynamicArm::joint_at_limit names it)
  Penetration,  //!< integrated, but a contact penetrates deeper than
                //!< DynamicsParams::max_penetration (DynamicWorld::max_depth): the contact
                //!< model is not to be trusted; a controller should stop pushing
};
std::string to_string(StepStatus s);

//! A simulated arm under joint-torque control, from an ArmDynamicsModel. The base frame f
//! is DART's world frame; the end-effector frame e is the kinematic model's. Joint position
//! limits are enforced as constraints (the joint stops at them) and reported by step();
//! torques are clipped to the model's limits. Deterministic: the same calls give the same
//! states bit for bit.
class DynamicArm {
 public:
  //! Throws vistask::Error on an invalid model or params (ArmDynamicsModel::validate,
  //! DynamicsParams::validate), or on q0 of the wrong size, not finite or outside the
  //! joint limits (naming the joint). q0 empty: the middle of each joint's range.
  explicit DynamicArm(ArmDynamicsModel model, DynamicsParams params = {},
                      const vpColVector& q0 = vpColVector());
  //! The arm in `world` (which its steps then advance). Throws vistask::Error as above, or
  //! when the world already has an arm.
  DynamicArm(DynamicWorld world, ArmDynamicsModel model, const vpColVector& q0 = vpColVector());
  ~DynamicArm();
  DynamicArm(DynamicArm&&) noexcept;
  DynamicArm& operator=(DynamicArm&&) noexcept;
  DynamicArm(const DynamicArm&) = delete;
  DynamicArm& operator=(const DynamicArm&) = delete;

  const ArmDynamicsModel& model() const;
  const DynamicsParams& params() const;
  unsigned dof() const;
  //! The world the arm is in (a handle: surfaces added to it are touched by the tool).
  DynamicWorld world() const;

  //! Welds `tool` to the flange (its frame is e), behind a wrist sensor of `sensor`'s noise
  //! and filter, sampled every step. Its mass then enters M(q), h and g(q). Throws
  //! vistask::Error on an invalid tool or sensor, or when a tool is already attached.
  void attach_tool(const ToolModel& tool, const WristSensorParams& sensor = {});
  //! True once a tool is attached.
  bool has_tool() const;
  //! The attached tool (throws vistask::Error when none).
  const ToolModel& tool() const;
  //! Pose of the tool point t in f (fMe without a tool).
  vpHomogeneousMatrix fMt() const;
  //! Geometric Jacobian of the tool point in f (6 x dof, rows v then omega).
  vpMatrix fJt() const;
  //! The wrench the world exerts on the tool through its contacts in the last step
  //! (fx, fy, fz, tx, ty, tz) [N, N m], about e's origin in e's axes, without noise: what
  //! an ideal sensor between the last link and the tool reads once tared with the tool's
  //! own weight compensated. Zero without a tool or contact.
  vpColVector contact_wrench_e() const;
  //! The wrist sensor's reading: contact_wrench_e() with the sensor's noise, low-passed
  //! (zero without a tool).
  vpColVector sensor_wrench_e() const;
  //! The sensor as a callable (vs::WrenchSensor's form): the reading moved to the frame x
  //! whose pose in e is eMx (the commanded frame of an admittance). Its reading is
  //! false without a tool. The callable refers to this arm: it must not outlive it.
  std::function<bool(vpColVector&)> wrench_sensor(const vpHomogeneousMatrix& eMx = {}) const;

  //! The torque applied from the next step on [N m]. Throws vistask::Error when tau has
  //! the wrong size (a programming error); a non-finite entry is a per-cycle fault: the
  //! torque is rejected, and the arm holds by gravity compensation (g(q) plus a joint
  //! damping of the model's viscous friction again) until a valid torque is set.
  TorqueStatus set_torque(const vpColVector& tau);
  //! The torque applied (after clipping, or the hold torque) [N m].
  vpColVector applied_torque() const;
  //! Joints clipped by the last set_torque (0-based).
  std::vector<unsigned> saturated_joints() const;

  //! Integrates one time step of the world with the applied torque, then samples the wrist
  //! sensor.
  StepStatus step();
  //! The 0-based joint at a limit after the last step (-1 when none).
  int joint_at_limit() const;

  //! Simulated time since construction [s].
  double time() const;
  //! Joint positions [rad] and velocities [rad/s].
  vpColVector q() const;
  vpColVector qdot() const;
  //! Sets the joint state (teleport; velocities zero when empty). Same checks as the
  //! constructor's q0; qdot must be finite.
  void set_state(const vpColVector& q, const vpColVector& qdot = vpColVector());

  //! Joint-space mass matrix M(q) (dof x dof) [kg m^2].
  vpMatrix mass_matrix() const;
  //! h(q, qd) = C(q, qd) qd + g(q) [N m].
  vpColVector bias_torque() const;
  //! g(q): the torque that holds the arm still against gravity [N m].
  vpColVector gravity_torque() const;
  //! Pose of e in f, from DART's bodies.
  vpHomogeneousMatrix fMe() const;
  //! Geometric Jacobian of e in f (6 x dof, rows v then omega: vpRobot::get_fJe's order).
  vpMatrix fJe() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vistask::robots
