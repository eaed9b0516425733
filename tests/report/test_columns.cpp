// The labels of a trace's columns come from the task's row metadata: term, camera,
// component and unit.
#include <gtest/gtest.h>

#include <vistask/report/columns.hpp>
#include <vistask/tasks/cartesian.hpp>

using namespace vistask;
using report::Column;

TEST(Columns, ImageRowsNameTermCameraComponentAndUnit) {
  const tasks::Task task =
      tasks::point_to_point("p1", "p5") && tasks::point_to_line("p2", "h1", "h2");
  const auto cols = report::error_columns(task, {"left", "right"});
  // Per camera: (u, v) of the point-to-point, then the line's distance; camera after camera
  // within each term, as Task::row_info stacks them.
  const auto rows = task.row_info(2);
  ASSERT_EQ(cols.size(), rows.size());
  ASSERT_EQ(cols.size(), 6u);
  EXPECT_EQ(cols[0].label(), "point_to_point(p1, p5)|left|u [px]");
  EXPECT_EQ(cols[1].label(), "point_to_point(p1, p5)|left|v [px]");
  EXPECT_EQ(cols[2].label(), "point_to_point(p1, p5)|right|u [px]");
  EXPECT_EQ(cols[3].label(), "point_to_point(p1, p5)|right|v [px]");
  EXPECT_EQ(cols[4].term, task.term_name(rows[4]));
  EXPECT_EQ(cols[4].camera, "left");
  EXPECT_EQ(cols[4].component, "distance");
  EXPECT_EQ(cols[5].camera, "right");
  for (std::size_t k = 0; k < cols.size(); ++k) {
    EXPECT_EQ(cols[k].quantity, "e");
    EXPECT_EQ(cols[k].unit, "px");
    EXPECT_EQ(cols[k].camera, rows[k].camera == 0 ? "left" : "right") << k;
  }
}

TEST(Columns, CartesianRowsHaveNoCameraAndTheirOwnUnits) {
  const tasks::Task task = tasks::pose_error("cMt", "c", vpHomogeneousMatrix(0, 0, 0.3, 0, 0, 0));
  const auto cols = report::error_columns(task, {"wrist"});
  ASSERT_EQ(cols.size(), 6u);
  EXPECT_EQ(cols[0].unit, "m");
  EXPECT_EQ(cols[0].component, "x");
  EXPECT_EQ(cols[2].component, "z");
  EXPECT_EQ(cols[3].unit, "rad");
  EXPECT_EQ(cols[3].component, "tux");
  EXPECT_EQ(cols[5].component, "tuz");
  for (const Column& c : cols) {
    EXPECT_TRUE(c.camera.empty());
    EXPECT_NE(c.label().find("|-|"), std::string::npos) << c.label();
  }
}

TEST(Columns, UserPrimitiveWithoutNamesGetsRowIndices) {
  // A primitive that names none of its rows: the component is the row index.
  struct TwoRows final : tasks::Primitive {
    std::string name() const override { return "two_rows(a)"; }
    std::size_t rows() const override { return 2; }
    std::vector<std::string> features() const override { return {"a"}; }
    tasks::EvalResult evaluate(const tasks::EvalContext&, double* e) const override {
      e[0] = e[1] = 0.0;
      return {};
    }
  };
  const tasks::Task task(std::make_shared<TwoRows>());
  const auto cols = report::error_columns(task, {"c0"});
  ASSERT_EQ(cols.size(), 2u);
  EXPECT_EQ(cols[0].label(), "two_rows(a)|c0|0 [px]");
  EXPECT_EQ(cols[1].label(), "two_rows(a)|c0|1 [px]");
}

TEST(Columns, OtherQuantities) {
  EXPECT_EQ((Column{"time", "", "", "", "s"}.label()), "time [s]");
  EXPECT_EQ((Column{"q", "", "", "3", ""}.label()), "q3");
  EXPECT_EQ((Column{"feature", "p1", "left", "v", "px"}.label()), "left|p1|v [px]");
}
