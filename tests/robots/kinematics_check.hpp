#pragma once
//! \file kinematics_check.hpp
//! Test helpers: central finite differences of forward kinematics, seeded random joints.

#include <random>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/core/vpRotationMatrix.h>
#include <visp3/core/vpThetaUVector.h>

#include <vistask/robots/arms/kinematics.hpp>

namespace vistask::robots::testing {

//! J_fe by central differences of fMe: linear part from the origin of e, angular part
//! from the log of dR = R(q + h) R(q - h)^T, all in f.
inline vpMatrix numeric_fJe(const ArmKinematics& arm, const vpColVector& q, double h = 1e-6) {
  const unsigned n = arm.dof();
  vpMatrix J(6, n);
  for (unsigned j = 0; j < n; ++j) {
    vpColVector qp = q, qm = q;
    qp[j] += h;
    qm[j] -= h;
    const vpHomogeneousMatrix Mp = arm.fMe(qp), Mm = arm.fMe(qm);
    const vpThetaUVector tu(Mp.getRotationMatrix() * Mm.getRotationMatrix().inverse());
    for (unsigned r = 0; r < 3; ++r) {
      J[r][j] = (Mp[r][3] - Mm[r][3]) / (2 * h);
      J[r + 3][j] = tu[r] / (2 * h);
    }
  }
  return J;
}

//! Uniform joint positions within the limits, shrunk by a margin, from a seeded engine.
inline vpColVector random_q(const ArmKinematics& arm, std::mt19937& rng, double margin = 1e-3) {
  const vpColVector lo = arm.q_min(), hi = arm.q_max();
  vpColVector q(arm.dof());
  for (unsigned i = 0; i < arm.dof(); ++i) {
    std::uniform_real_distribution<double> u(lo[i] + margin, hi[i] - margin);
    q[i] = u(rng);
  }
  return q;
}

//! Largest absolute entry of A - B.
inline double max_abs_diff(const vpMatrix& A, const vpMatrix& B) {
  double m = 0;
  for (unsigned r = 0; r < A.getRows(); ++r)
    for (unsigned c = 0; c < A.getCols(); ++c) m = std::max(m, std::abs(A[r][c] - B[r][c]));
  return m;
}

}  // namespace vistask::robots::testing
