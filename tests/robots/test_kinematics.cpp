#include <vistask/robots/arms/kinematics.hpp>

#include <random>

#include <gtest/gtest.h>

#include <visp3/core/vpThetaUVector.h>

#include <vistask/robots/arms/arm_models.hpp>

#include "kinematics_check.hpp"

using namespace vistask::robots;
using vistask::robots::testing::random_q;

namespace {

double translation_error(const vpHomogeneousMatrix& A, const vpHomogeneousMatrix& B) {
  return (A.getTranslationVector() - B.getTranslationVector()).frobeniusNorm();
}

double rotation_error(const vpHomogeneousMatrix& A, const vpHomogeneousMatrix& B) {
  return vpThetaUVector(A.getRotationMatrix() * B.getRotationMatrix().t()).getTheta();
}

vpColVector middle(const ArmKinematics& arm) {
  return 0.5 * (arm.q_min() + arm.q_max());
}

}  // namespace

// Poses of random joint configurations are reached from the middle of the ranges, within
// the joint limits (the solution need not be the configuration drawn).
TEST(SolveIk, ReachesPosesOfRandomConfigurationsWithinTheLimits) {
  std::mt19937 rng(31);
  const DhKinematics wam = barrett_wam(), jaco = kinova_jaco();
  for (const ArmKinematics* arm :
       {static_cast<const ArmKinematics*>(&wam), static_cast<const ArmKinematics*>(&jaco)}) {
    int reached = 0;
    for (int trial = 0; trial < 20; ++trial) {
      const vpColVector q_target = random_q(*arm, rng, 0.3);
      const vpColVector q_seed = 0.7 * q_target + 0.3 * middle(*arm);
      const vpHomogeneousMatrix wMe = arm->fMe(q_target);
      const auto q = solve_ik(*arm, wMe, q_seed);
      if (!q) continue;
      ++reached;
      EXPECT_LT(translation_error(arm->fMe(*q), wMe), 1e-6) << arm->name() << " " << trial;
      EXPECT_LT(rotation_error(arm->fMe(*q), wMe), 1e-6) << arm->name() << " " << trial;
      for (unsigned i = 0; i < arm->dof(); ++i) {
        EXPECT_GE((*q)[i], arm->q_min()[i]);
        EXPECT_LE((*q)[i], arm->q_max()[i]);
      }
    }
    EXPECT_GE(reached, 18) << arm->name();
  }
}

TEST(SolveIk, APoseOutOfReachGivesNothing) {
  const DhKinematics wam = barrett_wam();
  const vpHomogeneousMatrix far(5.0, 0.0, 0.5, 0.0, 0.0, 0.0);
  EXPECT_FALSE(solve_ik(wam, far, middle(wam)).has_value());
}
