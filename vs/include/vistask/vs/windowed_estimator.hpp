#pragma once
//! \file windowed_estimator.hpp
//! A windowed least-squares estimate of the visual-motor Jacobian: the Ĵ that best explains
//! the last N pairs (Δq_i, Δe_i), regularised towards the previous estimate so that
//! directions the recent motion did not excite keep their value:
//!   Ĵ = argmin Σ_i ‖Δe_i − Ĵ Δq_i‖² + ρ ‖Ĵ − Ĵ_prev‖²_F
//!     = (ΔE ΔQᵀ + ρ Ĵ_prev)(ΔQ ΔQᵀ + ρ I)⁻¹.
//! Where Broyden follows the latest secant (and its noise), the window averages the noise of
//! N secants (Sutanto et al. 1998; Farahmand, Shademan & Jägersand 2007 for local
//! least-squares Jacobian estimation).

#include <cstddef>
#include <deque>

#include <vistask/vs/jacobian_estimator.hpp>

namespace vistask::vs {

struct WindowedParams {
  //! Pairs kept, >= 1.
  std::size_t window{6};
  //! ρ relative to the mean ‖Δq‖² of the window, > 0: the pull towards the previous Ĵ.
  double regularisation{1.0};
  //! ‖Δq‖ below which a pair is not kept [rad or m], >= 0.
  double min_step{0.02};
  //! Condition number σ_1 / σ_rank above which an update is rejected if it is worse than
  //! the current one, >= 1.
  double max_condition{1e4};
  //! Throws vistask::Error naming the bad value.
  void validate() const;
};

class WindowedEstimator final : public JacobianEstimator {
 public:
  //! Validates params (throws vistask::Error).
  explicit WindowedEstimator(WindowedParams params = {});
  void reset(const vpMatrix& J0, std::size_t rank = 0) override;
  void clear() override;
  bool initialised() const override { return initialised_; }
  const vpMatrix& jacobian() const override { return J_; }
  double min_step() const override { return params_.min_step; }
  UpdateStatus update(const vpColVector& dq, const vpColVector& de) override;
  //! Pairs currently in the window.
  std::size_t pairs() const { return dq_.size(); }
  const WindowedParams& params() const { return params_; }

 private:
  WindowedParams params_;
  bool initialised_{false};
  std::size_t rank_{0};
  vpMatrix J_;
  std::deque<vpColVector> dq_, de_;
};

}  // namespace vistask::vs
