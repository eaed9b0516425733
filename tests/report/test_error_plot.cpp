// The error plot: data per unit, a script that names no folder (it runs from its own), the
// stage changes and tolerances in it, and an image made by gnuplot.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <vistask/report/error_plot.hpp>

#include "camera_run.hpp"

using namespace vistask;
namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool have_gnuplot() {
  return std::system("command -v gnuplot >/dev/null 2>&1") == 0;
}

}  // namespace

TEST(ErrorPlot, ScriptMarksStagesAndTolerancesAndRunsFromItsFolder) {
  const auto run = report::testing::run_camera();
  const fs::path dir = fs::temp_directory_path() / "vistask_test_report_plot";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const report::ErrorPlot plot =
      report::write_error_plot(run.trace, *run.log, dir.string(), "two stages");
  EXPECT_EQ(plot.data, "error.dat");
  EXPECT_EQ(plot.script, "error.gp");
  const std::string gp = slurp(dir / "error.gp");
  // No folder in the script: the data and the image are named as they are.
  EXPECT_EQ(gp.find(dir.string()), std::string::npos);
  EXPECT_NE(gp.find("set output 'error.png'"), std::string::npos);
  EXPECT_NE(gp.find("plot 'error.dat'"), std::string::npos);
  // The second stage starts at its first step, with a vertical line and its name.
  const std::size_t second = run.log->spans()[1].first_step;
  EXPECT_NE(gp.find("from " + std::to_string(second) + ", graph 0 to " + std::to_string(second) +
                    ", graph 1"),
            std::string::npos)
      << gp;
  EXPECT_NE(gp.find("'approach' at 0, graph"), std::string::npos) << gp;
  EXPECT_NE(gp.find("'final' at " + std::to_string(second) + ", graph"), std::string::npos);
  // Tolerance lines at 5 px over the first stage and 0.5 px over the second.
  EXPECT_NE(gp.find("from 0, 5 to " + std::to_string(second - 1) + ", 5 nohead"), std::string::npos)
      << gp;
  EXPECT_NE(gp.find("from " + std::to_string(second) + ", 0.5 to"), std::string::npos) << gp;
  EXPECT_NE(gp.find("'tolerance 0.5 px'"), std::string::npos);

  // One data line per step; only pixel rows in this run.
  std::ifstream data(dir / "error.dat");
  std::string line;
  std::getline(data, line);
  std::size_t n = 0;
  while (std::getline(data, line)) {
    std::istringstream s(line);
    std::string step, t, px, m, rad, N;
    s >> step >> t >> px >> m >> rad >> N;
    EXPECT_EQ(m, "?");
    EXPECT_EQ(rad, "?");
    ++n;
  }
  EXPECT_EQ(n, run.trace.size());

  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot is not installed (scripts/install-deps)";
  ASSERT_EQ(plot.image, "error.png") << plot.why_not;
  EXPECT_GT(fs::file_size(dir / "error.png"), 1000u);

  // Moved elsewhere, the folder's script remakes the image from there.
  const fs::path moved = fs::temp_directory_path() / "vistask_test_report_plot_moved";
  fs::remove_all(moved);
  fs::rename(dir, moved);
  fs::remove(moved / "error.png");
  const std::string cmd = "cd '" + moved.string() + "' && gnuplot error.gp 2>/dev/null";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_TRUE(fs::exists(moved / "error.png"));
}

// gnuplot is spawned from PATH: with none on it, the data and the script are still written
// and why_not says it is not installed (a missing gnuplot is not an error).
TEST(ErrorPlot, WithoutGnuplotOnThePathWritesDataAndScriptAndSaysWhy) {
  const auto run = report::testing::run_camera();
  const fs::path dir = fs::temp_directory_path() / "vistask_test_report_plot_no_gnuplot";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const char* old = std::getenv("PATH");
  const std::string saved = old ? old : "";
  ASSERT_EQ(setenv("PATH", dir.string().c_str(), 1), 0);  // a folder with no gnuplot in it
  const report::ErrorPlot plot =
      report::write_error_plot(run.trace, *run.log, dir.string(), "two stages");
  ASSERT_EQ(setenv("PATH", saved.c_str(), 1), 0);
  EXPECT_EQ(plot.why_not, "gnuplot is not installed");
  EXPECT_EQ(plot.image, "");
  EXPECT_FALSE(fs::exists(dir / "error.png"));
  EXPECT_GT(fs::file_size(dir / "error.dat"), 0u);
  EXPECT_GT(fs::file_size(dir / "error.gp"), 0u);
}
