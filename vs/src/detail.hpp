#pragma once
//! \file detail.hpp
//! Private helpers of vistask::vs: Eigen views of ViSP storage, the singular values of a
//! Jacobian through its smaller Gram matrix, and message formatting. Not installed.

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpMatrix.h>
#include <Eigen/Dense>

namespace vistask::vs::detail {

using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using MatMap = Eigen::Map<RowMat>;
using CMatMap = Eigen::Map<const RowMat>;
using VecMap = Eigen::Map<Eigen::VectorXd>;
using CVecMap = Eigen::Map<const Eigen::VectorXd>;

//! Largest Gram matrix held in fixed storage (no heap); larger ones fall back to the heap.
constexpr int kMaxSmall = 8;
using SmallMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxSmall, kMaxSmall>;
using SmallVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxSmall, 1>;

// vpMatrix / vpColVector store their elements contiguously, row-major.
inline CMatMap map(const vpMatrix& m) {
  return CMatMap(m.data, static_cast<Eigen::Index>(m.getRows()),
                 static_cast<Eigen::Index>(m.getCols()));
}
inline MatMap map(vpMatrix& m) {
  return MatMap(m.data, static_cast<Eigen::Index>(m.getRows()),
                static_cast<Eigen::Index>(m.getCols()));
}
inline CVecMap map(const vpColVector& v) {
  return CVecMap(v.data, static_cast<Eigen::Index>(v.size()));
}
inline VecMap map(vpColVector& v) {
  return VecMap(v.data, static_cast<Eigen::Index>(v.size()));
}

inline bool all_finite(const double* p, unsigned n) {
  for (unsigned i = 0; i < n; ++i)
    if (!std::isfinite(p[i])) return false;
  return true;
}

//! Extreme singular values of a matrix (of its min(rows, cols) singular values).
struct SingularRange {
  double sigma_min{0.0};
  double sigma_max{0.0};
  //! sigma_max / sigma_min, infinite when sigma_min is 0.
  double condition() const {
    return sigma_min > 0.0 ? sigma_max / sigma_min : std::numeric_limits<double>::infinity();
  }
};

template <class Mat>
SingularRange singular_range_impl(const CMatMap& J, unsigned rank) {
  const bool tall = J.rows() >= J.cols();
  const Eigen::Index k = tall ? J.cols() : J.rows();
  Mat G(k, k);
  if (tall)
    G.noalias() = J.transpose() * J;
  else
    G.noalias() = J * J.transpose();
  Eigen::SelfAdjointEigenSolver<Mat> es(G, Eigen::EigenvaluesOnly);
  const auto& l = es.eigenvalues();
  const Eigen::Index low = rank > 0 && rank < k ? k - static_cast<Eigen::Index>(rank) : 0;
  return {std::sqrt(std::max(l(low), 0.0)), std::sqrt(std::max(l(k - 1), 0.0))};
}

//! Singular values from the eigenvalues of the smaller Gram matrix (JᵀJ or JJᵀ). Squaring
//! limits the resolution of sigma_min to about 1e-8 sigma_max, enough for conditioning
//! guards. With 0 < rank < min(rows, cols), sigma_min is the rank-th largest singular
//! value. J must be finite and non-empty.
inline SingularRange singular_range(const CMatMap& J, unsigned rank = 0) {
  if (std::min(J.rows(), J.cols()) <= kMaxSmall) return singular_range_impl<SmallMat>(J, rank);
  return singular_range_impl<Eigen::MatrixXd>(J, rank);
}

inline std::string num(double x) {
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
}

}  // namespace vistask::vs::detail
