#include <vistask/config/pose_file.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <visp3/core/vpMath.h>
#include <visp3/core/vpPoseVector.h>

#include "config_test_helpers.hpp"

using ::testing::HasSubstr;
using vistask::config::read_pose_file;
using vistask::config::write_pose_file;
using vistask::config::testing::data;
using vistask::config::testing::error_of;

// Written by vpPoseVector::saveYAML and read back: the pose to the 6 significant digits that
// ViSP writes, and the file is the one ViSP's own loadYAML reads.
TEST(PoseFile, RoundTripThroughViSPsFormat) {
  const std::string path = ::testing::TempDir() + "vistask_pose_file_eMc.yaml";
  const vpHomogeneousMatrix eMc(0.04, -0.03, 0.07, vpMath::rad(4.0), vpMath::rad(-6.0),
                                vpMath::rad(92.0));
  write_pose_file(path, eMc, "# eMc: t [m], theta-u [rad]");
  const vpPoseVector expected(eMc), back(read_pose_file(path));
  vpPoseVector visp;
  ASSERT_TRUE(vpPoseVector::loadYAML(path, visp));
  for (unsigned i = 0; i < 6; ++i) {
    EXPECT_NEAR(back[i], expected[i], 1e-5 * std::max(1.0, std::abs(expected[i])));
    EXPECT_NEAR(back[i], visp[i], 1e-12);
  }
  std::ifstream f(path);
  std::stringstream text;
  text << f.rdbuf();
  EXPECT_THAT(text.str(), HasSubstr("# eMc: t [m], theta-u [rad]\nrows: 6\ncols: 1\ndata:"));
  std::remove(path.c_str());
}

TEST(PoseFile, NotANumberNamesTheLine) {
  const std::string path = data("pose_not_a_number.yaml");
  EXPECT_THAT(error_of([&] { read_pose_file(path); }),
              HasSubstr(path + ":6: key 'data[2][0]': 'zero' is not a number"));
}

TEST(PoseFile, UnwritablePath) {
  EXPECT_THAT(error_of([] { write_pose_file("/nonexistent/eMc.yaml", vpHomogeneousMatrix()); }),
              HasSubstr("cannot write '/nonexistent/eMc.yaml'"));
}
