#include <vistask/vs/uvs_law.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <vistask/core/error.hpp>

#include "detail.hpp"
#include "dls.hpp"

namespace vistask::vs {

void UvsParams::validate() const {
  using detail::num;
  if (!(std::isfinite(lambda) && lambda > 0.0))
    throw Error("UvsParams::lambda = " + num(lambda) + " must be finite and > 0");
  if (adaptive) adaptive->validate();
  if (!(singular_threshold >= 0.0 && singular_threshold <= 1.0))
    throw Error("UvsParams::singular_threshold = " + num(singular_threshold) +
                " must be in [0, 1]");
  if (!(std::isfinite(max_damping) && max_damping >= 0.0))
    throw Error("UvsParams::max_damping = " + num(max_damping) + " must be finite and >= 0");
  if (!(singular_floor >= 0.0 && singular_floor <= singular_threshold))
    throw Error("UvsParams::singular_floor = " + num(singular_floor) +
                " must be in [0, singular_threshold = " + num(singular_threshold) + "]");
  if (!(max_speed > 0.0))
    throw Error("UvsParams::max_speed = " + num(max_speed) +
                " must be > 0 (infinity removes the bound)");
}

bool saturate_speed(vpColVector& qdot, double max_speed) {
  const double largest = qdot.size() ? qdot.infinityNorm() : 0.0;
  if (!(largest > max_speed)) return false;
  qdot *= max_speed / largest;
  return true;
}

UvsLaw::UvsLaw(UvsParams params) : params_(std::move(params)) {
  params_.validate();
}

namespace {

void zero(UvsResult& out, UvsStatus status) {
  out.status = status;
  out.qdot = 0.0;
}

// Iterations of the power and inverse iterations estimating λ_max and λ_min of the Gram
// matrix. Their Rayleigh quotients converge like (λ2/λ1)^(2k): 4 iterations give a few
// digits even for clustered spectra, which is all the damping schedule needs.
constexpr int kIterations = 4;

// Small dense kernels on a k x k row-major buffer. At these sizes (k <= 12) hand-written
// loops beat Eigen's general (blocked) products and triangular solves several times over,
// and a size known at compile time (K > 0) lets the compiler unroll them; K = 0 takes the
// size at run time.
template <std::size_t K>
struct Gram {
  static_assert(K <= 16, "fixed Gram sizes are small");
  std::size_t k_;
  double* g;  // k x k, the Gram matrix (lower triangle used)
  double* l;  // k x k, its Cholesky factor (lower); the diagonal holds 1 / L(i, i)
  std::size_t size() const { return K > 0 ? K : k_; }
  double& G(std::size_t i, std::size_t j) { return g[i * size() + j]; }
  double& L(std::size_t i, std::size_t j) { return l[i * size() + j]; }

  // Copies the lower triangle of G into its upper one.
  void symmetrise() {
    const std::size_t k = size();
    for (std::size_t i = 0; i < k; ++i)
      for (std::size_t j = 0; j < i; ++j) G(j, i) = G(i, j);
  }
  // y = A x for a full k x k row-major A (G after symmetrise(), or its inverse): independent
  // rows, so unlike the triangular solves it is bound by throughput, not latency.
  void multiply(const double* A, const double* x, double* y) const {
    const std::size_t k = size();
    for (std::size_t i = 0; i < k; ++i) {
      double s = 0.0;
      for (std::size_t j = 0; j < k; ++j) s += A[i * k + j] * x[j];
      y[i] = s;
    }
  }
  void multiply(const double* x, double* y) const { multiply(g, x, y); }
  // inv ← (L Lᵀ)⁻¹ = L⁻ᵀ L⁻¹, full, from the factor of factor(); `t` (k x k) receives L⁻¹.
  // The columns of L⁻¹ are independent forward substitutions, computed row by row so that
  // they overlap.
  void invert(double* inv, double* t) {
    const std::size_t k = size();
    auto T = [&](std::size_t i, std::size_t j) -> double& { return t[i * k + j]; };
    for (std::size_t i = 0; i < k; ++i) {
      for (std::size_t j = 0; j < i; ++j) {
        double s = 0.0;
        for (std::size_t q = j; q < i; ++q) s -= L(i, q) * T(q, j);
        T(i, j) = s * L(i, i);
      }
      T(i, i) = L(i, i);
    }
    for (std::size_t i = 0; i < k; ++i)
      for (std::size_t j = 0; j <= i; ++j) {
        double s = 0.0;
        for (std::size_t q = i; q < k; ++q) s += T(q, i) * T(q, j);
        inv[i * k + j] = inv[j * k + i] = s;
      }
  }
  // Cholesky of G + mu2 I into L; false when not positive definite.
  bool factor(double mu2) {
    const std::size_t k = size();
    for (std::size_t j = 0; j < k; ++j) {
      double d = G(j, j) + mu2;
      for (std::size_t p = 0; p < j; ++p) d -= L(j, p) * L(j, p);
      if (!(d > 0.0) || !std::isfinite(d)) return false;
      const double inv = 1.0 / std::sqrt(d);
      L(j, j) = inv;
      for (std::size_t i = j + 1; i < k; ++i) {
        double s = G(i, j);
        for (std::size_t p = 0; p < j; ++p) s -= L(i, p) * L(j, p);
        L(i, j) = s * inv;
      }
    }
    return true;
  }
  // x ← L⁻ᵀ x.
  void back_solve(double* x) {
    const std::size_t k = size();
    for (std::size_t i = k; i-- > 0;) {
      double s = x[i];
      for (std::size_t p = i + 1; p < k; ++p) s -= L(p, i) * x[p];
      x[i] = s * L(i, i);
    }
  }
  // x ← (L Lᵀ)⁻¹ x.
  void solve(double* x) {
    const std::size_t k = size();
    for (std::size_t i = 0; i < k; ++i) {
      double s = x[i];
      for (std::size_t p = 0; p < i; ++p) s -= L(i, p) * x[p];
      x[i] = s * L(i, i);
    }
    for (std::size_t i = k; i-- > 0;) {
      double s = x[i];
      for (std::size_t p = i + 1; p < k; ++p) s -= L(p, i) * x[p];
      x[i] = s * L(i, i);
    }
  }
};

double dot(const double* a, const double* b, std::size_t k) {
  double s = 0.0;
  for (std::size_t i = 0; i < k; ++i) s += a[i] * b[i];
  return s;
}

// Normalises x; false when its norm is zero or not finite.
bool normalise(double* x, std::size_t k) {
  const double n = std::sqrt(dot(x, x, k));
  if (!(n > 0.0) || !std::isfinite(n)) return false;
  const double inv = 1.0 / n;
  for (std::size_t i = 0; i < k; ++i) x[i] *= inv;
  return true;
}

// The largest (or smallest) eigenvalue of G on span{a, b} (Rayleigh–Ritz), given Ga and
// Gb: at least (at most) the Rayleigh quotient of a alone, and still at most λ_max (at
// least λ_min) of G. `fallback` (a's Rayleigh quotient) when b adds nothing measurable to a.
double ritz2(const double* a, const double* Ga, const double* b, const double* Gb, std::size_t k,
             bool largest, double fallback) {
  const double aa = dot(a, a, k), bb = dot(b, b, k);
  if (!(aa > 0.0) || !(bb > 0.0) || !std::isfinite(aa) || !std::isfinite(bb)) return fallback;
  const double ia = 1.0 / std::sqrt(aa);
  const double c = dot(a, b, k) * ia;  // b = c q1 + w, q1 = a / |a|
  double ww = 0.0, t11 = 0.0, t12 = 0.0, t22 = 0.0;
  for (std::size_t i = 0; i < k; ++i) {
    const double w = b[i] - c * ia * a[i];
    ww += w * w;
  }
  // Too close to a: the rounding in w would outweigh what it adds.
  if (!(ww > 1e-8 * bb)) return fallback;
  const double iw = 1.0 / std::sqrt(ww);
  for (std::size_t i = 0; i < k; ++i) {
    const double q1 = ia * a[i], q2 = iw * (b[i] - c * q1);
    const double g1 = ia * Ga[i], g2 = iw * (Gb[i] - c * g1);
    t11 += q1 * g1;
    t12 += 0.5 * (q1 * g2 + q2 * g1);
    t22 += q2 * g2;
  }
  // The eigenvalues of [[t11, t12], [t12, t22]] without cancellation: with d = |t11 − t22| / 2
  // and r = hypot(d, t12), they are lo − t12² / (r + d) and hi + t12² / (r + d), lo and hi
  // the smaller and the larger of t11, t22.
  const double lo = std::min(t11, t22), hi = std::max(t11, t22);
  const double d = 0.5 * (hi - lo), r = std::hypot(d, t12);
  const double shift = r + d > 0.0 ? t12 * t12 / (r + d) : 0.0;
  const double value = largest ? hi + shift : lo - shift;
  if (!std::isfinite(value)) return fallback;
  return largest ? std::max(value, fallback) : std::min(value, fallback);
}

// A fixed, generic start vector (not orthogonal to any eigenvector in practice).
void start_vector(double* x, std::size_t k) {
  for (std::size_t i = 0; i < k; ++i) {
    const double t = static_cast<double>(i);
    x[i] = 1.0 + 0.37 * t - 0.05 * t * t;
  }
  normalise(x, k);
}

// From out.sigma_min and out.sigma_max: the condition, then the damping μ² of the schedule
// μ² = (1 − (r/ε)²)(μ_max σ_max)² for r = σ_min/σ_max < ε. False when Ĵ counts as
// singular (σ_max = 0 or r below singular_floor).
template <class Out>
bool damping_schedule(const UvsParams& p, Out& out, double& mu2) {
  out.condition =
      out.sigma_min > 0.0 ? out.sigma_max / out.sigma_min : std::numeric_limits<double>::infinity();
  if (!(out.sigma_max > 0.0) || out.sigma_min < p.singular_floor * out.sigma_max) return false;
  mu2 = 0.0;
  const double r = out.sigma_min / out.sigma_max;
  if (r < p.singular_threshold) {
    const double t = r / p.singular_threshold;
    const double mu_max = p.max_damping * out.sigma_max;
    mu2 = (1.0 - t * t) * mu_max * mu_max;
  }
  out.damping = std::sqrt(mu2);
  return true;
}

// Damped least squares on the smaller Gram matrix G, factored once by Cholesky (a second
// time only when damping is on). Tall (m >= n), G = ĴᵀĴ: q̇ = (G + μ²I)⁻¹ Ĵᵀ e. Wide,
// G = ĴĴᵀ: q̇ = Ĵᵀ (G + μ²I)⁻¹ e. Both equal (ĴᵀĴ + μ²I)⁻¹ Ĵᵀ e, and Ĵ⁺ e when μ = 0 and Ĵ
// has full rank. σ_max, σ_min are Rayleigh-quotient estimates (σ_max from below, σ_min
// from above). `work` holds 4k² + 5k doubles.
//
// `deflate` (tall, 3 <= n) is the rank-limited law for rank = n − 1, the 6-DOF task on a
// 7-joint arm: the one left-out direction v, the eigenvector of G's smallest eigenvalue,
// comes from inverse iteration on G + δI (δ = 1e-12 trace(G); it converges in one or two
// steps when that eigenvalue is far below the others, as a structural null direction is),
// and G' = G + trace(G) v vᵀ moves it to the top of the spectrum. G' then has the kept
// eigenpairs of G as its lowest ones, so the full-rank machinery on G' gives σ_rank, and
// q̇ = P (G' + μ²I)⁻¹ P Ĵᵀ e with P = I − v vᵀ is the truncated law
// Σ_kept v_i v_iᵀ Ĵᵀ e / (l_i + μ²). It returns false, and the caller runs the
// eigen-decomposition instead, unless the residual r = ‖Gv − ρv‖ (ρ = vᵀGv) vouches for v:
// the second eigenvalue of G is at least β = 1 / ‖G'⁻¹‖_F (interlacing: a positive rank-one
// update raises each eigenvalue at most to the next one), so sin∠(v, v_min) <= r / (β − ρ);
// v is accepted when r is at the rounding level of G (64 ε trace) or that angle is below
// 1e-10, and when β > singular_floor² trace, so that the Singular decision cannot differ.
template <std::size_t K>
bool solve(const double* J, std::size_t m, std::size_t n, const double* e, const UvsParams& p,
           bool deflate, double* work, double gain, double* qdot, detail::DlsFigures& out,
           double* left_out) {
  const bool tall = m >= n;
  auto fail = [&](UvsStatus status) {
    out.status = status;
    for (std::size_t i = 0; i < n; ++i) qdot[i] = 0.0;
  };
  const std::size_t k = K > 0 ? K : (tall ? n : m);
  if (K > 0 && tall) n = K;  // the same value, known at compile time
  if (K > 0 && !tall) m = K;
  Gram<K> gram{k, work, work + k * k};
  double* inv = work + 2 * k * k;
  double* tmp = inv + k * k;
  double* x = tmp + k * k;
  double* y = x + k;
  double* z = y + k;
  double* v = z + k;  // the left-out direction when deflating
  if (tall && K > 0) {
    // Accumulated in a local array, which the compiler knows J does not alias, so the
    // lower triangle stays in registers across the rows.
    // The whole square, not the triangle: the rows of the update are full-length vector
    // operations, and G(i, j), G(j, i) are the same sums of the same products (symmetric
    // exactly).
    double acc[K > 0 ? K * K : 1] = {};
    for (std::size_t r = 0; r < m; ++r) {
      const double* row = J + r * n;
      for (std::size_t i = 0; i < K; ++i) {
        const double ji = row[i];
        for (std::size_t j = 0; j < K; ++j) acc[i * K + j] += ji * row[j];
      }
    }
    std::copy(acc, acc + K * K, gram.g);
  } else if (tall) {
    for (std::size_t i = 0; i < k * k; ++i) gram.g[i] = 0.0;
    for (std::size_t r = 0; r < m; ++r) {
      const double* row = J + r * n;
      for (std::size_t i = 0; i < n; ++i) {
        const double ji = row[i];
        for (std::size_t j = 0; j <= i; ++j) gram.G(i, j) += ji * row[j];
      }
    }
  } else {
    for (std::size_t i = 0; i < m; ++i)
      for (std::size_t j = 0; j <= i; ++j) gram.G(i, j) = dot(J + i * n, J + j * n, n);
  }

  if (!(tall && K > 0)) gram.symmetrise();

  // Power iteration on G and inverse iteration through G⁻¹, both as matrix-vector products.
  // The iterates are not normalised (the Rayleigh quotient xᵀGx / xᵀx does not need it):
  // scaling G by 1 / trace(G) and G⁻¹ by λ_max keeps them far from under- and overflow.
  double trace = 0.0;
  for (std::size_t i = 0; i < k; ++i) trace += gram.G(i, i);
  const double shrink = trace > 0.0 ? 1.0 / trace : 1.0;
  double rho = 0.0, residual = 0.0;
  if (deflate) {
    const double delta = 1e-12 * trace;
    if (!(trace > 0.0) || !gram.factor(delta)) return false;
    // The first step from L e_k: (L Lᵀ)⁻¹ L e_k = L⁻ᵀ e_k, one back substitution. Without
    // pivoting, the Cholesky factor of a matrix with one small eigenvalue puts it in its
    // last pivot (unless the null direction has no last component), so this is close.
    for (std::size_t i = 0; i < k; ++i) v[i] = 0.0;
    v[k - 1] = 1.0;
    gram.back_solve(v);
    if (!normalise(v, k)) return false;
    // Then inverse iteration until the residual is at the rounding level of G, or small
    // against the gap it implies: each step multiplies the residual by about
    // c = (l_1 + δ) / (l_2 + δ), so the ratio of successive residuals estimates the gap
    // l_2 ≈ (ρ + δ) / c. When the steps left cannot get there at that rate (a ratio near
    // 1: no clear gap, no structural null direction), the eigen-decomposition is the tool.
    constexpr double eps = std::numeric_limits<double>::epsilon();
    constexpr int max_steps = 8;
    double last = 0.0;
    bool converged = false;
    for (int it = 0; it < max_steps && !converged; ++it) {
      gram.solve(v);
      if (!normalise(v, k)) return false;
      gram.multiply(v, y);
      rho = dot(v, y, k);
      residual = 0.0;
      for (std::size_t i = 0; i < k; ++i) residual += (y[i] - rho * v[i]) * (y[i] - rho * v[i]);
      residual = std::sqrt(residual);
      if (residual <= 64.0 * eps * trace) {
        converged = true;
      } else if (it > 0) {
        const double c = residual / last;
        if (!(c < 0.5)) return false;
        const double target = 1e-11 * (std::max(rho, 0.0) + delta) / c;
        converged = residual <= target;
        // Steps still needed at rate c, against those left.
        if (!converged && std::log(target / residual) / std::log(c) > max_steps - 1 - it)
          return false;
      }
      last = residual;
    }
    if (!converged) return false;
  }

  // Deflating, the power iteration starts from G's column of largest diagonal (G e_j, j
  // = argmax G_jj), which leans towards the top eigenvector; the full-rank path keeps its
  // fixed start.
  if (deflate) {
    std::size_t j = 0;
    for (std::size_t i = 1; i < k; ++i)
      if (gram.G(i, i) > gram.G(j, j)) j = i;
    for (std::size_t i = 0; i < k; ++i) x[i] = shrink * gram.G(i, j);
  } else {
    start_vector(x, k);
  }
  double* prev = tmp;  // the iterate before the last one (tmp is free until invert)
  for (int it = 0; it < kIterations; ++it) {
    gram.multiply(x, y);
    std::copy(x, x + k, prev);
    for (std::size_t i = 0; i < k; ++i) x[i] = shrink * y[i];
  }
  gram.multiply(x, y);
  const double xx = dot(x, x, k);
  double lmax = xx > 0.0 && std::isfinite(xx) ? std::max(dot(x, y, k) / xx, 0.0) : 0.0;
  if (deflate) {
    // Rayleigh–Ritz on the last two iterates (G prev = x / shrink): nearly free, and a
    // digit or two better than the last iterate's quotient on a clustered top.
    double* g_prev = prev + k;
    for (std::size_t i = 0; i < k; ++i) g_prev[i] = x[i] / shrink;
    lmax = std::max(ritz2(x, y, prev, g_prev, k, true, lmax), 0.0);
  }

  if (deflate) {
    // G' = G + trace(G) v vᵀ.
    for (std::size_t i = 0; i < k; ++i)
      for (std::size_t j = 0; j < k; ++j) gram.G(i, j) += trace * v[i] * v[j];
  }

  bool factored = gram.factor(0.0);
  bool inverted = false;
  double lmin = 0.0;
  if (deflate && !factored) return false;
  if (factored) {
    gram.invert(inv, tmp);
    inverted = true;
    if (deflate) {
      const double f2 = dot(inv, inv, k * k);
      const double beta = f2 > 0.0 && std::isfinite(f2) ? 1.0 / std::sqrt(f2) : 0.0;
      constexpr double eps = std::numeric_limits<double>::epsilon();
      const double floor2 = p.singular_floor * p.singular_floor;
      if (!(beta - rho > 0.0) || !(beta > floor2 * trace) ||
          !(residual <= std::max(64.0 * eps * trace, 1e-10 * (beta - rho))))
        return false;
    }
    const double grow = lmax > 0.0 ? lmax : 1.0;
    if (deflate) {  // likewise from G'⁻¹'s column of largest diagonal
      std::size_t j = 0;
      for (std::size_t i = 1; i < k; ++i)
        if (inv[i * k + i] > inv[j * k + j]) j = i;
      for (std::size_t i = 0; i < k; ++i) x[i] = grow * inv[i * k + j];
    } else {
      start_vector(x, k);
    }
    // The two iterates before the last: G' x_j = grow x_{j-1}, so G' of the one before
    // the last is grow times the one before it.
    double* prev2 = tmp;
    double* prev1 = tmp + k;
    for (int it = 0; it < kIterations; ++it) {
      gram.multiply(inv, x, y);
      std::copy(prev1, prev1 + k, prev2);
      std::copy(x, x + k, prev1);
      for (std::size_t i = 0; i < k; ++i) x[i] = grow * y[i];
    }
    gram.multiply(x, y);
    const double vv = dot(x, x, k), vgv = dot(x, y, k);
    if (vv > 0.0 && std::isfinite(vv) && std::isfinite(vgv)) {
      lmin = std::max(vgv / vv, 0.0);
      if (deflate) {
        double* g_prev1 = tmp + 2 * k;
        for (std::size_t i = 0; i < k; ++i) g_prev1[i] = grow * prev2[i];
        lmin = std::max(ritz2(x, y, prev1, g_prev1, k, false, lmin), 0.0);
      }
      lmin = std::min(lmin, lmax);
    }
  }
  out.sigma_max = std::sqrt(lmax);
  out.sigma_min = std::sqrt(lmin);
  double mu2 = 0.0;
  if (!damping_schedule(p, out, mu2)) {
    fail(UvsStatus::Singular);
    return true;
  }
  if (mu2 > 0.0) {
    factored = gram.factor(mu2);
    inverted = false;  // the damped system is solved through its own factor
  }
  if (!factored) {  // only with singular_floor = 0
    fail(UvsStatus::Singular);
    return true;
  }
  // x ← P x = x − (v·x) v, when deflating.
  auto project = [&](double* x_) {
    if (!deflate) return;
    const double c = dot(v, x_, k);
    for (std::size_t i = 0; i < k; ++i) x_[i] -= c * v[i];
  };
  // z ← (G + μ²I)⁻¹ z: a product with G⁻¹ when undamped, else the damped factor's solve.
  auto solve_z = [&] {
    if (inverted) {
      gram.multiply(inv, z, y);
      std::copy(y, y + k, z);
    } else {
      gram.solve(z);
    }
  };

  if (tall) {
    for (std::size_t i = 0; i < n; ++i) z[i] = 0.0;
    for (std::size_t r2 = 0; r2 < m; ++r2) {
      const double* row = J + r2 * n;
      for (std::size_t i = 0; i < n; ++i) z[i] += row[i] * e[r2];
    }
    project(z);
    solve_z();
    project(z);
    for (std::size_t i = 0; i < n; ++i) qdot[i] = -gain * z[i];
  } else {
    std::copy(e, e + m, z);
    solve_z();
    for (std::size_t i = 0; i < n; ++i) qdot[i] = 0.0;
    for (std::size_t r2 = 0; r2 < m; ++r2) {
      const double* row = J + r2 * n;
      for (std::size_t i = 0; i < n; ++i) qdot[i] -= gain * row[i] * z[r2];
    }
  }
  if (!detail::all_finite(qdot, static_cast<unsigned>(n))) fail(UvsStatus::Singular);
  if (deflate && left_out) std::copy(v, v + k, left_out);
  return true;
}

// The rank-truncated law: with Gram eigenpairs (l_i, v_i) ascending, only the `rank`
// largest take part, each damped as l_i / (l_i + μ²). Tall: q̇ = Σ v_i v_iᵀ Ĵᵀ e / (l_i + μ²);
// wide: q̇ = Ĵᵀ Σ v_i v_iᵀ e / (l_i + μ²).
template <class Mat>
void solve_truncated(const double* J, std::size_t m, std::size_t n, const double* e,
                     const UvsParams& p, std::size_t rank, UvsResult& out) {
  const bool tall = m >= n;
  const Eigen::Index k = static_cast<Eigen::Index>(tall ? n : m);
  const detail::CMatMap Jm(J, static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(n));
  const detail::CVecMap em(e, static_cast<Eigen::Index>(m));
  Mat G(k, k);
  if (tall && Mat::RowsAtCompileTime != Eigen::Dynamic) {
    // The lower triangle by rank-one accumulation (the solver reads no more): Eigen's
    // blocked product costs more than the arithmetic at these sizes.
    G.setZero();
    for (std::size_t r = 0; r < m; ++r) {
      const double* row = J + r * n;
      for (Eigen::Index i = 0; i < k; ++i)
        for (Eigen::Index j = 0; j <= i; ++j) G(i, j) += row[i] * row[j];
    }
  } else if (tall) {
    G.noalias() = Jm.transpose() * Jm;
  } else {
    G.noalias() = Jm * Jm.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Mat> es(G);
  const auto& l = es.eigenvalues();
  const Eigen::Index first = k - static_cast<Eigen::Index>(rank);
  out.sigma_max = std::sqrt(std::max(l(k - 1), 0.0));
  out.sigma_min = std::sqrt(std::max(l(first), 0.0));
  double mu2 = 0.0;
  if (!damping_schedule(p, out, mu2)) return zero(out, UvsStatus::Singular);
  using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, Mat::MaxRowsAtCompileTime, 1>;
  Vec b = tall ? Vec(Jm.transpose() * em) : Vec(em);
  Vec x = Vec::Zero(k);
  for (Eigen::Index i = first; i < k; ++i) {
    const double li = std::max(l(i), 0.0) + mu2;
    if (li > 0.0) x += es.eigenvectors().col(i) * (es.eigenvectors().col(i).dot(b) / li);
  }
  detail::VecMap qdot(out.qdot.data, static_cast<Eigen::Index>(n));
  if (tall)
    qdot = -out.gain * x;
  else
    qdot.noalias() = -out.gain * (Jm.transpose() * x);
  if (!detail::all_finite(out.qdot.data, static_cast<unsigned>(n)))
    return zero(out, UvsStatus::Singular);
}

// The damped solve with the Gram size as a compile-time constant for the sizes of arms and
// tasks (k <= 12, fixed storage, no heap), at run time (on the heap) above.
template <std::size_t K>
bool solve_fixed(const double* J, std::size_t m, std::size_t n, const double* e, const UvsParams& p,
                 bool deflate, double gain, double* qdot, detail::DlsFigures& out,
                 double* left_out) {
  double work[4 * K * K + 5 * K];
  return solve<K>(J, m, n, e, p, deflate, work, gain, qdot, out, left_out);
}

}  // namespace

bool detail::damped_least_squares(const double* J, std::size_t m, std::size_t n, const double* e,
                                  const UvsParams& p, bool deflate, double gain, double* qdot,
                                  DlsFigures& out, double* left_out) {
  deflate = deflate && m >= n && n >= 3;
  switch (std::min(m, n)) {
    case 1:
      return solve_fixed<1>(J, m, n, e, p, deflate, gain, qdot, out, left_out);
    case 2:
      return solve_fixed<2>(J, m, n, e, p, deflate, gain, qdot, out, left_out);
    case 3:
      return solve_fixed<3>(J, m, n, e, p, deflate, gain, qdot, out, left_out);
    case 4:
      return solve_fixed<4>(J, m, n, e, p, deflate, gain, qdot, out, left_out);
    case 5:
      return solve_fixed<5>(J, m, n, e, p, deflate, gain, qdot, out, left_out);
    case 6:
      return solve_fixed<6>(J, m, n, e, p, deflate, gain, qdot, out, left_out);
    case 7:
      return solve_fixed<7>(J, m, n, e, p, deflate, gain, qdot, out, left_out);
    case 8:
      return solve_fixed<8>(J, m, n, e, p, deflate, gain, qdot, out, left_out);
    case 9:
      return solve_fixed<9>(J, m, n, e, p, deflate, gain, qdot, out, left_out);
    case 10:
      return solve_fixed<10>(J, m, n, e, p, deflate, gain, qdot, out, left_out);
    case 11:
      return solve_fixed<11>(J, m, n, e, p, deflate, gain, qdot, out, left_out);
    case 12:
      return solve_fixed<12>(J, m, n, e, p, deflate, gain, qdot, out, left_out);
    default: {
      const std::size_t k = std::min(m, n);
      std::vector<double> work(4 * k * k + 5 * k);
      return solve<0>(J, m, n, e, p, deflate, work.data(), gain, qdot, out, left_out);
    }
  }
}

namespace {

// The kernel into a UvsResult (out.gain set, out.qdot sized).
bool kernel(const double* J, std::size_t m, std::size_t n, const double* e, const UvsParams& p,
            bool deflate, UvsResult& out) {
  detail::DlsFigures f;
  if (!detail::damped_least_squares(J, m, n, e, p, deflate, out.gain, out.qdot.data, f))
    return false;
  out.status = f.status;
  out.sigma_min = f.sigma_min;
  out.sigma_max = f.sigma_max;
  out.condition = f.condition;
  out.damping = f.damping;
  return true;
}

}  // namespace

void UvsLaw::compute(const vpMatrix& J, const vpColVector& e, std::size_t rank,
                     UvsResult& out) const {
  const unsigned m = J.getRows(), n = J.getCols();
  out.qdot.resize(n, false);
  out.status = UvsStatus::Ok;
  out.gain = 0.0;
  out.sigma_min = out.sigma_max = out.damping = 0.0;
  out.saturated = false;
  out.condition = std::numeric_limits<double>::infinity();
  if (m == 0 || n == 0 || e.size() != m || !detail::all_finite(J.data, m * n) ||
      !detail::all_finite(e.data, m))
    return zero(out, UvsStatus::InvalidInput);

  // An adaptive gain is evaluated on the unit-gain command, so the solve runs with gain 1.
  out.gain = params_.adaptive ? 1.0 : params_.lambda;
  const std::size_t k = std::min(m, n);
  constexpr std::size_t kSmall = detail::kMaxSmall;
  if (rank > 0 && rank < k) {
    // One left-out direction (a 6-DOF task on a 7-joint arm) by deflation, when the
    // fixed-size kernels serve the size and the deflation vouches for its direction (see
    // solve); else the eigen-decomposition, with fixed-size solvers for the Gram sizes of
    // 6- and 7-joint arms (unrolled, several times faster than on run-time sizes).
    const bool deflated = rank + 1 == k && m >= n && k >= 3 && k <= 12 &&
                          kernel(J.data, m, n, e.data, params_, true, out);
    if (!deflated) {
      if (k == 7)
        solve_truncated<Eigen::Matrix<double, 7, 7>>(J.data, m, n, e.data, params_, rank, out);
      else if (k == 6)
        solve_truncated<Eigen::Matrix<double, 6, 6>>(J.data, m, n, e.data, params_, rank, out);
      else if (k <= kSmall)
        solve_truncated<detail::SmallMat>(J.data, m, n, e.data, params_, rank, out);
      else
        solve_truncated<Eigen::MatrixXd>(J.data, m, n, e.data, params_, rank, out);
    }
  } else {
    kernel(J.data, m, n, e.data, params_, false, out);
  }
  if (!out.ok()) return;
  if (params_.adaptive) {
    // λ(‖Ĵ⁺e‖∞), as vpServo evaluates vpAdaptiveGain on the task's velocity before the gain.
    out.gain = params_.adaptive->value(out.qdot.infinityNorm());
    out.qdot *= out.gain;
  }
  out.saturated = saturate_speed(out.qdot, params_.max_speed);
}

UvsResult UvsLaw::compute(const vpMatrix& J, const vpColVector& e, std::size_t rank) const {
  UvsResult out;
  compute(J, e, rank, out);
  return out;
}

}  // namespace vistask::vs
