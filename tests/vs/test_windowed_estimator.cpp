#include <vistask/vs/windowed_estimator.hpp>

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include <vistask/core/error.hpp>

#include "random_matrices.hpp"

using namespace vistask::vs;
using vistask::vs::test::random_matrix;
using vistask::vs::test::random_vector;

TEST(WindowedEstimator, RecoversALinearMapFromExactSecants) {
  std::mt19937 rng(4);
  const vpMatrix J = random_matrix(8, 5, rng, 100.0);
  vpMatrix J0 = J;
  for (unsigned i = 0; i < 8; ++i)
    for (unsigned j = 0; j < 5; ++j) J0[i][j] *= 1.3;
  WindowedParams p;
  p.min_step = 0.0;
  p.regularisation = 1e-3;
  WindowedEstimator est(p);
  est.reset(J0);
  for (int k = 0; k < 30; ++k) {
    const vpColVector dq = random_vector(5, rng, 0.01);
    ASSERT_EQ(est.update(dq, J * dq), UpdateStatus::Updated);
  }
  EXPECT_EQ(est.pairs(), p.window);
  EXPECT_LT((est.jacobian() - J).frobeniusNorm() / J.frobeniusNorm(), 1e-3);
}

TEST(WindowedEstimator, AveragesNoiseBetterThanOneSecant) {
  // The same noisy secants through Broyden-like single fits (window 1) and a window of 12:
  // the window's estimate is nearer the truth.
  std::mt19937 rng(8);
  const vpMatrix J = random_matrix(6, 3, rng, 50.0);
  std::normal_distribution<double> noise(0.0, 0.5);
  auto run = [&](std::size_t window) {
    std::mt19937 r(21);
    WindowedParams p;
    p.window = window;
    p.min_step = 0.0;
    p.regularisation = 0.05;
    WindowedEstimator est(p);
    est.reset(J);
    double err = 0.0;
    for (int k = 0; k < 200; ++k) {
      const vpColVector dq = random_vector(3, r, 0.02);
      vpColVector de = J * dq;
      for (unsigned i = 0; i < 6; ++i) de[i] += noise(r);
      est.update(dq, de);
      if (k >= 100) err += (est.jacobian() - J).frobeniusNorm();
    }
    return err / 100;
  };
  EXPECT_LT(run(12), 0.5 * run(1));
}

TEST(WindowedEstimator, SmallStepsAndBadInputLeaveTheEstimate) {
  WindowedEstimator est;
  vpMatrix J(2, 2);
  J[0][0] = 1;
  J[1][1] = 2;
  vpColVector dq(2, 1e-4), de(2, 1.0);
  EXPECT_EQ(est.update(dq, de), UpdateStatus::SkippedInvalidInput);  // not initialised
  est.reset(J);
  EXPECT_EQ(est.update(dq, de), UpdateStatus::SkippedSmallStep);
  dq = 0.1;
  de[1] = NAN;
  EXPECT_EQ(est.update(dq, de), UpdateStatus::SkippedInvalidInput);
  EXPECT_EQ(est.update(vpColVector(3, 0.1), vpColVector(2, 1.0)),
            UpdateStatus::SkippedInvalidInput);
  EXPECT_EQ(est.jacobian()[1][1], 2.0);
  EXPECT_EQ(est.pairs(), 0u);
  est.clear();
  EXPECT_FALSE(est.initialised());
  EXPECT_THROW(est.reset(vpMatrix()), vistask::Error);
}

TEST(WindowedEstimator, BadParamsAreNamed) {
  auto message = [](WindowedParams p) {
    try {
      p.validate();
    } catch (const vistask::Error& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  WindowedParams p;
  p.window = 0;
  EXPECT_NE(message(p).find("window = 0"), std::string::npos);
  p = {};
  p.regularisation = -1;
  EXPECT_NE(message(p).find("regularisation = -1"), std::string::npos);
  p = {};
  p.max_condition = 0.5;
  EXPECT_NE(message(p).find("max_condition = 0.5"), std::string::npos);
}
