#include <vistask/robots/arms/dh_kinematics.hpp>

#include <cmath>
#include <sstream>
#include <utility>

#include <visp3/core/vpRotationMatrix.h>
#include <visp3/core/vpTranslationVector.h>

#include <vistask/core/error.hpp>

namespace vistask::robots {

namespace {

void fail(const std::string& arm, const std::string& what) {
  throw Error("DhKinematics \"" + arm + "\": " + what);
}

std::string joint_value(unsigned i, const char* field, double value) {
  std::ostringstream os;
  os << "joint " << i << " " << field << " = " << value;
  return os.str();
}

}  // namespace

DhKinematics::DhKinematics(std::string name, std::vector<DhJoint> joints,
                           const vpHomogeneousMatrix& fM0, const vpHomogeneousMatrix& flange_Me)
    : name_(std::move(name)), joints_(std::move(joints)), fM0_(fM0), flange_Me_(flange_Me) {
  if (joints_.empty()) fail(name_, "empty joint chain");
  for (unsigned i = 0; i < joints_.size(); ++i) {
    const DhJoint& j = joints_[i];
    for (double v : {j.a, j.alpha, j.d, j.theta_offset, j.q_min, j.q_max, j.qdot_max}) {
      if (!std::isfinite(v))
        fail(name_, "joint " + std::to_string(i) + " has a non-finite parameter");
    }
    if (!(j.q_min < j.q_max)) {
      fail(name_,
           joint_value(i, "q_min", j.q_min) + " is not below q_max = " + std::to_string(j.q_max));
    }
    if (!(j.qdot_max > 0.0))
      fail(name_, joint_value(i, "qdot_max", j.qdot_max) + " is not positive");
  }
  if (!fM0_.isAnHomogeneousMatrix()) fail(name_, "fM0 is not a rigid transform");
  if (!flange_Me_.isAnHomogeneousMatrix()) fail(name_, "flange_Me is not a rigid transform");
}

vpHomogeneousMatrix DhKinematics::link_transform(unsigned i, double q_i) const {
  const DhJoint& j = joints_.at(i);
  const double th = j.theta_offset + q_i;
  const double ct = std::cos(th), st = std::sin(th);
  const double ca = std::cos(j.alpha), sa = std::sin(j.alpha);
  vpHomogeneousMatrix T;
  // clang-format off
  T[0][0] = ct; T[0][1] = -st * ca; T[0][2] = st * sa;  T[0][3] = j.a * ct;
  T[1][0] = st; T[1][1] = ct * ca;  T[1][2] = -ct * sa; T[1][3] = j.a * st;
  T[2][0] = 0;  T[2][1] = sa;       T[2][2] = ca;       T[2][3] = j.d;
  // clang-format on
  return T;
}

vpHomogeneousMatrix DhKinematics::fMe(const vpColVector& q) const {
  vpHomogeneousMatrix fMi = fM0_;
  for (unsigned i = 0; i < joints_.size(); ++i) fMi = fMi * link_transform(i, q[i]);
  return fMi * flange_Me_;
}

vpMatrix DhKinematics::fJe(const vpColVector& q) const {
  const unsigned n = dof();
  // Axis z_{i-1} and origin o_{i-1} of the frame before each joint, in f.
  std::vector<vpColVector> z(n, vpColVector(3)), o(n, vpColVector(3));
  vpHomogeneousMatrix fMi = fM0_;
  for (unsigned i = 0; i < n; ++i) {
    for (unsigned r = 0; r < 3; ++r) {
      z[i][r] = fMi[r][2];
      o[i][r] = fMi[r][3];
    }
    fMi = fMi * link_transform(i, q[i]);
  }
  const vpHomogeneousMatrix fMe = fMi * flange_Me_;
  vpColVector p_e(3);
  for (unsigned r = 0; r < 3; ++r) p_e[r] = fMe[r][3];

  vpMatrix J(6, n);
  for (unsigned i = 0; i < n; ++i) {
    const vpColVector v = vpColVector::crossProd(z[i], p_e - o[i]);
    for (unsigned r = 0; r < 3; ++r) {
      J[r][i] = v[r];
      J[r + 3][i] = z[i][r];
    }
  }
  return J;
}

vpColVector DhKinematics::q_min() const {
  vpColVector v(dof());
  for (unsigned i = 0; i < dof(); ++i) v[i] = joints_[i].q_min;
  return v;
}

vpColVector DhKinematics::q_max() const {
  vpColVector v(dof());
  for (unsigned i = 0; i < dof(); ++i) v[i] = joints_[i].q_max;
  return v;
}

vpColVector DhKinematics::qdot_max() const {
  vpColVector v(dof());
  for (unsigned i = 0; i < dof(); ++i) v[i] = joints_[i].qdot_max;
  return v;
}

}  // namespace vistask::robots
