// The trace CSV of a real two-stage run: labelled columns, the values of the trace under
// them, the stage of each step, and the column table beside it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <vistask/core/error.hpp>
#include <vistask/report/trace_csv.hpp>

#include "camera_run.hpp"
#include "csv.hpp"

using namespace vistask;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("vistask_test_report_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

}  // namespace

TEST(TraceCsv, ColumnsAreLabelledAndHoldTheTrace) {
  const auto run = report::testing::run_camera();
  ASSERT_EQ(run.results.size(), 2u);
  ASSERT_EQ(run.results[1].status, vs::ServoStatus::Converged);
  ASSERT_EQ(run.log->steps(), run.trace.size());
  ASSERT_EQ(run.log->spans().size(), 2u);

  const fs::path dir = scratch("csv");
  const std::string path = (dir / "trace.csv").string();
  const auto cols = report::write_trace_csv(run.trace, *run.log, {"eye"}, path);
  const auto rows = report::testing::read_csv(path);
  ASSERT_EQ(rows.size(), run.trace.size() + 1);
  ASSERT_EQ(rows[0].size(), cols.size());
  for (std::size_t k = 0; k < cols.size(); ++k) EXPECT_EQ(rows[0][k], cols[k].label());

  // The eight error rows: both stages have the same task, so they share the columns.
  std::vector<std::size_t> e_cols;
  for (std::size_t k = 0; k < cols.size(); ++k)
    if (cols[k].quantity == "e") e_cols.push_back(k);
  ASSERT_EQ(e_cols.size(), 8u);
  const char* uv[] = {"u", "v"};
  for (std::size_t k = 0; k < 8; ++k) {
    const report::Column& c = cols[e_cols[k]];
    EXPECT_EQ(c.camera, "eye");
    EXPECT_EQ(c.component, uv[k % 2]);
    EXPECT_EQ(c.unit, "px");
    EXPECT_EQ(c.term.rfind("point_to_target(p" + std::to_string(k / 2), 0), 0u) << c.term;
  }
  // Each step's cells are its error rows and its stage's name.
  for (std::size_t i = 0; i < run.trace.size(); ++i) {
    const vs::TraceRow& r = run.trace[i];
    const auto& cells = rows[i + 1];
    EXPECT_EQ(cells[1], run.log->span_of(i)->stage.name);
    if (r.e.size() == 0) continue;
    for (std::size_t k = 0; k < 8; ++k)
      EXPECT_NEAR(std::stod(cells[e_cols[k]]), r.e[static_cast<unsigned>(k)],
                  1e-9 * (1.0 + std::abs(r.e[static_cast<unsigned>(k)])));
  }
  EXPECT_EQ(rows[1][1], "approach");
  EXPECT_EQ(rows.back()[1], "final");

  // Features: u and v of p0..p3 in the camera "eye".
  std::size_t features = 0;
  for (const auto& c : cols)
    if (c.quantity == "feature") {
      EXPECT_EQ(c.camera, "eye");
      ++features;
    }
  EXPECT_EQ(features, 8u);

  // The column table.
  const auto table = report::testing::read_csv((dir / "trace_columns.csv").string());
  ASSERT_EQ(table.size(), cols.size() + 1);
  EXPECT_EQ(table[0], (std::vector<std::string>{"index", "label", "quantity", "term", "camera",
                                                "component", "unit"}));
  const auto& first_e = table[e_cols[0] + 1];
  EXPECT_EQ(first_e[1], cols[e_cols[0]].label());
  EXPECT_EQ(first_e[2], "e");
  EXPECT_EQ(first_e[3], cols[e_cols[0]].term);
  EXPECT_EQ(first_e[4], "eye");
  EXPECT_EQ(first_e[5], "u");
  EXPECT_EQ(first_e[6], "px");
}

TEST(TraceCsv, StagesOfDifferentTasksGetTheirOwnColumns) {
  const auto run = report::testing::run_camera();
  // The same steps logged with a second stage of other terms: its steps fill other columns
  // (the rows match in number, so they are labelled by that stage's terms).
  report::StageLog other;
  other.on_stage_start(0, run.log->spans()[0].stage);
  for (std::size_t i = 0; i < run.log->spans()[0].end_step; ++i) other.on_step({});
  other.on_stage_end(0, run.log->spans()[0].stage, *run.log->spans()[0].result);
  vs::Stage renamed = run.log->spans()[1].stage;
  renamed.task = tasks::point_to_point("p0", "p1") && tasks::point_to_point("p2", "p3") &&
                 tasks::point_to_point("p1", "p2") && tasks::point_to_point("p3", "p0");
  other.on_stage_start(1, renamed);
  for (std::size_t i = run.log->spans()[1].first_step; i < run.log->spans()[1].end_step; ++i)
    other.on_step({});
  other.on_stage_end(1, renamed, *run.log->spans()[1].result);
  const auto cols = report::trace_columns(run.trace, other, {"eye"});
  std::size_t e = 0, p2p = 0;
  for (const auto& c : cols) {
    e += c.quantity == "e";
    p2p += c.term.rfind("point_to_point(", 0) == 0;
  }
  EXPECT_EQ(e, 16u);
  EXPECT_EQ(p2p, 8u);
}

TEST(TraceCsv, UnwritablePathThrowsNamingIt) {
  const auto run = report::testing::run_camera();
  const std::string bad = "/dev/null/trace.csv";
  try {
    report::write_trace_csv(run.trace, *run.log, {"eye"}, bad);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
  }
}
