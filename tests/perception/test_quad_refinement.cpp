#include <vistask/perception/quad_refinement.hpp>

#include <array>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include <vistask/core/error.hpp>

using namespace vistask;
using perception::QuadRefinement;

namespace {

// A dark square (grey 20) with a one-cell black border ring inside a bright margin
// (grey 230) on a mid-grey (120) image, drawn by area: each pixel is the mean of 32 x 32
// staggered samples over its footprint (32^2 distinct abscissas and ordinates, so that
// axis-aligned edges are drawn to 1/1024 px).
// The square has centre (cu, cv), side s px and is rotated by angle a.
vpImage<unsigned char> square_image(double cu, double cv, double s, double a, double noise,
                                    unsigned seed, std::array<vpImagePoint, 4>& corners) {
  vpImage<unsigned char> I(480, 640, 120);
  const double ca = std::cos(a), sa = std::sin(a), h = s / 2, cell = s / 8;
  for (int k = 0; k < 4; ++k) {
    const double x = (k == 1 || k == 2) ? h : -h, y = (k >= 2) ? -h : h;
    corners[k] = vpImagePoint(cv + sa * x + ca * y, cu + ca * x - sa * y);
  }
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, noise);
  const int N = 32;
  for (int i = 0; i < 480; ++i) {
    for (int j = 0; j < 640; ++j) {
      const double du = j - cu, dv = i - cv;
      if (std::abs(du) > 0.8 * s || std::abs(dv) > 0.8 * s) continue;
      double sum = 0;
      for (int si = 0; si < N; ++si) {
        for (int sj = 0; sj < N; ++sj) {
          const double u = du + (sj + (si + 0.5) / N) / N - 0.5,
                       v = dv + (si + (sj + 0.5) / N) / N - 0.5;
          const double x = ca * u + sa * v, y = -sa * u + ca * v;  // square frame
          const double m = std::max(std::abs(x), std::abs(y));
          double grey = 120;
          if (m < h - cell) {
            grey =
                ((static_cast<int>(std::floor(x / cell)) + static_cast<int>(std::floor(y / cell))) %
                 2)
                    ? 230
                    : 20;
          } else if (m < h) {
            grey = 20;
          } else if (m < h + cell) {
            grey = 230;
          }
          sum += grey;
        }
      }
      I[i][j] = static_cast<unsigned char>(
          std::clamp(std::round(sum / (N * N) + (noise > 0 ? g(rng) : 0.0)), 0.0, 255.0));
    }
  }
  return I;
}

double max_error(const std::array<vpImagePoint, 4>& a, const std::array<vpImagePoint, 4>& b) {
  double e = 0;
  for (int k = 0; k < 4; ++k) e = std::max(e, vpImagePoint::distance(a[k], b[k]));
  return e;
}

}  // namespace

TEST(QuadRefinement, RecoversTheCornersOfAnAreaSampledSquare) {
  // Start 0.6 px off in a random direction per corner, as a coarse detector would.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> off(-0.42, 0.42);
  for (const double angle : {0.0, 0.13, 0.61}) {
    for (const double phase : {0.0, 0.25, 0.5}) {
      std::array<vpImagePoint, 4> truth;
      const vpImage<unsigned char> I =
          square_image(320.3 + phase, 240.1 - phase, 120.7, angle, 0.0, 1, truth);
      std::array<vpImagePoint, 4> c = truth;
      for (auto& p : c) p = vpImagePoint(p.get_i() + off(rng), p.get_j() + off(rng));
      ASSERT_EQ(perception::refine_quad_corners(I, c), QuadRefinement::Refined);
      EXPECT_LT(max_error(c, truth), 0.01) << "angle " << angle << " phase " << phase;
    }
  }
}

TEST(QuadRefinement, NoiseAveragesOutAlongTheEdges) {
  std::array<vpImagePoint, 4> truth;
  const vpImage<unsigned char> I = square_image(300.6, 250.2, 100.0, 0.3, 4.0, 2, truth);
  std::array<vpImagePoint, 4> c = truth;
  for (auto& p : c) p = vpImagePoint(p.get_i() + 0.3, p.get_j() - 0.3);
  ASSERT_EQ(perception::refine_quad_corners(I, c), QuadRefinement::Refined);
  EXPECT_LT(max_error(c, truth), 0.05);
}

TEST(QuadRefinement, TooSmallOrUnusableSquaresAreLeftUnchanged) {
  std::array<vpImagePoint, 4> truth;
  const vpImage<unsigned char> small = square_image(100, 100, 24.0, 0.2, 0.0, 1, truth);
  std::array<vpImagePoint, 4> c = truth;
  EXPECT_EQ(perception::refine_quad_corners(small, c), QuadRefinement::TooSmall);
  EXPECT_EQ(max_error(c, truth), 0.0);

  // A uniform image has no edge: no profile has contrast.
  const vpImage<unsigned char> flat(480, 640, 128);
  c = {vpImagePoint(100, 100), vpImagePoint(100, 200), vpImagePoint(200, 200),
       vpImagePoint(200, 100)};
  const auto before = c;
  EXPECT_EQ(perception::refine_quad_corners(flat, c), QuadRefinement::TooFewProfiles);
  EXPECT_EQ(max_error(c, before), 0.0);

  // Corners 3 px off: the edges found are farther than max_shift_px from them.
  const vpImage<unsigned char> I = square_image(320, 240, 120.0, 0.0, 0.0, 1, truth);
  c = truth;
  for (auto& p : c) p = vpImagePoint(p.get_i() + 3.0, p.get_j() + 3.0);
  const auto shifted = c;
  perception::QuadRefinementParams p;
  p.max_shift_px = 1.0;
  EXPECT_EQ(perception::refine_quad_corners(I, c, p), QuadRefinement::Rejected);
  EXPECT_EQ(max_error(c, shifted), 0.0);

  // Corners partly outside the image: no crash, unchanged.
  c = {vpImagePoint(-50, -50), vpImagePoint(-50, 100), vpImagePoint(100, 100),
       vpImagePoint(100, -50)};
  const auto outside = c;
  EXPECT_NE(perception::refine_quad_corners(flat, c), QuadRefinement::Refined);
  EXPECT_EQ(max_error(c, outside), 0.0);
}

TEST(QuadRefinementParams, ValidateNamesTheBadValue) {
  perception::QuadRefinementParams p;
  EXPECT_NO_THROW(p.validate());
  p.end_margin = 0.6;
  EXPECT_THROW(
      {
        try {
          p.validate();
        } catch (const Error& e) {
          EXPECT_NE(std::string(e.what()).find("end_margin = 0.6"), std::string::npos);
          throw;
        }
      },
      Error);
  p = {};
  p.max_profiles = 2;
  EXPECT_THROW(p.validate(), Error);
  p = {};
  p.cells_across = std::nan("");
  EXPECT_THROW(p.validate(), Error);
}
