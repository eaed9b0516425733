// The fast paths of the UVS and priority laws (Cholesky, Rayleigh–Ritz estimates, deflation
// of one left-out direction) against slow references through ViSP's SVD, on seeded well-
// and ill-conditioned systems, rank-deficient ones and bad input; and their steady state
// without heap allocation. Its own binary: it replaces the global operator new to count.

#include <vistask/vs/priority_law.hpp>
#include <vistask/vs/uvs_law.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "../support/count_allocations.hpp"
#include "random_matrices.hpp"

using namespace vistask::vs;
using vistask::vs::test::random_matrix;
using vistask::vs::test::random_vector;

namespace {

// J = U diag(s) Vᵀ (m >= n) with random orthonormal U, V; s in any order.
vpMatrix with_singular_values(unsigned m, unsigned n, const std::vector<double>& s,
                              std::mt19937& rng) {
  vpMatrix U = random_matrix(m, m, rng), V = random_matrix(n, n, rng), Vt;
  vpColVector w;
  U.svd(w, Vt);
  V.svd(w, Vt);
  vpMatrix S(m, n);
  for (unsigned i = 0; i < s.size(); ++i) S[i][i] = s[i];
  return U * S * V.t();
}

// The SVD of a tall A: singular values descending, and their left and right vectors.
struct Svd {
  std::vector<double> s;
  std::vector<vpColVector> u, v;
  explicit Svd(const vpMatrix& A) {
    vpMatrix U = A, V;
    vpColVector w;
    U.svd(w, V);
    std::vector<unsigned> order(w.size());
    for (unsigned i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](unsigned a, unsigned b) { return w[a] > w[b]; });
    for (unsigned i : order) {
      s.push_back(w[i]);
      u.push_back(U.getCol(i));
      v.push_back(V.getCol(i));
    }
  }
  // Σ_{i < keep} σ_i / (σ_i² + μ²) v_i u_iᵀ r: the damped, truncated pseudo-inverse.
  vpColVector dls(const vpColVector& r, unsigned keep, double mu) const {
    vpColVector x(static_cast<unsigned>(v[0].size()), 0.0);
    for (unsigned i = 0; i < keep; ++i)
      x += (s[i] / (s[i] * s[i] + mu * mu) * vpColVector::dotProd(u[i], r)) * v[i];
    return x;
  }
};

// What the law did before its fast paths, from the exact singular values: the status and
// the damping of its schedule (thesis eq. 3.4 with Chiaverini's damping).
struct Expected {
  UvsStatus status;
  double damping;
};
Expected schedule(const UvsParams& p, double s_max, double s_min) {
  if (!(s_max > 0.0) || s_min < p.singular_floor * s_max) return {UvsStatus::Singular, 0.0};
  const double r = s_min / s_max;
  if (r >= p.singular_threshold) return {UvsStatus::Ok, 0.0};
  const double t = r / p.singular_threshold;
  return {UvsStatus::Ok, std::sqrt(1.0 - t * t) * p.max_damping * s_max};
}

UvsParams unbounded(double lambda) {
  UvsParams p;
  p.lambda = lambda;
  p.max_speed = std::numeric_limits<double>::infinity();
  return p;
}

}  // namespace

TEST(LawReference, RankLimitedUvsLawMatchesTheSvdReference) {
  // Tall Jacobians of the rank a task gives them plus one left-out direction whose singular
  // value s0 ranges from exactly zero (structural: the deflation) to half the smallest
  // kept one (no clear gap: the eigen-decomposition), kept spectra of condition 3 to 1e5.
  const UvsParams p = unbounded(0.7);
  const UvsLaw law(p);
  int cases = 0, damped = 0;
  for (unsigned seed = 0; seed < 30; ++seed) {
    std::mt19937 rng(5000 + seed);
    std::uniform_real_distribution<double> log_cond(std::log(3.0), std::log(1e5));
    for (auto [m, n] : {std::pair{16u, 7u}, {12u, 7u}, {7u, 7u}, {16u, 6u}, {32u, 12u}, {9u, 3u}}) {
      for (double gap : {0.0, 1e-9, 1e-4, 1e-2, 0.5}) {
        const unsigned rank = n - 1;
        const double cond = std::exp(log_cond(rng));
        std::vector<double> s(n, 0.0);
        for (unsigned i = 0; i < rank; ++i)
          s[i] = 900.0 * std::pow(1.0 / cond, rank > 1 ? double(i) / (rank - 1) : 0.0);
        s[rank] = gap * s[rank - 1];
        const vpMatrix J = with_singular_values(m, n, s, rng);
        const vpColVector e = random_vector(m, rng, 10.0);
        const UvsResult r = law.compute(J, e, rank);
        const Svd svd(J);
        const Expected ex = schedule(p, svd.s[0], svd.s[rank - 1]);
        ASSERT_EQ(r.status, ex.status) << m << "x" << n << " cond " << cond << " gap " << gap;
        // The command is the truncated DLS with the damping the law reports, to the
        // precision of a law on the Gram matrix, which squares the condition: its left-out
        // eigenvector is determined to ε (σ_max / σ_rank)², and where s0 is not zero the
        // error of that direction shows in the command ...
        const vpColVector ref = -0.7 * svd.dls(e, rank, r.damping);
        const double kept_cond = svd.s[0] / svd.s[rank - 1];
        const double tol =
            std::max(1e-8, 1e3 * std::numeric_limits<double>::epsilon() * kept_cond * kept_cond);
        EXPECT_LT((r.qdot - ref).frobeniusNorm(), tol * ref.frobeniusNorm())
            << m << "x" << n << " cond " << cond << " gap " << gap << " seed " << seed;
        // ... which is the exact schedule's within the σ estimates (2 %).
        EXPECT_NEAR(r.damping, ex.damping, 1e-2 * p.max_damping * svd.s[0])
            << m << "x" << n << " cond " << cond << " gap " << gap;
        EXPECT_LE(r.sigma_max, svd.s[0] * (1.0 + 1e-9));
        EXPECT_GE(r.sigma_max, svd.s[0] * (1.0 - 2e-2));
        EXPECT_GE(r.sigma_min, svd.s[rank - 1] * (1.0 - 1e-6));
        EXPECT_LE(r.sigma_min, svd.s[rank - 1] * (1.0 + 2e-2));
        damped += r.damping > 0.0;
        ++cases;
      }
    }
  }
  EXPECT_GT(damped, cases / 4);  // both branches of the schedule ran
  EXPECT_LT(damped, 3 * cases / 4);
}

TEST(LawReference, RankLimitedUvsLawStatusOnBadInputIsUnchanged) {
  const UvsLaw law;
  std::mt19937 rng(77);
  const vpColVector e = random_vector(16, rng, 10.0);
  // A zero Jacobian, and one that lost a second direction, are singular: zero command.
  for (const vpMatrix& J :
       {vpMatrix(16, 7, 0.0), with_singular_values(16, 7, {900, 500, 300, 200, 100, 0, 0}, rng),
        with_singular_values(16, 7, {900, 500, 300, 200, 100, 1e-4, 0}, rng)}) {
    const UvsResult r = law.compute(J, e, 6);
    EXPECT_EQ(r.status, UvsStatus::Singular);
    EXPECT_EQ(r.qdot.size(), 7u);
    EXPECT_EQ(r.qdot.frobeniusNorm(), 0.0);
  }
  // A zero error gives a zero command, not a status.
  const vpMatrix J = with_singular_values(16, 7, {900, 500, 300, 200, 100, 50, 0}, rng);
  const UvsResult zero_e = law.compute(J, vpColVector(16, 0.0), 6);
  EXPECT_EQ(zero_e.status, UvsStatus::Ok);
  EXPECT_EQ(zero_e.qdot.frobeniusNorm(), 0.0);
  // NaN or infinite rows, and a size mismatch, are invalid input.
  for (double bad : {std::nan(""), std::numeric_limits<double>::infinity()}) {
    vpMatrix Jb = J;
    for (unsigned j = 0; j < 7; ++j) Jb[3][j] = bad;
    const UvsResult r = law.compute(Jb, e, 6);
    EXPECT_EQ(r.status, UvsStatus::InvalidInput);
    EXPECT_EQ(r.qdot.frobeniusNorm(), 0.0);
    vpColVector eb = e;
    eb[5] = bad;
    EXPECT_EQ(law.compute(J, eb, 6).status, UvsStatus::InvalidInput);
  }
  EXPECT_EQ(law.compute(J, vpColVector(15, 1.0), 6).status, UvsStatus::InvalidInput);
}

TEST(LawReference, TwoLevelPriorityLawMatchesTheSvdReference) {
  // A 16-row task of rank 6 on a 7-joint arm, its left-out direction s0 from exactly zero
  // to no clear gap, a 7-row posture below (identity or random), with a feed-forward: the
  // command is q1 + (J2 N1)⁺_μ2 (ė*2 − J2 q1) with q1 = J1⁺_μ1 ė*1 and N1 = I − V1 V1ᵀ,
  // through the SVD, with the dampings the law reports per level.
  const UvsParams p = unbounded(0.9);
  const PriorityLaw law(p);
  const std::vector<LevelRows> levels = {{0, 16, 6}, {16, 7, 7}};
  int cases = 0, damped = 0;
  for (unsigned seed = 0; seed < 40; ++seed) {
    std::mt19937 rng(7000 + seed);
    std::uniform_real_distribution<double> log_cond(std::log(3.0), std::log(1e4));
    for (double gap : {0.0, 1e-6, 1e-2, 0.5}) {
      const double cond = std::exp(log_cond(rng));
      std::vector<double> s(7, 0.0);
      for (unsigned i = 0; i < 6; ++i) s[i] = 500.0 * std::pow(1.0 / cond, i / 5.0);
      s[6] = gap * s[5];
      const vpMatrix J1 = with_singular_values(16, 7, s, rng);
      vpMatrix J2;
      J2.eye(7);
      if (seed % 2) J2 = random_matrix(7, 7, rng);
      vpMatrix J(23, 7);
      for (unsigned i = 0; i < 23; ++i)
        for (unsigned j = 0; j < 7; ++j) J[i][j] = i < 16 ? J1[i][j] : J2[i - 16][j];
      const vpColVector e = random_vector(23, rng, 5.0), de_dt = random_vector(23, rng, 1.0);
      UvsResult out;
      std::vector<LevelResult> per;
      law.compute(J, e, de_dt, levels, out, &per);
      ASSERT_TRUE(out.ok()) << "seed " << seed << " gap " << gap;
      ASSERT_EQ(per.size(), 2u);
      // Level 1.
      const Svd svd1(J1);
      vpColVector r1(16), r2(7);
      for (unsigned i = 0; i < 16; ++i) r1[i] = -0.9 * e[i] - de_dt[i];
      for (unsigned i = 0; i < 7; ++i) r2[i] = -0.9 * e[16 + i] - de_dt[16 + i];
      const vpColVector q1 = svd1.dls(r1, 6, per[0].damping);
      const Expected ex = schedule(p, svd1.s[0], svd1.s[5]);
      EXPECT_NEAR(per[0].damping, ex.damping, 1e-2 * p.max_damping * svd1.s[0]);
      EXPECT_EQ(per[0].used, 6u);
      // Level 2 in the null-space N1 = v v ᵀ of the kept directions.
      vpMatrix N1(7, 7, 0.0);
      for (unsigned i = 0; i < 7; ++i)
        for (unsigned j = 0; j < 7; ++j) N1[i][j] = svd1.v[6][i] * svd1.v[6][j];
      const Svd svd2(J2 * N1);
      ASSERT_EQ(per[1].used, 1u);
      const vpColVector q = q1 + svd2.dls(r2 - J2 * q1, 1, per[1].damping);
      // To the precision of the Gram matrix (see above).
      const double kept_cond = svd1.s[0] / svd1.s[5];
      const double tol =
          std::max(1e-8, 1e3 * std::numeric_limits<double>::epsilon() * kept_cond * kept_cond);
      EXPECT_LT((out.qdot - q).frobeniusNorm(), tol * q.frobeniusNorm())
          << "seed " << seed << " gap " << gap << " cond " << cond;
      // The posture moves nothing along the directions the task kept.
      for (unsigned i = 0; i < 6; ++i)
        EXPECT_LT(std::abs(vpColVector::dotProd(svd1.v[i], out.qdot - q1)),
                  tol * out.qdot.frobeniusNorm());
      damped += per[0].damping > 0.0;
      ++cases;
    }
  }
  EXPECT_GT(damped, cases / 5);  // the damping branch ran on the primary level
  EXPECT_LT(damped, 4 * cases / 5);
}

TEST(LawReference, TheStepsAllocateNothingInSteadyState) {
  std::mt19937 rng(3);
  const vpMatrix full = with_singular_values(16, 7, {900, 500, 300, 200, 100, 60, 20}, rng);
  const vpMatrix ill = with_singular_values(16, 7, {900, 500, 300, 200, 100, 10, 3}, rng);
  const vpMatrix six = with_singular_values(16, 7, {900, 500, 300, 200, 100, 3, 0}, rng);
  const vpMatrix no_gap = random_matrix(16, 7, rng, 100.0);  // rank 6 asked of a rank-7 Ĵ
  const vpColVector e = random_vector(16, rng, 10.0);
  const UvsLaw law;
  UvsResult out;
  law.compute(full, e, 0, out);  // sizes out.qdot
  const long before = vistask::test::heap_allocations();
  for (int i = 0; i < 10; ++i) {
    law.compute(full, e, 0, out);
    law.compute(ill, e, 0, out);
    law.compute(six, e, 6, out);
    law.compute(no_gap, e, 6, out);
  }
  EXPECT_EQ(vistask::test::heap_allocations() - before, 0);

  vpMatrix J(23, 7, 0.0);
  for (unsigned i = 0; i < 16; ++i)
    for (unsigned j = 0; j < 7; ++j) J[i][j] = six[i][j];
  for (unsigned j = 0; j < 7; ++j) J[16 + j][j] = 1.0;
  const vpColVector e2 = random_vector(23, rng), none;
  const std::vector<LevelRows> levels = {{0, 16, 6}, {16, 7, 7}};
  const PriorityLaw priority;
  std::vector<LevelResult> per;
  priority.compute(J, e2, none, levels, out, &per);  // sizes per
  const long start = vistask::test::heap_allocations();
  for (int i = 0; i < 10; ++i) {
    priority.compute(J, e2, none, levels, out, &per);
    priority.compute(J, e2, none, levels, out);
  }
  EXPECT_EQ(vistask::test::heap_allocations() - start, 0);
}
