#include <vistask/core/error.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

using ::testing::HasSubstr;

TEST(Error, IsARuntimeErrorWithItsMessage) {
  try {
    throw vistask::Error("Params: gain = -1 is not positive");
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("gain = -1"));
  }
}

TEST(FormatValue, ShowsSmallValuesAndIntegersAsTheyAre) {
  EXPECT_EQ(vistask::format_value(1e-9), "1e-09");
  EXPECT_EQ(vistask::format_value(2.0), "2");
  EXPECT_EQ(vistask::format_value(-0.01), "-0.01");
  EXPECT_EQ(vistask::format_value(0.5235987756), "0.523599");
}
