// The per-frame pipelines of perception in steady state: a kept TabletopSegmenter (with its
// result kept, segment(cloud, result)) and a kept OctreeMap allocate nothing per frame once
// they have seen the frames. Its own binary: the allocator is replaced to count heap
// allocations (as tests/robots/test_rgbd_sensor.cpp does with operator new; here malloc
// and its kin, which operator new calls, so that C allocations count too).

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <vector>

#include <gtest/gtest.h>

#include <vistask/perception/cloud.hpp>
#include <vistask/perception/octree_map.hpp>
#include <vistask/perception/tabletop.hpp>
#include <vistask/robots/rgbd/rgbd_frame.hpp>
#include <vistask/robots/rgbd/rgbd_sensor.hpp>
#include <vistask/robots/scenes/tabletop_scene.hpp>

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

// Every heap allocation, whatever the library that makes it: the C allocator's entry points
// are replaced (glibc: the executable's malloc takes precedence over libc's), and operator
// new, OctoMap, OpenCV and the 2 MiB blocks of the octree's pool all come through them.
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* p);

void* malloc(std::size_t size) {
  ++g_allocations;
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  ++g_allocations;
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) {
  ++g_allocations;
  return __libc_realloc(p, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  ++g_allocations;
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  ++g_allocations;
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** p, std::size_t alignment, std::size_t size) {
  ++g_allocations;
  *p = __libc_memalign(alignment, size);
  return *p ? 0 : ENOMEM;
}
void free(void* p) {
  __libc_free(p);
}
}

using namespace vistask;

namespace {

struct Frame {
  perception::OrganisedCloud cloud;
  vpHomogeneousMatrix wMk;
};

//! `count` frames of a sensor fixed over random_tabletop(seed), each with its own noise.
std::vector<Frame> fixed_sensor_frames(std::uint64_t seed, int count) {
  const robots::TabletopScene scene = robots::random_tabletop(seed);
  robots::RgbdSensor sensor;
  robots::RgbdFrame rgbd;
  std::vector<Frame> frames;
  for (int k = 0; k < count; ++k) {
    sensor.render(scene.scene, scene.wMk, rgbd);
    frames.push_back(
        {perception::cloud_from_depth(rgbd.depth, rgbd.colour, rgbd.intrinsics), scene.wMk});
  }
  return frames;
}

perception::TabletopParams params_for(const vpHomogeneousMatrix& wMk) {
  perception::TabletopParams p;
  p.up_k = vpTranslationVector(wMk[2][0], wMk[2][1], wMk[2][2]);  // z_w seen from k
  return p;
}

}  // namespace

// A fixed sensor's frames (each with its own noise, so hull vertices and object pixels
// vary): once each has been segmented, segmenting them again allocates nothing.
TEST(FrameAllocations, AKeptTabletopSegmenterAllocatesNothingPerFrame) {
  const std::vector<Frame> frames = fixed_sensor_frames(3, 6);
  perception::TabletopSegmenter segmenter(params_for(frames[0].wMk));
  perception::TabletopResult result;
  long warm_up = 0;
  for (const Frame& f : frames) {
    const long before = g_allocations.load();
    segmenter.segment(f.cloud, result);
    warm_up += g_allocations.load() - before;
  }
  EXPECT_GT(warm_up, 0);  // the counter sees the segmenter's allocations
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const long before = g_allocations.load();
    segmenter.segment(frames[k].cloud, result);
    const long allocations = g_allocations.load() - before;
    ASSERT_EQ(result.status, perception::TabletopStatus::Ok) << "frame " << k;
    EXPECT_GE(result.objects.size(), 3u);
    EXPECT_EQ(allocations, 0) << "frame " << k;
  }
}

// Scenes with different numbers of objects and hull vertices, in turn: once each has been
// seen, a second round allocates nothing (the result's vectors are kept by size).
TEST(FrameAllocations, ATabletopSegmenterOverChangingScenesAllocatesNothingOnceTheyAreSeen) {
  std::vector<Frame> frames;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) frames.push_back(fixed_sensor_frames(seed, 1)[0]);
  // One segmenter for all: up_k of the first scene, within the angle limit of the others.
  perception::TabletopSegmenter segmenter(params_for(frames[0].wMk));
  perception::TabletopResult result;
  std::vector<std::size_t> objects;
  for (const Frame& f : frames) {
    segmenter.segment(f.cloud, result);
    objects.push_back(result.objects.size());
  }
  const long before = g_allocations.load();
  for (std::size_t k = 0; k < frames.size(); ++k) {
    segmenter.segment(frames[k].cloud, result);
    EXPECT_EQ(result.objects.size(), objects[k]) << "scene " << k + 1;
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  // The scenes did change the result's sizes.
  bool changed = false;
  for (std::size_t n : objects) changed = changed || n != objects[0];
  EXPECT_TRUE(changed);
}

// The by-value segment() is the same computation.
TEST(FrameAllocations, SegmentIntoAResultEqualsSegmentByValue) {
  const std::vector<Frame> frames = fixed_sensor_frames(5, 3);
  perception::TabletopSegmenter a(params_for(frames[0].wMk)), b(params_for(frames[0].wMk));
  perception::TabletopResult kept;
  for (const Frame& f : frames) {
    a.segment(f.cloud, kept);
    const perception::TabletopResult fresh = b.segment(f.cloud);
    ASSERT_EQ(kept.status, fresh.status);
    ASSERT_EQ(kept.objects.size(), fresh.objects.size());
    EXPECT_EQ(kept.plane.hull.size(), fresh.plane.hull.size());
    EXPECT_EQ(kept.plane.inliers, fresh.plane.inliers);
    for (std::size_t k = 0; k < kept.objects.size(); ++k) {
      EXPECT_EQ(kept.objects[k].pixels, fresh.objects[k].pixels);
      EXPECT_EQ(kept.objects[k].centroid, fresh.objects[k].centroid);
    }
  }
}

// A kept map rebuilt from a fixed sensor's frames, and from a moved sensor's.
TEST(FrameAllocations, AKeptOctreeMapAllocatesNothingPerFrame) {
  std::vector<Frame> frames = fixed_sensor_frames(3, 4);
  const std::vector<Frame> other = fixed_sensor_frames(7, 2);
  frames.insert(frames.end(), other.begin(), other.end());
  for (const int min_points : {1, 2}) {
    perception::OctreeMapParams params;
    params.min_points_per_cell = min_points;
    const long before_warm_up = g_allocations.load();
    perception::OctreeMap map(params);
    for (const Frame& f : frames) map.build(f.cloud, f.wMk);  // warm-up: every frame once
    EXPECT_GT(g_allocations.load() - before_warm_up, 0);
    for (std::size_t k = 0; k < frames.size(); ++k) {
      const long before = g_allocations.load();
      const std::size_t points = map.build(frames[k].cloud, frames[k].wMk);
      const long allocations = g_allocations.load() - before;
      EXPECT_GT(points, 100000u);
      EXPECT_GT(map.occupied_cells(), 10000u);
      EXPECT_EQ(allocations, 0) << "frame " << k << ", min_points_per_cell " << min_points;
    }
  }
}
