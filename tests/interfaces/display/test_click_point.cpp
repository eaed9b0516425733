// A click lifted through registered depth: the clicked pixel's point when it has depth,
// else the nearest pixel with depth within the radius, else a status.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <vistask/core/error.hpp>
#include <vistask/interfaces/display/click_point.hpp>

namespace {

using vistask::interfaces::display::ClickLiftParams;
using vistask::interfaces::display::ClickStatus;
using vistask::interfaces::display::lift_click;

// A fronto-parallel wall 1.2 m away seen by a 64 x 48 sensor.
vistask::perception::OrganisedCloud wall() {
  const vpCameraParameters cam(60.0, 60.0, 31.5, 23.5);
  vpImage<float> depth(48, 64, 1.2f);
  vpImage<vpRGBa> colour(48, 64, vpRGBa(100, 100, 100, 255));
  return vistask::perception::cloud_from_depth(depth, colour, cam);
}

void punch_hole(vistask::perception::OrganisedCloud& cloud, int u0, int v0, int half) {
  for (int v = v0 - half; v <= v0 + half; ++v)
    for (int u = u0 - half; u <= u0 + half; ++u)
      cloud.at(u, v).z = std::numeric_limits<float>::quiet_NaN();
}

TEST(LiftClick, AClickOnDepthIsTheBackProjectedPoint) {
  const auto cloud = wall();
  const auto p = lift_click(cloud, vpImagePoint(30.2, 41.8));  // (i = v, j = u)
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p.u, 42);
  EXPECT_EQ(p.v, 30);
  EXPECT_EQ(p.offset_px, 0.0);
  // (u - cu) / px * z, (v - cv) / py * z, z.
  EXPECT_NEAR(p.p_k[0], (42 - 31.5) / 60.0 * 1.2, 1e-6);
  EXPECT_NEAR(p.p_k[1], (30 - 23.5) / 60.0 * 1.2, 1e-6);
  EXPECT_NEAR(p.p_k[2], 1.2, 1e-6);
}

TEST(LiftClick, AClickInAHoleTakesTheNearestPixelWithDepthWithinTheRadius) {
  auto cloud = wall();
  punch_hole(cloud, 20, 20, 2);  // pixels 18..22 have no depth
  const auto p = lift_click(cloud, vpImagePoint(20, 21));
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p.u, 23);  // two columns to the right: the nearest pixel with depth
  EXPECT_EQ(p.v, 20);
  EXPECT_DOUBLE_EQ(p.offset_px, 2.0);
}

TEST(LiftClick, AHoleWiderThanTheRadiusGivesNoDepthAndNoPoint) {
  auto cloud = wall();
  punch_hole(cloud, 20, 20, 8);
  const auto p = lift_click(cloud, vpImagePoint(20, 20), ClickLiftParams{6.0});
  EXPECT_EQ(p.status, ClickStatus::NoDepth);
  EXPECT_FALSE(p.ok());
  // With a radius that reaches the hole's edge the same click finds depth.
  EXPECT_TRUE(lift_click(cloud, vpImagePoint(20, 20), ClickLiftParams{9.0}).ok());
}

TEST(LiftClick, AClickOffTheImageIsReportedAsSuch) {
  const auto cloud = wall();
  EXPECT_EQ(lift_click(cloud, vpImagePoint(-3, 10)).status, ClickStatus::OutsideImage);
  EXPECT_EQ(lift_click(cloud, vpImagePoint(10, 63.6)).status, ClickStatus::OutsideImage);
  EXPECT_TRUE(lift_click(cloud, vpImagePoint(47.4, 63.4)).ok());  // the last pixel
  EXPECT_STREQ(to_string(ClickStatus::OutsideImage), "outside image");
}

TEST(LiftClick, BadInputIsNamed) {
  const auto cloud = wall();
  try {
    lift_click(cloud, vpImagePoint(10, 10), ClickLiftParams{-1.0});
    FAIL();
  } catch (const vistask::Error& e) {
    EXPECT_NE(std::string(e.what()).find("search_radius_px"), std::string::npos);
  }
  EXPECT_THROW(lift_click(cloud, vpImagePoint(std::nan(""), 10)), vistask::Error);
  vistask::perception::OrganisedCloud flat;
  flat.width = 10;
  flat.height = 1;
  flat.points.resize(10);
  EXPECT_THROW(lift_click(flat, vpImagePoint(0, 0)), vistask::Error);
}

}  // namespace
