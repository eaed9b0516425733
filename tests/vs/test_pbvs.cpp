// PBVS through the servo loop against ViSP: the Cartesian pose terms of tasks/cartesian.hpp
// (e = (c*t_c, θu(c*R_c)), stacked with &&) run calibrated by the loop on ViSP's free camera
// command the same twists as vpServo EYEINHAND_CAMERA with vpFeatureTranslation(cdMc) and
// vpFeatureThetaU(cdRc), step after step.

#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <visp3/robot/vpSimulatorCamera.h>
#include <visp3/visual_features/vpFeatureThetaU.h>
#include <visp3/visual_features/vpFeatureTranslation.h>
#include <visp3/vs/vpServo.h>

#include <vistask/tasks/cartesian.hpp>
#include <vistask/vs/servo_loop.hpp>

using namespace vistask;

namespace {

const vpHomogeneousMatrix cdMo(0, 0, 0.75, 0, 0, 0);
const vpHomogeneousMatrix cMo_start(0.15, -0.1, 1., vpMath::rad(10), vpMath::rad(-10),
                                    vpMath::rad(50));
constexpr double kLambda = 0.5;
constexpr int kSteps = 60;

std::vector<vpColVector> visp_reference() {
  vpServo task;
  task.setServo(vpServo::EYEINHAND_CAMERA);
  task.setInteractionMatrixType(vpServo::CURRENT);
  task.setLambda(kLambda);
  vpFeatureTranslation t(vpFeatureTranslation::cdMc);
  vpFeatureThetaU tu(vpFeatureThetaU::cdRc);
  task.addFeature(t);
  task.addFeature(tu);
  vpSimulatorCamera robot;
  robot.setSamplingTime(0.040);
  robot.setMaxTranslationVelocity(10.0);  // no saturation in either run
  robot.setMaxRotationVelocity(10.0);
  const vpHomogeneousMatrix wMo = robot.getPosition() * cMo_start;
  std::vector<vpColVector> sent;
  for (int k = 0; k < kSteps; ++k) {
    const vpHomogeneousMatrix cdMc = cdMo * (robot.getPosition().inverse() * wMo).inverse();
    t.buildFrom(cdMc);
    tu.buildFrom(cdMc);
    const vpColVector v = task.computeControlLaw();
    robot.setVelocity(vpRobot::CAMERA_FRAME, v);
    sent.push_back(v);
  }
  return sent;
}

}  // namespace

TEST(PbvsAgainstVpServo, PoseTermsThroughTheLoopCommandVpServosTwists) {
  const std::vector<vpColVector> ref = visp_reference();
  vpSimulatorCamera robot;
  robot.setSamplingTime(0.040);
  robot.setMaxTranslationVelocity(10.0);
  robot.setMaxRotationVelocity(10.0);
  const vpHomogeneousMatrix wMo = robot.getPosition() * cMo_start;
  vs::ServoParams params;
  params.dt = 0.040;
  params.mode = vs::CommandMode::CameraTwist;
  params.law.lambda = kLambda;
  params.law.singular_threshold = params.law.singular_floor;  // vpServo's plain pseudo-inverse
  params.source = vs::JacobianSource::Model;
  params.model.frames = vs::commanded_frame_jacobian("c");  // the camera's own twist
  vs::ServoLoop loop(
      robot,
      [&](tasks::Views& views) {
        views = tasks::Views(1);
        views.set_pose("cMo", robot.getPosition().inverse() * wMo);
        return true;
      },
      params);
  vs::Stage stage("pbvs", tasks::pose_error("cMo", "c", cdMo), 0.5, kSteps);
  stage.tolerance_m = 1e-12;
  stage.tolerance_rad = 1e-12;
  const vs::StageResult r = loop.run(stage);
  EXPECT_EQ(r.status, vs::ServoStatus::IterationLimit);
  const auto& rows = loop.trace().rows();
  ASSERT_EQ(rows.size(), ref.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < ref.size(); ++k)
    worst = std::max(worst, (rows[k].qdot - ref[k]).infinityNorm());
  EXPECT_LT(worst, 1e-12);
  // The pose error decays as PBVS's does, e(t) = e(0) exp(−λ t), to the discretisation.
  const double e0 = rows.front().norm_e, e1 = rows.back().norm_e, t = (kSteps - 1) * 0.040;
  EXPECT_NEAR(e1 / e0, std::exp(-kLambda * t), 0.01);
}
