// Stable task identity (issue 9, acceptance 3): the hexagon grasp on the WAM with 0.3 px of
// noise, by Broyden UVS, once with the task built once and once with the task rebuilt from
// fresh primitives at every step. Structural equality keeps the estimate and its Broyden
// history across the rebuilt tasks, so both runs take the same steps: same iterations and
// the same velocities to 1e-12.

#include <cmath>

#include <gtest/gtest.h>

#include <vistask/robots/arms/simulated_arm.hpp>
#include <vistask/vs/servo_loop.hpp>

#include "hexagon_trial.hpp"

using namespace vistask;

namespace {

struct Steps {
  std::vector<vpColVector> qdot;
  std::size_t updates{0};
  vs::ServoStatus status{vs::ServoStatus::Running};
};

Steps run(bool rebuild) {
  const robots::HexagonScene scene = robots::make_hexagon_scene("wam");
  const vs::ServoParams params = trials::trial_params(scene);
  robots::SimulatedArm arm(scene.arm, vpHomogeneousMatrix(), params.dt);
  arm.setPosition(vpRobot::JOINT_STATE, scene.q_pregrasp);
  robots::NoiseSource noise({0.3, 11});
  vs::ServoLoop loop(
      arm,
      [&](tasks::Views& v) {
        v = scene.rig.project(arm.wMe(), scene.markers, &noise);
        return true;
      },
      params);
  Steps out;
  const tasks::Task once = scene.grasp_task();
  for (int k = 0; k < 300; ++k) {
    // HexagonScene::grasp_task builds new primitives at each call.
    out.status = loop.step(rebuild ? scene.grasp_task() : once, 0.5);
    if (loop.last_update() == vs::UpdateStatus::Updated) ++out.updates;
    out.qdot.push_back(loop.state().qdot);
    if (out.status != vs::ServoStatus::Running) break;
  }
  return out;
}

}  // namespace

TEST(RebuiltTask, ATaskRebuiltEveryCycleRunsAsTheTaskBuiltOnce) {
  const robots::HexagonScene scene = robots::make_hexagon_scene("wam");
  ASSERT_NE(scene.grasp_task().terms()[0].primitive,
            scene.grasp_task().terms()[0].primitive);  // new objects
  ASSERT_EQ(scene.grasp_task(), scene.grasp_task());   // equal structure
  const Steps once = run(false), rebuilt = run(true);
  EXPECT_EQ(once.status, vs::ServoStatus::Converged);
  ASSERT_EQ(once.qdot.size(), rebuilt.qdot.size());
  EXPECT_EQ(once.status, rebuilt.status);
  EXPECT_GT(rebuilt.updates, 10u);  // the rebuilt task did get Broyden updates
  EXPECT_EQ(once.updates, rebuilt.updates);
  double worst = 0.0;
  for (std::size_t k = 0; k < once.qdot.size(); ++k) {
    ASSERT_EQ(once.qdot[k].size(), rebuilt.qdot[k].size());
    for (unsigned i = 0; i < once.qdot[k].size(); ++i)
      worst = std::max(worst, std::abs(once.qdot[k][i] - rebuilt.qdot[k][i]));
  }
  EXPECT_LE(worst, 1e-12);
  RecordProperty("iterations", static_cast<int>(once.qdot.size()));
}
