#pragma once
//! \file arms/kinematics.hpp
//! The kinematic model of a serial arm: forward kinematics, geometric Jacobian and joint
//! limits, and the inverse kinematics on any such model. A model is a const value; the
//! joint state lives in the robot (SimulatedArm).

#include <optional>
#include <string>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMatrix.h>

namespace vistask::robots {

//! Forward kinematics and limits of a serial arm with revolute joints; frames: f base, e
//! end-effector (flange, or tool if one is part of the model).
class ArmKinematics {
 public:
  virtual ~ArmKinematics() = default;

  //! Model name, e.g. "barrett_wam".
  virtual std::string name() const = 0;
  //! Number of joints.
  virtual unsigned dof() const = 0;
  //! Pose of the end-effector in the base frame at joint positions q (dim dof, rad).
  virtual vpHomogeneousMatrix fMe(const vpColVector& q) const = 0;
  //! Geometric Jacobian J_fe (6 x dof): rows 0-2 the linear velocity of the origin of e,
  //! rows 3-5 the angular velocity of e, both expressed in f (vpRobot::get_fJe).
  virtual vpMatrix fJe(const vpColVector& q) const = 0;
  //! Lower joint position limits (dim dof, rad).
  virtual vpColVector q_min() const = 0;
  //! Upper joint position limits (dim dof, rad).
  virtual vpColVector q_max() const = 0;
  //! Joint speed limits, positive (dim dof, rad/s).
  virtual vpColVector qdot_max() const = 0;
};

//! Joints reaching wMe_desired (the end-effector pose in the base frame) by damped
//! Gauss-Newton steps from q_seed within the joint limits; a redundant arm's null space is
//! pulled towards the middle of the joint ranges. Nothing when the pose error stays above
//! 1e-6 m / 1e-6 rad.
std::optional<vpColVector> solve_ik(const ArmKinematics& arm,
                                    const vpHomogeneousMatrix& wMe_desired,
                                    const vpColVector& q_seed, unsigned max_iterations = 500);

}  // namespace vistask::robots
