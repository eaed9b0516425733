#pragma once
//! \file broyden.hpp
//! Online estimation of the visual-motor Jacobian Ĵ (rows: task error rows, columns: joints)
//! by Broyden's rank-one update with forgetting factor, thesis eq. 3.5:
//!   Ĵ ← Ĵ + α (Δe − Ĵ Δq) Δqᵀ / (Δqᵀ Δq).

#include <string>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpMatrix.h>

#include <vistask/vs/jacobian_estimator.hpp>

namespace vistask::vs {

//! Parameters of the Broyden estimator.
struct BroydenParams {
  //! Forgetting factor α of thesis eq. 3.5, in (0, 1]; 1 fits the latest (Δq, Δe) exactly.
  //! The default 0.25 lets each secant move Ĵ a quarter of the way, so that the pixel noise
  //! of one secant is averaged with about the last four (1 follows noise; docs/servo_tuning.md).
  double alpha{0.25};
  //! ‖Δq‖ below which no update is made (the secant is noise-dominated) [rad or m], >= 0.
  //! ServoLoop keeps the start of the secant until the joints have moved this far, so a
  //! larger value averages pixel noise over a longer baseline. The default, 0.02 rad, is a
  //! baseline over which the hexagon grasp's features move by several pixels on the
  //! simulated arms, so 0.3 px of noise is a few percent of a secant; a tiny baseline (the
  //! former 1e-6) lets a 0.2 px noise draw dominate Δe and the loop stalls.
  double min_step{0.02};
  //! Condition number σ_max/σ_min of Ĵ above which an update is rejected if it also makes
  //! the condition worse than before; >= 1 (infinity disables the guard).
  double max_condition{1e4};

  //! Dead zone on the secant residual ‖Δe − Ĵ Δq‖ [px], >= 0: an update is made only when
  //! the motion is explained worse than this, so that pixel noise alone does not move Ĵ
  //! (the dead-zone modification of adaptive estimators). Set it a few times the expected
  //! norm of the noise on Δe (about sigma_px * sqrt(2 * rows)); 0 disables it.
  double residual_deadzone{0.0};
  //! Throws vistask::Error naming the bad value.
  void validate() const;
};

//! Broyden estimator of Ĵ (thesis eq. 3.5) with conditioning guard. The guard tracks Weyl
//! bounds on the singular values across cheap rank-one updates and computes the exact
//! singular range only when the bound cannot prove the condition acceptable, so most
//! updates cost O(rows·cols) and allocate nothing. An update that could give a non-finite
//! entry (a step so small that 1/‖Δq‖² overflows, which min_step = 0 and max_condition =
//! infinity would otherwise let through) is refused with RejectedNonFinite and the old Ĵ
//! kept, so Ĵ is always finite. The guard measures the condition as
//! σ_1 / σ_rank with the rank given to reset(), so that a rank-deficient-by-construction Ĵ
//! (a 6-DOF task on a 7-joint arm) is not taken for an ill-conditioned one.
class BroydenEstimator final : public JacobianEstimator {
 public:
  //! Validates params (throws vistask::Error).
  explicit BroydenEstimator(BroydenParams params = {});

  //! Starts from J0 (e.g. from exploratory motions); throws vistask::Error when J0 is empty
  //! or has a non-finite element.
  void reset(const vpMatrix& J0, std::size_t rank = 0) override;
  //! Forgets Ĵ (initialised() becomes false).
  void clear() override;
  //! True once reset() has been given a Jacobian.
  bool initialised() const override { return initialised_; }
  //! The current estimate Ĵ (rows x cols); empty when not initialised.
  const vpMatrix& jacobian() const override { return J_; }
  double min_step() const override { return params_.min_step; }
  //! An upper bound on the condition number of Ĵ (exact right after reset or a guarded
  //! update).
  double condition_bound() const;
  const BroydenParams& params() const { return params_; }

  //! One update from the joint displacement dq (size cols) and the resulting error change de
  //! (size rows). Never throws; Ĵ is left bit-for-bit unchanged unless Updated is returned.
  UpdateStatus update(const vpColVector& dq, const vpColVector& de) override;

 private:
  BroydenParams params_;
  unsigned rank_{0};
  bool initialised_{false};
  vpMatrix J_;
  vpMatrix candidate_;        // preallocated: the guarded update is computed here
  vpColVector residual_;      // preallocated: Δe − Ĵ Δq
  double sigma_max_ub_{0.0};  // upper bound on σ_max(Ĵ)
  double sigma_min_lb_{0.0};  // lower bound on σ_min(Ĵ)
  bool exact_{false};         // bounds are the exact values
};

}  // namespace vistask::vs
