#include <vistask/core/rotation.hpp>

#include <gtest/gtest.h>

#include <visp3/core/vpMatrix.h>

TEST(RotationFromAxes, ColumnsAreTheAxes) {
  const vpRotationMatrix R0(vpThetaUVector(0.3, -0.5, 1.1));
  const vpTranslationVector x(R0[0][0], R0[1][0], R0[2][0]), y(R0[0][1], R0[1][1], R0[2][1]),
      z(R0[0][2], R0[1][2], R0[2][2]);
  const vpRotationMatrix R = vistask::rotation_from_axes(x, y, z);
  for (unsigned r = 0; r < 3; ++r)
    for (unsigned c = 0; c < 3; ++c) EXPECT_EQ(R[r][c], R0[r][c]);
  // It maps b's axes to their coordinates in a.
  const vpTranslationVector ez(0, 0, 1);
  const vpTranslationVector z_a = R * ez;
  for (unsigned r = 0; r < 3; ++r) EXPECT_NEAR(z_a[r], z[r], 1e-15);
  EXPECT_NEAR(vpMatrix(R).det(), 1.0, 1e-12);
}
