#include <vistask/robots/arms/arm_models.hpp>

#include <random>

#include <gtest/gtest.h>

#include <visp3/core/vpRxyzVector.h>

#include "kinematics_check.hpp"

using namespace vistask::robots;
using vistask::robots::testing::max_abs_diff;
using vistask::robots::testing::numeric_fJe;
using vistask::robots::testing::random_q;

namespace {

void expect_jacobian_matches_finite_differences(const ArmKinematics& arm, unsigned seed) {
  std::mt19937 rng(seed);
  for (int trial = 0; trial < 30; ++trial) {
    const vpColVector q = random_q(arm, rng);
    EXPECT_LT(max_abs_diff(arm.fJe(q), numeric_fJe(arm, q)), 1e-6)
        << arm.name() << " trial " << trial;
  }
}

vpHomogeneousMatrix dh(double alpha, double a, double d, double theta) {
  return vpHomogeneousMatrix(0, 0, 0, 0, 0, theta) * vpHomogeneousMatrix(a, 0, d, 0, 0, 0) *
         vpHomogeneousMatrix(0, 0, 0, alpha, 0, 0);
}

}  // namespace

TEST(ArmModels, BarrettWamJacobianMatchesFiniteDifferences) {
  const DhKinematics wam = barrett_wam();
  EXPECT_EQ(wam.dof(), 7u);
  expect_jacobian_matches_finite_differences(wam, 11);
}

TEST(ArmModels, KinovaJacoJacobianMatchesFiniteDifferences) {
  const DhKinematics jaco = kinova_jaco();
  EXPECT_EQ(jaco.dof(), 6u);
  expect_jacobian_matches_finite_differences(jaco, 12);
}

TEST(ArmModels, Viper850JacobianMatchesFiniteDifferences) {
  const auto viper = viper850();
  EXPECT_EQ(viper->dof(), 6u);
  expect_jacobian_matches_finite_differences(*viper, 13);
}

// At q = 0 the WAM stands straight up: the elbow offsets cancel and the tool plate is
// 0.55 + 0.3 + 0.06 m above the shoulder.
TEST(ArmModels, BarrettWamZeroPoseIsUpright) {
  const DhKinematics wam = barrett_wam();
  const vpHomogeneousMatrix fMe = wam.fMe(vpColVector(7, 0.0));
  EXPECT_NEAR(fMe[0][3], 0.0, 1e-12);
  EXPECT_NEAR(fMe[1][3], 0.0, 1e-12);
  EXPECT_NEAR(fMe[2][3], 0.91, 1e-12);
}

// The model with the base flip equals Kinova's table taken literally, with theta1 = -q1.
TEST(ArmModels, KinovaJacoEqualsKinovaTableWithReversedFirstJoint) {
  const double pi = M_PI, aa = pi / 6, sa = std::sin(aa), s2a = std::sin(2 * aa);
  const double D1 = 0.2755, D2 = 0.41, D3 = 0.2073, D4 = 0.0741, D5 = 0.0741, D6 = 0.16,
               e2 = 0.0098;
  const double d4b = D3 + sa / s2a * D4, d5b = sa / s2a * (D4 + D5), d6b = sa / s2a * D5 + D6;
  const DhKinematics jaco = kinova_jaco();
  std::mt19937 rng(21);
  for (int trial = 0; trial < 10; ++trial) {
    const vpColVector q = random_q(jaco, rng);
    const vpHomogeneousMatrix expected =
        dh(pi / 2, 0, D1, -q[0]) * dh(pi, D2, 0, q[1] - pi / 2) *
        dh(pi / 2, 0, -e2, q[2] + pi / 2) * dh(2 * aa, 0, -d4b, q[3]) *
        dh(2 * aa, 0, -d5b, q[4] - pi) * dh(pi, 0, -d6b, q[5] + 100 * pi / 180);
    EXPECT_LT(max_abs_diff(jaco.fMe(q), expected), 1e-12);
  }
}

TEST(ArmModels, PublishedLimitsAreConsistent) {
  for (const DhKinematics& arm : {barrett_wam(), kinova_jaco()}) {
    for (unsigned i = 0; i < arm.dof(); ++i) {
      EXPECT_LT(arm.q_min()[i], arm.q_max()[i]) << arm.name() << " joint " << i;
      EXPECT_GT(arm.qdot_max()[i], 0.0) << arm.name() << " joint " << i;
    }
  }
}
