#include <vistask/perception/tabletop_textbook.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vistask/core/error.hpp>
#include <vistask/perception/tabletop.hpp>
#include <vistask/robots/rgbd/rgbd_sensor.hpp>
#include <vistask/robots/scenes/tabletop_scene.hpp>

using namespace vistask::perception;
namespace robots = vistask::robots;
using ::testing::HasSubstr;

namespace {

// The frames of tests/bench/bench_tabletop.cpp: robots::random_tabletop seeds 1-8, seen by
// the default RgbdSensor (noise model on), up_k = z_w seen from k.
struct Frame {
  OrganisedCloud cloud;
  vpTranslationVector up_k;
  vpHomogeneousMatrix wMk;
};

const std::vector<Frame>& bench_frames() {
  static const std::vector<Frame> all = [] {
    std::vector<Frame> f;
    robots::RgbdSensor sensor;
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      const robots::TabletopScene scene = robots::random_tabletop(seed);
      const robots::RgbdFrame frame = sensor.render(scene.scene, scene.wMk);
      Frame x;
      x.cloud = cloud_from_depth(frame.depth, frame.colour, frame.intrinsics);
      x.up_k = vpTranslationVector(scene.wMk[2][0], scene.wMk[2][1], scene.wMk[2][2]);
      x.wMk = scene.wMk;
      f.push_back(std::move(x));
    }
    return f;
  }();
  return all;
}

double dist(const vpTranslationVector& a, const vpTranslationVector& b) {
  return (a - b).frobeniusNorm();
}

// Whether p's foot on the plane (normal n) is inside the convex polygon `hull` (in order,
// either way round).
bool over_hull(const vpTranslationVector& p, const std::vector<vpTranslationVector>& hull,
               const vpTranslationVector& n) {
  int sign = 0;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const vpTranslationVector& a = hull[i];
    const vpTranslationVector& b = hull[(i + 1) % hull.size()];
    const vpTranslationVector ab = b - a, ap = p - a;
    const vpTranslationVector c = vpTranslationVector::cross(ab, ap);
    const double s = c[0] * n[0] + c[1] * n[1] + c[2] * n[2];
    const int si = s > 0.0 ? 1 : (s < 0.0 ? -1 : 0);
    if (si == 0) continue;
    if (sign == 0) sign = si;
    if (si != sign) return false;
  }
  return true;
}

// A fast-path object as the textbook pipeline sees it: its points at least min_height above
// the plane, averaged per voxel of PCL's VoxelGrid (cells floor(p / leaf), as VoxelGrid's
// are), then the mean of the voxel points over the hull (inside the prism) and their number.
struct Voxelised {
  vpTranslationVector centroid;
  std::size_t voxels{0};
  // The voxel points whose foot is outside the hull.
  std::size_t outside{0};
};

Voxelised voxelised(const OrganisedCloud& cloud, const TabletopObject& o, const TablePlane& plane,
                    double min_height, double leaf, const std::vector<vpTranslationVector>& hull) {
  std::map<std::array<long, 3>, std::pair<std::array<double, 3>, std::size_t>> cells;
  for (std::uint32_t i : o.pixels) {
    const CloudPoint& p = cloud.points[i];
    const double h =
        plane.normal[0] * p.x + plane.normal[1] * p.y + plane.normal[2] * p.z + plane.d;
    if (h < min_height) continue;
    const std::array<long, 3> key{static_cast<long>(std::floor(p.x / leaf)),
                                  static_cast<long>(std::floor(p.y / leaf)),
                                  static_cast<long>(std::floor(p.z / leaf))};
    auto& c = cells[key];
    c.first[0] += p.x, c.first[1] += p.y, c.first[2] += p.z;
    ++c.second;
  }
  Voxelised v;
  for (const auto& [key, c] : cells) {
    const double n = static_cast<double>(c.second);
    const vpTranslationVector q(c.first[0] / n, c.first[1] / n, c.first[2] / n);
    if (over_hull(q, hull, plane.normal)) {
      v.centroid = v.centroid + q;
      ++v.voxels;
    } else {
      ++v.outside;
    }
  }
  if (v.voxels) v.centroid /= static_cast<double>(v.voxels);
  return v;
}

}  // namespace

TEST(TextbookTabletopParams, DefaultsAreValidAndErrorsNameTheValue) {
  EXPECT_NO_THROW(TextbookTabletopParams{}.validate());
  auto message = [](TextbookTabletopParams p) {
    try {
      p.validate();
    } catch (const vistask::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  TextbookTabletopParams p;
  p.voxel_size = -0.5;
  EXPECT_THAT(message(p), HasSubstr("voxel_size must be > 0 (got -0.5)"));
  p = {};
  p.max_height = 0.005;
  EXPECT_THAT(message(p), HasSubstr("max_height must be finite and > min_height (got 0.005)"));
  p = {};
  p.min_cluster_size = 0;
  EXPECT_THAT(message(p), HasSubstr("min_cluster_size must be >= 1 (got 0)"));
}

TEST(TextbookTabletop, AnEmptyCloudIsEmptyCloud) {
  OrganisedCloud cloud;
  EXPECT_EQ(segment_tabletop_textbook(cloud, {}).status, TabletopStatus::EmptyCloud);
}

// The benchmark's side-by-side comparison is fair only if both paths find the same
// objects: on each of its frames, the textbook pipeline and the fast path (both with their
// default parameters, the textbook cropped to z_w >= 0.3 m) find the same plane and as many
// objects, matched one to one: each fast-path object, seen as the textbook sees it (its
// points above min_height averaged per 1 cm voxel, those over the textbook's hull), has its
// centroid within 5 mm of a textbook object's, as many voxels within 10 %, and a height
// within 5 mm (a voxel point is the mean of the points in its voxel). The fast path keeps
// the part of an object that stands beyond the table's visible hull (TabletopParams::
// min_height); the textbook's prism cuts it off: 2 of the 49 objects here, by 44 and 108
// voxel points. The fast path's own centroids, of all its full-resolution points down to
// base_height and denser on the near side, are up to 26 mm from the textbook's.
TEST(TextbookTabletop, FindsTheFastPathsObjectsOnTheBenchmarkFrames) {
  double worst_centroid = 0.0, worst_height = 0.0, worst_voxels = 0.0, worst_own = 0.0;
  std::size_t objects = 0, cut = 0;
  for (std::size_t k = 0; k < bench_frames().size(); ++k) {
    const Frame& f = bench_frames()[k];
    TabletopParams fp;
    fp.up_k = f.up_k;
    const TabletopResult fast = TabletopSegmenter(fp).segment(f.cloud);
    TextbookTabletopParams tp;
    tp.up_k = f.up_k;
    tp.wMk = f.wMk;
    const TextbookTabletopResult text = segment_tabletop_textbook(f.cloud, tp);
    ASSERT_EQ(fast.status, TabletopStatus::Ok) << "frame " << k;
    ASSERT_EQ(text.status, TabletopStatus::Ok) << "frame " << k;
    // The same plane.
    const vpTranslationVector nf = fast.plane.normal, nt = text.normal;
    EXPECT_GT(nf[0] * nt[0] + nf[1] * nt[1] + nf[2] * nt[2], std::cos(2.0 * M_PI / 180.0))
        << "frame " << k;
    EXPECT_NEAR(fast.plane.d, text.d, 0.01) << "frame " << k;
    EXPECT_EQ(fast.objects.size(), text.objects.size()) << "frame " << k;
    std::vector<bool> used(text.objects.size(), false);
    for (const TabletopObject& o : fast.objects) {
      const Voxelised v =
          voxelised(f.cloud, o, fast.plane, tp.min_height, tp.voxel_size, text.hull);
      double best = std::numeric_limits<double>::infinity();
      std::size_t j_best = 0;
      for (std::size_t j = 0; j < text.objects.size(); ++j)
        if (!used[j] && dist(v.centroid, text.objects[j].centroid) < best) {
          best = dist(v.centroid, text.objects[j].centroid);
          j_best = j;
        }
      ASSERT_TRUE(std::isfinite(best)) << "frame " << k << ": an object the textbook misses";
      used[j_best] = true;
      ++objects;
      const TextbookObject& t = text.objects[j_best];
      const double dh = std::abs(o.extents[2] - t.height);
      const double dn = std::abs(static_cast<double>(v.voxels) - static_cast<double>(t.voxels)) /
                        static_cast<double>(t.voxels);
      worst_centroid = std::max(worst_centroid, best);
      worst_height = std::max(worst_height, dh);
      worst_voxels = std::max(worst_voxels, dn);
      worst_own = std::max(worst_own, dist(o.centroid, t.centroid));
      EXPECT_LE(best, 0.005) << "frame " << k;
      EXPECT_LE(dn, 0.10) << "frame " << k;
      EXPECT_LE(dh, 0.005) << "frame " << k;
      cut += v.outside > 0 ? 1 : 0;
    }
  }
  std::printf(
      "textbook vs fast path: %zu objects on %zu frames (%zu beyond the hull), "
      "voxelised centroids within %.2f mm, voxel counts within %.1f %%, heights within "
      "%.2f mm (the fast path's own centroids within %.2f mm)\n",
      objects, bench_frames().size(), cut, 1e3 * worst_centroid, 100.0 * worst_voxels,
      1e3 * worst_height, 1e3 * worst_own);
  EXPECT_EQ(objects, 49u);
}
