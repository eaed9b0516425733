#pragma once
//! \file arms/joint_drive.hpp
//! How a SimulatedArm's joints follow a velocity command over one sampling period. Without
//! a drive the arm integrates the command exactly (q += qdot dt); a drive puts a plant in
//! between, e.g. an arm with inertia under an inner torque loop (robots/dynamics).

#include <visp3/core/vpColVector.h>

namespace vistask::robots {

//! The joint state at the end of a period.
struct JointDriveState {
  vpColVector q;     //!< joint positions [rad]
  vpColVector qdot;  //!< joint velocities, as measured [rad/s]
  //! True when a joint was stopped at a position limit during the period.
  bool joint_limit_reached{false};
};

//! A joint-velocity plant: given a command, it moves the joints for one period.
class JointDrive {
 public:
  virtual ~JointDrive() = default;
  //! Places the joints at q, at rest (SimulatedArm::init and setPosition). q is within
  //! the limits and of the arm's size (the arm checks it).
  virtual void reset(const vpColVector& q) = 0;
  //! Follows qdot_command (finite, within the speed limits: the arm saturates it) for dt
  //! seconds from the state the drive is in; returns the state at the end.
  virtual JointDriveState follow(const vpColVector& qdot_command, double dt) = 0;
};

}  // namespace vistask::robots
