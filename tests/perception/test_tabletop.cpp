#include <vistask/perception/pcd_io.hpp>
#include <vistask/perception/tabletop.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <visp3/core/vpRotationMatrix.h>
#include <visp3/core/vpTranslationVector.h>

#include <vistask/core/error.hpp>
#include <vistask/core/look_at.hpp>
#include <vistask/robots/rgbd/rgbd_sensor.hpp>
#include <vistask/robots/scenes/tabletop_scene.hpp>

#include "tabletop_common.hpp"  // perception's private height pass
#include "test_helpers.hpp"

using vistask::look_at;
using vistask::perception::testing::dot;
using vistask::perception::testing::error_of;
using namespace vistask::perception;
namespace robots = vistask::robots;
using ::testing::HasSubstr;

namespace {

// ---- A small analytic ray caster: rectangles and boxes, exact depth plus seeded noise ----

struct Solid {
  enum Kind { Rect, Box } kind;
  std::uint16_t id;
  vpHomogeneousMatrix wMo;
  double sx, sy, sz;  // full sizes [m]; a Rect lies in o's x-y plane
};

struct Synthetic {
  OrganisedCloud cloud;
  vpImage<std::uint16_t> label;
  vpHomogeneousMatrix wMk;
};

// Ray parameter of the first hit of o + t d (in the solid's frame), or +inf.
double hit(const Solid& s, const double o[3], const double d[3]) {
  const double inf = std::numeric_limits<double>::infinity();
  if (s.kind == Solid::Rect) {
    if (std::abs(d[2]) < 1e-12) return inf;
    const double t = -o[2] / d[2];
    if (t <= 0) return inf;
    const double x = o[0] + t * d[0], y = o[1] + t * d[1];
    return std::abs(x) <= s.sx / 2 && std::abs(y) <= s.sy / 2 ? t : inf;
  }
  const double half[3] = {s.sx / 2, s.sy / 2, s.sz / 2};
  double t0 = 0.0, t1 = inf;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-12) {
      if (std::abs(o[a]) > half[a]) return inf;
      continue;
    }
    double ta = (-half[a] - o[a]) / d[a], tb = (half[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 <= t1 && t0 > 0 ? t0 : inf;
}

Synthetic cast(const std::vector<Solid>& solids, const vpHomogeneousMatrix& wMk,
               double noise_sigma = 0.0, unsigned W = 320, unsigned H = 240,
               std::uint32_t seed = 7) {
  const vpCameraParameters cam(262.5, 262.5, (W - 1) / 2.0, (H - 1) / 2.0);
  vpImage<float> depth(H, W, std::numeric_limits<float>::quiet_NaN());
  vpImage<vpRGBa> colour(H, W, vpRGBa(128, 128, 128, 255));
  Synthetic out;
  out.label.resize(H, W, 0);
  out.wMk = wMk;
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<vpHomogeneousMatrix> oMk;
  for (const Solid& s : solids) oMk.push_back(s.wMo.inverse() * wMk);
  for (unsigned v = 0; v < H; ++v)
    for (unsigned u = 0; u < W; ++u) {
      const double dk[3] = {(u - cam.get_u0()) / cam.get_px(), (v - cam.get_v0()) / cam.get_py(),
                            1.0};
      double best = std::numeric_limits<double>::infinity();
      std::uint16_t id = 0;
      for (std::size_t k = 0; k < solids.size(); ++k) {
        const vpHomogeneousMatrix& M = oMk[k];
        double o[3], d[3];
        for (int r = 0; r < 3; ++r) {
          o[r] = M[r][3];
          d[r] = M[r][0] * dk[0] + M[r][1] * dk[1] + M[r][2] * dk[2];
        }
        const double t = hit(solids[k], o, d);  // = depth along z_k, since dk[2] = 1
        if (t < best) {
          best = t;
          id = solids[k].id;
        }
      }
      if (std::isfinite(best)) {
        depth[v][u] = static_cast<float>(best + noise_sigma * best * best * noise(rng));
        out.label[v][u] = id;
      }
    }
  out.cloud = cloud_from_depth(depth, colour, cam);
  return out;
}

vpHomogeneousMatrix place(double x, double y, double z, double yaw = 0.0) {
  return vpHomogeneousMatrix(x, y, z, 0.0, 0.0, yaw);
}

constexpr double kTableTop = 0.75;
constexpr std::uint16_t kFloor = 1, kTable = 2;

// A 1.2 x 0.8 m table on a floor, seen from 1 m at 45 degrees, with boxes (id >= 10) on it.
std::vector<Solid> table_scene(const std::vector<Solid>& boxes) {
  std::vector<Solid> s{{Solid::Rect, kFloor, place(0, 0, 0), 8.0, 8.0, 0.0},
                       {Solid::Rect, kTable, place(0, 0, kTableTop), 1.2, 0.8, 0.0}};
  s.insert(s.end(), boxes.begin(), boxes.end());
  return s;
}

Solid box_on_table(std::uint16_t id, double x, double y, double sx, double sy, double sz,
                   double yaw = 0.0) {
  return {Solid::Box, id, place(x, y, kTableTop + sz / 2, yaw), sx, sy, sz};
}

vpHomogeneousMatrix default_view() {
  return look_at(vpTranslationVector(0.0, -0.7, kTableTop + 0.7),
                 vpTranslationVector(0.0, 0.0, kTableTop));
}

// The expected normal in k: z_w expressed in k.
vpTranslationVector up_in(const vpHomogeneousMatrix& wMk) {
  const vpRotationMatrix kRw = wMk.getRotationMatrix().inverse();
  return vpTranslationVector(kRw[0][2], kRw[1][2], kRw[2][2]);
}

TabletopParams params_for(const Synthetic& s) {
  TabletopParams p;
  p.up_k = up_in(s.wMk);
  p.min_cluster_points = 30;
  return p;
}

// The centroid of the cloud's points with this label.
vpTranslationVector label_centroid(const Synthetic& s, std::uint16_t id,
                                   std::size_t* count = nullptr) {
  vpTranslationVector c;
  std::size_t n = 0;
  for (std::size_t i = 0; i < s.cloud.points.size(); ++i) {
    const CloudPoint& p = s.cloud.points[i];
    if (s.label.bitmap[i] != id || !p.valid()) continue;
    c[0] += p.x, c[1] += p.y, c[2] += p.z;
    ++n;
  }
  if (count) *count = n;
  return n ? c / static_cast<double>(n) : c;
}

// The label most of the object's pixels carry.
std::uint16_t majority_label(const Synthetic& s, const TabletopObject& o) {
  std::map<std::uint16_t, std::size_t> votes;
  for (std::uint32_t i : o.pixels) ++votes[s.label.bitmap[i]];
  return std::max_element(votes.begin(), votes.end(),
                          [](const auto& a, const auto& b) { return a.second < b.second; })
      ->first;
}

}  // namespace
namespace vistask::perception {
void PrintTo(TabletopStatus s, std::ostream* os) {
  *os << to_string(s);
}
}  // namespace vistask::perception
namespace {

double dist(const vpTranslationVector& a, const vpTranslationVector& b) {
  return (a - b).frobeniusNorm();
}

// What every result must satisfy, whatever the scene: finite geometry consistent with the
// plane, pixels valid, sorted and in the cloud.
void expect_well_formed(const TabletopResult& r, const OrganisedCloud& cloud,
                        const TabletopParams& p) {
  if (r.status == TabletopStatus::EmptyCloud || r.status == TabletopStatus::NoPlane) {
    EXPECT_TRUE(r.objects.empty());
    return;
  }
  const vpTranslationVector up = p.up_k / p.up_k.frobeniusNorm();
  EXPECT_NEAR(r.plane.normal.frobeniusNorm(), 1.0, 1e-9);
  EXPECT_GE(dot(r.plane.normal, up), std::cos(p.max_normal_angle_deg * M_PI / 180.0) - 1e-9);
  EXPECT_GE(r.plane.hull.size(), 3u);
  for (const vpTranslationVector& h : r.plane.hull)
    EXPECT_NEAR(dot(r.plane.normal, h) + r.plane.d, 0.0, 1e-4);
  EXPECT_EQ(r.status == TabletopStatus::Ok, !r.objects.empty());
  for (std::size_t k = 0; k < r.objects.size(); ++k) {
    const TabletopObject& o = r.objects[k];
    if (k > 0) {
      EXPECT_GE(r.objects[k - 1].pixels.size(), o.pixels.size());
    }
    ASSERT_GE(o.pixels.size(), static_cast<std::size_t>(p.min_cluster_points));
    EXPECT_TRUE(std::is_sorted(o.pixels.begin(), o.pixels.end()));
    for (std::uint32_t i : o.pixels) {
      ASSERT_LT(i, cloud.points.size());
      ASSERT_TRUE(cloud.points[i].valid());
    }
    for (unsigned a = 0; a < 3; ++a) {
      EXPECT_TRUE(std::isfinite(o.centroid[a]));
      EXPECT_TRUE(std::isfinite(o.extents[a]));
      EXPECT_GE(o.extents[a], 0.0);
    }
    EXPECT_GE(o.extents[0], o.extents[1]);
    // Box frame: z_b is the plane normal, the box sits on the plane; the top point is the
    // centroid's foot raised to the box top.
    for (unsigned a = 0; a < 3; ++a) EXPECT_NEAR(o.kMb[a][2], r.plane.normal[a], 1e-9);
    const vpTranslationVector centre = o.kMb.getTranslationVector();
    EXPECT_NEAR(dot(r.plane.normal, centre) + r.plane.d, o.extents[2] / 2, 1e-9);
    EXPECT_NEAR(dot(r.plane.normal, o.top_point) + r.plane.d, o.extents[2], 1e-9);
    const vpTranslationVector up_shift = o.top_point - o.centroid;
    EXPECT_NEAR(vpTranslationVector::cross(up_shift, r.plane.normal).frobeniusNorm(), 0.0, 1e-9);
  }
}

}  // namespace

// ---- Parameters ----

TEST(TabletopParams, DefaultsAreValid) {
  EXPECT_NO_THROW(TabletopParams{}.validate());
}

TEST(TabletopParams, ErrorsNameTheValue) {
  const struct {
    const char* field;
    void (*set)(TabletopParams&);
    const char* value;
  } cases[] = {
      {"up_k", [](TabletopParams& p) { p.up_k = vpTranslationVector(0.0, 0.0, 0.0); }, "0, 0, 0"},
      {"up_k", [](TabletopParams& p) { p.up_k = vpTranslationVector(0.0, NAN, 1.0); }, "0, nan, 1"},
      {"max_normal_angle_deg", [](TabletopParams& p) { p.max_normal_angle_deg = 95; }, "95"},
      {"plane_threshold", [](TabletopParams& p) { p.plane_threshold = -0.01; }, "-0.01"},
      {"ransac_iterations", [](TabletopParams& p) { p.ransac_iterations = 0; }, "0"},
      {"min_height", [](TabletopParams& p) { p.min_height = -0.5; }, "-0.5"},
      {"max_height", [](TabletopParams& p) { p.max_height = 0.005; }, "0.005"},
      {"cluster_tolerance", [](TabletopParams& p) { p.cluster_tolerance = 0; }, "0"},
      {"base_height", [](TabletopParams& p) { p.base_height = 0.02; }, "0.02"},
      {"min_cluster_points", [](TabletopParams& p) { p.min_cluster_points = 0; }, "0"},
      {"max_cluster_points", [](TabletopParams& p) { p.max_cluster_points = 10; }, "10"},
      {"voxel_size", [](TabletopParams& p) { p.voxel_size = std::nan(""); }, "nan"},
      {"min_plane_points", [](TabletopParams& p) { p.min_plane_points = 2; }, "2"},
      {"min_plane_width", [](TabletopParams& p) { p.min_plane_width = -1; }, "-1"},
      {"plane_patch_link", [](TabletopParams& p) { p.plane_patch_link = 0; }, "0"},
      {"max_plane_searches", [](TabletopParams& p) { p.max_plane_searches = 0; }, "0"},
      {"plane_separation", [](TabletopParams& p) { p.plane_separation = 0.001; }, "0.001"},
  };
  for (const auto& c : cases) {
    TabletopParams p;
    c.set(p);
    const std::string what = error_of([&] { p.validate(); });
    EXPECT_THAT(what, HasSubstr(c.field)) << c.field;
    EXPECT_THAT(what, HasSubstr(std::string("got ") + c.value)) << c.field;
    // Both entry points validate.
    EXPECT_THAT(error_of([&] { TabletopSegmenter s(p); }), HasSubstr(c.field));
    EXPECT_THAT(error_of([&] { segment_tabletop_pcl(OrganisedCloud{}, p); }), HasSubstr(c.field));
  }
}

TEST(TabletopParams, StatusNames) {
  EXPECT_EQ(to_string(TabletopStatus::Ok), "Ok");
  EXPECT_EQ(to_string(TabletopStatus::EmptyCloud), "EmptyCloud");
  EXPECT_EQ(to_string(TabletopStatus::NoPlane), "NoPlane");
  EXPECT_EQ(to_string(TabletopStatus::NoObjects), "NoObjects");
}

// ---- Analytic scenes ----

TEST(TabletopSynthetic, BothPathsFindTheBoxesAndDescribeThem) {
  const std::vector<Solid> boxes{box_on_table(10, -0.25, 0.05, 0.10, 0.06, 0.08),
                                 box_on_table(11, 0.15, -0.12, 0.15, 0.12, 0.05, 0.5),
                                 box_on_table(12, 0.05, 0.22, 0.05, 0.05, 0.20)};
  const Synthetic s = cast(table_scene(boxes), default_view(), 0.0015);
  const TabletopParams p = params_for(s);
  TabletopSegmenter fast(p);
  const TabletopResult results[2] = {fast.segment(s.cloud), segment_tabletop_pcl(s.cloud, p)};
  const vpTranslationVector up = up_in(s.wMk);
  const vpTranslationVector table_point =
      s.wMk.inverse() * vpTranslationVector(0.0, 0.0, kTableTop);
  for (const TabletopResult& r : results) {
    ASSERT_EQ(r.status, TabletopStatus::Ok);
    expect_well_formed(r, s.cloud, p);
    EXPECT_GT(dot(r.plane.normal, up), std::cos(0.5 * M_PI / 180.0));
    EXPECT_NEAR(dot(r.plane.normal, table_point) + r.plane.d, 0.0, 0.002);
    ASSERT_EQ(r.objects.size(), boxes.size());
    std::vector<bool> seen(boxes.size(), false);
    for (const TabletopObject& o : r.objects) {
      const std::uint16_t id = majority_label(s, o);
      ASSERT_GE(id, 10);
      ASSERT_LT(id, 10 + boxes.size());
      EXPECT_FALSE(seen[id - 10]);
      seen[id - 10] = true;
      const Solid& b = boxes[id - 10];
      EXPECT_LT(dist(o.centroid, label_centroid(s, id)), 0.005) << id;
      EXPECT_NEAR(o.extents[2], b.sz, 0.008) << id;
      EXPECT_NEAR(o.extents[0], std::max(b.sx, b.sy), 0.015) << id;
      EXPECT_NEAR(o.extents[1], std::min(b.sx, b.sy), 0.015) << id;
      // The box's centre is above the true footprint's centre.
      const vpTranslationVector centre_w = s.wMk * o.kMb.getTranslationVector();
      EXPECT_NEAR(centre_w[0], b.wMo[0][3], 0.01) << id;
      EXPECT_NEAR(centre_w[1], b.wMo[1][3], 0.01) << id;
    }
  }
  // The two paths agree.
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    EXPECT_LT(dist(results[0].objects[k].centroid, results[1].objects[k].centroid), 0.01);
    EXPECT_EQ(majority_label(s, results[0].objects[k]), majority_label(s, results[1].objects[k]));
  }
}

TEST(TabletopSynthetic, FastPathIsDeterministicAndReusable) {
  const Synthetic a =
      cast(table_scene({box_on_table(10, 0.0, 0.0, 0.1, 0.1, 0.1)}), default_view(), 0.0015);
  const Synthetic b = cast(table_scene({box_on_table(10, 0.2, 0.1, 0.08, 0.05, 0.12)}),
                           default_view(), 0.0015, 160, 120);
  TabletopParams p = params_for(a);
  p.min_plane_points = 200;
  TabletopSegmenter seg(p);
  const TabletopResult r1 = seg.segment(a.cloud);
  const TabletopResult small = seg.segment(b.cloud);  // another size in between
  const TabletopResult r2 = seg.segment(a.cloud);
  ASSERT_EQ(r1.status, TabletopStatus::Ok);
  ASSERT_EQ(small.status, TabletopStatus::Ok);
  EXPECT_EQ(small.objects.size(), 1u);
  ASSERT_EQ(r1.objects.size(), r2.objects.size());
  EXPECT_EQ(r1.plane.d, r2.plane.d);
  for (std::size_t k = 0; k < r1.objects.size(); ++k) {
    EXPECT_EQ(r1.objects[k].pixels, r2.objects[k].pixels);
    EXPECT_EQ(r1.objects[k].centroid, r2.objects[k].centroid);
  }
}

TEST(TabletopSynthetic, ReferenceAcceptsAnUnorganisedCloud) {
  const Synthetic s =
      cast(table_scene({box_on_table(10, 0.0, 0.0, 0.1, 0.1, 0.1)}), default_view(), 0.0015);
  OrganisedCloud flat = s.cloud;
  flat.width = static_cast<unsigned>(flat.points.size());
  flat.height = 1;
  const TabletopParams p = params_for(s);
  const TabletopResult r = segment_tabletop_pcl(flat, p);
  ASSERT_EQ(r.status, TabletopStatus::Ok);
  ASSERT_EQ(r.objects.size(), 1u);
  EXPECT_LT(dist(r.objects[0].centroid, label_centroid(s, 10)), 0.005);
  // The fast path needs the grid.
  TabletopSegmenter fast(p);
  EXPECT_EQ(fast.segment(flat).status, TabletopStatus::EmptyCloud);
}

// ---- Bad input: a status and an empty result, never garbage ----

TEST(TabletopBadInput, EmptyAndAllNaNCloudsAreEmptyCloud) {
  const Synthetic s = cast(table_scene({}), default_view());
  OrganisedCloud nan_cloud = s.cloud;
  for (CloudPoint& q : nan_cloud.points) q.x = q.y = q.z = std::numeric_limits<float>::quiet_NaN();
  const TabletopParams p = params_for(s);
  TabletopSegmenter fast(p);
  const OrganisedCloud empty;
  const OrganisedCloud* clouds[] = {&nan_cloud, &empty};
  for (const OrganisedCloud* c : clouds) {
    const TabletopResult rf = fast.segment(*c), rp = segment_tabletop_pcl(*c, p);
    EXPECT_EQ(rf.status, TabletopStatus::EmptyCloud);
    EXPECT_EQ(rp.status, TabletopStatus::EmptyCloud);
    EXPECT_TRUE(rf.objects.empty());
    EXPECT_TRUE(rp.objects.empty());
  }
}

TEST(TabletopBadInput, AWallOnlyIsNoPlane) {
  // A wall 1.5 m ahead, seen from a sensor looking 20 degrees down: no horizontal plane.
  const std::vector<Solid> wall{
      {Solid::Box, 3, vpHomogeneousMatrix(0.0, 1.5, 1.0, 0.0, 0.0, 0.0), 6.0, 0.02, 6.0}};
  const vpHomogeneousMatrix wMk =
      look_at(vpTranslationVector(0, 0, 1.2), vpTranslationVector(0, 1.5, 0.65));
  const Synthetic s = cast(wall, wMk, 0.0015);
  ASSERT_GT(s.cloud.valid_count(), s.cloud.points.size() * 9 / 10);
  const TabletopParams p = params_for(s);
  TabletopSegmenter fast(p);
  for (const TabletopResult& r : {fast.segment(s.cloud), segment_tabletop_pcl(s.cloud, p)}) {
    EXPECT_EQ(r.status, TabletopStatus::NoPlane);
    EXPECT_TRUE(r.objects.empty());
  }
}

TEST(TabletopBadInput, AnEmptyTableIsNoObjects) {
  const Synthetic s = cast(table_scene({}), default_view(), 0.0015);
  const TabletopParams p = params_for(s);
  TabletopSegmenter fast(p);
  for (const TabletopResult& r : {fast.segment(s.cloud), segment_tabletop_pcl(s.cloud, p)}) {
    EXPECT_EQ(r.status, TabletopStatus::NoObjects);
    EXPECT_TRUE(r.objects.empty());
    expect_well_formed(r, s.cloud, p);
    EXPECT_GT(r.plane.inliers, s.cloud.valid_count() / 4);
  }
}

TEST(TabletopBadInput, ObjectsWiderThanTheTable) {
  // A board larger than the table in both directions, then a long bar across it that sticks
  // out on both sides: results stay well formed and the two paths agree on the status.
  const std::vector<std::vector<Solid>> scenes{
      {box_on_table(10, 0.0, 0.0, 1.6, 1.2, 0.05)},
      {box_on_table(10, 0.0, 0.0, 2.0, 0.1, 0.08), box_on_table(11, 0.2, -0.2, 0.1, 0.1, 0.1)}};
  for (const auto& boxes : scenes) {
    const Synthetic s = cast(table_scene(boxes), default_view(), 0.0015);
    const TabletopParams p = params_for(s);
    TabletopSegmenter fast(p);
    const TabletopResult rf = fast.segment(s.cloud), rp = segment_tabletop_pcl(s.cloud, p);
    expect_well_formed(rf, s.cloud, p);
    expect_well_formed(rp, s.cloud, p);
    EXPECT_EQ(rf.status, rp.status);
    EXPECT_EQ(rf.objects.size(), rp.objects.size());
    // Every object lies above the plane and inside the prism's height.
    for (const TabletopResult* r : {&rf, &rp})
      for (const TabletopObject& o : r->objects) EXPECT_LE(o.extents[2], p.max_height + 1e-9);
  }
}

// ---- Hostile clouds (issue 11): far, non-finite and inconsistent points, huge extents ----

namespace {

// A small scene (160x120) both paths segment into one box.
struct SmallScene {
  Synthetic s;
  TabletopParams p;
};
SmallScene small_scene() {
  SmallScene x{cast(table_scene({box_on_table(10, 0.0, 0.0, 0.1, 0.1, 0.1)}), default_view(),
                    0.0015, 160, 120),
               {}};
  x.p = params_for(x.s);
  x.p.min_plane_points = 200;
  return x;
}

void expect_same_objects(const TabletopResult& a, const TabletopResult& b) {
  EXPECT_EQ(a.status, b.status);
  ASSERT_EQ(a.objects.size(), b.objects.size());
  EXPECT_EQ(a.plane.inliers, b.plane.inliers);
  for (std::size_t k = 0; k < a.objects.size(); ++k) {
    EXPECT_EQ(a.objects[k].pixels, b.objects[k].pixels) << k;
    EXPECT_EQ(a.objects[k].centroid, b.objects[k].centroid) << k;
  }
}

}  // namespace

TEST(TabletopBadInput, FarAndNonFinitePointsAreLeftOutAndCounted) {
  // Finite x = 2.9e38 aborted PCL's kd-tree; far coordinates (beyond 1e4 m) and a NaN or
  // infinite x or y beside a finite z are left out, and the result is the one of the cloud
  // without those points.
  const SmallScene x = small_scene();
  OrganisedCloud hostile = x.s.cloud, without = x.s.cloud;
  const float inf = std::numeric_limits<float>::infinity(),
              nan = std::numeric_limits<float>::quiet_NaN();
  std::size_t changed = 0;
  for (std::size_t i = 0; i < hostile.points.size(); i += 37) {
    CloudPoint& q = hostile.points[i];
    if (!q.valid()) continue;
    switch (changed++ % 6) {
      case 0:
        q.x = 2.9e38f;
        break;
      case 1:
        q.y = -1.0001e4f;
        break;
      case 2:
        q.z = 3e4f;
        break;
      case 3:
        q.x = nan;
        break;
      case 4:
        q.y = inf;
        break;
      default:
        q.x = q.y = q.z = -3e38f;
    }
    without.points[i].x = without.points[i].y = without.points[i].z = nan;
  }
  ASSERT_GT(changed, 100u);
  TabletopSegmenter fast(x.p);
  const TabletopResult fast_hostile = fast.segment(hostile), fast_without = fast.segment(without);
  const TabletopResult ref_hostile = segment_tabletop_pcl(hostile, x.p),
                       ref_without = segment_tabletop_pcl(without, x.p);
  EXPECT_EQ(fast_hostile.dropped_points, changed);
  EXPECT_EQ(ref_hostile.dropped_points, changed);
  EXPECT_EQ(fast_without.dropped_points, 0u);
  EXPECT_EQ(ref_without.dropped_points, 0u);
  ASSERT_EQ(fast_without.status, TabletopStatus::Ok);
  ASSERT_EQ(ref_without.status, TabletopStatus::Ok);
  expect_same_objects(fast_hostile, fast_without);
  expect_same_objects(ref_hostile, ref_without);
  EXPECT_FALSE(ref_hostile.voxel_enlarged);

  // Nothing within range: EmptyCloud, every point with depth counted.
  OrganisedCloud far = x.s.cloud;
  for (CloudPoint& q : far.points) q.x += 2e4f;
  for (const TabletopResult& r : {fast.segment(far), segment_tabletop_pcl(far, x.p)}) {
    EXPECT_EQ(r.status, TabletopStatus::EmptyCloud);
    EXPECT_EQ(r.dropped_points, x.s.cloud.valid_count());
    EXPECT_TRUE(r.objects.empty());
  }
}

TEST(TabletopBadInput, AVoxelLeafThatWouldOverflowPclsIndicesIsEnlarged) {
  // PCL's VoxelGrid gives up past 2^31 - 1 voxels ("Leaf size is too small ... Integer
  // indices would overflow") and passes its input through, NaN points included, which its
  // kd-tree then asserts on. The reference enlarges the leaf until the indices fit, and says
  // so; the cloud's extent / leaf, per axis, multiplied, is then below 2^31 - 1.
  const SmallScene x = small_scene();
  auto cells = [](const OrganisedCloud& c, double leaf) {
    double lo[3] = {1e30, 1e30, 1e30}, hi[3] = {-1e30, -1e30, -1e30};
    for (const CloudPoint& q : c.points) {
      if (!q.valid()) continue;
      const double v[3] = {q.x, q.y, q.z};
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], v[a]);
        hi[a] = std::max(hi[a], v[a]);
      }
    }
    double n = 1.0;
    for (int a = 0; a < 3; ++a) n *= std::floor((hi[a] - lo[a]) / leaf) + 1.0;
    return n;
  };
  const TabletopResult normal = segment_tabletop_pcl(x.s.cloud, x.p);
  EXPECT_FALSE(normal.voxel_enlarged);
  EXPECT_EQ(normal.voxel_size, x.p.voxel_size);
  ASSERT_EQ(normal.status, TabletopStatus::Ok);

  // A leaf of 10 um over a 2 m scene: 10^15 voxels.
  TabletopParams fine = x.p;
  fine.voxel_size = 1e-5;
  ASSERT_GT(cells(x.s.cloud, fine.voxel_size), 2147483647.0);
  const TabletopResult r = segment_tabletop_pcl(x.s.cloud, fine);
  EXPECT_TRUE(r.voxel_enlarged);
  EXPECT_GT(r.voxel_size, fine.voxel_size);
  EXPECT_LT(cells(x.s.cloud, r.voxel_size), 2147483647.0);
  EXPECT_GT(cells(x.s.cloud, r.voxel_size / 1.02), 0.5 * 2147483647.0);  // the smallest
  EXPECT_EQ(r.status, TabletopStatus::Ok);
  EXPECT_EQ(r.objects.size(), normal.objects.size());
  expect_well_formed(r, x.s.cloud, fine);

  // The default leaf over a cloud with points 9 km apart (within the coordinate bound).
  OrganisedCloud wide = x.s.cloud;
  wide.points[0] = CloudPoint{9000.0f, -9000.0f, 9000.0f, 0, 0, 0};
  wide.points[1] = CloudPoint{-9000.0f, 9000.0f, 1.0f, 0, 0, 0};
  ASSERT_GT(cells(wide, x.p.voxel_size), 2147483647.0);
  const TabletopResult w = segment_tabletop_pcl(wide, x.p);
  EXPECT_TRUE(w.voxel_enlarged);
  EXPECT_EQ(w.dropped_points, 0u);
  EXPECT_LT(cells(wide, w.voxel_size), 2147483647.0);
  EXPECT_TRUE(w.objects.empty() || w.status == TabletopStatus::Ok);
}

TEST(TabletopBadInput, ACloudWhoseGridDoesNotMatchItsPoints) {
  // width x height above the number of points: the fast path has no grid (EmptyCloud), the
  // reference reads the points as an unorganised cloud, never outside them.
  const SmallScene x = small_scene();
  OrganisedCloud short_cloud = x.s.cloud;
  short_cloud.points.resize(short_cloud.points.size() / 2);
  OrganisedCloud flat = short_cloud;
  flat.width = static_cast<unsigned>(flat.points.size());
  flat.height = 1;
  TabletopSegmenter fast(x.p);
  EXPECT_EQ(fast.segment(short_cloud).status, TabletopStatus::EmptyCloud);
  expect_same_objects(segment_tabletop_pcl(short_cloud, x.p), segment_tabletop_pcl(flat, x.p));
}

// ---- Recorded clouds ----

// Written where VISTASK_TABLETOP_PCD says (the ctest fixture of the vistask_tabletop_pcd
// tool's tests), else in the test's scratch folder.
TEST(TabletopPcd, ARecordedSceneSegmentsLikeTheLiveCloud) {
  const std::vector<Solid> boxes{box_on_table(10, -0.25, 0.05, 0.10, 0.06, 0.08),
                                 box_on_table(11, 0.15, -0.12, 0.15, 0.12, 0.05, 0.5),
                                 box_on_table(12, 0.05, 0.22, 0.05, 0.05, 0.20)};
  const Synthetic s = cast(table_scene(boxes), default_view(), 0.0015, 640, 480);
  const char* env = std::getenv("VISTASK_TABLETOP_PCD");
  const std::string path =
      env ? std::string(env) : ::testing::TempDir() + "vistask_tabletop_recorded.pcd";
  write_pcd(path, s.cloud, PcdFormat::BinaryCompressed);
  const OrganisedCloud recorded = read_pcd(path);
  TabletopParams p = params_for(s);
  p.min_cluster_points = 50;
  TabletopSegmenter fast(p);
  const TabletopResult live = fast.segment(s.cloud), back = fast.segment(recorded);
  ASSERT_EQ(live.status, TabletopStatus::Ok);
  ASSERT_EQ(back.objects.size(), boxes.size());
  ASSERT_EQ(live.objects.size(), back.objects.size());
  for (std::size_t k = 0; k < live.objects.size(); ++k) {
    EXPECT_EQ(live.objects[k].pixels, back.objects[k].pixels);
    EXPECT_EQ(live.objects[k].centroid, back.objects[k].centroid);
  }
  if (!env) std::remove(path.c_str());
}

TEST(TabletopSynthetic, AnObjectCutByTheImageBorderKeepsItsVisiblePart) {
  // A tall box close to the sensor, its base below the image's bottom edge: the table under
  // its top face is out of view, so the prism over the visible table's hull alone would cut
  // it; with the intrinsics, points over unseen table are kept.
  const vpHomogeneousMatrix wMk = look_at(vpTranslationVector(0.0, -0.45, kTableTop + 0.45),
                                          vpTranslationVector(0.0, 0.05, kTableTop));
  const std::vector<Solid> boxes{box_on_table(10, 0.0, -0.22, 0.12, 0.08, 0.18),
                                 box_on_table(11, 0.15, 0.15, 0.08, 0.08, 0.08)};
  const Synthetic s = cast(table_scene(boxes), wMk, 0.0015);
  std::size_t visible = 0, bottom_row = 0;
  for (unsigned u = 0; u < s.label.getWidth(); ++u)
    bottom_row += s.label[s.label.getHeight() - 1][u] == 10 ? 1 : 0;
  label_centroid(s, 10, &visible);
  ASSERT_GT(bottom_row, 0u) << "the box must be cut by the border";
  ASSERT_GE(visible, 200u);
  const TabletopParams p = params_for(s);
  TabletopSegmenter fast(p);
  OrganisedCloud no_intrinsics = s.cloud;
  no_intrinsics.intrinsics.reset();
  for (const bool with_intrinsics : {true, false}) {
    const OrganisedCloud& c = with_intrinsics ? s.cloud : no_intrinsics;
    for (const TabletopResult& r : {fast.segment(c), segment_tabletop_pcl(c, p)}) {
      ASSERT_EQ(r.status, TabletopStatus::Ok);
      expect_well_formed(r, c, p);
      std::size_t kept = 0;
      for (const TabletopObject& o : r.objects)
        for (std::uint32_t i : o.pixels) kept += s.label.bitmap[i] == 10 ? 1 : 0;
      if (with_intrinsics)
        EXPECT_GT(kept, visible * 9 / 10);
      else
        EXPECT_LT(kept, visible * 9 / 10);  // what the prism alone keeps
    }
  }
}

// ---- Acceptance on the simulated RGB-D sensor (issue 4, acceptance 1) ----
//
// Scenes: robots::random_tabletop(seed), rendered by an RgbdSensor with its noise model on
// (sensor seed = scene seed), cloud_from_depth, up_k = z_w seen from k.
// Ground truth of an object: its visible valid pixels (label == id and depth valid), and
// the centroid of the cloud's points there (the measured points, so that the comparison
// is about which pixels are selected, not about the sensor's noise).
// Required: every object (all at least 4 cm along every dimension, and beyond the sensor's
// minimum range: robots::TabletopSceneParams::min_object_range) with at least 200 visible
// valid pixels, slivers cut by the image border included. Found: a detection with IoU
// |det & gt| / |det | gt| >= 0.8 with it. Spurious: a detection that no single object
// explains (no object holds half of its pixels).

namespace {

struct SensorScene {
  robots::TabletopScene scene;
  robots::RgbdFrame frame;
  OrganisedCloud cloud;
  TabletopParams params;
};

SensorScene sensor_scene(std::uint64_t seed) {
  SensorScene s;
  s.scene = robots::random_tabletop(seed);
  robots::RgbdSensorParams sp;
  sp.seed = seed;
  robots::RgbdSensor sensor(sp);
  s.frame = sensor.render(s.scene.scene, s.scene.wMk);
  s.cloud = cloud_from_depth(s.frame.depth, s.frame.colour, s.frame.intrinsics);
  s.params.up_k = up_in(s.scene.wMk);
  // Below the generator's 2 cm between footprints (the default 2 cm merges neighbours).
  s.params.cluster_tolerance = 0.015;
  // The bottom 3-5 mm of the side faces too: the seed-126 sliver is a quarter of it
  // (TabletopParams::base_height).
  s.params.base_height = 0.003;
  return s;
}

struct GroundTruth {
  std::uint16_t id;
  std::size_t pixels{0};
  vpTranslationVector centroid;
};

std::vector<GroundTruth> ground_truth(const SensorScene& s) {
  std::vector<GroundTruth> gt;
  for (std::uint16_t id : s.scene.object_ids) {
    GroundTruth g;
    g.id = id;
    for (std::size_t i = 0; i < s.cloud.points.size(); ++i) {
      const CloudPoint& p = s.cloud.points[i];
      if (s.frame.label.bitmap[i] != id || !p.valid()) continue;
      g.centroid[0] += p.x, g.centroid[1] += p.y, g.centroid[2] += p.z;
      ++g.pixels;
    }
    if (g.pixels) g.centroid /= static_cast<double>(g.pixels);
    gt.push_back(g);
  }
  return gt;
}

struct Tally {
  std::size_t scenes{0}, required{0}, found{0}, detections{0}, spurious{0};
  double max_centroid_error{0.0}, sum_centroid_error{0.0}, min_iou{1.0};
  std::vector<std::string> failures;

  void print(const char* name) const {
    std::printf(
        "%s: %zu scenes, %zu/%zu required objects found, %zu/%zu detections spurious, "
        "centroid error mean %.2f mm max %.2f mm, min IoU of found %.3f\n",
        name, scenes, found, required, spurious, detections,
        found ? 1e3 * sum_centroid_error / static_cast<double>(found) : 0.0,
        1e3 * max_centroid_error, min_iou);
  }
};

void evaluate(const SensorScene& s, const TabletopResult& r, std::uint64_t seed, Tally& t) {
  ++t.scenes;
  const std::vector<GroundTruth> gt = ground_truth(s);
  // Overlap of each detection with each object.
  std::vector<std::map<std::uint16_t, std::size_t>> inter(r.objects.size());
  for (std::size_t k = 0; k < r.objects.size(); ++k)
    for (std::uint32_t i : r.objects[k].pixels) ++inter[k][s.frame.label.bitmap[i]];
  t.detections += r.objects.size();
  for (std::size_t k = 0; k < r.objects.size(); ++k) {
    bool explained = false;
    for (const GroundTruth& g : gt)
      explained = explained || 2 * inter[k][g.id] >= r.objects[k].pixels.size();
    if (!explained) {
      ++t.spurious;
      t.failures.push_back("seed " + std::to_string(seed) + ": spurious detection of " +
                           std::to_string(r.objects[k].pixels.size()) + " pixels");
    }
  }
  for (const GroundTruth& g : gt) {
    if (g.pixels < 200) continue;
    double best_iou = 0.0;
    std::size_t best = 0;
    for (std::size_t k = 0; k < r.objects.size(); ++k) {
      const double in = static_cast<double>(inter[k][g.id]);
      const double iou = in / (static_cast<double>(r.objects[k].pixels.size() + g.pixels) - in);
      if (iou > best_iou) {
        best_iou = iou;
        best = k;
      }
    }
    ++t.required;
    if (best_iou < 0.8) {
      t.failures.push_back("seed " + std::to_string(seed) + ": object " + std::to_string(g.id) +
                           " (" + std::to_string(g.pixels) + " pixels) missed, best IoU " +
                           std::to_string(best_iou));
      continue;
    }
    ++t.found;
    t.min_iou = std::min(t.min_iou, best_iou);
    const double e = dist(r.objects[best].centroid, g.centroid);
    t.sum_centroid_error += e;
    t.max_centroid_error = std::max(t.max_centroid_error, e);
    if (e > 0.005)
      t.failures.push_back("seed " + std::to_string(seed) + ": object " + std::to_string(g.id) +
                           " centroid off by " + std::to_string(1e3 * e) + " mm");
  }
}

// Every required object found, no more than 1% spurious detections, every found centroid
// within 5 mm.
void expect_meets_the_bar(const Tally& t) {
  for (const std::string& f : t.failures) ADD_FAILURE() << f;
  EXPECT_EQ(t.found, t.required);
  EXPECT_LE(t.spurious * 100, t.detections);
  EXPECT_LE(t.max_centroid_error, 0.005);
}

// The number of scenes the reference runs on: a seeded subset in the unit test, all 200 in
// the TabletopReference200 ctest test (VISTASK_TABLETOP_REFERENCE_SCENES=200).
int reference_scenes() {
  const char* env = std::getenv("VISTASK_TABLETOP_REFERENCE_SCENES");
  return env ? std::max(1, std::atoi(env)) : 25;
}

}  // namespace

TEST(TabletopAcceptance, FastPathOn200Scenes) {
  Tally t;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    const SensorScene s = sensor_scene(seed);
    const TabletopParams& p = s.params;  // up_k differs per scene
    TabletopSegmenter fast(p);
    const TabletopResult r = fast.segment(s.cloud);
    EXPECT_EQ(r.status, TabletopStatus::Ok) << "seed " << seed;
    expect_well_formed(r, s.cloud, p);
    evaluate(s, r, seed, t);
  }
  t.print("fast path");
  expect_meets_the_bar(t);
}

// The fast path's height pass, row by row, against its meaning written plainly (with the
// branches the pass leaves out), in both of its builds: AVX2, where the processor has it,
// and the baseline. Rows of four sensor scenes, with points out of range and without
// depth put in, and heights on the class boundaries.
TEST(TabletopHeightPass, BothBuildsGiveEachPixelItsClassAndEachRowItsInliers) {
  using detail::HeightPass;
  using detail::RowCounts;
  std::printf("height pass: the AVX2 build %s here\n",
              vistask::cpu_has_avx2() ? "runs" : "does not run");
  const float inf = std::numeric_limits<float>::infinity(),
              nan = std::numeric_limits<float>::quiet_NaN();
  std::size_t candidates = 0, lows = 0, inliers = 0, outs = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const SensorScene s = sensor_scene(seed);
    TabletopSegmenter fast(s.params);
    const TabletopResult r = fast.segment(s.cloud);
    ASSERT_EQ(r.status, TabletopStatus::Ok) << "seed " << seed;
    const unsigned W = s.cloud.width;
    const std::int32_t w = static_cast<std::int32_t>(W);
    HeightPass k{{static_cast<float>(r.plane.normal[0]), static_cast<float>(r.plane.normal[1]),
                  static_cast<float>(r.plane.normal[2])},
                 static_cast<float>(r.plane.d),
                 static_cast<float>(s.params.base_height),
                 static_cast<float>(s.params.min_height),
                 static_cast<float>(s.params.max_height),
                 static_cast<float>(s.params.plane_threshold),
                 0};
    std::vector<std::int32_t> cols[2][2], labels[2];
    std::vector<std::uint8_t> flags[2];
    for (int b = 0; b < 2; ++b) {
      cols[b][0].assign(W, -1), cols[b][1].assign(W, -1);
      labels[b].resize(W), flags[b].resize(W);
    }
    std::vector<std::int32_t> want_first(W, -1), want_last(W, -1);
    for (unsigned v = 0; v < s.cloud.height; v += 7) {
      std::vector<CloudPoint> row(s.cloud.points.begin() + v * W,
                                  s.cloud.points.begin() + (v + 1) * W);
      for (unsigned u = v % 5; u < W; u += 53) {  // hostile points, and heights on the bounds
        switch ((u + v) % 7) {
          case 0:
            row[u].x = 2.9e38f;
            break;
          case 1:
            row[u].y = inf;
            break;
          case 2:
            row[u].z = nan, row[u].x = nan, row[u].y = nan;
            break;
          case 3:
            row[u].x = nan;
            break;
          case 4:
            row[u].z = -2e4f;
            break;
          default: {  // moved along the normal onto a bound
            const float bounds[4] = {k.hbase, k.hmin, k.hmax, k.thr};
            const float nx = k.n[0] * row[u].x + k.n[1] * row[u].y + k.n[2] * row[u].z + k.d;
            const float want = bounds[(u / 53) % 4];
            row[u].x += (want - nx) * k.n[0], row[u].y += (want - nx) * k.n[1];
            row[u].z += (want - nx) * k.n[2];
          }
        }
      }
      k.v = static_cast<std::int32_t>(v);
      // Every other row a few pixels short, so that the AVX2 build's last ones are run
      // by its remainder loop.
      const std::int32_t wr = v % 14 == 0 ? w : w - 5;
      RowCounts got[2];
      for (int b = 0; b < 2; ++b)
        got[b] = detail::height_row(
            row.data(), wr, k, labels[b].data(), flags[b].data(), cols[b][0].data(),
            cols[b][1].data(),
            b == 0 ? vistask::KernelBuild::Best : vistask::KernelBuild::Baseline);
      RowCounts want{0, 0, wr, -1};
      for (unsigned u = 0; u < static_cast<unsigned>(wr); ++u) {
        const CloudPoint& p = row[u];
        const float lim = static_cast<float>(kMaxTabletopCoordinate);
        const bool in = std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) &&
                        std::abs(p.x) <= lim && std::abs(p.y) <= lim && std::abs(p.z) <= lim;
        if (p.valid() && !in) ++want.out;
        std::int32_t cls = detail::kNotCandidate;
        bool inlier = false;
        if (in) {
          const float h = k.n[0] * p.x + k.n[1] * p.y + k.n[2] * p.z + k.d;
          if (h >= k.hbase && h < k.hmin) cls = detail::kLow;
          if (h >= k.hmin && h <= k.hmax) cls = detail::kUnlabelled;
          inlier = std::abs(h) <= k.thr;
        }
        if (inlier) {
          ++want.inliers;
          want.first = std::min(want.first, static_cast<std::int32_t>(u));
          want.last = static_cast<std::int32_t>(u);
          if (want_first[u] < 0) want_first[u] = k.v;
          want_last[u] = k.v;
        }
        candidates += cls == detail::kUnlabelled;
        lows += cls == detail::kLow;
        for (int b = 0; b < 2; ++b) {
          ASSERT_EQ(labels[b][u], cls)
              << "seed " << seed << " pixel (" << u << ", " << v << ") build " << b;
          const int flag = cls == detail::kUnlabelled ? 1 : cls == detail::kLow ? 2 : 0;
          ASSERT_EQ(flags[b][u], flag) << "build " << b;
          ASSERT_EQ(cols[b][0][u], want_first[u]) << "column " << u << " build " << b;
          ASSERT_EQ(cols[b][1][u], want_last[u]) << "column " << u << " build " << b;
        }
      }
      inliers += static_cast<std::size_t>(want.inliers);
      outs += static_cast<std::size_t>(want.out);
      for (int b = 0; b < 2; ++b) {
        EXPECT_EQ(got[b].out, want.out) << "row " << v << " build " << b;
        EXPECT_EQ(got[b].inliers, want.inliers) << "row " << v << " build " << b;
        EXPECT_EQ(got[b].first, want.first) << "row " << v << " build " << b;
        EXPECT_EQ(got[b].last, want.last) << "row " << v << " build " << b;
      }
    }
  }
  // Every class was seen, and points out of range.
  EXPECT_GT(candidates, 1000u);
  EXPECT_GT(lows, 100u);
  EXPECT_GT(inliers, 10000u);
  EXPECT_GT(outs, 100u);
}

// The reference meets the same bar, and on every scene the two paths agree on the object
// count and on each centroid within 1 cm. Seeds 1, 9, 17, ... (every 8th) by default.
TEST(TabletopAcceptance, ReferenceMeetsTheBarAndAgreesWithTheFastPath) {
  const int n = reference_scenes();
  const int stride = n >= 200 ? 1 : std::max(1, 200 / n);
  Tally t;
  std::size_t agreeing = 0, compared = 0;
  double max_gap = 0.0;
  for (int k = 0; k < n && 1 + k * stride <= 200; ++k) {
    const std::uint64_t seed = 1 + static_cast<std::uint64_t>(k * stride);
    const SensorScene s = sensor_scene(seed);
    TabletopSegmenter fast(s.params);
    const TabletopResult rf = fast.segment(s.cloud);
    const TabletopResult rp = segment_tabletop_pcl(s.cloud, s.params);
    EXPECT_EQ(rp.status, TabletopStatus::Ok) << "seed " << seed;
    expect_well_formed(rp, s.cloud, s.params);
    evaluate(s, rp, seed, t);
    ++compared;
    bool agree = rf.objects.size() == rp.objects.size();
    EXPECT_EQ(rf.objects.size(), rp.objects.size()) << "seed " << seed;
    std::vector<bool> used(rp.objects.size(), false);
    for (const TabletopObject& o : rf.objects) {
      double best = std::numeric_limits<double>::infinity();
      std::size_t j_best = 0;
      for (std::size_t j = 0; j < rp.objects.size(); ++j)
        if (!used[j] && dist(o.centroid, rp.objects[j].centroid) < best) {
          best = dist(o.centroid, rp.objects[j].centroid);
          j_best = j;
        }
      if (std::isfinite(best)) {
        used[j_best] = true;
        max_gap = std::max(max_gap, best);
      }
      agree = agree && best <= 0.01;
      EXPECT_LE(best, 0.01) << "seed " << seed;
    }
    agreeing += agree ? 1 : 0;
  }
  t.print("PCL reference");
  std::printf("fast vs reference: %zu/%zu scenes agree, largest centroid gap %.2f mm\n", agreeing,
              compared, 1e3 * max_gap);
  expect_meets_the_bar(t);
}

// ---- Bad input on the simulated RGB-D sensor ----

TEST(TabletopBadInput, SensorTableWithNothingOnItIsNoObjects) {
  robots::TabletopSceneParams sp;
  sp.min_objects = sp.max_objects = 0;
  for (std::uint64_t seed : {3u, 4u, 5u}) {
    const robots::TabletopScene scene = robots::random_tabletop(seed, sp);
    ASSERT_TRUE(scene.object_ids.empty());
    robots::RgbdSensorParams rp;
    rp.seed = seed;
    robots::RgbdSensor sensor(rp);
    const robots::RgbdFrame frame = sensor.render(scene.scene, scene.wMk);
    const OrganisedCloud cloud = cloud_from_depth(frame.depth, frame.colour, frame.intrinsics);
    TabletopParams p;
    p.up_k = up_in(scene.wMk);
    TabletopSegmenter fast(p);
    for (const TabletopResult& r : {fast.segment(cloud), segment_tabletop_pcl(cloud, p)}) {
      EXPECT_EQ(r.status, TabletopStatus::NoObjects) << "seed " << seed;
      EXPECT_TRUE(r.objects.empty());
      expect_well_formed(r, cloud, p);
      // The plane is the table's, not the floor's: d is the sensor's height above the table.
      EXPECT_NEAR(r.plane.d, scene.wMk[2][3] - sp.table_height, 0.01) << "seed " << seed;
    }
  }
}

TEST(TabletopBadInput, SensorWallOnlyIsNoPlane) {
  // A 4 x 3 m wall 1.2 m ahead of a sensor looking 20 degrees down at it.
  robots::RgbdScene scene;
  robots::SceneSolid wall;
  wall.id = 1;
  wall.shape = robots::Shape::Plane;
  wall.wMo = vpHomogeneousMatrix(0.0, 1.2, 1.0, M_PI / 2, 0.0, 0.0);  // the x-z plane of w
  wall.size = {{4.0, 3.0, 0.0}};
  scene.solids.push_back(wall);
  const vpHomogeneousMatrix wMk =
      look_at(vpTranslationVector(0, 0, 1.2), vpTranslationVector(0, 1.2, 0.76));
  robots::RgbdSensor sensor;
  const robots::RgbdFrame frame = sensor.render(scene, wMk);
  const OrganisedCloud cloud = cloud_from_depth(frame.depth, frame.colour, frame.intrinsics);
  ASSERT_GT(cloud.valid_count(), cloud.points.size() / 2);
  TabletopParams p;
  p.up_k = up_in(wMk);
  TabletopSegmenter fast(p);
  for (const TabletopResult& r : {fast.segment(cloud), segment_tabletop_pcl(cloud, p)}) {
    EXPECT_EQ(r.status, TabletopStatus::NoPlane);
    EXPECT_TRUE(r.objects.empty());
  }
}
