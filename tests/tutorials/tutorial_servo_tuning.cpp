// The code of docs/servo_tuning.md's tutorial: the README's task (the hexagon grasp) on the
// simulated WAM at 1 px of pixel noise, where the defaults stop at the iteration limit.
// The tutorial reads the stop cause, measures the noise of the task's rows at rest, and sets
// the tolerances from it; then the same defaults converge. The tutorial quotes the parts
// between the "// [name]" markers (tests/tutorials/check_snippets.cmake keeps them equal).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include <gtest/gtest.h>

#include <vistask/robots/arms/simulated_arm.hpp>
#include <vistask/robots/scenes/hexagon_scene.hpp>
#include <vistask/vs/servo_loop.hpp>

using namespace vistask;

namespace {

// [noise]
// The noise of a task's rows: the task evaluated on `frames` observations at rest, the
// standard deviation of each row over them, and their RMS over the rows [px].
double row_noise_px(const std::function<bool(tasks::Views&)>& observe, const tasks::Task& task,
                    std::size_t frames) {
  std::vector<vpColVector> es;
  for (std::size_t k = 0; k < frames; ++k) {
    tasks::Views views;
    vpColVector e;
    if (!observe(views) || !task.evaluate(views, 0.0, vpColVector(), e).ok()) return NAN;
    es.push_back(e);
  }
  const unsigned m = es.front().size();
  double sum = 0.0;
  for (unsigned r = 0; r < m; ++r) {
    double mean = 0.0, sq = 0.0;
    for (const vpColVector& e : es) mean += e[r] / es.size();
    for (const vpColVector& e : es) sq += (e[r] - mean) * (e[r] - mean);
    sum += sq / (es.size() - 1);
  }
  return std::sqrt(sum / m);
}
// [noise]

struct Outcome {
  vs::SequenceResult result;
  double row_noise_px{0.0};
  double error_3d_m{0.0};
};

// [run]
// The README's task on the WAM with 1 px of noise and the default ServoParams. With
// `from_noise`, each stage's tolerance is 1.5 times the measured row noise when that is
// larger than the README's tolerance.
Outcome grasp(bool from_noise) {
  const robots::HexagonScene scene = robots::make_hexagon_scene("wam");
  robots::NoiseSource noise({/*sigma_px=*/1.0, /*seed=*/1});
  const vs::ServoParams params;
  robots::SimulatedArm arm(scene.arm, vpHomogeneousMatrix(), params.dt);
  arm.setPosition(vpRobot::JOINT_STATE, scene.q_pregrasp);
  auto observe = [&](tasks::Views& views) {
    views = scene.rig.project(arm.wMe(), scene.markers, &noise);
    return true;
  };

  Outcome out;
  out.row_noise_px = row_noise_px(observe, scene.grasp_task(), 30);
  const double floor = from_noise ? 1.5 * out.row_noise_px : 0.0;
  vs::Sequence sequence;
  sequence.then({"approach", scene.approach_task(), std::max(1.0, floor), 300})
      .then({"grasp", scene.grasp_task(), std::max(0.5, floor), 300});
  vs::ServoLoop loop(arm, observe, params);
  out.result = loop.run(sequence);
  out.error_3d_m = scene.gripper_error_m(arm.wMe());
  return out;
}
// [run]

}  // namespace

TEST(TutorialServoTuning, AToleranceBelowTheNoiseStopsAtTheIterationLimit) {
  // [diagnose]
  const Outcome readme = grasp(/*from_noise=*/false);
  const vs::StageResult& last = readme.result.stages.back();
  std::printf("README tolerances: %s in stage %zu after %zu iterations, rms %.2f px: %s\n",
              vs::to_string(last.status).c_str(), readme.result.stages.size(), last.iterations,
              last.rms_px, last.cause.describe().c_str());
  std::printf("measured row noise at rest: %.2f px\n", readme.row_noise_px);
  // [diagnose]
  EXPECT_EQ(last.status, vs::ServoStatus::IterationLimit);
  EXPECT_EQ(last.cause.max_iterations, 300u);
  // Point-to-point rows are the difference of two observed points, point-to-line rows
  // combine three, with the lever arm of a line's points: their noise is above the 1 px of
  // each coordinate.
  EXPECT_GT(readme.row_noise_px, 1.0);
  // The loop stopped on a plateau at the noise, not far from the goal: the README's
  // tolerance was below what the rows can show.
  EXPECT_GT(last.rms_px, 0.5 * readme.row_noise_px);
  EXPECT_LT(last.rms_px, 2.0 * readme.row_noise_px);
}

TEST(TutorialServoTuning, TolerancesFromTheMeasuredNoiseConverge) {
  const Outcome tuned = grasp(/*from_noise=*/true);
  std::printf("tolerances from the noise: %s, gripper within %.1f mm of its goal\n",
              vs::to_string(tuned.result.status).c_str(), 1e3 * tuned.error_3d_m);
  EXPECT_EQ(tuned.result.status, vs::ServoStatus::Converged);
  // A tolerance of several pixels decides the grasp to within a couple of centimetres in
  // these cameras (14 mm measured); a tighter grasp needs less noise, not other gains.
  EXPECT_LT(tuned.error_3d_m, 0.02);
}
