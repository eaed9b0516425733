#include <vistask/tasks/image_line.hpp>

#include <cmath>

#include <gtest/gtest.h>

#include <vistask/core/error.hpp>

using vistask::tasks::ImageLine;

namespace {
vpImagePoint uv(double u, double v) {
  return vpImagePoint(v, u);
}
}  // namespace

TEST(ImageLine, DistanceIsSignedPixelDistance) {
  // Horizontal line v = 10 oriented towards +u: normal (0, -1), so d(u, v) = 10 - v.
  const ImageLine l = ImageLine::through_or_throw(uv(0, 10), uv(100, 10));
  EXPECT_NEAR(std::hypot(l.a(), l.b()), 1.0, 1e-15);
  EXPECT_NEAR(l.signed_distance(uv(50, 10)), 0.0, 1e-12);
  EXPECT_NEAR(l.signed_distance(uv(50, 13)), -3.0, 1e-12);
  EXPECT_NEAR(l.signed_distance(uv(50, 13)), -l.signed_distance(uv(50, 7)), 1e-12);
}

TEST(ImageLine, HandComputedDiagonal) {
  // Line through (0,0) and (3,4): normal (4,-3)/5 up to orientation. The point (4,-3) is at
  // distance 5 from it, the point (6, 8) on it.
  const ImageLine l = ImageLine::through_or_throw(uv(0, 0), uv(3, 4));
  EXPECT_NEAR(l.a(), 0.8, 1e-15);
  EXPECT_NEAR(l.b(), -0.6, 1e-15);
  EXPECT_NEAR(l.c(), 0.0, 1e-15);
  EXPECT_NEAR(l.signed_distance(uv(4, -3)), 5.0, 1e-12);
  EXPECT_NEAR(l.signed_distance(uv(6, 8)), 0.0, 1e-12);
  EXPECT_NEAR(l.du(), 0.6, 1e-15);
  EXPECT_NEAR(l.dv(), 0.8, 1e-15);
}

TEST(ImageLine, HomogeneousCrossProductAgrees) {
  // l ~ p x q in homogeneous coordinates, for arbitrary points.
  const double p[3] = {12.5, -3.0, 1.0}, q[3] = {-7.0, 40.25, 1.0};
  const double cross[3] = {p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2],
                           p[0] * q[1] - p[1] * q[0]};
  const ImageLine l = ImageLine::through_or_throw(uv(p[0], p[1]), uv(q[0], q[1]));
  const double s = l.a() / cross[0];
  EXPECT_NEAR(l.b(), s * cross[1], 1e-12);
  EXPECT_NEAR(l.c(), s * cross[2], 1e-12);
}

TEST(ImageLine, CoincidentPointsAreRejected) {
  EXPECT_FALSE(ImageLine::through(uv(5, 5), uv(5, 5)).has_value());
  EXPECT_FALSE(ImageLine::through(uv(5, 5), uv(NAN, 5)).has_value());
  try {
    ImageLine::through_or_throw(uv(5, 7), uv(5, 7));
    FAIL() << "expected vistask::Error";
  } catch (const vistask::Error& e) {
    EXPECT_NE(std::string(e.what()).find("u=5, v=7"), std::string::npos) << e.what();
  }
}
