#include <vistask/vs/broyden.hpp>

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include <vistask/core/error.hpp>

using vistask::vs::BroydenEstimator;
using vistask::vs::BroydenParams;
using vistask::vs::UpdateStatus;

#include "random_matrices.hpp"

using vistask::vs::test::random_matrix;
using vistask::vs::test::random_vector;

namespace {

bool bit_equal(const vpMatrix& a, const vpMatrix& b) {
  if (a.getRows() != b.getRows() || a.getCols() != b.getCols()) return false;
  for (unsigned i = 0; i < a.size(); ++i)
    if (a.data[i] != b.data[i]) return false;
  return true;
}

BroydenParams params(double alpha, double min_step = 1e-6, double max_condition = 1e4) {
  BroydenParams p;
  p.alpha = alpha;
  p.min_step = min_step;
  p.max_condition = max_condition;
  return p;
}

}  // namespace

TEST(Broyden, RecoversConstantLinearMap) {
  for (unsigned seed : {1u, 2u, 3u, 4u, 5u}) {
    std::mt19937 rng(seed);
    const vpMatrix J = random_matrix(12, 7, rng, 100.0);
    BroydenEstimator est(params(1.0, 1e-9, std::numeric_limits<double>::infinity()));
    est.reset(J + random_matrix(12, 7, rng, 30.0));
    int updated = 0;
    for (int k = 0; k < 400; ++k) {
      const vpColVector dq = random_vector(7, rng, 0.01);  // persistently exciting
      if (est.update(dq, J * dq) == UpdateStatus::Updated) ++updated;
    }
    EXPECT_EQ(updated, 400);
    EXPECT_LT((est.jacobian() - J).frobeniusNorm() / J.frobeniusNorm(), 1e-3) << "seed " << seed;
  }
}

TEST(Broyden, FitsTheLatestSecantWithAlphaOne) {
  std::mt19937 rng(11);
  BroydenEstimator est(params(1.0));
  est.reset(random_matrix(8, 3, rng, 10.0));
  const vpColVector dq = random_vector(3, rng, 0.1), de = random_vector(8, rng);
  ASSERT_EQ(est.update(dq, de), UpdateStatus::Updated);
  EXPECT_LT((est.jacobian() * dq - de).frobeniusNorm(), 1e-10 * de.frobeniusNorm());
}

TEST(Broyden, TinyOrInvalidStepLeavesJacobianExactlyUnchanged) {
  std::mt19937 rng(3);
  BroydenEstimator est;
  const vpMatrix J0 = random_matrix(12, 7, rng);
  est.reset(J0);
  const vpColVector de = random_vector(12, rng);
  EXPECT_EQ(est.update(vpColVector(7, 0.0), de), UpdateStatus::SkippedSmallStep);
  EXPECT_EQ(est.update(random_vector(7, rng, 1e-9), de), UpdateStatus::SkippedSmallStep);
  vpColVector bad = random_vector(7, rng);
  bad[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(est.update(bad, de), UpdateStatus::SkippedInvalidInput);
  vpColVector bad_e = de;
  bad_e[0] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(est.update(random_vector(7, rng), bad_e), UpdateStatus::SkippedInvalidInput);
  EXPECT_EQ(est.update(random_vector(6, rng), de), UpdateStatus::SkippedInvalidInput);
  EXPECT_TRUE(bit_equal(est.jacobian(), J0));
}

TEST(Broyden, UninitialisedSkips) {
  BroydenEstimator est;
  EXPECT_FALSE(est.initialised());
  EXPECT_EQ(est.update(vpColVector(2, 1.0), vpColVector(2, 1.0)),
            UpdateStatus::SkippedInvalidInput);
}

TEST(Broyden, RejectsUpdateThatMakesJacobianIllConditioned) {
  // J0 = I (condition 1); an update with alpha = 1 that maps dq = e0 to almost nothing would
  // make column 0 vanish: condition ~1e6 > max_condition = 1e3.
  vpMatrix J0(4, 3);
  for (unsigned i = 0; i < 3; ++i) J0[i][i] = 1.0;
  BroydenEstimator est(params(1.0, 1e-9, 1e3));
  est.reset(J0);
  vpColVector dq(3, 0.0), de(4, 0.0);
  dq[0] = 0.1;
  de[0] = 1e-7;
  EXPECT_EQ(est.update(dq, de), UpdateStatus::RejectedIllConditioned);
  EXPECT_TRUE(bit_equal(est.jacobian(), J0));
  // A benign update still goes through, and the bound stays a valid one.
  de[0] = 0.12;
  EXPECT_EQ(est.update(dq, de), UpdateStatus::Updated);
  EXPECT_NEAR(est.jacobian()[0][0], 1.2, 1e-12);
  EXPECT_GE(est.condition_bound(), 1.2 - 1e-12);
}

TEST(Broyden, AcceptsImprovingUpdateOfAnIllConditionedJacobian) {
  vpMatrix J0(3, 2);
  J0[0][0] = 1.0;
  J0[1][1] = 1e-6;  // condition 1e6 > max_condition
  BroydenEstimator est(params(1.0, 1e-9, 1e3));
  est.reset(J0);
  vpColVector dq(2, 0.0), de(3, 0.0);
  dq[1] = 0.1;
  de[1] = 0.01;  // column 1 becomes 0.1: condition 1e1
  EXPECT_EQ(est.update(dq, de), UpdateStatus::Updated);
  EXPECT_NEAR(est.jacobian()[1][1], 0.1, 1e-12);
}

TEST(Broyden, BadParamsAndJacobiansThrowNamingTheValue) {
  auto message = [](auto f) {
    try {
      f();
    } catch (const vistask::Error& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  EXPECT_NE(message([] { BroydenEstimator(params(1.5)); }).find("alpha = 1.5"), std::string::npos);
  EXPECT_NE(message([] { BroydenEstimator(params(0.5, -1.0)); }).find("min_step = -1"),
            std::string::npos);
  EXPECT_NE(message([] { BroydenEstimator(params(0.5, 1e-6, 0.5)); }).find("max_condition = 0.5"),
            std::string::npos);
  BroydenEstimator est;
  EXPECT_NE(message([&] { est.reset(vpMatrix()); }).find("empty"), std::string::npos);
  vpMatrix J(2, 2);
  J[1][0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message([&] { est.reset(J); }).find("J0(1, 0)"), std::string::npos);
}

TEST(Broyden, RankParameterJudgesConditionOnTheTaskRank) {
  // A rank-6 12x7 map (6-DOF task, 7 joints): without the rank every update that worsens
  // the (infinite) condition is rejected; with rank 6 the map is recovered.
  std::mt19937 rng(17);
  std::normal_distribution<double> g(0.0, 1.0);
  vpMatrix A(12, 6), B(6, 7);
  for (unsigned i = 0; i < 12; ++i)
    for (unsigned j = 0; j < 6; ++j) A[i][j] = g(rng);
  for (unsigned i = 0; i < 6; ++i)
    for (unsigned j = 0; j < 7; ++j) B[i][j] = g(rng);
  const vpMatrix J = A * B;
  BroydenParams p;
  p.alpha = 1.0;
  BroydenEstimator est(p);
  vpMatrix J0 = J;
  for (unsigned i = 0; i < 12; ++i)
    for (unsigned j = 0; j < 7; ++j) J0[i][j] += 0.3 * g(rng);
  est.reset(J0, 6);
  int rejected = 0;
  for (int k = 0; k < 400; ++k) {
    vpColVector dq(7);
    for (unsigned j = 0; j < 7; ++j) dq[j] = 0.01 * g(rng);
    if (est.update(dq, J * dq) == UpdateStatus::RejectedIllConditioned) ++rejected;
  }
  EXPECT_EQ(rejected, 0);
  EXPECT_LT((est.jacobian() - J).frobeniusNorm() / J.frobeniusNorm(), 1e-3);
}

TEST(Broyden, ResidualDeadzoneIgnoresSecantsExplainedWithinNoise) {
  std::mt19937 rng(23);
  const vpMatrix J = random_matrix(12, 7, rng, 100.0);
  BroydenParams p;
  p.residual_deadzone = 2.0;  // px
  p.alpha = 0.5;
  p.min_step = 0.0;
  BroydenEstimator est(p);
  est.reset(J);
  const vpColVector dq = random_vector(7, rng, 0.01);
  // Δe = J Δq plus a 1 px residual: within the dead zone, Ĵ stays bit for bit.
  vpColVector small = J * dq;
  small[0] += 1.0;
  EXPECT_EQ(est.update(dq, small), UpdateStatus::SkippedWithinNoise);
  EXPECT_TRUE(bit_equal(est.jacobian(), J));
  // A 5 px residual is beyond it: the update is made and fits the secant (α = 0.5 halves it).
  vpColVector large = J * dq;
  large[0] += 5.0;
  EXPECT_EQ(est.update(dq, large), UpdateStatus::Updated);
  const vpColVector predicted = est.jacobian() * dq;
  EXPECT_NEAR(predicted[0] - (J * dq)[0], 2.5, 1e-9);
  p.residual_deadzone = -1.0;
  try {
    BroydenEstimator bad(p);
    FAIL() << "expected vistask::Error";
  } catch (const vistask::Error& e) {
    EXPECT_NE(std::string(e.what()).find("residual_deadzone = -1"), std::string::npos) << e.what();
  }
}

TEST(Broyden, ANonFiniteJacobianIsNeverAccepted) {
  // Every guard off: no minimum step, no condition bound. A step of 1e-160 rad makes
  // ‖Δq‖² = 1e-320 (subnormal) and α/‖Δq‖² overflow; the update is refused and Ĵ kept.
  std::mt19937 rng(21);
  BroydenEstimator est(params(0.5, 0.0, std::numeric_limits<double>::infinity()));
  const vpMatrix J0 = random_matrix(6, 4, rng, 100.0);
  est.reset(J0);
  vpColVector dq(4, 0.0);
  dq[1] = 1e-160;
  const vpColVector de = random_vector(6, rng, 1.0);
  EXPECT_EQ(est.update(dq, de), UpdateStatus::RejectedNonFinite);
  EXPECT_TRUE(bit_equal(est.jacobian(), J0));
  // A step just large enough that the update stays finite (but huge) is still an update of
  // a finite Ĵ; and every entry of Ĵ stays finite whatever the sequence of tiny steps.
  for (double step : {1e-160, 1e-155, 1e-154, 1e-150, 1e-100, 1e-20}) {
    vpColVector d = random_vector(4, rng, 1.0);
    d *= step / d.frobeniusNorm();
    const UpdateStatus s = est.update(d, random_vector(6, rng, 1.0));
    for (unsigned i = 0; i < est.jacobian().size(); ++i)
      ASSERT_TRUE(std::isfinite(est.jacobian().data[i])) << step << " " << to_string(s);
  }
  EXPECT_EQ(vistask::vs::to_string(UpdateStatus::RejectedNonFinite), "RejectedNonFinite");
}
