#include <vistask/config/scene_file.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "config_test_helpers.hpp"

using ::testing::HasSubstr;
using vistask::config::read_hexagon_scene_file;
using vistask::config::testing::data;
using vistask::config::testing::error_of;

namespace {

void expect_same(const vpHomogeneousMatrix& a, const vpHomogeneousMatrix& b) {
  for (unsigned i = 0; i < 4; ++i)
    for (unsigned j = 0; j < 4; ++j) EXPECT_EQ(a[i][j], b[i][j]) << i << ", " << j;
}

}  // namespace

// examples/scenes/hexagon.yaml is 01_hexagon_grasp's built-in scene and task on the WAM,
// value for value (the run itself is compared in tests/examples).
TEST(SceneFile, HexagonYamlIsTheBuiltInScene) {
  const auto file = read_hexagon_scene_file(std::string(VISTASK_SCENES_DIR) + "/hexagon.yaml");
  const vistask::robots::HexagonScene built_in = vistask::robots::make_hexagon_scene("wam");
  EXPECT_EQ(file.arm, "wam");
  EXPECT_EQ(file.scene.arm->name(), built_in.arm->name());
  ASSERT_EQ(file.scene.q_goal.size(), built_in.q_goal.size());
  for (unsigned i = 0; i < built_in.q_goal.size(); ++i) {
    EXPECT_EQ(file.scene.q_goal[i], built_in.q_goal[i]);
    EXPECT_EQ(file.scene.q_pregrasp[i], built_in.q_pregrasp[i]);
  }
  expect_same(file.scene.wMe_goal, built_in.wMe_goal);
  ASSERT_EQ(file.scene.rig.size(), 2u);
  for (std::size_t c = 0; c < 2; ++c) {
    EXPECT_EQ(file.scene.rig.camera(c).name, built_in.rig.camera(c).name);
    expect_same(file.scene.rig.camera(c).pose, built_in.rig.camera(c).pose);
  }
  ASSERT_EQ(file.scene.markers.size(), built_in.markers.size());
  for (std::size_t k = 0; k < built_in.markers.size(); ++k) {
    EXPECT_EQ(file.scene.markers[k].name, built_in.markers[k].name);
    for (unsigned i = 0; i < 3; ++i)
      EXPECT_EQ(file.scene.markers[k].position[i], built_in.markers[k].position[i]);
  }
  ASSERT_EQ(file.sequence.size(), 2u);
  EXPECT_EQ(file.sequence[0].name, "approach");
  EXPECT_TRUE(file.sequence[0].task == built_in.approach_task());
  EXPECT_EQ(file.sequence[0].tolerance_px, 2.0);
  EXPECT_EQ(file.sequence[0].max_iterations, 300u);
  EXPECT_EQ(file.sequence[1].name, "grasp");
  EXPECT_TRUE(file.sequence[1].task == built_in.grasp_task());
  EXPECT_EQ(file.sequence[1].tolerance_px, 0.25);
}

// Each malformed file: its name, the line and the key, and what is wrong.
TEST(SceneFile, UnknownKey) {
  const std::string path = data("unknown_key.yaml");
  const std::string e = error_of([&] { read_hexagon_scene_file(path); });
  EXPECT_THAT(e, HasSubstr(path + ":5: key 'scene.apothm': unknown key"));
  EXPECT_THAT(e, HasSubstr("apothem"));  // the known keys are listed
}

TEST(SceneFile, WrongType) {
  const std::string path = data("wrong_type.yaml");
  EXPECT_THAT(error_of([&] { read_hexagon_scene_file(path); }),
              HasSubstr(path + ":7: key 'stages[0].tolerance_px': 'small' is not a number"));
}

TEST(SceneFile, MissingKey) {
  const std::string path = data("missing_key.yaml");
  EXPECT_THAT(error_of([&] { read_hexagon_scene_file(path); }),
              HasSubstr(path + ":3: key 'scene.grasp_w' is missing"));
}

TEST(SceneFile, BadValue) {
  const std::string path = data("bad_value.yaml");
  EXPECT_THAT(error_of([&] { read_hexagon_scene_file(path); }),
              HasSubstr(path + ":5: key 'scene.apothem': -0.025 must be positive"));
}

TEST(SceneFile, UnknownFeature) {
  const std::string path = data("unknown_feature.yaml");
  EXPECT_THAT(
      error_of([&] { read_hexagon_scene_file(path); }),
      HasSubstr(path + ":10: key 'stages[0].task[1].point_to_line[2]': 'h9' is not one of the "
                       "features (p1, p2"));
}

TEST(SceneFile, NotYaml) {
  const std::string path = data("not_yaml.yaml");
  const std::string e = error_of([&] { read_hexagon_scene_file(path); });
  EXPECT_THAT(e, HasSubstr(path + ":"));
  EXPECT_THAT(e, HasSubstr(": not YAML: "));
}

TEST(SceneFile, MissingFile) {
  EXPECT_THAT(error_of([] { read_hexagon_scene_file("/nonexistent/scene.yaml"); }),
              HasSubstr("'/nonexistent/scene.yaml': cannot open the file"));
}

// A scene whose grasp is out of the arm's reach names the scene key.
TEST(SceneFile, UnreachableGraspNamesTheScene) {
  const std::string path = ::testing::TempDir() + "vistask_unreachable_scene.yaml";
  {
    std::ofstream f(path);
    f << "arm: jaco\nscene:\n  grasp_w: [3.0, 0.0, 0.45]\n  approach_w: [1.0, 0.0, -0.7]\n"
         "stages:\n  - {name: grasp, tolerance_px: 0.25, task: [{point_to_point: [p1, p5]}]}\n";
  }
  EXPECT_THAT(error_of([&] { read_hexagon_scene_file(path); }),
              HasSubstr(path + ":3: key 'scene': make_hexagon_scene: "));
  std::remove(path.c_str());
}
