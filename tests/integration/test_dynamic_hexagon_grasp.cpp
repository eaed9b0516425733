// The hexagon grasp (thesis Fig. 3.7B) on the dynamic arms: the same servo loop and
// parameters as on the kinematic arms, the joints now moved by a DART arm with link
// inertias under a 1 kHz joint loop (robots/dynamics, DynamicJointDrive).

#include <gtest/gtest.h>

#include <vistask/robots/dynamics/arm_models.hpp>
#include <vistask/robots/dynamics/dynamic_joint_drive.hpp>

#include "hexagon_trial.hpp"

using namespace vistask;

class DynamicHexagonGrasp : public ::testing::TestWithParam<const char*> {};

TEST_P(DynamicHexagonGrasp, ConvergesInTheImageAndIn3dAsOnTheKinematicArm) {
  const robots::HexagonScene scene = robots::make_hexagon_scene(GetParam());
  const trials::TrialResult kinematic =
      trials::run_trial(scene, scene.q_pregrasp, 0.0, 7, 300, std::nullopt, 0.25);
  auto drive = std::make_shared<robots::DynamicJointDrive>(robots::dynamics_model(GetParam()));
  const trials::TrialResult dynamic = trials::run_trial(
      scene, scene.q_pregrasp, 0.0, 7, 300, std::nullopt, 0.25, vs::JacobianSource::Broyden, drive);
  ASSERT_TRUE(dynamic.converged()) << vs::to_string(dynamic.status);
  EXPECT_LT(dynamic.rms_px, 0.5);
  EXPECT_LT(dynamic.error_3d_m, 2e-3);
  EXPECT_TRUE(dynamic.limits_respected);
  // 25 Hz servo periods of 40 inner steps each (exploratory moves not counted as iterations).
  EXPECT_GE(drive->arm().time(), 0.04 * static_cast<double>(dynamic.iterations) - 1e-9);
  RecordProperty("kinematic_iterations", static_cast<int>(kinematic.iterations));
  RecordProperty("dynamic_iterations", static_cast<int>(dynamic.iterations));
  std::printf(
      "%s: kinematic %zu iterations (%.3f px, %.2f mm), dynamic %zu (%.3f px, %.2f mm), "
      "%zu inner steps scaled to the torque limits\n",
      GetParam(), kinematic.iterations, kinematic.rms_px, 1e3 * kinematic.error_3d_m,
      dynamic.iterations, dynamic.rms_px, 1e3 * dynamic.error_3d_m, drive->scaled_steps());
}

INSTANTIATE_TEST_SUITE_P(Arms, DynamicHexagonGrasp, ::testing::Values("wam", "jaco", "viper850"));

TEST(DynamicHexagonGrasp, MonteCarloOnTheDynamicWamWithPixelNoise) {
  const robots::HexagonScene scene = robots::make_hexagon_scene("wam");
  Rng rng(20261216);
  const int trials = 20;
  int converged = 0;
  for (int t = 0; t < trials; ++t) {
    const vpColVector q0 = trials::random_start(scene, rng, 0.3);
    auto drive = std::make_shared<robots::DynamicJointDrive>(robots::barrett_wam_dynamics());
    const trials::TrialResult r = trials::run_trial(scene, q0, 0.3, 1000 + t, 300, std::nullopt,
                                                    0.5, vs::JacobianSource::Broyden, drive);
    EXPECT_TRUE(r.limits_respected) << "trial " << t;
    if (r.converged()) ++converged;
  }
  RecordProperty("converged", converged);
  std::printf("dynamic WAM, 0.3 px: %d of %d converged\n", converged, trials);
  // 19 of these 20 converge, as on the kinematic arm (the one left loses a feature at its
  // start on both).
  EXPECT_GE(converged, 18) << converged << " of " << trials << " trials converged";
}
