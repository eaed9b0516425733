// The hexagon grasp Monte-Carlo (thesis Fig. 3.7B), three controllers side by side on the
// same 200 seeded start configurations (each joint within +-0.3 rad of the pre-grasp pose,
// every feature visible) with 0.3 px pixel noise and a budget of 300 servo iterations:
//   - Broyden UVS: no calibration at all (exploratory motions, then eq. 3.5 updates);
//   - the same with the windowed least-squares estimator in place of Broyden's update;
//   - calibrated IBVS with the true camera model (intrinsics and wMc);
//   - calibrated IBVS with a wrong model: focal lengths +20% (left) and -20% (right), both
//     camera poses off by 5 cm and 5 degrees.
// Each benchmark runs the 200 trials once and reports the success rate, the median number
// of iterations of the successful trials and the median final 3D error of the gripper.
//
// Run: ./bench_hexagon_montecarlo [--benchmark_filter=...]

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <visp3/core/vpMath.h>

#include "hexagon_trial.hpp"

using namespace vistask;

namespace {

constexpr int kTrials = 200;

std::vector<vpColVector> start_configurations(const robots::HexagonScene& scene) {
  Rng rng(20261214);
  std::vector<vpColVector> q0;
  for (int t = 0; t < kTrials; ++t) q0.push_back(trials::random_start(scene, rng, 0.3));
  return q0;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

void run(benchmark::State& state, const std::string& arm, int controller) {
  const robots::HexagonScene scene = robots::make_hexagon_scene(arm);
  const std::vector<vpColVector> q0 = start_configurations(scene);
  std::optional<trials::CameraModel> model;
  if (controller == 1) model = trials::CameraModel{scene.rig};
  if (controller == 2) {
    const double t = 0.05 / std::sqrt(3.0);  // 5 cm in all
    const vpHomogeneousMatrix offset(
        vpTranslationVector(t, -t, t),
        vpThetaUVector(vpMath::rad(5.0) / std::sqrt(2.0), 0.0, vpMath::rad(5.0) / std::sqrt(2.0)));
    model = trials::perturbed_model(scene.rig, {1.2, 0.8}, offset);
  }
  int converged = 0;
  std::vector<double> iterations, errors_mm;
  for (auto _ : state) {
    converged = 0;
    iterations.clear();
    errors_mm.clear();
    for (int t = 0; t < kTrials; ++t) {
      const trials::TrialResult r = trials::run_trial(
          scene, q0[t], 0.3, 1000 + t, 300, model, 0.5,
          controller == 3 ? vs::JacobianSource::WindowedLeastSquares : vs::JacobianSource::Broyden);
      if (r.converged()) {
        ++converged;
        iterations.push_back(static_cast<double>(r.iterations));
        errors_mm.push_back(1e3 * r.error_3d_m);
      }
    }
  }
  state.counters["success_%"] = 100.0 * converged / kTrials;
  state.counters["median_iter"] = median(iterations);
  state.counters["median_3d_err_mm"] = median(errors_mm);
}

}  // namespace

BENCHMARK_CAPTURE(run, wam_broyden_uvs, std::string("wam"), 0)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run, wam_windowed_least_squares, std::string("wam"), 3)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run, wam_ibvs_true_model, std::string("wam"), 1)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run, wam_ibvs_wrong_model, std::string("wam"), 2)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
