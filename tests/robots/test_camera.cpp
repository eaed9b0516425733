#include <vistask/robots/cameras/camera.hpp>
#include <vistask/robots/cameras/marker.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vistask/core/error.hpp>

#include "kinematics_check.hpp"

using namespace vistask::robots;
using ::testing::HasSubstr;
using vistask::robots::testing::max_abs_diff;

namespace {
std::string message_of(const Camera& c) {
  try {
    c.validate();
  } catch (const vistask::Error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Camera, PoseInWorldFollowsTheMount) {
  const vpHomogeneousMatrix wMe(0.3, 0.1, 0.8, 0.2, -0.4, 1.0);
  Camera fixed;
  fixed.pose = vpHomogeneousMatrix(1, 2, 3, 0.1, 0.2, 0.3);
  EXPECT_LT(max_abs_diff(fixed.wMc(wMe), fixed.pose), 1e-15);
  Camera hand = fixed;
  hand.mount = Mount::EyeInHand;
  EXPECT_LT(max_abs_diff(hand.wMc(wMe), wMe * hand.pose), 1e-15);
}

TEST(Camera, ValidateNamesTheBadValue) {
  Camera c;
  c.name = "left";
  EXPECT_EQ(message_of(c), "");
  Camera no_size = c;
  no_size.width = 0;
  EXPECT_THAT(message_of(no_size), HasSubstr("left"));
  EXPECT_THAT(message_of(no_size), HasSubstr("image size"));
  Camera bad_focal = c;
  bad_focal.intrinsics = vpCameraParameters(-600, 600, 320, 240);
  EXPECT_THAT(message_of(bad_focal), HasSubstr("px"));
  Camera distorted = c;
  distorted.intrinsics = vpCameraParameters(600, 600, 320, 240, 0.1, -0.1);
  EXPECT_THAT(message_of(distorted), HasSubstr("distortion"));
  Camera unnamed = c;
  unnamed.name.clear();
  EXPECT_THAT(message_of(unnamed), HasSubstr("empty name"));
}

TEST(Marker, PositionInWorldFollowsTheAttachment) {
  const vpHomogeneousMatrix wMe(0.3, 0.1, 0.8, 0.2, -0.4, 1.0);
  Marker tip{"tip", Attachment::EndEffector, vpTranslationVector(0, 0, 0.1)};
  const vpTranslationVector p = tip.position_w(wMe);
  const vpHomogeneousMatrix expected = wMe * vpHomogeneousMatrix(0, 0, 0.1, 0, 0, 0);
  for (unsigned r = 0; r < 3; ++r) EXPECT_NEAR(p[r], expected[r][3], 1e-15);
  Marker goal{"goal", Attachment::World, vpTranslationVector(1, 2, 3)};
  EXPECT_DOUBLE_EQ(goal.position_w(wMe)[1], 2.0);
  EXPECT_EQ(feature_names({tip, goal}), (std::vector<std::string>{"tip", "goal"}));
  EXPECT_THROW(Marker{}.validate(), vistask::Error);
}
