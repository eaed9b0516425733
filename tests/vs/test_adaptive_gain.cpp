#include <vistask/vs/adaptive_gain.hpp>

#include <gtest/gtest.h>
#include <visp3/vs/vpAdaptiveGain.h>

#include <vistask/core/error.hpp>

using vistask::vs::AdaptiveGain;

TEST(AdaptiveGain, MatchesVpAdaptiveGain) {
  const AdaptiveGain g{4.0, 0.4, 30.0};
  const vpAdaptiveGain ref(4.0, 0.4, 30.0);
  for (double x : {0.0, 1e-3, 0.01, 0.1, 0.5, 1.0, 10.0, 1e3})
    EXPECT_NEAR(g.value(x), ref.value_const(x), 1e-12) << "x = " << x;
  EXPECT_DOUBLE_EQ(g.value(0.0), 4.0);
}

TEST(AdaptiveGain, EqualGainsAreConstant) {
  const AdaptiveGain g{0.7, 0.7, 5.0};
  EXPECT_DOUBLE_EQ(g.value(0.0), 0.7);
  EXPECT_DOUBLE_EQ(g.value(100.0), 0.7);
}

TEST(AdaptiveGain, ValidateNamesBadValue) {
  AdaptiveGain g{0.1, 0.4, 1.0};
  try {
    g.validate();
    FAIL() << "no throw";
  } catch (const vistask::Error& e) {
    EXPECT_NE(std::string(e.what()).find("gain_at_zero = 0.1"), std::string::npos) << e.what();
  }
  g = {1.0, -1.0, 1.0};
  EXPECT_THROW(g.validate(), vistask::Error);
  g = {1.0, 0.5, -2.0};
  EXPECT_THROW(g.validate(), vistask::Error);
}
