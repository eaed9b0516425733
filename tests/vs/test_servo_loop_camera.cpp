// The CAMERA_FRAME path: ViSP's free-flying vpSimulatorCamera looking at four 3D points,
// servoed uncalibrated (exploratory Jacobian + Broyden) to the pixels seen from a desired pose.

#include <vistask/vs/servo_loop.hpp>

#include <cmath>

#include <gtest/gtest.h>

#include "camera_scene.hpp"

using namespace vistask;
using namespace vistask::vs::test;

TEST(ServoLoopCamera, ConvergesWithVpSimulatorCamera) {
  const vpHomogeneousMatrix cdMo(0.0, 0.0, 0.75, 0.0, 0.0, 0.0);
  const vpHomogeneousMatrix cMo0(0.05, -0.04, 0.85, vpMath::rad(8), vpMath::rad(-6),
                                 vpMath::rad(15));
  const vpHomogeneousMatrix wMo;  // object at the world origin
  vpSimulatorCamera robot;
  robot.setSamplingTime(0.04);
  robot.setPosition(wMo * cMo0.inverse());

  const vs::Observe observe = [&](tasks::Views& views) {
    observe_square(robot, views);
    return true;
  };
  const tasks::Task task = square_task(cdMo);

  vs::ServoParams p;
  p.mode = vs::CommandMode::CameraTwist;
  p.law.lambda = 1.0;
  p.exploration.step = 0.005;
  p.broyden.alpha = 0.5;
  vs::ServoLoop loop(robot, observe, p);
  const vs::StageResult r = loop.run({"align", task, 0.5, 600});
  ASSERT_EQ(r.status, vs::ServoStatus::Converged) << vs::to_string(r.status) << " rms " << r.rms_px;
  EXPECT_EQ(loop.jacobian().getRows(), 8u);
  EXPECT_EQ(loop.jacobian().getCols(), 6u);
  // The 3D meaning: four points matched in the image means the desired pose is reached.
  const vpHomogeneousMatrix cMo = robot.getPosition().inverse() * wMo;
  const vpHomogeneousMatrix cdMc = cdMo * cMo.inverse();
  EXPECT_LT(cdMc.getTranslationVector().frobeniusNorm(), 5e-3);
  const vpThetaUVector tu(cdMc.getRotationMatrix());
  EXPECT_LT(std::sqrt(tu[0] * tu[0] + tu[1] * tu[1] + tu[2] * tu[2]), vpMath::rad(0.5));
  // q is the integral of the commanded twists: its last row matches the traced commands.
  const auto& rows = loop.trace().rows();
  ASSERT_GE(rows.size(), 2u);
  const auto& a = rows[rows.size() - 2];
  const auto& b = rows.back();
  EXPECT_LT((b.q - a.q - a.qdot * 0.04).frobeniusNorm(), 1e-12);
}
