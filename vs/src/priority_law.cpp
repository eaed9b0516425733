#include <vistask/vs/priority_law.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "detail.hpp"
#include "dls.hpp"

namespace vistask::vs {

PriorityLaw::PriorityLaw(UvsParams params) : params_(std::move(params)) {
  params_.validate();
}

namespace {

using Mat = detail::SmallMat;
using Vec = detail::SmallVec;

// Each level works in the coordinates of what the levels above left free: an orthonormal
// basis W (n x d) of the remaining null-space, N = W Wᵀ. With H = J_kᵀ J_k and
// g = J_kᵀ (ė*_k − J_k q̇), the level's Gram matrix is Wᵀ H W (d x d) and its right-hand
// side Wᵀ g; its kept eigenvectors U give the motion W U (...) and the next basis is W
// times the eigenvectors it did not keep. Everything stays n x n (no heap for n <= 8).
template <class M, class V>
void compute_impl(const UvsParams& p, const detail::CMatMap& J, const detail::CVecMap& e,
                  const double* de_dt, const std::vector<LevelRows>& levels, UvsResult& out,
                  std::vector<LevelResult>* per_level) {
  const Eigen::Index n = J.cols();
  M W = M::Identity(n, n);
  V qdot = V::Zero(n);
  if (per_level) per_level->assign(levels.size(), LevelResult{});
  Eigen::SelfAdjointEigenSolver<M> es(n);
  for (std::size_t k = 0; k < levels.size(); ++k) {
    const Eigen::Index d = W.cols();
    if (d == 0) break;  // nothing left for the levels below
    const LevelRows& L = levels[k];
    const Eigen::Index off = static_cast<Eigen::Index>(L.offset),
                       m = static_cast<Eigen::Index>(L.rows);
    const auto Jk = J.middleRows(off, m);
    M H(n, n);
    H.noalias() = Jk.transpose() * Jk;
    // g = J_kᵀ (−λ e_k − ∂e_k/∂t) − H q̇: the level's desired rate minus what the levels
    // above already cause, in joint space.
    V g(n);
    g.noalias() = Jk.transpose() * e.segment(off, m);
    g *= -out.gain;
    if (de_dt) g.noalias() -= Jk.transpose() * Eigen::Map<const Eigen::VectorXd>(de_dt + off, m);
    g.noalias() -= H * qdot;
    M G(d, d);
    G.noalias() = W.transpose() * H * W;
    es.compute(G);
    const auto& l = es.eigenvalues();  // ascending
    const double lmax = std::max(l(d - 1), 0.0);
    std::size_t want = L.rank > 0 ? L.rank : static_cast<std::size_t>(std::min<Eigen::Index>(m, n));
    want = std::min<std::size_t>(want, static_cast<std::size_t>(d));
    Eigen::Index first = d - static_cast<Eigen::Index>(want);
    const double floor2 = p.singular_floor * p.singular_floor * lmax;
    while (first < d && !(l(first) > floor2 && l(first) > 0.0)) ++first;
    const std::size_t used = static_cast<std::size_t>(d - first);
    if (used == 0 || !(lmax > 0.0)) {
      if (k == 0) {
        out.sigma_max = std::sqrt(lmax);
        out.sigma_min = 0.0;
        out.condition = std::numeric_limits<double>::infinity();
        out.status = UvsStatus::Singular;
        out.qdot = 0.0;
        return;
      }
      continue;
    }
    const double smax = std::sqrt(lmax), smin = std::sqrt(std::max(l(first), 0.0));
    double mu2 = 0.0;
    const double ratio = smin / smax;
    if (ratio < p.singular_threshold) {
      const double t = ratio / p.singular_threshold;
      const double mu_max = p.max_damping * smax;
      mu2 = (1.0 - t * t) * mu_max * mu_max;
    }
    V b(d);
    b.noalias() = W.transpose() * g;
    V z = V::Zero(d);
    for (Eigen::Index i = first; i < d; ++i) {
      const auto u = es.eigenvectors().col(i);
      z.noalias() += u * (u.dot(b) / (std::max(l(i), 0.0) + mu2));
    }
    qdot.noalias() += W * z;
    // The next levels keep the directions this one did not use.
    const M rest = W * es.eigenvectors().leftCols(first);
    W = rest;
    if (k == 0) {
      out.sigma_max = smax;
      out.sigma_min = smin;
      out.condition = smax / smin;
      out.damping = std::sqrt(mu2);
    }
    if (per_level) (*per_level)[k] = {smin, smax, std::sqrt(mu2), used};
  }
  detail::map(out.qdot) = qdot;
  if (!detail::all_finite(out.qdot.data, out.qdot.size())) {
    out.status = UvsStatus::Singular;
    out.qdot = 0.0;
  }
}

// The same law without an eigen-decomposition, for n <= 8 joints and the level shapes a
// task of a few levels has: a level that keeps every direction it can (the posture below a
// 6-DOF task, or any tall level last) is the UVS law's damped least squares on its
// projected Jacobian A = J_k W; a level that leaves one direction out (a 6-DOF task on a
// 7-joint arm) is its deflated form, whose left-out direction v gives the next basis W v.
// The σ figures are the kernel's Rayleigh–Ritz estimates. False (nothing written to out)
// when a level is of another shape, too large for the fixed buffers, or met its floor: the
// eigen-decomposition (compute_impl) then computes the whole command.
bool compute_fast(const UvsParams& p, const double* J, std::size_t n, const double* e,
                  const double* de_dt, const std::vector<LevelRows>& levels, UvsResult& out,
                  std::vector<LevelResult>* per_level) {
  constexpr std::size_t kN = static_cast<std::size_t>(detail::kMaxSmall);
  constexpr std::size_t kRows = 64;  // rows of a level in the fixed buffers
  if (n > kN) return false;
  double W[kN * kN], W_next[kN], qdot[kN], z[kN], v[kN], A[kRows * kN], r[kRows];
  std::size_t d = n;  // W is n x d, row-major; W = I at the top
  for (std::size_t i = 0; i < n; ++i) {
    qdot[i] = 0.0;
    for (std::size_t j = 0; j < n; ++j) W[i * n + j] = i == j ? 1.0 : 0.0;
  }
  LevelResult figures[8];
  if (levels.size() > 8) return false;
  for (std::size_t k = 0; k < levels.size(); ++k) {
    if (d == 0) break;  // nothing left for the levels below
    const LevelRows& L = levels[k];
    const std::size_t m = L.rows, off = L.offset;
    if (m > kRows) return false;
    const bool last = k + 1 == levels.size();
    std::size_t want = L.rank > 0 ? L.rank : std::min(m, n);
    want = std::min(want, d);
    const bool full = want == std::min(m, d) && (m >= d || last);
    const bool one_out = want + 1 == d && m >= d && d >= 3;
    if (!full && !one_out) return false;
    // A = J_k W and r = −λ e_k − ∂e_k/∂t − J_k q̇, the level's rate less what the levels
    // above already cause.
    const double* Jk = J + off * n;
    const double* Ak = Jk;
    if (k > 0) {
      for (std::size_t i = 0; i < m; ++i)
        for (std::size_t j = 0; j < d; ++j) {
          double s = 0.0;
          for (std::size_t q = 0; q < n; ++q) s += Jk[i * n + q] * W[q * d + j];
          A[i * d + j] = s;
        }
      Ak = A;
    }
    for (std::size_t i = 0; i < m; ++i) {
      double s = -out.gain * e[off + i] - (de_dt ? de_dt[off + i] : 0.0);
      for (std::size_t q = 0; q < n; ++q) s -= Jk[i * n + q] * qdot[q];
      r[i] = s;
    }
    detail::DlsFigures f;
    // z = (AᵀA + μ²I)⁻¹ Aᵀ r (the kernel's −gain with gain −1), in W's coordinates.
    if (!detail::damped_least_squares(Ak, m, d, r, p, one_out, -1.0, z, f, v)) return false;
    if (f.status != UvsStatus::Ok) return false;
    for (std::size_t i = 0; i < n; ++i) {
      double s = 0.0;
      for (std::size_t j = 0; j < d; ++j) s += W[i * d + j] * z[j];
      qdot[i] += s;
    }
    figures[k] = {f.sigma_min, f.sigma_max, f.damping, want};
    if (k == 0) {
      out.sigma_max = f.sigma_max;
      out.sigma_min = f.sigma_min;
      out.condition = f.condition;
      out.damping = f.damping;
    }
    // The next levels keep the directions this one did not use: none, or W v.
    if (one_out) {
      for (std::size_t i = 0; i < n; ++i) {
        double s = 0.0;
        for (std::size_t j = 0; j < d; ++j) s += W[i * d + j] * v[j];
        W_next[i] = s;
      }
      std::copy(W_next, W_next + n, W);
      d = 1;
    } else {
      d = 0;
    }
  }
  if (per_level) {
    per_level->assign(levels.size(), LevelResult{});
    for (std::size_t k = 0; k < levels.size(); ++k) (*per_level)[k] = figures[k];
  }
  std::copy(qdot, qdot + n, out.qdot.data);
  if (!detail::all_finite(out.qdot.data, out.qdot.size())) {
    out.status = UvsStatus::Singular;
    out.qdot = 0.0;
  }
  return true;
}

}  // namespace

void PriorityLaw::compute(const vpMatrix& J, const vpColVector& e, const vpColVector& de_dt,
                          const std::vector<LevelRows>& levels, UvsResult& out,
                          std::vector<LevelResult>* per_level) const {
  const unsigned m = J.getRows(), n = J.getCols();
  out.qdot.resize(n, false);
  out.status = UvsStatus::Ok;
  out.gain = params_.lambda;
  out.sigma_min = out.sigma_max = out.damping = 0.0;
  out.saturated = false;
  out.condition = std::numeric_limits<double>::infinity();
  std::size_t total = 0;
  for (const LevelRows& L : levels) {
    if (L.offset != total || L.rows == 0) total = static_cast<std::size_t>(-1);
    if (total != static_cast<std::size_t>(-1)) total += L.rows;
  }
  const bool ff = de_dt.size() != 0;
  if (m == 0 || n == 0 || e.size() != m || levels.empty() || total != m ||
      (ff && de_dt.size() != m) || !detail::all_finite(J.data, m * n) ||
      !detail::all_finite(e.data, m) || (ff && !detail::all_finite(de_dt.data, m))) {
    out.status = UvsStatus::InvalidInput;
    out.qdot = 0.0;
    return;
  }
  if (params_.adaptive) {
    // The gain of the primary level's unit-gain command, as the single-level law does.
    const UvsLaw unit([&] {
      UvsParams q = params_;
      q.adaptive.reset();
      q.lambda = 1.0;
      q.max_speed = std::numeric_limits<double>::infinity();  // the gain sees the raw command
      return q;
    }());
    vpMatrix J0(static_cast<unsigned>(levels[0].rows), n);
    vpColVector e0(static_cast<unsigned>(levels[0].rows));
    for (unsigned i = 0; i < J0.getRows(); ++i) {
      e0[i] = e[i];
      for (unsigned j = 0; j < n; ++j) J0[i][j] = J[i][j];
    }
    const UvsResult r = unit.compute(J0, e0, levels[0].rank);
    out.gain = r.ok() ? params_.adaptive->value(r.qdot.infinityNorm())
                      : params_.adaptive->gain_at_infinity;
  }
  const detail::CMatMap Jm = detail::map(J);
  const detail::CVecMap em = detail::map(e);
  const double* rate = ff ? de_dt.data : nullptr;
  if (!compute_fast(params_, J.data, n, e.data, rate, levels, out, per_level)) {
    if (n <= static_cast<unsigned>(detail::kMaxSmall))
      compute_impl<Mat, Vec>(params_, Jm, em, rate, levels, out, per_level);
    else
      compute_impl<Eigen::MatrixXd, Eigen::VectorXd>(params_, Jm, em, rate, levels, out, per_level);
  }
  if (out.ok()) out.saturated = saturate_speed(out.qdot, params_.max_speed);
}

}  // namespace vistask::vs
