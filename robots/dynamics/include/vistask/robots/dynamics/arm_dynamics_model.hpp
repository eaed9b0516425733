#pragma once
//! \file dynamics/arm_dynamics_model.hpp
//! The mass properties of the simulated arms: one rigid body per link, in the frames of
//! their kinematic models, with the joints' torque limits and friction. Values only; the
//! DART plant that integrates them is DynamicArm (dynamics/dynamic_arm.hpp).

#include <string>
#include <vector>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/core/vpTranslationVector.h>

#include <vistask/robots/arms/dh_kinematics.hpp>

namespace vistask::robots {

//! The mass properties of one rigid link, in its own frame (DH frame i for link i).
struct LinkInertia {
  //! Mass [kg], > 0.
  double mass{0.0};
  //! Centre of mass in the link frame [m].
  vpTranslationVector com;
  //! Inertia tensor about the centre of mass, axes of the link frame [kg m^2]: symmetric,
  //! positive definite, its principal moments obeying the triangle inequality.
  vpMatrix inertia{vpMatrix(3, 3, 0.0)};
  //! Throws vistask::Error starting with `owner` on a mass <= 0, a non-finite value, or an
  //! inertia that is not symmetric positive definite or violates the triangle inequality.
  void validate(const std::string& owner) const;
};

//! A serial arm with the masses of its links: the kinematic chain of robots/arms (the same
//! joint order, limits and end-effector frame), link i rigidly attached to DH frame i.
struct ArmDynamicsModel {
  //! The chain; link i moves with DH frame i (i = 1..n).
  DhKinematics kinematics;
  //! One per joint: links[i] is the link that joint i moves.
  std::vector<LinkInertia> links;
  //! Joint torque limits, positive [N m] (dim dof).
  vpColVector tau_max;
  //! Viscous joint friction [N m s/rad], >= 0 (dim dof).
  vpColVector viscous_friction;
  //! Coulomb joint friction [N m], >= 0 (dim dof).
  vpColVector coulomb_friction;
  //! Where the values come from, for the docs and reports.
  std::string source;

  //! Throws vistask::Error naming the link or joint on a size mismatch, a mass <= 0, a
  //! non-finite value, an inertia that is not symmetric positive definite or violates the
  //! triangle inequality, a torque limit <= 0 or a negative friction.
  void validate() const;
  //! Sum of the link masses [kg].
  double total_mass() const;
};

//! The inertia of a uniform solid cylinder of `mass` [kg] and `radius` [m] whose axis joins
//! the points `from` and `to` of a link frame [m]; its centre of mass is their midpoint. A
//! segment shorter than the radius gives a solid sphere of that radius.
//! The inertia of a uniform solid box of `mass` [kg] and extents `size` [m] along the axes
//! of a frame centred on it (centre of mass at `centre`).
LinkInertia uniform_box(double mass, const vpTranslationVector& size,
                        const vpTranslationVector& centre = vpTranslationVector(0, 0, 0));

LinkInertia uniform_cylinder(double mass, double radius, const vpTranslationVector& from,
                             const vpTranslationVector& to);

//! Barrett WAM 7-DOF (the kinematics of barrett_wam()): Barrett's inertial specifications
//! of September 2008 for links 1-7 (masses, centres of mass and inertias about them in the
//! DH link frames, as published in libbarrett's wam7w configuration); torque limits the
//! control-signal limits of that configuration plus the largest gravity torque of each joint
//! (25, 50, 25, 25, 6, 6, 5 N m). Motor rotor inertias are not included (Barrett does not
//! publish them per joint).
ArmDynamicsModel barrett_wam_dynamics();

//! Kinova JACO2 j2n6s300 (the kinematics of kinova_jaco()): the link masses of Kinova's
//! j2n6s300 description (kinova-ros), the hand's with its three fingers; Kinova publishes
//! no centres of mass or inertias in the DH frames, so each link is a uniform cylinder of
//! radius 0.04 m between the origins of its DH frames (uniform_cylinder). Torque limits:
//! the peak torques of Kinova's actuator specifications, 30.5 N m for the KA-75+ of joints
//! 1-3 and 6.8 N m for the KA-58 of joints 4-6.
ArmDynamicsModel kinova_jaco_dynamics();

//! Adept Viper 850 as a DH chain equal to ViSP's vpViper850 model (viper850_dh()). Adept
//! publishes the arm's 28 kg only: 22 kg of it is spread over the moving links (8, 6, 4,
//! 2.5, 1, 0.5 kg, the rest being the fixed base), each a uniform cylinder of radius 0.06 m
//! between the origins of its DH frames; the torque limits (150, 150, 80, 20, 20, 10 N m)
//! are at least twice the largest gravity torque of each joint over its range.
ArmDynamicsModel viper850_dynamics();

//! ViSP's vpViper850 kinematics as standard DH (vpViper's own table, flange at d6): the
//! same fMe as Viper850Kinematics to rounding, the same limits, qdot_max 2 rad/s.
DhKinematics viper850_dh();

}  // namespace vistask::robots
