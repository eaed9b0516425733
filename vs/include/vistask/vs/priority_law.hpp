#pragma once
//! \file priority_law.hpp
//! Prioritised damped least squares for a task of several levels (tasks::Task, `a >> b`):
//! each level k asks for the error rate ė*_k = −λ e_k − ∂e_k/∂t and gets it only within the
//! null-space of the levels above it (Siciliano & Slotine 1991; Chiaverini 1997):
//!   q̇_0 = 0,  N_0 = I,
//!   q̇_k = q̇_{k−1} + (J_k N_{k−1})⁺_μ (ė*_k − J_k q̇_{k−1}),
//!   N_k = N_{k−1} − V_k V_kᵀ,
//! with V_k the right singular vectors of J_k N_{k−1} kept by the level's rank. Because V_k
//! spans a subspace of range(N_{k−1}), N_k stays an exact orthogonal projector whatever the
//! damping μ_k of each level, so a lower level never moves the rows of a higher one (to
//! round-off), even where damping is on. Each level is solved in an orthonormal basis of
//! what the levels above left free, so its problem is only as large as that null-space: by
//! the UVS law's Cholesky path when the level keeps every direction it can, or leaves one
//! out by deflation (see UvsLaw::compute), else by an eigen-decomposition.

#include <cstddef>
#include <vector>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpMatrix.h>

#include <vistask/vs/uvs_law.hpp>

namespace vistask::vs {

//! The rows of one priority level in the stacked Jacobian.
struct LevelRows {
  std::size_t offset{0};
  std::size_t rows{0};
  //! The rank the task gives the level (tasks::Task::rank); 0 means all it can have.
  std::size_t rank{0};
};

//! Per-level figures of the last computation.
struct LevelResult {
  //! Extreme kept singular values of J_k N_{k−1}, and the damping applied.
  double sigma_min{0.0}, sigma_max{0.0}, damping{0.0};
  //! Directions the level used (the rank of its projected Jacobian kept).
  std::size_t used{0};
};

class PriorityLaw {
 public:
  //! The same parameters as the single-level law (gain, damping schedule, floor, speed
  //! bound, applied to the whole prioritised command).
  explicit PriorityLaw(UvsParams params = {});
  const UvsParams& params() const { return params_; }

  //! q̇ into out.qdot (out.gain, sigma_* and damping of level 0). `de_dt` (size of e, or
  //! empty) is the feed-forward ∂e/∂t. Level 0 singular gives Singular (zero q̇); a lower
  //! level with nothing left to use is skipped. Never throws.
  void compute(const vpMatrix& J, const vpColVector& e, const vpColVector& de_dt,
               const std::vector<LevelRows>& levels, UvsResult& out,
               std::vector<LevelResult>* per_level = nullptr) const;

 private:
  UvsParams params_;
};

}  // namespace vistask::vs
