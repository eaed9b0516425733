#include <vistask/robots/scenes/tabletop_scene.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <visp3/core/vpMath.h>

#include <vistask/core/error.hpp>
#include <vistask/robots/rgbd/rgbd_sensor.hpp>

using namespace vistask::robots;

namespace {

//! A colour as one comparable number (vpRGBa's operator== is not const in ViSP 3.5).
std::uint32_t rgba(const vpRGBa& c) {
  return static_cast<std::uint32_t>(c.R) << 24 | static_cast<std::uint32_t>(c.G) << 16 |
         static_cast<std::uint32_t>(c.B) << 8 | c.A;
}

using Polygon = std::vector<std::array<double, 2>>;

//! An object's footprint on the table as a convex polygon in w (x, y): a box's bottom face,
//! or the 64-gon circumscribing a disc.
Polygon footprint(const SceneSolid& s) {
  Polygon p;
  const double cx = s.wMo[0][3], cy = s.wMo[1][3];
  if (s.shape == Shape::Box) {
    for (int k = 0; k < 4; ++k) {
      const double x = (k == 1 || k == 2 ? 0.5 : -0.5) * s.size[0];
      const double y = (k >= 2 ? 0.5 : -0.5) * s.size[1];
      p.push_back(
          {{cx + s.wMo[0][0] * x + s.wMo[0][1] * y, cy + s.wMo[1][0] * x + s.wMo[1][1] * y}});
    }
  } else {
    const int n = 64;
    const double r = 0.5 * s.size[0] / std::cos(M_PI / n);
    for (int k = 0; k < n; ++k) {
      const double a = 2 * M_PI * k / n;
      p.push_back({{cx + r * std::cos(a), cy + r * std::sin(a)}});
    }
  }
  return p;
}

double segment_point_distance(const std::array<double, 2>& a, const std::array<double, 2>& b,
                              const std::array<double, 2>& p) {
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const double t =
      std::clamp(((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
  return std::hypot(a[0] + t * dx - p[0], a[1] + t * dy - p[1]);
}

bool inside(const Polygon& poly, const std::array<double, 2>& p) {
  // Convex polygon, either orientation: p is on the same side of every edge.
  int pos = 0, neg = 0;
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const auto& a = poly[k];
    const auto& b = poly[(k + 1) % poly.size()];
    const double c = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
    pos += c > 0;
    neg += c < 0;
  }
  return pos == 0 || neg == 0;
}

//! Distance between two convex polygons, 0 when they intersect.
double distance(const Polygon& a, const Polygon& b) {
  if (inside(a, b[0]) || inside(b, a[0])) return 0.0;
  double d = 1e300;
  for (int pass = 0; pass < 2; ++pass) {
    const Polygon& p = pass ? b : a;
    const Polygon& q = pass ? a : b;
    for (std::size_t k = 0; k < p.size(); ++k) {
      for (const auto& v : q)
        d = std::min(d, segment_point_distance(p[k], p[(k + 1) % p.size()], v));
    }
  }
  // Edges that cross have no vertex near the other polygon only when one pierces the other,
  // which puts a vertex inside.
  for (const auto& v : a) {
    if (inside(b, v)) return 0.0;
  }
  for (const auto& v : b) {
    if (inside(a, v)) return 0.0;
  }
  return d;
}

double height_of(const SceneSolid& s) {
  return s.shape == Shape::Sphere ? s.size[0] : s.size[2];
}

template <typename F>
void expect_throw_naming(F&& f, const std::string& what) {
  try {
    f();
    ADD_FAILURE() << "no vistask::Error thrown, expected one naming " << what;
  } catch (const vistask::Error& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

//! The distance from the sensor's centre to the nearest object point of the frame, the
//! table and the floor left out [m].
double nearest_object_point(const TabletopScene& t, const RgbdFrame& frame) {
  double nearest = std::numeric_limits<double>::infinity();
  for (int v = 0; v < static_cast<int>(frame.label.getHeight()); ++v)
    for (int u = 0; u < static_cast<int>(frame.label.getWidth()); ++u) {
      const std::uint16_t id = frame.label[v][u];
      if (id == t.table_id || id == t.floor_id || id == 0) continue;
      if (const auto p = point_at(frame, u, v)) nearest = std::min(nearest, p->frobeniusNorm());
    }
  return nearest;
}

}  // namespace

TEST(TabletopScene, InvariantsHoldOverManySeeds) {
  const TabletopSceneParams params;
  RgbdSensorParams sensor_params;
  sensor_params.noise.enabled = false;
  RgbdSensor sensor(sensor_params);
  RgbdFrame frame;
  std::set<int> counts;
  std::set<Shape> shapes;
  double min_d = 1e9, max_d = 0, min_tilt = 90, max_tilt = 0;
  double min_range = std::numeric_limits<double>::infinity();
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const TabletopScene t = random_tabletop(seed, params);
    ASSERT_NO_THROW(t.scene.validate());
    const int n = static_cast<int>(t.object_ids.size());
    ASSERT_GE(n, 3);
    ASSERT_LE(n, 8);
    counts.insert(n);
    ASSERT_EQ(t.scene.solids.size(), static_cast<std::size_t>(n) + 2);
    ASSERT_EQ(t.floor_id, 1);
    ASSERT_EQ(t.table_id, 2);

    const SceneSolid* floor = t.scene.find(t.floor_id);
    const SceneSolid* table = t.scene.find(t.table_id);
    ASSERT_NE(floor, nullptr);
    ASSERT_NE(table, nullptr);
    EXPECT_EQ(floor->shape, Shape::Plane);
    EXPECT_EQ(table->shape, Shape::Plane);
    EXPECT_NEAR(floor->wMo[2][3], 0.0, 1e-12);
    EXPECT_NEAR(table->wMo[2][3], params.table_height, 1e-12);
    EXPECT_NEAR(table->wMo[2][2], 1.0, 1e-12);  // horizontal
    EXPECT_NEAR(table->size[0], params.table_length, 1e-12);
    EXPECT_NEAR(table->size[1], params.table_width, 1e-12);

    std::vector<Polygon> feet;
    std::set<std::uint32_t> colours;
    for (std::uint16_t id : t.object_ids) {
      const SceneSolid* s = t.scene.find(id);
      ASSERT_NE(s, nullptr);
      ASSERT_GE(id, 3);
      ASSERT_NE(s->shape, Shape::Plane);
      shapes.insert(s->shape);
      const std::vector<double> sizes =
          s->shape == Shape::Box        ? std::vector<double>{s->size[0], s->size[1], s->size[2]}
          : s->shape == Shape::Cylinder ? std::vector<double>{s->size[0], s->size[2]}
                                        : std::vector<double>{s->size[0]};
      for (double v : sizes) {
        EXPECT_GE(v, params.min_object_size);
        EXPECT_LE(v, params.max_object_size);
      }
      // Upright, the bottom on the table top.
      EXPECT_NEAR(s->wMo[2][2], 1.0, 1e-12);
      EXPECT_NEAR(s->wMo[2][3] - 0.5 * height_of(*s), params.table_height, 1e-12);
      const Polygon foot = footprint(*s);
      for (const auto& v : foot) {
        EXPECT_LE(std::abs(v[0]), 0.5 * params.table_length - 0.0195);
        EXPECT_LE(std::abs(v[1]), 0.5 * params.table_width - 0.0195);
      }
      for (const Polygon& other : feet) EXPECT_GE(distance(foot, other), 0.0195);
      feet.push_back(foot);
      colours.insert(s->colour.R << 16 | s->colour.G << 8 | s->colour.B);
    }
    EXPECT_EQ(colours.size(), static_cast<std::size_t>(n));

    // Sensor: distance to the table centre, tilt of the optical axis, aim near the centre.
    const vpTranslationVector eye = t.wMk.getTranslationVector();
    const double d = std::hypot(eye[0], eye[1], eye[2] - params.table_height);
    EXPECT_GE(d, params.min_distance - 1e-9);
    EXPECT_LE(d, params.max_distance + 1e-9);
    const double zx = t.wMk[0][2], zy = t.wMk[1][2], zz = t.wMk[2][2];
    const double tilt = vpMath::deg(std::asin(-zz));
    EXPECT_GE(tilt, params.min_tilt_deg - 1e-9);
    EXPECT_LE(tilt, params.max_tilt_deg + 1e-9);
    min_d = std::min(min_d, d);
    max_d = std::max(max_d, d);
    min_tilt = std::min(min_tilt, tilt);
    max_tilt = std::max(max_tilt, tilt);
    const double s = (params.table_height - eye[2]) / zz;
    EXPECT_LE(std::hypot(eye[0] + s * zx, eye[1] + s * zy), 0.05 + 1e-9);
    // ViSP camera frame: x horizontal, y pointing down in the world.
    EXPECT_NEAR(t.wMk[2][0], 0.0, 1e-9);
    EXPECT_LT(t.wMk[2][1], 0.0);
    ASSERT_TRUE(t.wMk.isAnHomogeneousMatrix());

    // The table fills a good part of the view, and its centre is in it.
    sensor.render(t.scene, t.wMk, frame);
    const long table_px =
        std::count(frame.label.bitmap, frame.label.bitmap + frame.label.getSize(), t.table_id);
    EXPECT_GT(table_px, static_cast<long>(frame.label.getSize() / 10));
    const vpTranslationVector c_k =
        t.wMk.inverse() * vpTranslationVector(0.0, 0.0, params.table_height);
    const auto px = pixel_of(frame, c_k);
    ASSERT_TRUE(px.has_value());
    EXPECT_GE((*px)[0], 0.0);
    EXPECT_LE((*px)[0], 639.0);
    EXPECT_GE((*px)[1], 0.0);
    EXPECT_LE((*px)[1], 479.0);

    // No object point the sensor sees is nearer than min_object_range (exact depth: the
    // blind zone is not applied).
    const double nearest = nearest_object_point(t, frame);
    EXPECT_GE(nearest, params.min_object_range - 1e-6);
    min_range = std::min(min_range, nearest);
  }
  // The draws cover their ranges.
  EXPECT_LT(min_range, params.min_object_range + 0.05);
  EXPECT_GE(counts.size(), 5u);
  EXPECT_EQ(shapes.size(), 3u);
  EXPECT_LT(min_d, 0.7);
  EXPECT_GT(max_d, 1.4);
  EXPECT_LT(min_tilt, 33.0);
  EXPECT_GT(max_tilt, 57.0);
}

TEST(TabletopScene, IsDeterministicInTheSeed) {
  const TabletopScene a = random_tabletop(77), b = random_tabletop(77), c = random_tabletop(78);
  ASSERT_EQ(a.scene.solids.size(), b.scene.solids.size());
  EXPECT_EQ(a.wMk, b.wMk);
  for (std::size_t k = 0; k < a.scene.solids.size(); ++k) {
    EXPECT_EQ(a.scene.solids[k].id, b.scene.solids[k].id);
    EXPECT_EQ(a.scene.solids[k].shape, b.scene.solids[k].shape);
    EXPECT_EQ(a.scene.solids[k].wMo, b.scene.solids[k].wMo);
    EXPECT_EQ(a.scene.solids[k].size, b.scene.solids[k].size);
    EXPECT_EQ(rgba(a.scene.solids[k].colour), rgba(b.scene.solids[k].colour));
  }
  EXPECT_FALSE(a.wMk == c.wMk);
}

TEST(TabletopScene, HonoursOtherParameters) {
  TabletopSceneParams params;
  params.min_objects = params.max_objects = 5;
  params.min_object_size = 0.05;
  params.max_object_size = 0.06;
  params.table_length = 0.6;
  params.table_width = 0.5;
  params.table_height = 0.9;
  params.min_distance = params.max_distance = 1.0;
  params.min_tilt_deg = params.max_tilt_deg = 45.0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const TabletopScene t = random_tabletop(seed, params);
    ASSERT_EQ(t.object_ids.size(), 5u);
    for (std::uint16_t id : t.object_ids) {
      const SceneSolid& s = *t.scene.find(id);
      EXPECT_NEAR(s.wMo[2][3] - 0.5 * height_of(s), 0.9, 1e-12);
      EXPECT_LE(std::abs(s.wMo[0][3]), 0.3);
      EXPECT_LE(std::abs(s.wMo[1][3]), 0.25);
    }
    const vpTranslationVector eye = t.wMk.getTranslationVector();
    EXPECT_NEAR(std::hypot(eye[0], eye[1], eye[2] - 0.9), 1.0, 1e-9);
    EXPECT_NEAR(vpMath::deg(std::asin(-t.wMk[2][2])), 45.0, 1e-9);
  }
}

TEST(TabletopScene, InvalidParametersAreNamed) {
  auto with = [](auto change) {
    TabletopSceneParams p;
    change(p);
    return p;
  };
  expect_throw_naming(
      [&] { random_tabletop(1, with([](TabletopSceneParams& p) { p.min_objects = 9; })); },
      "[9, 8]");
  expect_throw_naming(
      [&] { random_tabletop(1, with([](TabletopSceneParams& p) { p.min_object_size = 0; })); },
      "min_object_size = 0");
  expect_throw_naming(
      [&] { random_tabletop(1, with([](TabletopSceneParams& p) { p.max_object_size = 0.01; })); },
      "max_object_size = 0.01");
  expect_throw_naming(
      [&] { random_tabletop(1, with([](TabletopSceneParams& p) { p.table_width = 0; })); },
      "table_width = 0");
  expect_throw_naming(
      [&] { random_tabletop(1, with([](TabletopSceneParams& p) { p.max_object_size = 0.9; })); },
      "does not fit");
  expect_throw_naming(
      [&] { random_tabletop(1, with([](TabletopSceneParams& p) { p.max_distance = 0.5; })); },
      "max_distance = 0.5");
  expect_throw_naming(
      [&] { random_tabletop(1, with([](TabletopSceneParams& p) { p.max_tilt_deg = 95; })); },
      "max_tilt_deg = 95");
  expect_throw_naming(
      [&] { random_tabletop(1, with([](TabletopSceneParams& p) { p.min_tilt_deg = -5; })); },
      "min_tilt_deg = -5");
  expect_throw_naming(
      [&] { random_tabletop(1, with([](TabletopSceneParams& p) { p.min_object_range = -1; })); },
      "min_object_range = -1");
  // A range the table's own size forbids: a clear error once the poses are exhausted.
  expect_throw_naming(
      [&] { random_tabletop(1, with([](TabletopSceneParams& p) { p.min_object_range = 2.0; })); },
      "keeps the objects min_object_range = 2");
  // Too many objects for the table: a clear error, not a hang or a short scene.
  expect_throw_naming(
      [&] {
        random_tabletop(1, with([](TabletopSceneParams& p) {
                          p.min_objects = p.max_objects = 60;
                          p.min_object_size = 0.15;
                        }));
      },
      "could not place 60 objects");
}

// Seed 81 draws a sensor pose first that puts a cylinder inside a Kinect's blind zone; the
// default min_object_range draws again, min_object_range = 0 keeps it.
TEST(TabletopScene, MinObjectRangeKeepsObjectsOutOfTheSensorsBlindZone) {
  RgbdSensorParams sensor_params;
  sensor_params.noise.enabled = false;
  RgbdSensor sensor(sensor_params);
  auto nearest = [&](const TabletopScene& t) {
    return nearest_object_point(t, sensor.render(t.scene, t.wMk));
  };
  TabletopSceneParams unlimited;
  unlimited.min_object_range = 0.0;
  const TabletopScene first = random_tabletop(81, unlimited), kept = random_tabletop(81);
  EXPECT_LT(nearest(first), 0.4);
  EXPECT_GE(nearest(kept), 0.5 - 1e-6);
  // Only the sensor pose is drawn again: the objects are the same.
  ASSERT_EQ(first.scene.solids.size(), kept.scene.solids.size());
  for (std::size_t k = 0; k < first.scene.solids.size(); ++k)
    EXPECT_EQ(first.scene.solids[k].wMo, kept.scene.solids[k].wMo);
  EXPECT_FALSE(first.wMk == kept.wMk);
  // A scene that never came near keeps its pose.
  EXPECT_EQ(random_tabletop(2, unlimited).wMk, random_tabletop(2).wMk);
}
