// Click distance and two-click distance on the simulated RGB-D sensor's view of a table
// with a box on it: metres against the scene's geometry (each clicked pixel's ray meets
// the table top or the box's top face at a point the test computes), exact to float
// precision with noise-free depth and within the thesis's "cm accuracy" with a Kinect's
// noise; a click with no depth is named.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <string>

#include <vistask/core/error.hpp>
#include <vistask/core/look_at.hpp>
#include <vistask/core/random.hpp>
#include <vistask/interfaces/display/click_distance.hpp>
#include <vistask/perception/cloud.hpp>
#include <vistask/robots/rgbd/rgbd_sensor.hpp>

namespace {

using namespace vistask::interfaces::display;
using vistask::robots::RgbdFrame;
using vistask::robots::RgbdScene;
using vistask::robots::SceneSolid;
using vistask::robots::Shape;

constexpr double kTable = 0.75;                 // table top height [m]
constexpr double kBoxTop = 0.85;                // the box's top face [m]
const vpTranslationVector kBox(0.1, 0.1, 0.8);  // box centre, 0.2 x 0.15 x 0.1 m

RgbdScene table_scene() {
  RgbdScene s;
  s.solids.push_back(
      SceneSolid{1, Shape::Plane, vpHomogeneousMatrix(), {12.0, 12.0, 0.0}, {90, 90, 90, 255}});
  s.solids.push_back(
      SceneSolid{2,
                 Shape::Plane,
                 vpHomogeneousMatrix(vpTranslationVector(0, 0, kTable), vpRotationMatrix()),
                 {1.2, 0.8, 0.0},
                 {160, 120, 80, 255}});
  s.solids.push_back(SceneSolid{3,
                                Shape::Box,
                                vpHomogeneousMatrix(kBox, vpRotationMatrix()),
                                {0.2, 0.15, 0.1},
                                {30, 140, 200, 255}});
  return s;
}

const vpHomogeneousMatrix kWMk = vistask::look_at({-0.9, 0.0, 1.45}, {0.0, 0.0, kTable});

struct View {
  RgbdFrame frame;
  vistask::perception::OrganisedCloud cloud;
};

View render(bool noise, std::uint64_t seed = 3) {
  vistask::robots::RgbdSensorParams p;
  p.noise.enabled = noise;
  p.seed = seed;
  vistask::robots::RgbdSensor sensor(p);
  View v;
  v.frame = sensor.render(table_scene(), kWMk);
  v.cloud =
      vistask::perception::cloud_from_depth(v.frame.depth, v.frame.colour, v.frame.intrinsics);
  return v;
}

// The integer pixel nearest to where the world point projects.
vpImagePoint pixel_of(const vpTranslationVector& p_w) {
  const vpTranslationVector p_k = kWMk.inverse() * p_w;
  const vpCameraParameters cam(525.0, 525.0, 319.5, 239.5);
  const double u = cam.get_u0() + cam.get_px() * p_k[0] / p_k[2];
  const double v = cam.get_v0() + cam.get_py() * p_k[1] / p_k[2];
  return vpImagePoint(std::round(v), std::round(u));
}

// The scene's point seen at integer pixel (u, v), in k: the ray through the pixel meets the
// box's top face if it passes within its footprint, else the table top.
vpTranslationVector truth_k(int u, int v) {
  const vpTranslationVector d_k((u - 319.5) / 525.0, (v - 239.5) / 525.0, 1.0);
  const vpTranslationVector o = kWMk.getTranslationVector();
  const vpTranslationVector d_w = kWMk.getRotationMatrix() * d_k;
  double t = (kBoxTop - o[2]) / d_w[2];
  const vpTranslationVector on_top = o + d_w * t;
  if (std::abs(on_top[0] - kBox[0]) > 0.1 || std::abs(on_top[1] - kBox[1]) > 0.075)
    t = (kTable - o[2]) / d_w[2];
  return d_k * t;  // d_k has z = 1, so t is the depth along z_k
}

vpTranslationVector truth_k(const ClickPoint& p) {
  return truth_k(p.u, p.v);
}

TEST(ClickDistance, IsTheSensorToPointDistanceOfTheScene) {
  const View view = render(false);
  for (const vpTranslationVector& p_w :
       {vpTranslationVector(-0.3, 0.25, kTable), vpTranslationVector(0.4, -0.3, kTable),
        vpTranslationVector(0.1, 0.1, kBoxTop), vpTranslationVector(0.15, 0.05, kBoxTop)}) {
    const auto d = click_distance(view.cloud, pixel_of(p_w));
    ASSERT_TRUE(d.ok());
    EXPECT_EQ(d.point.offset_px, 0.0);
    EXPECT_NEAR(d.distance_m, truth_k(d.point).frobeniusNorm(), 1e-5);
    // It is the point's distance from the sensor, to within the half pixel of rounding.
    EXPECT_NEAR(d.distance_m, (kWMk.getTranslationVector() - p_w).frobeniusNorm(), 0.005);
  }
}

TEST(ClickDistance, FromAReferencePointGivenInTheSensorFrame) {
  const View view = render(false);
  // The world origin (an arm's base, say) expressed in k.
  ClickDistanceParams params;
  params.reference_k = kWMk.inverse().getTranslationVector();
  const vpTranslationVector p_w(-0.3, 0.25, kTable);
  const auto d = click_distance(view.cloud, pixel_of(p_w), params);
  ASSERT_TRUE(d.ok());
  const vpTranslationVector truth_w = kWMk * truth_k(d.point);
  EXPECT_NEAR(d.distance_m, truth_w.frobeniusNorm(), 1e-5);
}

TEST(TwoClickDistance, IsTheDistanceBetweenTheClickedPoints) {
  const View view = render(false);
  // Across the table's near half, 0.8 m apart, and from the table to the box's top.
  const vpTranslationVector a(-0.4, -0.3, kTable), b(0.4, -0.3, kTable), c(0.1, 0.1, kBoxTop);
  const auto ab = two_click_distance(view.cloud, pixel_of(a), pixel_of(b));
  ASSERT_TRUE(ab.ok());
  EXPECT_NEAR(ab.distance_m, (truth_k(ab.first) - truth_k(ab.second)).frobeniusNorm(), 1e-5);
  EXPECT_NEAR(ab.distance_m, 0.8, 0.005);
  const auto ac = two_click_distance(view.cloud, pixel_of(a), pixel_of(c));
  ASSERT_TRUE(ac.ok());
  EXPECT_NEAR(ac.distance_m, (a - c).frobeniusNorm(), 0.005);
}

TEST(TwoClickDistance, HasCentimetreAccuracyWithKinectNoise) {
  // Rulers on the table: 50 seeded pairs of table points clear of the box, clicked at their
  // pixels, in a frame with the Kinect's depth noise and quantisation.
  const View view = render(true, 11);
  vistask::Rng rng(5);
  double worst = 0.0, sum = 0.0;
  int n = 0;
  while (n < 50) {
    const vpTranslationVector a(rng.uniform(-0.55, 0.55), rng.uniform(-0.38, 0.38), kTable);
    const vpTranslationVector b(rng.uniform(-0.55, 0.55), rng.uniform(-0.38, 0.38), kTable);
    const auto near_box = [](const vpTranslationVector& p) {
      return std::abs(p[0] - kBox[0]) < 0.25 && std::abs(p[1] - kBox[1]) < 0.2;
    };
    if (near_box(a) || near_box(b)) continue;
    const auto d = two_click_distance(view.cloud, pixel_of(a), pixel_of(b));
    ASSERT_TRUE(d.ok()) << to_string(d.status);
    const double err =
        std::abs(d.distance_m - (truth_k(d.first) - truth_k(d.second)).frobeniusNorm());
    worst = std::max(worst, err);
    sum += err;
    ++n;
  }
  EXPECT_LT(worst, 0.01);
  std::cout << "two-click distance with Kinect noise: mean error " << 1000.0 * sum / n
            << " mm, worst " << 1000.0 * worst << " mm over " << n << " pairs\n";
}

TEST(ClickDistance, AClickWithNoDepthIsNamedAndANearbyOneUsesTheNearestDepth) {
  View view = render(false);
  // A 21 x 21 px patch without depth (an IR-absorbing black object on the table).
  const vpImagePoint hole = pixel_of({-0.3, -0.2, kTable});
  const int u0 = static_cast<int>(hole.get_u()), v0 = static_cast<int>(hole.get_v());
  for (int v = v0 - 10; v <= v0 + 10; ++v)
    for (int u = u0 - 10; u <= u0 + 10; ++u)
      view.cloud.at(u, v).z = std::numeric_limits<float>::quiet_NaN();
  const auto none = click_distance(view.cloud, hole);
  EXPECT_EQ(none.point.status, ClickStatus::NoDepth);
  EXPECT_FALSE(none.ok());
  EXPECT_TRUE(std::isnan(none.distance_m));
  // Six pixels right of the centre: the patch's edge is 5 px away, within the 6 px radius.
  const auto edge = click_distance(view.cloud, vpImagePoint(v0, u0 + 6));
  ASSERT_TRUE(edge.ok());
  EXPECT_EQ(edge.point.u, u0 + 11);
  EXPECT_DOUBLE_EQ(edge.point.offset_px, 5.0);
  EXPECT_NEAR(edge.distance_m, truth_k(edge.point).frobeniusNorm(), 1e-5);

  const vpImagePoint table = pixel_of({0.4, -0.3, kTable});
  EXPECT_EQ(two_click_distance(view.cloud, hole, table).status, TwoClickStatus::FirstNoDepth);
  EXPECT_EQ(two_click_distance(view.cloud, table, hole).status, TwoClickStatus::SecondNoDepth);
  EXPECT_EQ(two_click_distance(view.cloud, vpImagePoint(-5, 10), hole).status,
            TwoClickStatus::FirstOutsideImage);
  const auto off = two_click_distance(view.cloud, table, vpImagePoint(100, 700));
  EXPECT_EQ(off.status, TwoClickStatus::SecondOutsideImage);
  EXPECT_TRUE(std::isnan(off.distance_m));
  EXPECT_STREQ(to_string(TwoClickStatus::SecondNoDepth), "second click: no depth");
  EXPECT_EQ(click_distance(view.cloud, vpImagePoint(480, 10)).point.status,
            ClickStatus::OutsideImage);
}

TEST(ClickDistance, BadParamsAreNamed) {
  const View view = render(false);
  ClickDistanceParams p;
  p.reference_k[1] = std::numeric_limits<double>::infinity();
  try {
    click_distance(view.cloud, vpImagePoint(10, 10), p);
    FAIL();
  } catch (const vistask::Error& e) {
    EXPECT_NE(std::string(e.what()).find("reference_k"), std::string::npos);
  }
  p = ClickDistanceParams{};
  p.lift.search_radius_px = -1.0;
  EXPECT_THROW(two_click_distance(view.cloud, vpImagePoint(1, 1), vpImagePoint(2, 2), p),
               vistask::Error);
}

}  // namespace
