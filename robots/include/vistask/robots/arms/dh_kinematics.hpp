#pragma once
//! \file arms/dh_kinematics.hpp
//! Serial arms described by standard (distal) Denavit-Hartenberg parameters.

#include <string>
#include <vector>

#include <vistask/robots/arms/kinematics.hpp>

namespace vistask::robots {

//! One revolute joint in standard (distal) DH form, whose link transform is
//! T_i = Rz(theta_offset + q_i) Tz(d) Tx(a) Rx(alpha).
struct DhJoint {
  //! Link length along x_i [m].
  double a{0.0};
  //! Link twist about x_i [rad].
  double alpha{0.0};
  //! Link offset along z_{i-1} [m].
  double d{0.0};
  //! Constant added to the joint position: theta_i = theta_offset + q_i [rad].
  double theta_offset{0.0};
  //! Lower joint position limit [rad].
  double q_min{-3.14159265358979};
  //! Upper joint position limit [rad].
  double q_max{3.14159265358979};
  //! Joint speed limit [rad/s], positive.
  double qdot_max{1.0};
};

//! An arm given by a chain of DhJoint, with fMe = fM0 * T_1 ... T_n * flange_Me.
class DhKinematics : public ArmKinematics {
 public:
  //! Throws vistask::Error on an empty chain, q_min >= q_max or qdot_max <= 0 (naming the
  //! joint index), or non-finite parameters.
  //! \param name the arm's name.
  //! \param joints the DH chain from the base to the flange, joint 1 first.
  //! \param fM0 pose of the DH frame 0 in the base frame f.
  //! \param flange_Me pose of e in the last DH frame n (tool or flange offset).
  DhKinematics(std::string name, std::vector<DhJoint> joints,
               const vpHomogeneousMatrix& fM0 = vpHomogeneousMatrix(),
               const vpHomogeneousMatrix& flange_Me = vpHomogeneousMatrix());

  std::string name() const override { return name_; }
  unsigned dof() const override { return static_cast<unsigned>(joints_.size()); }
  vpHomogeneousMatrix fMe(const vpColVector& q) const override;
  //! Analytic: column i is [z_{i-1} x (p_e - o_{i-1}); z_{i-1}] in f.
  vpMatrix fJe(const vpColVector& q) const override;
  vpColVector q_min() const override;
  vpColVector q_max() const override;
  vpColVector qdot_max() const override;

  //! The joints of the chain.
  const std::vector<DhJoint>& joints() const { return joints_; }
  //! Pose of DH frame 0 in f.
  const vpHomogeneousMatrix& fM0() const { return fM0_; }
  //! Pose of e in the last DH frame.
  const vpHomogeneousMatrix& flange_Me() const { return flange_Me_; }
  //! Link transform T_i = (i-1)M(i) of joint i (0-based index) at joint position q_i.
  vpHomogeneousMatrix link_transform(unsigned i, double q_i) const;

 private:
  std::string name_;
  std::vector<DhJoint> joints_;
  vpHomogeneousMatrix fM0_;
  vpHomogeneousMatrix flange_Me_;
};

}  // namespace vistask::robots
