#include <vistask/vs/command.hpp>

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "random_matrices.hpp"

using namespace vistask::vs;
using vistask::vs::test::random_vector;

TEST(ShapeCommand, SaturationKeepsDirection) {
  std::mt19937 rng(8);
  const vpColVector free = random_vector(7, rng, 3.0);
  CommandLimits limits;
  limits.qdot_max.resize(7);
  for (unsigned i = 0; i < 7; ++i) limits.qdot_max[i] = 0.05 * (1.0 + i);
  vpColVector sat = free;
  const ShapeResult r = shape_command(sat, vpColVector(), 0.04, limits);
  ASSERT_EQ(r.status, ShapeStatus::Ok);
  ASSERT_TRUE(r.saturated);
  double s = 0.0, worst = 0.0;
  for (unsigned i = 0; i < 7; ++i) {
    s = std::max(s, std::abs(free[i]) / limits.qdot_max[i]);
    worst = std::max(worst, std::abs(sat[i]) / limits.qdot_max[i]);
  }
  EXPECT_NEAR(worst, 1.0, 1e-12);  // one joint exactly at its limit
  EXPECT_LT((sat * s - free).frobeniusNorm(), 1e-12 * free.frobeniusNorm());
}

TEST(ShapeCommand, JointLimitsScaleTheWholeCommandAndStopWhenPushedOutward) {
  CommandLimits limits;
  limits.q_min = vpColVector(2, -1.0);
  limits.q_max = vpColVector(2, 1.0);
  vpColVector q(2, 0.0);
  q[0] = 0.9;
  vpColVector qdot(2);
  qdot[0] = 5.0;  // would reach 1.1 in 0.04 s
  qdot[1] = -1.0;
  ShapeResult r = shape_command(qdot, q, 0.04, limits);
  ASSERT_EQ(r.status, ShapeStatus::Ok);
  EXPECT_NEAR(r.limit_scale, 0.5, 1e-12);
  EXPECT_EQ(r.limiting_joint, 0u);
  EXPECT_NEAR(q[0] + qdot[0] * 0.04, 1.0, 1e-12);  // exactly onto the limit
  EXPECT_NEAR(qdot[1], -0.5, 1e-12);               // direction kept
  q[0] = 1.0;
  qdot[0] = 1.0;
  qdot[1] = 0.3;
  r = shape_command(qdot, q, 0.04, limits);
  EXPECT_EQ(r.status, ShapeStatus::JointLimit);
  EXPECT_EQ(qdot.frobeniusNorm(), 0.0);
  // Inward from the limit is free.
  qdot[0] = -1.0;
  EXPECT_EQ(shape_command(qdot, q, 0.04, limits).status, ShapeStatus::Ok);
  EXPECT_EQ(qdot[0], -1.0);
}

TEST(ShapeCommand, NonFiniteCommandsAndSizeMismatchesGiveZero) {
  vpColVector qdot(3, 1.0);
  qdot[1] = NAN;
  EXPECT_EQ(shape_command(qdot, vpColVector(), 0.04, {}).status, ShapeStatus::Invalid);
  EXPECT_EQ(qdot.frobeniusNorm(), 0.0);
  vpColVector ok(3, 1.0);
  EXPECT_EQ(shape_command(ok, vpColVector(), 0.04, {vpColVector(2, 1.0), {}, {}}).status,
            ShapeStatus::Invalid);
  EXPECT_EQ(ok.frobeniusNorm(), 0.0);
}

TEST(SaturateTwist, TranslationAndRotationLimitsKeepTheDirection) {
  vpColVector v(6, 0.0);
  v[0] = 0.4;
  v[5] = 0.7;
  EXPECT_TRUE(saturate_twist(v, 0.2, 1.0));
  EXPECT_NEAR(v[0], 0.2, 1e-15);
  EXPECT_NEAR(v[5], 0.35, 1e-15);
  EXPECT_FALSE(saturate_twist(v, 0.0, 0.0));  // no limits
}
