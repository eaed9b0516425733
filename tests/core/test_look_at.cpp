#include <vistask/core/look_at.hpp>

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <visp3/core/vpMatrix.h>

#include <vistask/core/error.hpp>

using ::testing::HasSubstr;
using vistask::look_at;

namespace {
vpTranslationVector in_camera(const vpHomogeneousMatrix& wMc, const vpTranslationVector& p_w) {
  const vpHomogeneousMatrix cMw = wMc.inverse();
  return cMw.getRotationMatrix() * p_w + cMw.getTranslationVector();
}
}  // namespace

TEST(LookAt, TargetOnTheOpticalAxisAndUpIsUp) {
  const vpTranslationVector eye(1.5, -0.8, 1.2), target(0.2, 0.1, 0.3), up(0, 0, 1);
  const vpHomogeneousMatrix wMc = look_at(eye, target, up);
  EXPECT_TRUE(wMc.isAnHomogeneousMatrix());
  EXPECT_NEAR(vpMatrix(wMc.getRotationMatrix()).det(), 1.0, 1e-12);
  const vpTranslationVector t_c = in_camera(wMc, target);
  EXPECT_NEAR(t_c[0], 0.0, 1e-12);
  EXPECT_NEAR(t_c[1], 0.0, 1e-12);
  EXPECT_NEAR(t_c[2], (target - eye).frobeniusNorm(), 1e-12);
  // A point above the target is higher in the image: smaller y_c (y down).
  const vpTranslationVector above_c = in_camera(wMc, target + vpTranslationVector(0, 0, 0.1));
  EXPECT_LT(above_c[1], 0.0);
  EXPECT_NEAR(above_c[0], 0.0, 1e-12);
}

TEST(LookAt, RejectsDegenerateInput) {
  const vpTranslationVector p(1, 2, 3);
  EXPECT_THROW(look_at(p, p), vistask::Error);
  EXPECT_THROW(look_at(vpTranslationVector(0, 0, 2), vpTranslationVector(0, 0, 0)), vistask::Error);
}

TEST(LookAt, ErrorsNameTheBadValues) {
  auto message_of = [](const vpTranslationVector& eye, const vpTranslationVector& target) {
    try {
      look_at(eye, target);
    } catch (const vistask::Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_THAT(message_of(vpTranslationVector(1, 2, 3), vpTranslationVector(1, 2, 3)),
              HasSubstr("eye (1, 2, 3) and target (1, 2, 3) coincide"));
  EXPECT_THAT(message_of(vpTranslationVector(0, 0, 2), vpTranslationVector(0, 0, 0)),
              HasSubstr("up_w (0, 0, 1) is parallel to the viewing direction (0, 0, -1)"));
}
