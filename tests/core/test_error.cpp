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
