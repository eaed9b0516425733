#include <vistask/perception/tag_pose_choice.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include <visp3/core/vpMath.h>

#include <vistask/perception/tag_detector.hpp>

using namespace vistask::perception;

namespace {
// The two solutions of a tag at 1 m tilted by +/- 10 degrees about the camera's y axis:
// the fronto-parallel flip mirrors the tilt.
const vpHomogeneousMatrix tilt_plus(0, 0, 1, 0, vpMath::rad(10), 0);
const vpHomogeneousMatrix tilt_minus(0, 0, 1, 0, vpMath::rad(-10), 0);
}  // namespace

TEST(RotationAngle, IsTheGeodesicDistance) {
  EXPECT_NEAR(rotation_angle(tilt_plus, tilt_minus), vpMath::rad(20), 1e-12);
  EXPECT_NEAR(rotation_angle(tilt_plus, tilt_plus), 0.0, 1e-7);
  const vpHomogeneousMatrix flip(0, 0, 0, M_PI, 0, 0);
  EXPECT_NEAR(rotation_angle(vpHomogeneousMatrix(), flip), M_PI, 1e-7);
  const vpHomogeneousMatrix a(0.1, -0.2, 0.3, 0.4, -1.0, 2.0), b(1, 2, 3, -0.3, 0.2, 0.1);
  EXPECT_NEAR(rotation_angle(a, b), rotation_angle(b, a), 1e-12);
  // Translation does not matter.
  EXPECT_NEAR(
      rotation_angle(a, vpHomogeneousMatrix(vpTranslationVector(5, 5, 5), a.getRotationMatrix())),
      0.0, 1e-7);
}

TEST(ChooseTagPose, SingleSolutionIsKept) {
  const PoseChoice c = choose_tag_pose({tilt_plus, 1e-6}, std::nullopt, tilt_minus, 4.0);
  EXPECT_EQ(c.cMt, tilt_plus);
  EXPECT_FALSE(c.ambiguous);
  EXPECT_FALSE(c.alternative.has_value());
}

TEST(ChooseTagPose, IdenticalSecondSolutionIsNotAnAmbiguity) {
  // ViSP's orthogonal iteration returns the first solution twice when there is only one.
  const PoseChoice c =
      choose_tag_pose({tilt_plus, 1e-6}, PoseCandidate{tilt_plus, 1e-6}, tilt_minus, 4.0);
  EXPECT_EQ(c.cMt, tilt_plus);
  EXPECT_FALSE(c.ambiguous);
  EXPECT_FALSE(c.alternative.has_value());
}

TEST(ChooseTagPose, ClearWinnerIgnoresThePreviousPose) {
  // Residuals 100x apart with flip_ratio 4: not ambiguous, the better fit wins even though
  // the worse one is the previous pose.
  const PoseChoice c =
      choose_tag_pose({tilt_plus, 1e-8}, PoseCandidate{tilt_minus, 1e-6}, tilt_minus, 4.0);
  EXPECT_EQ(c.cMt, tilt_plus);
  EXPECT_FALSE(c.ambiguous);
  ASSERT_TRUE(c.alternative.has_value());
  EXPECT_EQ(c.alternative->cMt, tilt_minus);
  // The same when the better fit is given second.
  const PoseChoice d =
      choose_tag_pose({tilt_minus, 1e-6}, PoseCandidate{tilt_plus, 1e-8}, tilt_minus, 4.0);
  EXPECT_EQ(d.cMt, tilt_plus);
  EXPECT_EQ(d.residual, 1e-8);
  EXPECT_FALSE(d.ambiguous);
}

TEST(ChooseTagPose, AmbiguousPairFollowsThePreviousPose) {
  // Residuals within a factor 2 < flip_ratio: the previous pose decides, whichever order
  // and whichever has the lower residual.
  const vpHomogeneousMatrix near_minus(0, 0, 1.1, 0.01, vpMath::rad(-8), 0.02);
  const vpHomogeneousMatrix near_plus(0, 0, 0.9, -0.01, vpMath::rad(12), 0.0);
  for (const bool swap : {false, true}) {
    const PoseCandidate a{tilt_plus, 1e-8}, b{tilt_minus, 2e-8};
    const PoseCandidate& first = swap ? b : a;
    const PoseCandidate& second = swap ? a : b;
    const PoseChoice m = choose_tag_pose(first, second, near_minus, 4.0);
    EXPECT_TRUE(m.ambiguous);
    EXPECT_EQ(m.cMt, tilt_minus);
    EXPECT_EQ(m.residual, 2e-8);
    ASSERT_TRUE(m.alternative.has_value());
    EXPECT_EQ(m.alternative->cMt, tilt_plus);
    const PoseChoice p = choose_tag_pose(first, second, near_plus, 4.0);
    EXPECT_TRUE(p.ambiguous);
    EXPECT_EQ(p.cMt, tilt_plus);
  }
}

TEST(ChooseTagPose, AmbiguousPairWithoutPreviousPoseTakesTheLowerResidual) {
  const PoseChoice c =
      choose_tag_pose({tilt_plus, 2e-8}, PoseCandidate{tilt_minus, 1e-8}, std::nullopt, 4.0);
  EXPECT_TRUE(c.ambiguous);
  EXPECT_EQ(c.cMt, tilt_minus);
}

TEST(ChooseTagPose, FlipRatioIsTheThreshold) {
  const PoseCandidate a{tilt_plus, 1e-8}, b{tilt_minus, 3e-8};
  EXPECT_TRUE(choose_tag_pose(a, b, std::nullopt, 3.0).ambiguous);
  EXPECT_FALSE(choose_tag_pose(a, b, std::nullopt, 2.9).ambiguous);
  EXPECT_FALSE(choose_tag_pose(a, b, std::nullopt, 1.0).ambiguous);
  // Two exact fits are ambiguous at any ratio.
  EXPECT_TRUE(choose_tag_pose({tilt_plus, 0.0}, PoseCandidate{tilt_minus, 0.0}, std::nullopt, 1.0)
                  .ambiguous);
}

TEST(ChooseTagPose, NonFiniteResidualLoses) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const PoseChoice c =
      choose_tag_pose({tilt_plus, nan}, PoseCandidate{tilt_minus, 1e-8}, tilt_plus, 4.0);
  EXPECT_FALSE(c.ambiguous);
  EXPECT_EQ(c.cMt, tilt_minus);
  const PoseChoice d =
      choose_tag_pose({tilt_plus, 1e-8}, PoseCandidate{tilt_minus, nan}, tilt_minus, 4.0);
  EXPECT_FALSE(d.ambiguous);
  EXPECT_EQ(d.cMt, tilt_plus);
}

// ---- planar_tag_poses: vistask's pose of a square from its corners ----------------------

namespace {

// The corners (vistask's pixel convention, tag_detector.hpp's order) of a tag of side s
// at cMt, with Gaussian noise of sigma px.
std::array<vpImagePoint, 4> project(const vpHomogeneousMatrix& cMt, double s,
                                    const vpCameraParameters& cam, std::mt19937& rng,
                                    double sigma) {
  std::normal_distribution<double> noise(0.0, sigma);
  const double h = s / 2, xy[4][2] = {{-h, -h}, {h, -h}, {h, h}, {-h, h}};
  std::array<vpImagePoint, 4> out;
  for (int i = 0; i < 4; ++i) {
    vpColVector P(4);
    P[0] = xy[i][0];
    P[1] = xy[i][1];
    P[2] = 0.0;
    P[3] = 1.0;
    const vpColVector c = cMt * P;
    const double u = cam.get_u0() + cam.get_px() * c[0] / c[2];
    const double v = cam.get_v0() + cam.get_py() * c[1] / c[2];
    out[i].set_uv(u + (sigma > 0 ? noise(rng) : 0.0), v + (sigma > 0 ? noise(rng) : 0.0));
  }
  return out;
}

double translation_distance(const vpHomogeneousMatrix& a, const vpHomogeneousMatrix& b) {
  return std::hypot(a[0][3] - b[0][3], a[1][3] - b[1][3], a[2][3] - b[2][3]);
}

}  // namespace

TEST(PlanarTagPoses, ExactCornersGiveThePoseBack) {
  const vpCameraParameters cam(600.0, 610.0, 320.0, 240.0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-vpMath::rad(55), vpMath::rad(55));
  std::uniform_real_distribution<double> lateral(-0.1, 0.1), depth(0.25, 1.5);
  for (int trial = 0; trial < 300; ++trial) {
    const vpHomogeneousMatrix cMt(lateral(rng), lateral(rng), depth(rng), M_PI + angle(rng),
                                  angle(rng), 3.0 * angle(rng));
    const auto corners = project(cMt, 0.08, cam, rng, 0.0);
    PoseCandidate first, second;
    const int n = planar_tag_poses(corners, cam, 0.08, first, second);
    ASSERT_GE(n, 1) << trial;
    EXPECT_LT(rotation_angle(first.cMt, cMt), 1e-7) << trial;
    EXPECT_LT(translation_distance(first.cMt, cMt), 1e-8) << trial;
    EXPECT_LT(first.residual, 1e-18) << trial;
    // The pose is a rigid transformation to the precision of doubles.
    const vpRotationMatrix R = first.cMt.getRotationMatrix();
    EXPECT_LT((vpMatrix(R * R.t()) - vpMatrix(vpRotationMatrix())).frobeniusNorm(), 1e-12) << trial;
    if (n == 2) {
      EXPECT_GT(rotation_angle(first.cMt, second.cMt), 1e-3) << trial;
    }
  }
}

TEST(PlanarTagPoses, ReachesTheMinimumOfViSPsVirtualVisualServoing) {
  // Noisy corners: our solutions and ViSP's VVS started from the true pose minimise the
  // same reprojection error, so VVS lands on one of ours; the second, when there is one,
  // is a local minimum too (VVS started from it stays there).
  const vpCameraParameters cam(600.0, 600.0, 320.0, 240.0);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> angle(-vpMath::rad(50), vpMath::rad(50));
  std::uniform_real_distribution<double> lateral(-0.1, 0.1), depth(0.3, 2.0);
  int seconds = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const vpHomogeneousMatrix cMt(lateral(rng), lateral(rng), depth(rng), M_PI + angle(rng),
                                  angle(rng), 3.0 * angle(rng));
    const auto corners = project(cMt, 0.1, cam, rng, 0.3);
    PoseCandidate first, second;
    const int n = planar_tag_poses(corners, cam, 0.1, first, second);
    ASSERT_GE(n, 1) << trial;
    const PoseCandidate* best = &first;
    if (n == 2 && second.residual < first.residual) best = &second;
    const auto visp = tag_pose_from_corners(corners, cam, 0.1, cMt);
    ASSERT_TRUE(visp) << trial;
    // VVS from the truth finds the global minimum or a local one: it is one of ours.
    const PoseCandidate& same = rotation_angle(visp->cMt, first.cMt) <
                                        (n == 2 ? rotation_angle(visp->cMt, second.cMt) : INFINITY)
                                    ? first
                                    : second;
    // VVS stops on its own criterion, a little short of the minimum: ours is as low or
    // lower, and VVS started from ours does not lower it.
    EXPECT_LT(rotation_angle(same.cMt, visp->cMt), 1e-4) << trial;
    EXPECT_LT(translation_distance(same.cMt, visp->cMt), 2e-5) << trial;
    EXPECT_LE(same.residual, visp->residual * (1 + 1e-9)) << trial;
    EXPECT_LE(best->residual, visp->residual * (1 + 1e-9)) << trial;
    const auto polish = tag_pose_from_corners(corners, cam, 0.1, same.cMt);
    ASSERT_TRUE(polish) << trial;
    EXPECT_GE(polish->residual, same.residual * (1 - 1e-9)) << trial;
    if (n == 2) {
      ++seconds;
      const auto stay = tag_pose_from_corners(corners, cam, 0.1, second.cMt);
      ASSERT_TRUE(stay) << trial;
      EXPECT_LT(rotation_angle(stay->cMt, second.cMt), 1e-5) << trial;
    }
  }
  EXPECT_GT(seconds, 0);  // the mirrored solution is found at least sometimes
}

TEST(PlanarTagPoses, DegenerateInputGivesNoSolution) {
  const vpCameraParameters cam(600.0, 600.0, 320.0, 240.0);
  PoseCandidate first, second;
  std::array<vpImagePoint, 4> same;
  for (auto& c : same) c.set_uv(100.0, 100.0);
  EXPECT_EQ(planar_tag_poses(same, cam, 0.1, first, second), 0);
  std::array<vpImagePoint, 4> nan = same;
  nan[2].set_uv(std::nan(""), 1.0);
  EXPECT_EQ(planar_tag_poses(nan, cam, 0.1, first, second), 0);
  std::array<vpImagePoint, 4> square;
  square[0].set_uv(100, 200);
  square[1].set_uv(200, 200);
  square[2].set_uv(200, 100);
  square[3].set_uv(100, 100);
  EXPECT_EQ(planar_tag_poses(square, cam, 0.0, first, second), 0);
  EXPECT_EQ(planar_tag_poses(square, cam, -0.1, first, second), 0);
  EXPECT_GE(planar_tag_poses(square, cam, 0.1, first, second), 1);
}
