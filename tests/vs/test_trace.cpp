#include <vistask/vs/trace.hpp>

#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include <vistask/core/error.hpp>
#include <vistask/vs/servo_loop.hpp>

#include "test_robot.hpp"

using namespace vistask;

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream s(line);
  while (std::getline(s, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

}  // namespace

TEST(Trace, CsvHasHeaderAndOneLinePerRow) {
  vs::Trace trace;
  for (std::size_t k = 0; k < 3; ++k) {
    vs::TraceRow row;
    row.iteration = k;
    row.stage = k / 2;
    row.status = k == 2 ? vs::ServoStatus::Converged : vs::ServoStatus::Running;
    row.q = vpColVector(2, 0.1 * k);
    row.qdot = vpColVector(2, -0.5);
    row.e = vpColVector(k == 1 ? 2 : 4, 1.5);  // e rows differ between rows
    row.norm_e = row.e.frobeniusNorm();
    row.rms_px = 1.5;
    row.views = tasks::Views(2);
    row.views[0].set("tip", vpImagePoint(10.0 + k, 20.0));
    if (k != 1) row.views[1].set("target", vpImagePoint(5.0, 6.0));
    trace.push_back(row);
  }
  const std::string path = ::testing::TempDir() + "/vistask_trace.csv";
  trace.write_csv(path);
  const auto lines = lines_of(path);
  ASSERT_EQ(lines.size(), 1u + trace.size());
  EXPECT_EQ(lines[0],
            "iter,stage,status,norm_e,rms_px,q0,q1,qdot0,qdot1,e0,e1,e2,e3,"
            "cam0.tip.u,cam0.tip.v,cam1.target.u,cam1.target.v");
  const auto header = split(lines[0]);
  for (std::size_t i = 1; i < lines.size(); ++i) EXPECT_EQ(split(lines[i]).size(), header.size());
  const auto r1 = split(lines[2]);
  EXPECT_EQ(r1[0], "1");
  EXPECT_EQ(r1[2], "Running");
  EXPECT_EQ(r1[11], "");    // e2 missing in that row
  EXPECT_EQ(r1[13], "20");  // u = j
  EXPECT_EQ(r1[14], "11");  // v = i
  EXPECT_EQ(r1[15], "");    // target not visible in camera 1
  EXPECT_EQ(split(lines[3])[2], "Converged");
  EXPECT_EQ(std::stod(split(lines[3])[1]), 1.0);
}

TEST(Trace, ServoLoopTraceRoundTrip) {
  vpColVector q0(4), goal(4);
  q0[0] = 0.1;
  goal[0] = 0.2;
  goal[2] = 0.1;
  vs::test::IntegratingArm arm(q0, 0.04);
  vs::ServoParams p;
  p.law.lambda = 2.0;
  vs::ServoLoop loop(
      arm,
      [&](tasks::Views& v) {
        vs::test::fill_views(arm.q(), v);
        return true;
      },
      p);
  const auto r = loop.run({"reach", vs::test::reach(goal), 0.1, 200});
  ASSERT_EQ(r.status, vs::ServoStatus::Converged);
  const std::string path = ::testing::TempDir() + "/vistask_loop_trace.csv";
  loop.trace().write_csv(path);
  const auto lines = lines_of(path);
  ASSERT_EQ(lines.size(), 1u + r.iterations);
  // iter..rms_px, q0..q3, qdot0..qdot3, e0..e3, and u, v of the one feature (the tip) in
  // each of the two cameras.
  EXPECT_EQ(split(lines[0]).size(), 5u + 4 + 4 + 4 + 2 * 2);
  EXPECT_EQ(split(lines.back())[2], "Converged");
  EXPECT_NEAR(std::stod(split(lines.back())[4]), r.rms_px, 1e-9);
}

TEST(Trace, UnwritablePathThrowsNamingIt) {
  vs::Trace trace;
  try {
    trace.write_csv("/nonexistent-dir/x.csv");
    FAIL() << "no throw";
  } catch (const vistask::Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.csv"), std::string::npos);
  }
}
