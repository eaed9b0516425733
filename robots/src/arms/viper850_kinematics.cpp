#include <vistask/robots/arms/viper850_kinematics.hpp>

#include <string>

#include <visp3/core/vpRotationMatrix.h>

#include <vistask/core/error.hpp>

namespace vistask::robots {

Viper850Kinematics::Viper850Kinematics(double qdot_max) : qdot_max_(6, qdot_max) {
  if (!(qdot_max > 0.0)) {
    throw Error("Viper850Kinematics: qdot_max = " + std::to_string(qdot_max) + " is not positive");
  }
}

vpHomogeneousMatrix Viper850Kinematics::fMe(const vpColVector& q) const {
  vpHomogeneousMatrix fMe;
  model_.get_fMe(q, fMe);
  return fMe;
}

vpMatrix Viper850Kinematics::fJe(const vpColVector& q) const {
  vpMatrix eJe;
  model_.get_eJe(q, eJe);
  const vpRotationMatrix fRe = fMe(q).getRotationMatrix();
  vpMatrix R6(6, 6, 0.0);
  for (unsigned r = 0; r < 3; ++r) {
    for (unsigned c = 0; c < 3; ++c) R6[r][c] = R6[r + 3][c + 3] = fRe[r][c];
  }
  return R6 * eJe;
}

}  // namespace vistask::robots
