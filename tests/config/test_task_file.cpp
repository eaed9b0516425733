#include <vistask/config/task_file.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vistask/tasks/task.hpp>

#include "config_test_helpers.hpp"

using ::testing::HasSubstr;
using vistask::config::read_task_file;
using vistask::config::testing::data;
using vistask::config::testing::error_of;

TEST(TaskFile, ReadsTheStagesAndTheirTerms) {
  const vistask::vs::Sequence s = read_task_file(data("task.yaml"));
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].name, "reach");
  EXPECT_EQ(s[0].tolerance_px, 0.5);
  EXPECT_EQ(s[0].max_iterations, 120u);
  // target_px is [u, v].
  const vistask::tasks::Task expected =
      vistask::tasks::point_to_point("tip", "goal") &&
      vistask::tasks::point_to_target("tip",
                                      vistask::tasks::Target::fixed(vpImagePoint(200.0, 320.5)));
  EXPECT_TRUE(s[0].task == expected);
}

TEST(TaskFile, FeaturesAreCheckedWhenKnown) {
  const std::string path = data("task.yaml");
  EXPECT_THAT(error_of([&] {
                read_task_file(path, {"tip", "target"});
              }),
              HasSubstr(path + ":6: key 'stages[0].task[0].point_to_point[1]': 'goal' is not one "
                               "of the features (tip, target)"));
}
