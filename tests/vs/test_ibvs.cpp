// Calibrated IBVS through vistask's API against ViSP's own vpServo, on the scenario of
// ViSP's tutorial-ibvs-4pts: the velocity sequences must agree to 1e-9 and both must stop
// at the same iteration.

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpPoint.h>
#include <visp3/robot/vpSimulatorCamera.h>
#include <visp3/visual_features/vpFeatureBuilder.h>
#include <visp3/vs/vpAdaptiveGain.h>
#include <visp3/vs/vpServo.h>

#include <vistask/vs/interaction.hpp>
#include <vistask/vs/servo_loop.hpp>

#include "../../examples/common/four_points.hpp"

using namespace vistask;

namespace {

const vpCameraParameters cam(800.0, 800.0, 320.0, 240.0);

// ViSP's tutorial loop, stopping when the squared error sum falls below 1e-4; returns the
// velocities it sent.
std::vector<vpColVector> visp_reference(bool adaptive) {
  const examples::FourPoints scene(cam);  // its poses and points only
  const vpHomogeneousMatrix cdMo = scene.cdMo;
  std::vector<vpPoint> point = scene.points();
  vpServo task;
  task.setServo(vpServo::EYEINHAND_CAMERA);
  task.setInteractionMatrixType(vpServo::CURRENT);
  if (adaptive)
    task.setLambda(vpAdaptiveGain(4, 0.4, 30));
  else
    task.setLambda(0.5);
  vpFeaturePoint p[4], pd[4];
  vpHomogeneousMatrix cMo = scene.cMo_start;
  for (int i = 0; i < 4; i++) {
    point[i].track(cdMo);
    vpFeatureBuilder::create(pd[i], point[i]);
    point[i].track(cMo);
    vpFeatureBuilder::create(p[i], point[i]);
    task.addFeature(p[i], pd[i]);
  }
  vpSimulatorCamera robot;
  robot.setSamplingTime(0.040);
  vpHomogeneousMatrix wMc;
  robot.getPosition(wMc);
  const vpHomogeneousMatrix wMo = wMc * cMo;
  std::vector<vpColVector> sent;
  for (int iter = 0; iter < 1000; ++iter) {
    robot.getPosition(wMc);
    cMo = wMc.inverse() * wMo;
    for (int i = 0; i < 4; i++) {
      point[i].track(cMo);
      vpFeatureBuilder::create(p[i], point[i]);
    }
    const vpColVector v = task.computeControlLaw();
    if (task.getError().sumSquare() < 1e-4) break;
    robot.setVelocity(vpRobot::CAMERA_FRAME, v);
    sent.push_back(v);
  }
  return sent;
}

// The same scenario as a vistask task of four point-to-point primitives in pixels.
struct VistaskRun {
  vs::StageResult result;
  std::vector<vpColVector> sent;
};

VistaskRun vistask_run(bool adaptive) {
  examples::FourPoints scene(cam);
  vs::ServoParams params = scene.ibvs_params();
  // vpServo's plain pseudo-inverse: no damping until the Jacobian is singular.
  params.law.singular_threshold = params.law.singular_floor;
  if (adaptive) params.law.adaptive = vs::AdaptiveGain{4.0, 0.4, 30.0};
  vs::ServoLoop loop(scene.robot(), scene.observe(), params);
  // sum (x - x*)^2 < 1e-4 in normalised coordinates is rms < f sqrt(1e-4 / 8) in pixels.
  VistaskRun run;
  run.result = loop.run({"ibvs", scene.task(), cam.get_px() * std::sqrt(1e-4 / 8.0), 1000});
  for (const auto& row : loop.trace().rows())
    if (row.status == vs::ServoStatus::Running) run.sent.push_back(row.qdot);
  return run;
}

}  // namespace

class IbvsAgainstVpServo : public ::testing::TestWithParam<bool> {};

TEST_P(IbvsAgainstVpServo, SameVelocitiesAndIterations) {
  const bool adaptive = GetParam();
  const std::vector<vpColVector> ref = visp_reference(adaptive);
  const VistaskRun run = vistask_run(adaptive);
  ASSERT_EQ(run.result.status, vs::ServoStatus::Converged);
  EXPECT_EQ(run.result.commands, ref.size());
  EXPECT_EQ(run.sent.size(), ref.size());
  // The tutorial's figures with ViSP 3.5.
  EXPECT_EQ(ref.size(), adaptive ? 91u : 191u);
  const std::size_t n = std::min(run.sent.size(), ref.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < n; ++k)
    for (unsigned j = 0; j < 6; ++j) worst = std::max(worst, std::abs(run.sent[k][j] - ref[k][j]));
  EXPECT_LT(worst, 1e-9) << "largest velocity difference over " << n << " steps";
}

INSTANTIATE_TEST_SUITE_P(Gains, IbvsAgainstVpServo, ::testing::Values(false, true),
                         [](const auto& param_info) {
                           return param_info.param ? "adaptive" : "constant";
                         });
