//! \file bench_tabletop.cpp
//! Tabletop objects on the same seeded 640x480 frames (robots::random_tabletop seeds 1-8,
//! RgbdSensor with its noise model on), side by side:
//!   BM_TabletopPclTextbook   PCL's textbook pipeline (segment_tabletop_textbook: voxel
//!                            grid 1 cm, one RANSAC plane near up_k, 2D hull, prism,
//!                            Euclidean clusters of the voxel points), which finds the fast
//!                            path's objects on these frames (test_tabletop_textbook.cpp);
//!   BM_TabletopPclReference  the accuracy-tuned reference built of the same PCL stages
//!                            (segment_tabletop_pcl: up to max_plane_searches plane searches
//!                            with a table-width test on each, then every full-resolution
//!                            pixel given its cluster by a kd-tree nearest-neighbour search);
//!   BM_TabletopFast          the organised-cloud fast path (TabletopSegmenter);
//!   BM_ToPclCloud            the conversion to a PCL cloud both PCL paths start with;
//!   BM_ReadFrame             the floor of any full-resolution pass: reading every point
//!                            of the frame once (the sum of z).
//! Each iteration segments one frame, cycling through the 8, so the time is per frame [ms].
//! Goal: fast <= 8 ms per frame and >= 5x faster than the reference, on one core (PCL's
//! FLANN searches go through OpenMP):
//!   OMP_NUM_THREADS=1 taskset -c 0 ./bench_tabletop --benchmark_repetitions=3
//!   --benchmark_report_aggregates_only=true   (one command line)

#include <vector>

#include <benchmark/benchmark.h>

#include <vistask/perception/cloud.hpp>
#include <vistask/perception/tabletop.hpp>
#include <vistask/perception/tabletop_textbook.hpp>
#include <vistask/robots/rgbd/rgbd_sensor.hpp>
#include <vistask/robots/scenes/tabletop_scene.hpp>

#include "pcl_cloud.hpp"  // perception's private conversion to PCL

namespace {

using namespace vistask;

struct Frame {
  perception::OrganisedCloud cloud;
  perception::TabletopParams params;
  vpHomogeneousMatrix wMk;
};

const std::vector<Frame>& frames() {
  static const std::vector<Frame> all = [] {
    std::vector<Frame> f;
    robots::RgbdSensor sensor;
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      const robots::TabletopScene scene = robots::random_tabletop(seed);
      const robots::RgbdFrame frame = sensor.render(scene.scene, scene.wMk);
      Frame x;
      x.cloud = perception::cloud_from_depth(frame.depth, frame.colour, frame.intrinsics);
      // z_w seen from k: the third row of wRk.
      x.params.up_k = vpTranslationVector(scene.wMk[2][0], scene.wMk[2][1], scene.wMk[2][2]);
      x.wMk = scene.wMk;
      f.push_back(x);
    }
    return f;
  }();
  return all;
}

void report(benchmark::State& state, std::size_t objects) {
  state.counters["objects_per_frame"] =
      benchmark::Counter(static_cast<double>(objects), benchmark::Counter::kAvgIterations);
}

void BM_TabletopPclTextbook(benchmark::State& state) {
  const std::vector<Frame>& f = frames();
  std::size_t k = 0, objects = 0;
  for (auto _ : state) {
    const Frame& x = f[k++ % f.size()];
    perception::TextbookTabletopParams params;
    params.up_k = x.params.up_k;
    params.wMk = x.wMk;  // the working volume z_w in [0.3, 3] m: the floor left out
    const perception::TextbookTabletopResult r =
        perception::segment_tabletop_textbook(x.cloud, params);
    objects += r.objects.size();
    benchmark::DoNotOptimize(r);
  }
  report(state, objects);
}
BENCHMARK(BM_TabletopPclTextbook)->Unit(benchmark::kMillisecond);

void BM_TabletopPclReference(benchmark::State& state) {
  const std::vector<Frame>& f = frames();
  std::size_t k = 0, objects = 0;
  for (auto _ : state) {
    const Frame& x = f[k++ % f.size()];
    const perception::TabletopResult r = perception::segment_tabletop_pcl(x.cloud, x.params);
    objects += r.objects.size();
    benchmark::DoNotOptimize(r);
  }
  report(state, objects);
}
BENCHMARK(BM_TabletopPclReference)->Unit(benchmark::kMillisecond)->Iterations(16);

void BM_TabletopFast(benchmark::State& state) {
  const std::vector<Frame>& f = frames();
  // One segmenter per frame's up_k, built outside the loop: a per-cycle user keeps one.
  // Its result is kept too (segment(cloud, result)), so that a frame allocates nothing.
  std::vector<perception::TabletopSegmenter> segmenters;
  for (const Frame& x : f) segmenters.emplace_back(x.params);
  std::vector<perception::TabletopResult> results(f.size());
  std::size_t k = 0, objects = 0;
  for (auto _ : state) {
    const std::size_t i = k++ % f.size();
    segmenters[i].segment(f[i].cloud, results[i]);
    objects += results[i].objects.size();
    benchmark::DoNotOptimize(results[i]);
  }
  report(state, objects);
}
BENCHMARK(BM_TabletopFast)->Unit(benchmark::kMillisecond);

void BM_ToPclCloud(benchmark::State& state) {
  const std::vector<Frame>& f = frames();
  pcl::PointCloud<pcl::PointXYZRGB> out;
  std::size_t k = 0;
  for (auto _ : state) {
    out = perception::to_pcl(f[k++ % f.size()].cloud);
    benchmark::DoNotOptimize(out.points.data());
  }
}
BENCHMARK(BM_ToPclCloud)->Unit(benchmark::kMillisecond);

void BM_ReadFrame(benchmark::State& state) {
  const std::vector<Frame>& f = frames();
  std::size_t k = 0;
  for (auto _ : state) {
    float sum = 0.0f;
    for (const perception::CloudPoint& p : f[k++ % f.size()].cloud.points)
      sum += p.valid() ? p.z : 0.0f;
    benchmark::DoNotOptimize(sum);
  }
}
BENCHMARK(BM_ReadFrame)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
