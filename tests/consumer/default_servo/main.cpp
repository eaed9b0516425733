// Built against an installed vistask through find_package(vistask): the README's task (the
// hexagon grasp, approach to 1 px then grasp to 0.5 px, 300 iterations each) with the
// default vs::ServoParams, seen by the two eye-to-hand cameras of robots::HexagonScene with
// seeded Gaussian pixel noise, on the simulated WAM, Jaco and Viper850.
//
// Without arguments: 0.3 px of noise, seed 1, on each arm; exits 0 when every arm
// converges and its gripper points end within 10 mm of their 3D goals.
// With arguments `consumer NOISE_PX... [--seeds N]`: the table of docs/servo_tuning.md,
// one line per arm and noise over seeds 1..N (default 10), always exiting 0.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <vistask/robots/arms/simulated_arm.hpp>
#include <vistask/robots/scenes/hexagon_scene.hpp>
#include <vistask/vs/servo_loop.hpp>

using namespace vistask;

namespace {

struct Run {
  vs::SequenceResult result;
  std::size_t iterations{0};
  double rms_px{0.0};
  double error_3d_m{0.0};
};

// The README's program, with nothing but the defaults.
Run run_readme_task(const std::string& arm, double noise_px, unsigned seed) {
  const robots::HexagonScene scene = robots::make_hexagon_scene(arm);
  robots::NoiseSource noise({noise_px, seed});
  const vs::ServoParams params;  // every default
  robots::SimulatedArm robot(scene.arm, vpHomogeneousMatrix(), params.dt);
  robot.setPosition(vpRobot::JOINT_STATE, scene.q_pregrasp);
  vs::ServoLoop loop(
      robot,
      [&](tasks::Views& views) {
        views = scene.rig.project(robot.wMe(), scene.markers, &noise);
        return true;
      },
      params);
  vs::Sequence sequence;
  sequence.then({"approach", scene.approach_task(), /*tolerance_px=*/1.0, /*max_iterations=*/300})
      .then({"grasp", scene.grasp_task(), 0.5, 300});
  Run run;
  run.result = loop.run(sequence);
  for (const vs::StageResult& s : run.result.stages) run.iterations += s.iterations;
  if (!run.result.stages.empty()) run.rms_px = run.result.stages.back().rms_px;
  run.error_3d_m = scene.gripper_error_m(robot.wMe());
  return run;
}

const char* const kArms[] = {"wam", "jaco", "viper850"};

}  // namespace

int main(int argc, char** argv) {
  if (argc == 1) {
    bool ok = true;
    for (const char* arm : kArms) {
      const Run r = run_readme_task(arm, 0.3, 1);
      const bool good = r.result.status == vs::ServoStatus::Converged && r.error_3d_m < 0.01;
      std::printf(
          "consumer: README task on %-8s at 0.3 px noise with default ServoParams: %s, "
          "%zu iterations, rms(e) %.3f px, gripper within %.2f mm%s%s\n",
          arm, vs::to_string(r.result.status).c_str(), r.iterations, r.rms_px, 1e3 * r.error_3d_m,
          good ? "" : " -- ", good ? "" : r.result.stages.back().reason.c_str());
      ok = ok && good;
    }
    return ok ? 0 : 1;
  }
  std::vector<double> noises;
  unsigned seeds = 10;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seeds" && i + 1 < argc)
      seeds = static_cast<unsigned>(std::strtoul(argv[++i], nullptr, 10));
    else
      noises.push_back(std::strtod(argv[i], nullptr));
  }
  std::printf(
      "| noise [px] | arm | converged | iterations (median) | final rms(e) [px] (median) "
      "| gripper 3D error [mm] (median) |\n|---|---|---|---|---|---|\n");
  for (double n : noises)
    for (const char* arm : kArms) {
      std::vector<double> it, px, mm;
      unsigned converged = 0;
      for (unsigned s = 1; s <= seeds; ++s) {
        const Run r = run_readme_task(arm, n, s);
        converged += r.result.status == vs::ServoStatus::Converged;
        it.push_back(static_cast<double>(r.iterations));
        px.push_back(r.rms_px);
        mm.push_back(1e3 * r.error_3d_m);
      }
      auto median = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        const std::size_t k = v.size() / 2;
        return v.size() % 2 ? v[k] : 0.5 * (v[k - 1] + v[k]);
      };
      std::printf("| %.1f | %s | %u / %u | %.0f | %.2f | %.1f |\n", n, arm, converged, seeds,
                  median(it), median(px), median(mm));
    }
  return 0;
}
