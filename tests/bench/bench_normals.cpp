//! \file bench_normals.cpp
//! Surface normals on one 640x480 organised cloud: the fixed tabletop of the surface tests
//! (tests/perception/surface_clouds.hpp: a table with four boxes seen from 1.25 m) seen by
//! the simulated Kinect (robots::RgbdSensor, noise on). PCL's integral-image normals for the whole
//! frame (Average 3D Gradient, thesis §5.2.2.3, and the covariance variant) against PCA local fits
//! at 100 pixels (path points). Run:
//!   ./bench_normals --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//! Measured (2 shared cores, load about 2.5; medians, wall / CPU): IntegralImageNormals
//! 39 / 34 ms, Covariance 62 / 61 ms, OneShot 204 / 201 ms; LocalNormals100 122 / 120 us.

#include <vector>

#include <benchmark/benchmark.h>

#include <vistask/perception/normals.hpp>
#include <vistask/robots/rgbd/rgbd_sensor.hpp>

#include "../perception/surface_clouds.hpp"

namespace {

using namespace vistask::perception;

const OrganisedCloud& frame() {
  static const OrganisedCloud cloud = [] {
    const vistask::test::Tabletop t = vistask::test::fixed_tabletop();
    vistask::robots::RgbdSensor sensor;
    const vistask::robots::RgbdFrame f = sensor.render(t.scene, t.wMk);
    return cloud_from_depth(f.depth, f.colour, f.intrinsics);
  }();
  return cloud;
}

void integral(benchmark::State& state, IntegralNormalMethod method) {
  const OrganisedCloud& cloud = frame();
  IntegralNormalParams params;
  params.method = method;
  IntegralNormalEstimator estimator(params);
  NormalImage normals;
  for (auto _ : state) {
    estimator.compute(cloud, normals);
    benchmark::DoNotOptimize(normals.normals.data());
  }
}

void BM_IntegralImageNormals(benchmark::State& state) {
  integral(state, IntegralNormalMethod::Average3DGradient);
}
BENCHMARK(BM_IntegralImageNormals)->Unit(benchmark::kMillisecond);

void BM_IntegralImageNormalsCovariance(benchmark::State& state) {
  integral(state, IntegralNormalMethod::CovarianceMatrix);
}
BENCHMARK(BM_IntegralImageNormalsCovariance)->Unit(benchmark::kMillisecond);

//! The one-shot function: a new estimator, and new integral images, per frame.
void BM_IntegralImageNormalsOneShot(benchmark::State& state) {
  const OrganisedCloud& cloud = frame();
  NormalImage normals;
  for (auto _ : state) {
    integral_image_normals(cloud, IntegralNormalParams{}, normals);
    benchmark::DoNotOptimize(normals.normals.data());
  }
}
BENCHMARK(BM_IntegralImageNormalsOneShot)->Unit(benchmark::kMillisecond);

void BM_LocalNormals100(benchmark::State& state) {
  const OrganisedCloud& cloud = frame();
  std::vector<Pixel> pixels;
  for (int k = 0; k < 100; ++k) pixels.push_back({40 + (k % 10) * 62, 30 + (k / 10) * 46});
  const LocalNormalParams params;
  std::vector<LocalNormal> out;
  for (auto _ : state) {
    local_normals(cloud, pixels, params, out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_LocalNormals100)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
