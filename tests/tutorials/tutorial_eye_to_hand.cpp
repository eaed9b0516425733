// The code of docs/tutorial_eye_to_hand.md: one eye-to-hand task, the hexagon grasp of
// thesis Fig. 3.7B on the simulated WAM, run uncalibrated (Broyden UVS) and calibrated
// (vs::eye_to_hand_model, ViSP's EYETOHAND_L_cVe_eJe), the latter with the true camera
// model and with a wrong one. The tutorial quotes the parts between the "// [name]" markers
// (tests/tutorials/check_snippets.cmake keeps them equal).
#include <algorithm>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <visp3/core/vpMath.h>

#include <vistask/robots/arms/simulated_arm.hpp>
#include <vistask/robots/scenes/hexagon_scene.hpp>
#include <vistask/vs/interaction.hpp>
#include <vistask/vs/servo_loop.hpp>

using namespace vistask;

namespace {

struct Outcome {
  vs::ServoStatus status{vs::ServoStatus::Running};
  std::size_t iterations{0};
  double error_3d_m{0.0};
};

// [model]
// The calibrated model: what you believe about the cameras (intrinsics, poses wMc) and
// where the gripper's markers are on the end-effector (p_e), with the arm's pose wMe and
// Jacobian eJe read from the robot at every step.
vs::ModelJacobian calibrated_model(const robots::HexagonScene& scene,
                                   const std::vector<vpCameraParameters>& intrinsics,
                                   const std::vector<vpHomogeneousMatrix>& wMc,
                                   robots::SimulatedArm& arm) {
  std::map<std::string, vpTranslationVector> points_e;
  for (const robots::Marker& m : scene.gripper_markers()) points_e[m.name] = m.position;
  return vs::eye_to_hand_model(
      intrinsics, wMc, points_e, [&arm] { return arm.wMe(); },
      [&arm](vpMatrix& eJe) {
        arm.get_eJe(eJe);
        return true;
      });
}
// [model]

// [run]
// Approach to 2 px, then grasp to 0.5 px, with 0.3 px of pixel noise. Calibrated when a
// model is given (the cameras' intrinsics and poses), uncalibrated otherwise.
Outcome grasp(const robots::HexagonScene& scene,
              const std::optional<std::pair<std::vector<vpCameraParameters>,
                                            std::vector<vpHomogeneousMatrix>>>& cameras) {
  vs::ServoParams params;
  params.dt = 0.04;
  params.law.lambda = 3.0;
  robots::SimulatedArm arm(scene.arm, vpHomogeneousMatrix(), params.dt);
  arm.setPosition(vpRobot::JOINT_STATE, scene.q_pregrasp);
  if (cameras) {
    params.source = vs::JacobianSource::Model;
    params.model = calibrated_model(scene, cameras->first, cameras->second, arm);
  } else {
    // Broyden against 0.3 px of noise: secants over at least 0.02 rad, forgetting factor
    // 0.25, exploratory columns averaged over 4 frames, a fresh exploration when the error
    // stops falling for 15 steps (the settings of 01_hexagon_grasp).
    params.source = vs::JacobianSource::Broyden;
    params.broyden.alpha = 0.25;
    params.broyden.min_step = 0.02;
    params.exploration.samples = 4;
    params.exploration.steps.resize(scene.arm->dof());
    for (unsigned i = 0; i < scene.arm->dof(); ++i)
      params.exploration.steps[i] = std::min(0.03, 0.9 * scene.arm->qdot_max()[i] * params.dt);
    params.stall_steps = 15;
  }
  robots::NoiseSource noise({0.3, /*seed=*/1});
  vs::ServoLoop loop(
      arm,
      [&](tasks::Views& views) {
        views = scene.rig.project(arm.wMe(), scene.markers, &noise);
        return true;
      },
      params);
  vs::Sequence sequence;
  sequence.then({"approach", scene.approach_task(), 2.0, 300})
      .then({"grasp", scene.grasp_task(), 0.5, 300});
  const vs::SequenceResult r = loop.run(sequence);
  Outcome out;
  out.status = r.status;
  for (const vs::StageResult& s : r.stages) out.iterations += s.iterations;
  out.error_3d_m = scene.gripper_error_m(arm.wMe());
  return out;
}
// [run]

}  // namespace

// [compare]
TEST(TutorialEyeToHand, CalibratedAndUncalibrated) {
  const robots::HexagonScene scene = robots::make_hexagon_scene("wam");
  std::vector<vpCameraParameters> intrinsics;
  std::vector<vpHomogeneousMatrix> wMc;
  for (const robots::Camera& c : scene.rig.cameras()) {
    intrinsics.push_back(c.intrinsics);
    wMc.push_back(c.pose);
  }
  // A wrong model: focal lengths 10 % long, camera poses 3 cm and 3 degrees off.
  std::vector<vpCameraParameters> wrong_intrinsics = intrinsics;
  std::vector<vpHomogeneousMatrix> wrong_wMc = wMc;
  const vpHomogeneousMatrix offset(0.03, 0.0, 0.0, 0.0, vpMath::rad(3), 0.0);
  for (std::size_t i = 0; i < intrinsics.size(); ++i) {
    const vpCameraParameters& c = intrinsics[i];
    wrong_intrinsics[i].initPersProjWithoutDistortion(1.1 * c.get_px(), 1.1 * c.get_py(),
                                                      c.get_u0(), c.get_v0());
    wrong_wMc[i] = wMc[i] * offset;
  }

  const Outcome uncalibrated = grasp(scene, std::nullopt);
  const Outcome calibrated = grasp(scene, std::make_pair(intrinsics, wMc));
  const Outcome miscalibrated = grasp(scene, std::make_pair(wrong_intrinsics, wrong_wMc));
  for (const auto& [name, o] : {std::pair<const char*, Outcome>{"uncalibrated", uncalibrated},
                                {"calibrated, true model", calibrated},
                                {"calibrated, wrong model", miscalibrated}})
    std::printf("%-24s %-10s %3zu iterations, gripper %.2f mm from its goal\n", name,
                vs::to_string(o.status).c_str(), o.iterations, 1e3 * o.error_3d_m);
  // [compare]
  EXPECT_EQ(uncalibrated.status, vs::ServoStatus::Converged);
  EXPECT_EQ(calibrated.status, vs::ServoStatus::Converged);
  // The grasp is projective (point-to-point, point-to-line): image convergence is 3D
  // convergence whatever the calibration, to the noise's few millimetres.
  EXPECT_LT(uncalibrated.error_3d_m, 0.01);
  EXPECT_LT(calibrated.error_3d_m, 0.01);
  if (miscalibrated.status == vs::ServoStatus::Converged) {
    EXPECT_LT(miscalibrated.error_3d_m, 0.01);
  }
}
