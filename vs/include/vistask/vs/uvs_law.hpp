#pragma once
//! \file uvs_law.hpp
//! The uncalibrated visual servoing law, thesis eq. 3.4, q̇ = −λ Ĵ⁺ e, made safe near
//! singularities by damped least squares q̇ = −λ (ĴᵀĴ + μ² I)⁻¹ Ĵᵀ e with a damping that
//! turns on smoothly as σ_min falls (Chiaverini 1997; Maciejewski & Klein 1988), and bounded
//! by a speed saturation that keeps the direction (UvsParams::max_speed). Per-joint limits
//! on the command are applied afterwards by vs::shape_command.

#include <cstddef>
#include <optional>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpMatrix.h>

#include <vistask/vs/adaptive_gain.hpp>

namespace vistask::vs {

//! Parameters of the UVS law. Singular-value thresholds are relative to σ_max(Ĵ), so they do
//! not depend on the units of Ĵ (px/rad, px/m).
struct UvsParams {
  //! Constant gain λ [1/s], > 0; used when `adaptive` is unset. The default 3 /s (λ dt =
  //! 0.12 at the loop's default dt of 0.04 s, well inside the 0 < λ dt < 2 of a discrete
  //! loop) converges a stage in tens of steps, well within a stage's default 300; with
  //! Broyden it also makes each step move enough for the secants to rise above the pixel
  //! noise. ViSP's tutorials use 0.5 with calibrated interaction matrices, which at dt
  //! 0.04 s takes about 200 steps to go from 20 px to 1 px (docs/servo_tuning.md).
  double lambda{3.0};
  //! Adaptive gain replacing `lambda`, evaluated like vpServo's vpAdaptiveGain on
  //! ‖Ĵ⁺e‖∞, the command before the gain (so its slope is in the command's units, the same
  //! whether e is in pixels or in normalised coordinates).
  std::optional<AdaptiveGain> adaptive;
  //! Damping starts when σ_min/σ_max falls below this, in [0, 1]:
  //! μ² = (1 − (r/ε)²) (μ_max σ_max)² for r = σ_min/σ_max < ε, else 0.
  double singular_threshold{1e-2};
  //! μ_max / σ_max, the damping reached when σ_min is 0; >= 0.
  double max_damping{1e-2};
  //! σ_min/σ_max below which Ĵ counts as singular and the command is zero, in
  //! [0, singular_threshold]; 0 declares only a zero Ĵ singular.
  double singular_floor{1e-6};
  //! Largest |q̇_i| the law commands [rad/s or m/s], > 0: a larger command is scaled as a
  //! whole, keeping its direction, so a large error (or a nearly singular Ĵ) never gives an
  //! unbounded velocity. The default, 1 rad/s (1 m/s for a twist), is of the order of the
  //! joint speed limits of the arms simulated here (0.63 to 2.5 rad/s) and of
  //! vpSimulatorCamera's (1 m/s, 90°/s). Infinity removes the bound, explicitly. In a
  //! ServoLoop the bound is applied to the whole command instead (see ServoParams).
  double max_speed{1.0};
  //! Throws vistask::Error naming the bad value.
  void validate() const;
};

//! What the law decided.
enum class UvsStatus {
  Ok,            //!< qdot holds the command
  Singular,      //!< σ_min/σ_max < singular_floor: qdot is zero
  InvalidInput,  //!< empty Ĵ, size mismatch (e, qdot_max) or non-finite input: qdot is zero
};

//! The command and the numbers behind it.
struct UvsResult {
  UvsStatus status{UvsStatus::Ok};
  //! The command q̇ (size cols of Ĵ) [rad/s or m/s].
  vpColVector qdot;
  //! The gain λ used.
  double gain{0.0};
  //! Estimates of the smallest and largest of the min(rows, cols) singular values of Ĵ.
  double sigma_min{0.0};
  double sigma_max{0.0};
  //! σ_max / σ_min (infinite when σ_min is 0).
  double condition{0.0};
  //! Damping μ applied (0 when well conditioned), in the units of Ĵ.
  double damping{0.0};
  //! True when max_speed scaled the command down.
  bool saturated{false};
  bool ok() const { return status == UvsStatus::Ok; }
  bool singular() const { return status == UvsStatus::Singular; }
};

//! Scales qdot as a whole so that every |q̇_i| <= max_speed, keeping its direction; true
//! when it scaled. Never throws.
bool saturate_speed(vpColVector& qdot, double max_speed);

//! The UVS law, thesis eq. 3.4. Stateless: one Cholesky factorisation of the smaller Gram
//! matrix (ĴᵀĴ or ĴĴᵀ) per call (two when damping is on), in fixed storage (no heap) when
//! min(rows, cols) <= 12 (<= 8 for the eigen-decomposition of the rank-limited path below).
//! σ_min and σ_max are Rayleigh-quotient estimates from inverse and power iteration (a few
//! digits; σ_max from below, σ_min from above).
class UvsLaw {
 public:
  //! Validates params (throws vistask::Error).
  explicit UvsLaw(UvsParams params = {});
  const UvsParams& params() const { return params_; }

  //! q̇ for Jacobian J (m x n) and error e (size m) into out, reusing out.qdot's storage.
  //! `rank` is the rank the task gives J (tasks::Task::rank): how many independent motions
  //! it constrains; 0 means min(rows, cols). A task that fixes a 6-DOF pose, run on a
  //! 7-joint arm, has rank 6: its Ĵ is rank-deficient by construction. With
  //! 0 < rank < min(rows, cols) the law works on the `rank` largest singular values (σ_min
  //! above is then σ_rank) and leaves the other directions out of the command. When one
  //! direction is left out of a tall J (rank = cols − 1, up to 12 columns) and it is
  //! clearly the smallest (a structural null direction), the law finds it by inverse
  //! iteration, certified by its residual, and runs the Cholesky path on the Gram matrix
  //! with that direction deflated (σ estimates as above, within a few tenths of a percent);
  //! otherwise through an eigen-decomposition of the Gram matrix (σ exact). Never throws.
  void compute(const vpMatrix& J, const vpColVector& e, std::size_t rank, UvsResult& out) const;
  //! Convenience returning a fresh result.
  UvsResult compute(const vpMatrix& J, const vpColVector& e, std::size_t rank = 0) const;

 private:
  UvsParams params_;
};

}  // namespace vistask::vs
