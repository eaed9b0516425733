#include <vistask/robots/cameras/pixel_noise.hpp>

#include <cmath>

#include <gtest/gtest.h>

#include <vistask/core/error.hpp>

using namespace vistask::robots;

TEST(PixelNoise, SameSeedSameSequence) {
  NoiseSource a(PixelNoise{1.5, 77}), b(PixelNoise{1.5, 77}), c(PixelNoise{1.5, 78});
  bool differs = false;
  for (int k = 0; k < 100; ++k) {
    const double x = a.draw_px();
    EXPECT_EQ(x, b.draw_px());
    differs = differs || x != c.draw_px();
  }
  EXPECT_TRUE(differs);
}

TEST(PixelNoise, HasTheRequestedStandardDeviation) {
  const double sigma = 2.0;
  NoiseSource noise(PixelNoise{sigma, 3});
  const int n = 40000;
  double sum = 0, sum2 = 0;
  for (int k = 0; k < n; ++k) {
    const double x = noise.draw_px();
    sum += x;
    sum2 += x * x;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 5 * sigma / std::sqrt(n));
  EXPECT_NEAR(sd, sigma, 0.03 * sigma);
}

TEST(PixelNoise, ZeroSigmaIsExact) {
  NoiseSource noise(PixelNoise{});
  const vpImagePoint p(10.25, 20.5);
  EXPECT_EQ(noise.perturb(p), p);
}

TEST(PixelNoise, RejectsNegativeSigma) {
  EXPECT_THROW(NoiseSource(PixelNoise{-1.0, 1}), vistask::Error);
}
