//! \file bench_rgbd_render.cpp
//! One 640x480 RGB-D frame (depth, colour, labels) of a random tabletop (floor, table, 3-8
//! objects) from RgbdSensor, with the Kinect noise model (noise, quantisation, missing data)
//! and without it, rendered into a reused frame. *_Seed1 renders the scene of seed 1; the
//! *_Scenes variants cycle through the scenes of seeds 0-49, one per iteration. Goal:
//! <= 10 ms per frame on one core. Run:
//!   ./bench_rgbd_render --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <vector>

#include <benchmark/benchmark.h>

#include <vistask/robots/rgbd/rgbd_sensor.hpp>
#include <vistask/robots/scenes/tabletop_scene.hpp>

namespace {

using namespace vistask::robots;

void render_frames(benchmark::State& state, bool noise, std::uint64_t first_seed, int scenes) {
  std::vector<TabletopScene> tabletops;
  for (int k = 0; k < scenes; ++k) tabletops.push_back(random_tabletop(first_seed + k));
  RgbdSensorParams params;
  params.noise.enabled = noise;
  RgbdSensor sensor(params);
  RgbdFrame frame;
  std::size_t k = 0;
  for (auto _ : state) {
    const TabletopScene& t = tabletops[k++ % tabletops.size()];
    sensor.render(t.scene, t.wMk, frame);
    benchmark::DoNotOptimize(frame.depth.bitmap);
    benchmark::ClobberMemory();
  }
}

void BM_RgbdRender_Noise_Seed1(benchmark::State& state) {
  render_frames(state, true, 1, 1);
}
void BM_RgbdRender_Exact_Seed1(benchmark::State& state) {
  render_frames(state, false, 1, 1);
}
void BM_RgbdRender_Noise_Scenes(benchmark::State& state) {
  render_frames(state, true, 0, 50);
}
void BM_RgbdRender_Exact_Scenes(benchmark::State& state) {
  render_frames(state, false, 0, 50);
}

}  // namespace

BENCHMARK(BM_RgbdRender_Noise_Seed1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RgbdRender_Exact_Seed1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RgbdRender_Noise_Scenes)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RgbdRender_Exact_Scenes)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
