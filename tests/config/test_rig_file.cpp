#include <vistask/config/rig_file.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "config_test_helpers.hpp"

using ::testing::HasSubstr;
using vistask::config::read_rig_file;
using vistask::config::testing::data;
using vistask::config::testing::error_of;

TEST(RigFile, ReadsEachCamera) {
  const vistask::robots::CameraRig rig = read_rig_file(data("rig.yaml"));
  ASSERT_EQ(rig.size(), 2u);
  const vistask::robots::Camera& left = rig.camera(0);
  EXPECT_EQ(left.name, "left");
  EXPECT_EQ(left.mount, vistask::robots::Mount::EyeToHand);
  EXPECT_EQ(left.intrinsics.get_py(), 810.0);
  EXPECT_EQ(left.width, 640u);  // the default
  // The pose: t [m] and theta-u [rad], as vpPoseVector.
  const vpHomogeneousMatrix expected(0.6, -0.2, 0.9, 3.0, 0.0, 0.0);
  for (unsigned i = 0; i < 4; ++i)
    for (unsigned j = 0; j < 4; ++j) EXPECT_DOUBLE_EQ(left.pose[i][j], expected[i][j]);
  const vistask::robots::Camera& wrist = rig.camera(1);
  EXPECT_EQ(wrist.mount, vistask::robots::Mount::EyeInHand);
  EXPECT_EQ(wrist.width, 1280u);
  EXPECT_EQ(wrist.height, 960u);
  EXPECT_DOUBLE_EQ(wrist.pose[2][3], 0.05);
}

TEST(RigFile, BadMountNamesTheKey) {
  const std::string path = data("rig_bad_mount.yaml");
  EXPECT_THAT(error_of([&] { read_rig_file(path); }),
              HasSubstr(path + ":4: key 'cameras[0].mount': 'on_the_wall' is not eye_to_hand or "
                               "eye_in_hand"));
}
