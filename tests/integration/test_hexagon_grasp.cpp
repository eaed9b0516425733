// The hexagon grasp of thesis Fig. 3.7B end to end: a seeded Monte-Carlo over start
// configurations with pixel noise, and convergence in 3D on every arm.

#include <gtest/gtest.h>

#include "hexagon_trial.hpp"

using namespace vistask;

TEST(HexagonGrasp, MonteCarloBroydenUvsConverges) {
  const robots::HexagonScene scene = robots::make_hexagon_scene("wam");
  Rng rng(20261214);
  const int trials = 200;
  int converged = 0;
  for (int t = 0; t < trials; ++t) {
    const vpColVector q0 = trials::random_start(scene, rng, 0.3);
    const trials::TrialResult r = trials::run_trial(scene, q0, 0.3, 1000 + t, 300);
    EXPECT_TRUE(r.limits_respected) << "trial " << t;
    if (r.converged()) {
      ++converged;
      EXPECT_LT(r.rms_px, 0.5) << "trial " << t;
    }
  }
  RecordProperty("converged", converged);
  EXPECT_GE(converged, 194) << converged << " of " << trials << " trials converged";
}

class HexagonGraspOnArm : public ::testing::TestWithParam<const char*> {};

TEST_P(HexagonGraspOnArm, ImageConvergenceImpliesThreeDConvergence) {
  const robots::HexagonScene scene = robots::make_hexagon_scene(GetParam());
  // As 01_hexagon_grasp, without pixel noise: approach to 2 px, close the gap to 0.25 px.
  const trials::TrialResult r =
      trials::run_trial(scene, scene.q_pregrasp, 0.0, 7, 300, std::nullopt, 0.25);
  ASSERT_TRUE(r.converged()) << vs::to_string(r.status);
  EXPECT_LT(r.rms_px, 0.5);
  EXPECT_LT(r.error_3d_m, 2e-3);
  EXPECT_TRUE(r.limits_respected);
}

INSTANTIATE_TEST_SUITE_P(Arms, HexagonGraspOnArm, ::testing::Values("wam", "jaco", "viper850"));
