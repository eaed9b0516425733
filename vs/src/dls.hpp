#pragma once
//! \file dls.hpp
//! The damped least-squares kernel of the UVS law (uvs_law.cpp), which the priority law
//! runs on each level too. Not installed.

#include <cstddef>

#include <vistask/vs/uvs_law.hpp>

namespace vistask::vs::detail {

//! What the kernel found, as in UvsResult.
struct DlsFigures {
  UvsStatus status{UvsStatus::Ok};
  double sigma_min{0.0};
  double sigma_max{0.0};
  double condition{0.0};
  double damping{0.0};
};

//! q (size n) ← −gain (AᵀA + μ²I)⁻¹ Aᵀ r for A (m x n, row-major, finite) and r (size m),
//! with μ from the damping schedule of p on estimates of σ_min and σ_max. With `deflate`
//! (m >= n >= 3) the law keeps the n − 1 largest singular values only, σ_min is the
//! (n − 1)-th, and `left_out` (size n, when given) receives the unit direction it left
//! out. False only when `deflate` could not vouch for that direction: q and figures are
//! then untouched and the caller needs an eigen-decomposition. Status Singular: q is zero.
//! No heap when min(m, n) <= 12.
bool damped_least_squares(const double* A, std::size_t m, std::size_t n, const double* r,
                          const UvsParams& p, bool deflate, double gain, double* q,
                          DlsFigures& figures, double* left_out = nullptr);

}  // namespace vistask::vs::detail
