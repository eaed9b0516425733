//! \file bench_octree.cpp
//! The octree map on one 640x480 frame of the simulated Kinect (robots::RgbdSensor, noise
//! on) of the fixed tabletop of the surface tests, 1 cm cells: building it from the
//! occupied cells only (keys deduplicated then set, the default; OctoMap's per-point
//! updateNode; the full free-space ray insertion), then one pointing ray from 1.5 m at an
//! object's top point, cast voxel by voxel and snapped to the four objects, against the
//! thesis's sphere search (eq 4.2); and a whole frame of pointing: objects, map, ray, snap.
//! The builds again on a 1280x960 sensor of the same field of view.
//! Goals: build <= 5 ms with the map kept, <= 10 ms into a new map, >= 5x OctoMap's
//! per-point build at 640x480 and at 1280x960; ray + snap <= 20 us. Run:
//!   ./bench_octree --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//! Figures: docs/performance.md.

#include <algorithm>
#include <cmath>
#include <vector>

#include <benchmark/benchmark.h>

#include <vistask/perception/octree_map.hpp>
#include <vistask/perception/snapping.hpp>
#include <vistask/perception/tabletop.hpp>
#include <vistask/robots/rgbd/rgbd_sensor.hpp>

#include "../perception/surface_clouds.hpp"

namespace {

using namespace vistask::perception;

//! A frame of the simulated Kinect (robots::RgbdSensor, noise on) from `wMk`; the n-th
//! frame of the sensor has the n-th noise draw.
//! `scale` 2 is a 1280x960 sensor of the same field of view (f = 1050 px).
vistask::test::AnalyticFrame kinect_frame(const vpHomogeneousMatrix& wMk, int n,
                                          unsigned scale = 1) {
  const vistask::test::Tabletop t = vistask::test::fixed_tabletop();
  vistask::robots::RgbdSensorParams sp;
  sp.width = 640 * scale;
  sp.height = 480 * scale;
  sp.intrinsics.initPersProjWithoutDistortion(525.0 * scale, 525.0 * scale, 0.5 * (sp.width - 1.0),
                                              0.5 * (sp.height - 1.0));
  vistask::robots::RgbdSensor sensor(sp);
  vistask::robots::RgbdFrame frame;
  for (int k = 0; k <= n; ++k) sensor.render(t.scene, wMk, frame);
  vistask::test::AnalyticFrame f;
  f.cloud = cloud_from_depth(frame.depth, frame.colour, frame.intrinsics);
  f.wMk = wMk;
  return f;
}

const vistask::test::AnalyticFrame& frame() {
  static const vistask::test::AnalyticFrame f =
      kinect_frame(vistask::test::fixed_tabletop().wMk, 0);
  return f;
}

//! The sensor's next frame from the same pose: what a fixed sensor sees next.
const vistask::test::AnalyticFrame& next_frame() {
  static const vistask::test::AnalyticFrame f =
      kinect_frame(vistask::test::fixed_tabletop().wMk, 1);
  return f;
}

//! The first two frames at 1280x960.
const vistask::test::AnalyticFrame& frame_1280() {
  static const vistask::test::AnalyticFrame f =
      kinect_frame(vistask::test::fixed_tabletop().wMk, 0, 2);
  return f;
}
const vistask::test::AnalyticFrame& next_frame_1280() {
  static const vistask::test::AnalyticFrame f =
      kinect_frame(vistask::test::fixed_tabletop().wMk, 1, 2);
  return f;
}

//! A frame from another pose, 25 cm to the side.
const vistask::test::AnalyticFrame& moved_frame() {
  static const vistask::test::AnalyticFrame f =
      kinect_frame(vistask::look_at({-1.0, 0.25, 1.5}, {0.0, 0.0, 0.75}), 0);
  return f;
}

//! Builds alternately from two frames (each iteration is one build), into one map kept
//! between frames or, with `new_map`, into a new map each time (its memory allocated and
//! freed with it).
void build(benchmark::State& state, OctreeInsertion insertion,
           const vistask::test::AnalyticFrame& second, bool new_map, int min_points = 1,
           const vistask::test::AnalyticFrame& first = frame()) {
  OctreeMapParams params;
  params.insertion = insertion;
  params.min_points_per_cell = min_points;
  OctreeMap map(params);
  map.build(second.cloud, second.wMk);
  bool odd = false;
  for (auto _ : state) {
    const auto& f = odd ? second : first;
    odd = !odd;
    if (new_map) {
      OctreeMap fresh(params);
      benchmark::DoNotOptimize(fresh.build(f.cloud, f.wMk));
    } else {
      benchmark::DoNotOptimize(map.build(f.cloud, f.wMk));
    }
  }
  state.counters["cells"] = double(map.occupied_cells());
  state.counters["nodes"] = double(map.size());
}

//! The default: a fixed sensor, frames with fresh noise.
void BM_OctreeBuildOccupied(benchmark::State& state) {
  build(state, OctreeInsertion::OccupiedKeys, next_frame(), false);
}
BENCHMARK(BM_OctreeBuildOccupied)->Unit(benchmark::kMillisecond);

//! Cells with 2 points or more (the acceptance tests' setting on the Kinect).
void BM_OctreeBuildOccupiedMin2(benchmark::State& state) {
  build(state, OctreeInsertion::OccupiedKeys, next_frame(), false, 2);
}
BENCHMARK(BM_OctreeBuildOccupiedMin2)->Unit(benchmark::kMillisecond);

//! The sensor moves 25 cm between frames.
void BM_OctreeBuildOccupiedMoving(benchmark::State& state) {
  build(state, OctreeInsertion::OccupiedKeys, moved_frame(), false);
}
BENCHMARK(BM_OctreeBuildOccupiedMoving)->Unit(benchmark::kMillisecond);

//! A new map for every frame.
void BM_OctreeBuildOccupiedNewMap(benchmark::State& state) {
  build(state, OctreeInsertion::OccupiedKeys, next_frame(), true);
}
BENCHMARK(BM_OctreeBuildOccupiedNewMap)->Unit(benchmark::kMillisecond);

//! OctoMap's own occupied-only update: updateNode per point, into an emptied tree.
void BM_OctreeBuildOccupiedPerPoint(benchmark::State& state) {
  build(state, OctreeInsertion::OccupiedPerPoint, next_frame(), false);
}
BENCHMARK(BM_OctreeBuildOccupiedPerPoint)->Unit(benchmark::kMillisecond);

//! OctoMap's full sensor model: insertPointCloud with free space along every ray.
void BM_OctreeBuildFreeSpaceRays(benchmark::State& state) {
  build(state, OctreeInsertion::FreeSpaceRays, next_frame(), false);
}
BENCHMARK(BM_OctreeBuildFreeSpaceRays)->Unit(benchmark::kMillisecond)->Iterations(2);

//! The same three at 1280x960 (4 times the points, about as many cells).
void BM_OctreeBuildOccupied1280(benchmark::State& state) {
  build(state, OctreeInsertion::OccupiedKeys, next_frame_1280(), false, 1, frame_1280());
}
BENCHMARK(BM_OctreeBuildOccupied1280)->Unit(benchmark::kMillisecond);

void BM_OctreeBuildOccupiedNewMap1280(benchmark::State& state) {
  build(state, OctreeInsertion::OccupiedKeys, next_frame_1280(), true, 1, frame_1280());
}
BENCHMARK(BM_OctreeBuildOccupiedNewMap1280)->Unit(benchmark::kMillisecond);

void BM_OctreeBuildOccupiedPerPoint1280(benchmark::State& state) {
  build(state, OctreeInsertion::OccupiedPerPoint, next_frame_1280(), false, 1, frame_1280());
}
BENCHMARK(BM_OctreeBuildOccupiedPerPoint1280)->Unit(benchmark::kMillisecond);

//! The map, the objects and a pointing ray at the second box's top point.
struct Pointing {
  OctreeMap map;
  std::vector<TabletopObject> objects;
  vpTranslationVector origin_w, direction_w;
  //! The aimed top point of the second box [m].
  vpTranslationVector top_w;
  vpHomogeneousMatrix wMk;
};

Pointing& pointing() {
  static Pointing p = [] {
    Pointing q;
    const vistask::test::Tabletop t = vistask::test::fixed_tabletop();
    const auto& f = frame();
    q.map.build(f.cloud, f.wMk);
    for (std::size_t i : t.boxes)
      q.objects.push_back(vistask::test::object_from_box(t.scene.solids[i], t.wMk));
    q.top_w = vistask::test::top_of(t.scene.solids[t.boxes[1]]);
    const double e = 35.0 * M_PI / 180.0, a = 20.0 * M_PI / 180.0;
    const vpTranslationVector u(std::cos(a) * std::cos(e), std::sin(a) * std::cos(e), std::sin(e));
    q.origin_w = q.top_w + u * 1.5;
    q.direction_w = q.top_w - q.origin_w;
    q.wMk = t.wMk;
    return q;
  }();
  return p;
}

void BM_RayCastAndSnap(benchmark::State& state) {
  Pointing& p = pointing();
  std::size_t first = 0;
  for (auto _ : state) {
    const RayHit hit = p.map.cast_ray(p.origin_w, p.direction_w, 3.0);
    if (hit.hit()) first = rank_objects(*hit.point_w, p.wMk, p.objects)[0].index;
    benchmark::DoNotOptimize(first);
  }
  if (first != 1) state.SkipWithError("the ray did not snap to its object");
}
BENCHMARK(BM_RayCastAndSnap)->Unit(benchmark::kMicrosecond);

void BM_RayCast(benchmark::State& state) {
  Pointing& p = pointing();
  for (auto _ : state) {
    benchmark::DoNotOptimize(p.map.cast_ray(p.origin_w, p.direction_w, 3.0));
  }
}
BENCHMARK(BM_RayCast)->Unit(benchmark::kMicrosecond);

void BM_SphereSearch(benchmark::State& state) {
  Pointing& p = pointing();
  const SphereSearchParams params;
  std::size_t first = 0;
  for (auto _ : state) {
    const RayHit hit = p.map.sphere_search(p.origin_w, p.direction_w, params);
    if (hit.hit()) first = rank_objects(*hit.point_w, p.wMk, p.objects)[0].index;
    benchmark::DoNotOptimize(first);
  }
  if (first != 1) state.SkipWithError("the sphere search did not snap to its object");
}
BENCHMARK(BM_SphereSearch)->Unit(benchmark::kMicrosecond);

//! One frame of the pointing interface on one core, a fixed sensor's frames in turn: the
//! objects on the table (TabletopSegmenter), the map (one map, rebuilt), the pointing ray
//! cast and snapped to the objects found.
void BM_PointingFrame(benchmark::State& state) {
  const Pointing& p = pointing();
  const auto &first = frame(), &second = next_frame();
  TabletopParams params;
  params.up_k = vpTranslationVector(p.wMk[2][0], p.wMk[2][1], p.wMk[2][2]);  // z_w seen from k
  TabletopSegmenter segmenter(params);
  OctreeMap map;
  bool odd = false;
  double outside = 0.0;
  for (auto _ : state) {
    const auto& f = odd ? second : first;
    odd = !odd;
    const TabletopResult objects = segmenter.segment(f.cloud);
    map.build(f.cloud, f.wMk);
    const RayHit hit = map.cast_ray(p.origin_w, p.direction_w, 3.0);
    if (!hit.hit() || objects.objects.empty()) {
      state.SkipWithError("the ray or the segmentation found nothing");
      break;
    }
    const std::size_t k = rank_objects(*hit.point_w, f.wMk, objects.objects)[0].index;
    // How far the aimed top point is outside the snapped object's box [m].
    const TabletopObject& o = objects.objects[k];
    const vpTranslationVector t_b = (f.wMk * o.kMb).inverse() * p.top_w;
    outside = 0.0;
    for (int i = 0; i < 3; ++i) outside = std::max(outside, std::abs(t_b[i]) - 0.5 * o.extents[i]);
  }
  if (outside > 0.01) state.SkipWithError("the ray snapped to another object");
}
BENCHMARK(BM_PointingFrame)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
