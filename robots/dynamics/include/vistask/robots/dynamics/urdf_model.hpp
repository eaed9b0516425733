#pragma once
//! \file dynamics/urdf_model.hpp
//! Arm models from URDF files, and the URDF of an ArmDynamicsModel.
//!
//! What is read: a serial chain of revolute joints (each with a fixed `<origin>`, any `<axis>`,
//! a `<limit>` with lower, upper, effort and velocity, and an optional `<dynamics>` with damping
//! and friction) from the root link to the end-effector link, the moving links each with an
//! `<inertial>`. Fixed joints may appear anywhere: the links they attach before the first
//! revolute joint are part of the base and do not move; the links they attach to a moving
//! link are lumped into its rigid body (masses, centres of mass and inertias combined, as
//! Gazebo's URDF conversion does; DART's loader welds them, the same rigid body). Visuals,
//! collisions, transmissions and
//! `<gazebo>` elements are ignored.
//!
//! What is refused, with a vistask::Error naming the file, the element and its line: a
//! missing or unreadable file, text that is not XML, no `<robot>`, a joint that is not
//! revolute or fixed (continuous, prismatic, floating, planar: the plant has revolute joints
//! with position limits only), a mimic joint, a moving link without `<inertial>`, a mass
//! <= 0, an inertia that is not symmetric positive definite, a revolute joint without
//! `<limit>` or without one of its four attributes, a malformed number, an unknown or
//! repeated link, and a tree whose movable joints do not form one chain (two fingers on a
//! hand, say: load the arm without them).
//!
//! The kinematics come back as DH parameters (DhKinematics), which DynamicArm and the
//! kinematic arms are built on. Any serial chain of revolute joints has a DH description
//! once the base and the end effector may be anywhere (fM0, flange_Me), so this subset loses
//! nothing kinematic; the price is that the DH frames are recomputed from the joint axes at
//! q = 0 (the common normal of consecutive axes; on intersecting axes x = z_{i-1} x z_i; on
//! parallel ones the normal through the previous origin), the link inertias are
//! re-expressed in those frames, and the table may differ from a hand-written one by the
//! usual DH freedoms (the sign of a, the direction of x on intersecting axes, the origin
//! along parallel axes) while fMe(q), M(q) and g(q) are the same. The URDF's link and joint
//! names are not kept: link i is the i-th moving body from the base. A general joint-tree
//! representation would keep them and allow branches, at the cost of a second kinematics
//! type beside DhKinematics throughout the robots module; a serial arm does not need it.
//!
//! DH's known weakness is nearly parallel axes: at an angle w apart and a distance r, their
//! common normal is about r / w away along the axes, and so are the DH frame and the centre
//! of mass of the link expressed in it. The kinematics stay exact to about 1e-11 m there,
//! but DART's rigid bodies sit at the DH frames, and M(q) loses about m (r / w)^2 * 1e-16
//! (measured against DART's own loader: 1.8e-7 kg m^2 for w = 1e-5 rad, r = 0.22 m,
//! m = 1.1 kg). Axes within UrdfLoadOptions::parallel_tolerance (default 1e-6 rad, where
//! the two errors are about equal) are taken as parallel instead: the model then turns
//! about an axis that is off the URDF's by at most that angle. Text with six or more
//! decimals of pi/2 lands below it.

#include <string>

#include <vistask/robots/dynamics/arm_dynamics_model.hpp>

namespace vistask::robots {

//! Options of load_urdf_model.
struct UrdfLoadOptions {
  //! The link that is the end-effector frame e: the last moving link or a link fixed to it.
  //! Empty: from the last moving link, follow fixed joints while a link has exactly one
  //! child, and take the link reached.
  std::string end_effector_link;
  //! Consecutive joint axes closer to parallel than this angle [rad] are taken as parallel
  //! (see the header comment), in [1e-12, 0.1).
  double parallel_tolerance{1e-6};
  //! Throws vistask::Error naming the bad value.
  void validate() const;
};

//! The arm of the URDF file at `path`: kinematics (named after `<robot name>`, base frame f
//! the root link's frame, joint limits from `<limit lower upper>`, qdot_max from its velocity),
//! link inertias in the DH frames, tau_max from `<limit effort>`, viscous and Coulomb friction
//! from `<dynamics damping friction>`, and source "URDF file " + path. Throws vistask::Error
//! naming the file (and, where there is one, the element and line) on any input the header
//! comment lists as refused, and on what ArmDynamicsModel::validate refuses.
ArmDynamicsModel load_urdf_model(const std::string& path, const UrdfLoadOptions& options = {});

//! The URDF text of `model`: a root link "world" (frame f) with a fixed joint to
//! "base_link", revolute joints joint1..jointn with links link1..linkn, and a fixed joint to
//! the link "ee" (frame e). URDF link i's frame is DH frame i-1 turned by theta_i (its
//! joint axis is z), so each `<inertial>` carries the pose of DH frame i in it and the
//! published inertias appear unchanged. Numbers are written to 12 significant digits and
//! values below 1e-12 in magnitude as 0, so that the text is stable; load_urdf_model of it
//! gives back the model to that precision (its source becomes the file's). Throws
//! vistask::Error on a model that ArmDynamicsModel::validate refuses.
std::string to_urdf(const ArmDynamicsModel& model);

//! The directory of the URDF files of the built-in arms, barrett_wam.urdf,
//! kinova_jaco.urdf and viper850.urdf (to_urdf of barrett_wam_dynamics(),
//! kinova_jaco_dynamics() and viper850_dynamics()): the source tree's robots/dynamics/models
//! while it exists (a build tree), else the installed `<prefix>/share/vistask/models`.
std::string urdf_model_directory();

}  // namespace vistask::robots
