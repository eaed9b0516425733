// The report folder and its page: checked before the run, every file it names is there, an
// image that cannot be written is an error; overlays carry a legend.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>

#include <visp3/core/vpImageConvert.h>
#include <visp3/io/vpImageIo.h>

#include <vistask/core/error.hpp>
#include <vistask/report/overlay.hpp>
#include <vistask/report/report.hpp>

#include "camera_run.hpp"

using namespace vistask;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("vistask_test_report_" + name);
  fs::remove_all(p);
  return p;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

bool same(const vpRGBa& p, const vpColor& c) {
  return p.R == c.R && p.G == c.G && p.B == c.B;
}

// Pixels of colour c inside the box.
std::size_t count_in(const vpImage<vpRGBa>& I, const vpRect& box, const vpColor& c) {
  std::size_t n = 0;
  for (int v = static_cast<int>(box.getTop()); v <= static_cast<int>(box.getBottom()); ++v)
    for (int u = static_cast<int>(box.getLeft()); u <= static_cast<int>(box.getRight()); ++u)
      if (v >= 0 && u >= 0 && v < static_cast<int>(I.getHeight()) &&
          u < static_cast<int>(I.getWidth()) && same(I[v][u], c))
        ++n;
  return n;
}

}  // namespace

TEST(Report, FolderIsCreatedAndChecked) {
  const fs::path dir = scratch("folder") / "a" / "b";
  report::Report r(dir.string(), "t");
  EXPECT_TRUE(fs::is_directory(dir));
  EXPECT_TRUE(fs::is_empty(dir));  // the write check leaves nothing behind
}

TEST(Report, FolderThatCannotBeMadeIsRefusedNamingIt) {
  // A folder under a regular file cannot be made, whoever runs the test.
  const fs::path base = scratch("refused");
  fs::create_directories(base);
  std::ofstream(base / "file") << "x";
  const std::string dir = (base / "file" / "report").string();
  const std::string msg = error_of([&] { report::Report r(dir, "t"); });
  EXPECT_NE(msg.find("cannot create the report folder '" + dir + "'"), std::string::npos) << msg;
  const std::string file = (base / "file").string();
  EXPECT_NE(error_of([&] {
              report::prepare_folder(file);
            }).find("cannot create the report folder '" + file + "'"),
            std::string::npos);
  EXPECT_NE(error_of([] { report::prepare_folder(""); }), "");
}

TEST(Report, ImageThatCannotBeWrittenIsAnError) {
  const fs::path dir = scratch("image");
  report::Report r(dir.string(), "t");
  const vpImage<vpRGBa> I(48, 64, vpRGBa(200, 200, 200));
  // A folder already holds the image's name.
  fs::create_directories(dir / "taken.png");
  const std::string msg = error_of([&] { r.image("taken.png", I, "x"); });
  EXPECT_NE(msg.find("cannot write the image '" + (dir / "taken.png").string() + "'"),
            std::string::npos)
      << msg;
  EXPECT_NE(error_of([&] { r.file("missing.txt", "x"); }).find("missing.txt"), std::string::npos);
}

TEST(Report, PageNamesOnlyFilesThatAreThere) {
  const auto run = report::testing::run_camera();
  const fs::path dir = scratch("page");
  report::Report r(dir.string(), "Four points");
  r.result("converged");
  r.stages(*run.log);
  r.trace(run.trace, *run.log, {"eye"});
  r.error_plot(run.trace, *run.log, "error", "plots/error");
  vpImage<vpRGBa> I(480, 640, vpRGBa(200, 200, 200));
  report::FeatureOverlay o;
  o.tracked = {"p0", "p1", "p2", "p3"};
  for (std::size_t i = 0; i < 4; ++i)
    o.desired.emplace_back("p" + std::to_string(i) + "*", run.desired[i]);
  report::draw_feature_overlay(I, run.trace, 0, o, "camera eye");
  r.image("images/camera eye.png", I, "the camera");
  const std::string md = fs::path(r.write()).filename().string();
  EXPECT_EQ(md, "report.md");

  std::ifstream in(dir / "report.md");
  const std::string page((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(page.rfind("# Four points\n", 0), 0u);
  EXPECT_NE(page.find("**Result:** converged"), std::string::npos);
  EXPECT_NE(page.find("| approach | Converged"), std::string::npos) << page;
  EXPECT_NE(page.find("| final | Converged"), std::string::npos) << page;
  std::set<std::string> named;
  const std::regex link(R"(\]\(([^)]+)\))");
  for (auto it = std::sregex_iterator(page.begin(), page.end(), link); it != std::sregex_iterator();
       ++it) {
    std::string target = (*it)[1];
    for (std::size_t p; (p = target.find("%20")) != std::string::npos;) target.replace(p, 3, " ");
    named.insert(target);
    EXPECT_TRUE(fs::exists(dir / target)) << target;
  }
  for (const char* f : {"trace.csv", "trace_columns.csv", "plots/error.gp", "plots/error.dat",
                        "images/camera eye.png"})
    EXPECT_EQ(named.count(f), 1u) << f;
}

TEST(Overlay, LegendShowsEveryTrajectoryColourAndTheTarget) {
  const auto run = report::testing::run_camera();
  vpImage<vpRGBa> I(480, 640, vpRGBa(200, 200, 200));
  report::FeatureOverlay o;
  o.tracked = {"p0", "p1", "p2", "p3"};
  o.desired.emplace_back("p0*", run.desired[0]);
  const vpRect box = report::draw_feature_overlay(I, run.trace, 0, o, "camera eye");
  EXPECT_GT(box.getWidth(), 60.0);
  // Title, 4 trajectories, target, start, current.
  EXPECT_GE(box.getHeight(), 8 * 20.0);
  EXPECT_GT(count_in(I, box, report::legend_panel_colour()), box.getArea() / 3);
  for (std::size_t k = 0; k < 4; ++k)
    EXPECT_GT(count_in(I, box, report::trajectory_colours()[k]), 10u) << k;
  EXPECT_GT(count_in(I, box, report::target_colour()), 10u);
  EXPECT_GT(count_in(I, box, vpColor::white), 100u);  // the entries' text

  // Outside the box, the trajectories are drawn in the same colours, and the labels on the
  // panel colour.
  const vpRect whole(0, 0, I.getWidth(), I.getHeight());
  for (std::size_t k = 0; k < 4; ++k)
    EXPECT_GT(count_in(I, whole, report::trajectory_colours()[k]),
              count_in(I, box, report::trajectory_colours()[k]))
        << k;
}
