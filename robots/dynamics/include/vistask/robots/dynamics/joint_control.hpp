#pragma once
//! \file dynamics/joint_control.hpp
//! Joint-space torque laws for a DynamicArm: gravity compensation, and a joint PD about a
//! set point with gravity compensation, tau = g(q) + Kp (q_d - q) + Kd (qdot_d - qdot).

#include <visp3/core/vpColVector.h>

#include <vistask/robots/dynamics/dynamic_arm.hpp>

namespace vistask::robots {

//! Diagonal joint PD gains: kp [N m/rad], kd [N m s/rad], both >= 0, one per joint.
struct JointPdGains {
  vpColVector kp;
  vpColVector kd;
  //! Throws vistask::Error naming the joint on a size other than dof, a negative or a
  //! non-finite gain.
  void validate(unsigned dof) const;
};

//! The WAM's joint position gains of libbarrett's wam7w configuration, which are also the
//! thesis's bilateral gains (thesis Table 6.1): kp diag(900, 2500, 600, 500, 50, 50, 8),
//! kd diag(10, 20, 5, 2, 0.5, 0.5, 0.05).
JointPdGains barrett_wam_joint_gains();

//! g(q): the torque that holds the arm where it is.
vpColVector gravity_compensation(const DynamicArm& arm);

//! g(q) + Kp (q_d - q) + Kd (qdot_d - qdot); qdot_d empty means zero. Throws
//! vistask::Error on sizes other than the arm's dof or non-finite set points.
vpColVector joint_pd(const DynamicArm& arm, const JointPdGains& gains, const vpColVector& q_d,
                     const vpColVector& qdot_d = vpColVector());

}  // namespace vistask::robots
