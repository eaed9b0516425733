#include <vistask/vs/command.hpp>
#include <vistask/vs/uvs_law.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>
#include <visp3/vs/vpAdaptiveGain.h>

#include <vistask/core/error.hpp>

using vistask::vs::AdaptiveGain;
using vistask::vs::UvsLaw;
using vistask::vs::UvsParams;
using vistask::vs::UvsResult;
using vistask::vs::UvsStatus;

#include "random_matrices.hpp"

using vistask::vs::test::random_matrix;
using vistask::vs::test::random_vector;

namespace {

// J = U diag(s) Vᵀ with random orthonormal U, V.
vpMatrix with_singular_values(unsigned m, unsigned n, const std::vector<double>& s,
                              std::mt19937& rng) {
  vpMatrix A = random_matrix(m, m, rng), B = random_matrix(n, n, rng);
  vpColVector w;
  vpMatrix U = A, V = B, Vt;
  U.svd(w, Vt);  // U is now orthonormal (m x m)
  V.svd(w, Vt);
  vpMatrix S(m, n);
  for (unsigned i = 0; i < s.size(); ++i) S[i][i] = s[i];
  return U * S * V.t();
}

}  // namespace

TEST(UvsLaw, EqualsPseudoInverseWhenWellConditioned) {
  UvsParams params;
  params.lambda = 0.7;
  const UvsLaw law(params);
  for (unsigned seed = 0; seed < 50; ++seed) {
    std::mt19937 rng(seed);
    for (auto [m, n] : {std::pair{12u, 7u}, {16u, 7u}, {8u, 6u}, {2u, 7u}, {4u, 4u}, {20u, 10u}}) {
      const vpMatrix J = random_matrix(m, n, rng, 200.0);
      const vpColVector e = random_vector(m, rng, 10.0);
      const UvsResult r = law.compute(J, e);
      ASSERT_TRUE(r.ok());
      if (r.damping > 0.0) continue;  // a random draw may be ill conditioned
      const vpColVector ref = -0.7 * (J.pseudoInverse() * e);
      EXPECT_LT((r.qdot - ref).frobeniusNorm(), 1e-9 * ref.frobeniusNorm())
          << m << "x" << n << " seed " << seed;
    }
  }
}

TEST(UvsLaw, SingularValueEstimatesAreClose) {
  std::mt19937 rng(5);
  const vpMatrix J = with_singular_values(12, 7, {900, 500, 300, 200, 100, 60, 20}, rng);
  const UvsResult r = UvsLaw().compute(J, random_vector(12, rng));
  EXPECT_NEAR(r.sigma_max, 900.0, 9.0);
  EXPECT_NEAR(r.sigma_min, 20.0, 0.2);
  EXPECT_NEAR(r.condition, 45.0, 1.0);
  EXPECT_EQ(r.damping, 0.0);
}

TEST(UvsLaw, DampingTurnsOnSmoothlyNearSingularity) {
  UvsParams p;
  p.singular_threshold = 1e-2;
  p.max_damping = 0.05;
  p.singular_floor = 1e-7;
  const UvsLaw law(p);
  std::mt19937 rng(9);
  double last_damping = -1.0;
  for (double smin : {20.0, 10.0, 5.0, 1.0, 0.1, 1e-3}) {
    const vpMatrix J = with_singular_values(12, 7, {1000, 800, 600, 400, 200, 100, smin}, rng);
    const UvsResult r = law.compute(J, random_vector(12, rng, 10.0));
    ASSERT_TRUE(r.ok()) << smin;
    const double ratio = smin / 1000.0;
    const double expected =
        ratio < 1e-2 ? std::sqrt(1.0 - (ratio / 1e-2) * (ratio / 1e-2)) * 0.05 * 1000.0 : 0.0;
    EXPECT_NEAR(r.damping, expected, 0.02 * 0.05 * 1000.0) << smin;
    EXPECT_GE(r.damping, last_damping);
    last_damping = r.damping;
    // Damped least squares bounds the gain: ‖q̇‖ <= λ ‖e‖ / (2μ) when μ > 0.
    if (r.damping > 0.0) {
      EXPECT_LE(r.qdot.frobeniusNorm(), 0.5 * 10.0 * 12 / (2 * r.damping));
    }
  }
}

TEST(UvsLaw, RankDeficientIsSingularWithZeroCommand) {
  std::mt19937 rng(2);
  vpMatrix J = random_matrix(12, 7, rng, 100.0);
  for (unsigned i = 0; i < 12; ++i) J[i][3] = 2.0 * J[i][1];  // dependent columns
  const UvsResult r = UvsLaw().compute(J, random_vector(12, rng));
  EXPECT_TRUE(r.singular());
  EXPECT_EQ(r.qdot.size(), 7u);
  EXPECT_EQ(r.qdot.frobeniusNorm(), 0.0);
  EXPECT_TRUE(UvsLaw().compute(vpMatrix(12, 7), random_vector(12, rng)).singular());
}

TEST(UvsLaw, IllConditionedCommandStaysBounded) {
  UvsParams p;
  p.singular_floor = 0.0;  // never give up; rely on damping
  const UvsLaw law(p);
  std::mt19937 rng(4);
  for (double smin : {1e-2, 1e-5, 1e-9, 0.0}) {
    const vpMatrix J = with_singular_values(12, 7, {500, 400, 300, 200, 100, 50, smin}, rng);
    const vpColVector e = random_vector(12, rng, 50.0);
    const UvsResult r = law.compute(J, e);
    ASSERT_TRUE(r.ok()) << smin;
    EXPECT_GT(r.damping, 0.0);
    // Damping bounds the command by λ ‖e‖ / 2μ whatever σ_min, since σ / (σ² + μ²) <= 1 / 2μ.
    EXPECT_LE(r.qdot.frobeniusNorm(), p.lambda * e.frobeniusNorm() / (2 * r.damping) * (1 + 1e-9));
    // Shaped to 0.3 per joint.
    vpColVector qdot = r.qdot;
    vistask::vs::shape_command(qdot, vpColVector(), 0.04, {vpColVector(7, 0.3), {}, {}});
    for (unsigned i = 0; i < 7; ++i) EXPECT_LE(std::abs(qdot[i]), 0.3 + 1e-12);
  }
}

TEST(UvsLaw, AdaptiveGainFollowsVpAdaptiveGain) {
  UvsParams p;
  p.adaptive = AdaptiveGain{2.0, 0.3, 0.1};
  p.max_speed = std::numeric_limits<double>::infinity();  // the gain's identity, unbounded
  const UvsLaw law(p);
  const vpAdaptiveGain ref(2.0, 0.3, 0.1);
  std::mt19937 rng(1);
  const vpMatrix J = random_matrix(8, 4, rng, 50.0);
  for (double scale : {0.01, 1.0, 30.0, 500.0}) {
    const vpColVector e = random_vector(8, rng, scale);
    const UvsResult r = law.compute(J, e);
    // vpServo evaluates the gain on the command before the gain, J⁺e.
    EXPECT_NEAR(r.gain, ref(vpColVector(J.pseudoInverse() * e)), 1e-9);
    EXPECT_LT((r.qdot + r.gain * (J.pseudoInverse() * e)).frobeniusNorm(),
              1e-9 * r.qdot.frobeniusNorm());
  }
}

TEST(UvsLaw, InvalidInputGivesZero) {
  const UvsLaw law;
  EXPECT_EQ(law.compute(vpMatrix(4, 2, 1.0), vpColVector(3, 1.0)).status, UvsStatus::InvalidInput);
  vpMatrix J(4, 2, 1.0);
  J[0][0] = std::nan("");
  const UvsResult r = law.compute(J, vpColVector(4, 1.0));
  EXPECT_EQ(r.status, UvsStatus::InvalidInput);
  EXPECT_EQ(r.qdot.frobeniusNorm(), 0.0);
}

TEST(UvsLaw, BadParamsThrowNamingTheValue) {
  auto message = [](UvsParams p) {
    try {
      p.validate();
    } catch (const vistask::Error& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  UvsParams p;
  p.lambda = -2.0;
  EXPECT_NE(message(p).find("lambda = -2"), std::string::npos) << message(p);
  p = {};
  p.singular_threshold = 2.0;
  EXPECT_NE(message(p).find("singular_threshold = 2"), std::string::npos);
  p = {};
  p.singular_floor = 0.5;
  EXPECT_NE(message(p).find("singular_floor = 0.5"), std::string::npos);
  p = {};
  p.max_damping = -1.0;
  EXPECT_NE(message(p).find("max_damping = -1"), std::string::npos);
  EXPECT_THROW(UvsLaw{p}, vistask::Error);
}

TEST(UvsLaw, RankParameterTruncatesStructuralNullDirections) {
  // A 12x7 Jacobian of rank 6, as a 6-DOF task gives a 7-joint arm: with rank = 6 the law
  // is the truncated pseudo-inverse, not Singular.
  std::mt19937 rng(61);
  const vpMatrix J = with_singular_values(12, 7, {900.0, 400.0, 200.0, 60.0, 40.0, 12.0, 0.0}, rng);
  const vpColVector e = random_vector(12, rng, 10.0);
  UvsParams p;
  p.lambda = 0.7;
  EXPECT_EQ(UvsLaw(p).compute(J, e).status, UvsStatus::Singular);  // full rank expected
  const UvsResult r = UvsLaw(p).compute(J, e, 6);
  ASSERT_EQ(r.status, UvsStatus::Ok);
  // Rayleigh-quotient estimates, σ_rank from above and σ_max from below.
  EXPECT_NEAR(r.sigma_min, 12.0, 12.0 * 1e-3);
  EXPECT_GE(r.sigma_min, 12.0 * (1.0 - 1e-9));
  EXPECT_NEAR(r.sigma_max, 900.0, 900.0 * 1e-3);
  EXPECT_LE(r.sigma_max, 900.0 * (1.0 + 1e-9));
  EXPECT_EQ(r.damping, 0.0);
  const vpColVector expected = -0.7 * (J.pseudoInverse(1e-9) * e);
  for (unsigned i = 0; i < 7; ++i)
    EXPECT_NEAR(r.qdot[i], expected[i], 1e-9 * (1 + std::abs(expected[i])));
  // A rank-6 matrix that loses a sixth direction is singular again.
  const vpMatrix J5 = with_singular_values(12, 7, {900.0, 400.0, 200.0, 60.0, 40.0, 0.0, 0.0}, rng);
  EXPECT_EQ(UvsLaw(p).compute(J5, e, 6).status, UvsStatus::Singular);
}

TEST(UvsLaw, TheDefaultParametersGiveABoundedCommandOnALargeError) {
  // A 1000 px error on a weak Jacobian (0.1 px/rad): the law asks for 5e3 rad/s before
  // the bound, and the default bound brings every |q̇_i| to 1 rad/s, direction kept.
  std::mt19937 rng(11);
  const vpMatrix J = with_singular_values(8, 6, {0.2, 0.18, 0.15, 0.12, 0.11, 0.1}, rng);
  const vpColVector e = random_vector(8, rng, 1000.0);
  const UvsResult r = UvsLaw().compute(J, e);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r.saturated);
  EXPECT_NEAR(r.qdot.infinityNorm(), UvsParams{}.max_speed, 1e-12);
  EXPECT_EQ(UvsParams{}.max_speed, 1.0);
  UvsParams unbounded;
  unbounded.max_speed = std::numeric_limits<double>::infinity();
  const UvsResult raw = UvsLaw(unbounded).compute(J, e);
  ASSERT_TRUE(raw.ok());
  EXPECT_FALSE(raw.saturated);
  EXPECT_GT(raw.qdot.infinityNorm(), 1e3);
  // The same direction: raw = s r for s = ‖raw‖∞ / ‖r‖∞.
  const double s = raw.qdot.infinityNorm() / r.qdot.infinityNorm();
  EXPECT_LT((raw.qdot - s * r.qdot).frobeniusNorm(), 1e-9 * raw.qdot.frobeniusNorm());
  // A small error is not touched.
  const vpColVector small = e * 1e-5;
  const UvsResult r_small = UvsLaw().compute(J, small);
  EXPECT_FALSE(r_small.saturated);
  EXPECT_LT((r_small.qdot - 1e-5 * raw.qdot).frobeniusNorm(), 1e-9 * r_small.qdot.frobeniusNorm());
}

TEST(UvsLaw, ASpeedBoundThatIsNotPositiveIsRefused) {
  for (double bad : {0.0, -1.0, std::nan("")}) {
    UvsParams p;
    p.max_speed = bad;
    try {
      p.validate();
      FAIL() << "no throw for " << bad;
    } catch (const vistask::Error& e) {
      EXPECT_NE(std::string(e.what()).find("UvsParams::max_speed"), std::string::npos) << e.what();
    }
  }
}

namespace {

// The slow reference: damped least squares through a full SVD of J (ViSP's),
// q̇ = −λ Σ_{i < rank} σ_i / (σ_i² + μ²) v_i u_iᵀ e over the `rank` largest singular values
// (rank 0: all of them), with the damping μ given.
vpColVector svd_dls(const vpMatrix& J, const vpColVector& e, double lambda, double mu,
                    unsigned rank, std::vector<double>& sigma) {
  const unsigned m = J.getRows(), n = J.getCols();
  vpMatrix U = J.getRows() >= J.getCols() ? J : J.t();  // svd needs rows >= cols
  vpColVector w;
  vpMatrix V;
  U.svd(w, V);
  const bool tall = m >= n;
  std::vector<unsigned> order(w.size());
  for (unsigned i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](unsigned a, unsigned b) { return w[a] > w[b]; });
  sigma.clear();
  for (unsigned i : order) sigma.push_back(w[i]);
  const unsigned keep = rank > 0 ? rank : static_cast<unsigned>(order.size());
  vpColVector qdot(n, 0.0);
  for (unsigned r = 0; r < keep; ++r) {
    const unsigned i = order[r];
    // J = U S Vᵀ when tall; Jᵀ = U S Vᵀ (so J = V S Uᵀ) when wide.
    const vpColVector u = tall ? U.getCol(i) : V.getCol(i);
    const vpColVector v = tall ? V.getCol(i) : U.getCol(i);
    const double f = w[i] / (w[i] * w[i] + mu * mu);
    qdot += (-lambda * f * vpColVector::dotProd(u, e)) * v;
  }
  return qdot;
}

}  // namespace

TEST(UvsLaw, FastPathMatchesAnSvdReferenceOnWellAndIllConditionedSystems) {
  // Seeded random systems of the sizes the law serves (tall, wide, 6 to 12 joints), full
  // rank and rank-limited, with condition numbers from 3 to 1e4: the ill-conditioned ones
  // (condition > 100) run the damping branch. With the damping the law reports, its
  // command is the SVD-based DLS command, and its σ estimates are close to the true ones.
  UvsParams p;
  p.lambda = 0.7;
  p.max_speed = std::numeric_limits<double>::infinity();
  const UvsLaw law(p);
  int damped = 0, cases = 0;
  for (unsigned seed = 0; seed < 40; ++seed) {
    std::mt19937 rng(1000 + seed);
    std::uniform_real_distribution<double> log_cond(std::log(3.0), std::log(1e4));
    for (auto [m, n, rank] : {std::tuple{16u, 7u, 0u},
                              {12u, 7u, 0u},
                              {16u, 7u, 6u},
                              {12u, 6u, 0u},
                              {4u, 7u, 0u},
                              {32u, 12u, 0u},
                              {64u, 12u, 11u},
                              {16u, 12u, 0u}}) {
      const unsigned k = std::min(m, n), kept = rank > 0 ? rank : k;
      const double cond = std::exp(log_cond(rng));
      std::vector<double> s(k, 0.0);
      for (unsigned i = 0; i < kept; ++i)
        s[i] = 900.0 * std::pow(1.0 / cond, kept > 1 ? double(i) / (kept - 1) : 0.0);
      const vpMatrix J = with_singular_values(m, n, s, rng);
      const vpColVector e = random_vector(m, rng, 10.0);
      const UvsResult r = law.compute(J, e, rank);
      ASSERT_TRUE(r.ok()) << m << "x" << n << " rank " << rank << " seed " << seed;
      std::vector<double> sigma;
      const vpColVector ref = svd_dls(J, e, 0.7, r.damping, rank, sigma);
      EXPECT_LT((r.qdot - ref).frobeniusNorm(), 1e-8 * ref.frobeniusNorm())
          << m << "x" << n << " rank " << rank << " cond " << cond << " seed " << seed;
      // Rayleigh-quotient estimates, σ_max from below and σ_min from above: full rank, a
      // digit or so on clustered spectra; rank-limited by deflation (one left-out
      // direction), whose iterations start from the Gram matrix's (and its inverse's)
      // column of largest diagonal and end in a Rayleigh–Ritz step on the last two
      // iterates, within 0.3 %; rank-limited otherwise, the Gram eigenvalues, exact.
      const double s_max = sigma.front(), s_min = sigma[kept - 1];
      if (rank > 0 && rank + 1 < k) {
        EXPECT_NEAR(r.sigma_max, s_max, 1e-9 * s_max);
        EXPECT_NEAR(r.sigma_min, s_min, 1e-6 * s_max);
      } else if (rank > 0) {
        EXPECT_LE(r.sigma_max, s_max * (1.0 + 1e-9));
        EXPECT_GE(r.sigma_max, (1.0 - 3e-3) * s_max);
        EXPECT_GE(r.sigma_min, s_min * (1.0 - 1e-6));
        EXPECT_LE(r.sigma_min, (1.0 + 3e-3) * s_min);
      } else {
        EXPECT_LE(r.sigma_max, s_max * (1.0 + 1e-9));
        EXPECT_GE(r.sigma_max, 0.75 * s_max);
        EXPECT_GE(r.sigma_min, s_min * (1.0 - 1e-6));
        EXPECT_LE(r.sigma_min, 1.5 * s_min);
      }
      // The damping follows the schedule on the true σ's within those estimates.
      const double ratio = s_min / s_max;
      if (ratio < 0.5 * p.singular_threshold) {
        EXPECT_GT(r.damping, 0.0);
      }
      if (ratio > 2.0 * p.singular_threshold) {
        EXPECT_EQ(r.damping, 0.0);
      }
      damped += r.damping > 0.0;
      ++cases;
    }
  }
  // Both branches ran.
  EXPECT_GT(damped, cases / 4);
  EXPECT_LT(damped, 3 * cases / 4);
}
