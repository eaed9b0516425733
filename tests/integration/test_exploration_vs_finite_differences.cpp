// The exploratory Jacobian of the servo loop, measured by moving the simulated arm, against
// central finite differences of the simulated arm + cameras (forward kinematics and
// projection, no robot motion).

#include <cmath>

#include <gtest/gtest.h>

#include <vistask/robots/arms/simulated_arm.hpp>

#include "hexagon_trial.hpp"

using namespace vistask;

namespace {

vpMatrix finite_differences(const robots::HexagonScene& scene, const tasks::Task& task,
                            const vpColVector& q, double h) {
  const unsigned n = scene.arm->dof();
  vpMatrix J(static_cast<unsigned>(task.rows(scene.rig.size())), n);
  for (unsigned j = 0; j < n; ++j) {
    vpColVector qp = q, qm = q, ep, em;
    qp[j] += h;
    qm[j] -= h;
    EXPECT_TRUE(task.evaluate(scene.rig.project(scene.arm->fMe(qp), scene.markers), ep).ok());
    EXPECT_TRUE(task.evaluate(scene.rig.project(scene.arm->fMe(qm), scene.markers), em).ok());
    for (unsigned i = 0; i < J.getRows(); ++i) J[i][j] = (ep[i] - em[i]) / (2 * h);
  }
  return J;
}

}  // namespace

class ExplorationOnArm : public ::testing::TestWithParam<const char*> {};

TEST_P(ExplorationOnArm, MatchesFiniteDifferencesWithinOnePercent) {
  const robots::HexagonScene scene = robots::make_hexagon_scene(GetParam());
  vs::ServoParams params = trials::trial_params(scene);
  robots::SimulatedArm arm(scene.arm, vpHomogeneousMatrix(), params.dt);
  arm.setPosition(vpRobot::JOINT_STATE, scene.q_pregrasp);
  vs::ServoLoop loop(
      arm,
      [&](tasks::Views& v) {
        v = scene.rig.project(arm.wMe(), scene.markers);
        return true;
      },
      params);
  const tasks::Task task = scene.grasp_task();
  ASSERT_EQ(loop.initialise(task), vs::ExplorationStatus::Ok);
  const vpMatrix J_fd = finite_differences(scene, task, scene.q_pregrasp, 1e-6);
  const vpMatrix& J = loop.jacobian();
  ASSERT_EQ(J.getRows(), J_fd.getRows());
  ASSERT_EQ(J.getCols(), J_fd.getCols());
  const double rel = (J - J_fd).frobeniusNorm() / J_fd.frobeniusNorm();
  EXPECT_LT(rel, 0.01) << "relative difference " << rel;
  // The arm came back to where it started.
  for (unsigned i = 0; i < arm.q().size(); ++i) EXPECT_NEAR(arm.q()[i], scene.q_pregrasp[i], 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Arms, ExplorationOnArm, ::testing::Values("wam", "jaco", "viper850"));
