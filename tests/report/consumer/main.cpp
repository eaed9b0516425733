// Built against an installed vistask through find_package(vistask COMPONENTS report): labels
// a composed task's error rows, and writes a report page with a legended image in a scratch
// folder.
#include <cstdio>
#include <filesystem>

#include <vistask/report/columns.hpp>
#include <vistask/report/overlay.hpp>
#include <vistask/report/report.hpp>

int main() {
  using namespace vistask;
  const tasks::Task task =
      tasks::point_to_point("p1", "p5") && tasks::point_to_line("p2", "h1", "h2");
  const auto cols = report::error_columns(task, {"left", "right"});
  const std::string dir =
      (std::filesystem::temp_directory_path() / "vistask_report_consumer").string();
  report::Report page(dir, "consumer");
  vpImage<vpRGBa> I(240, 320, vpRGBa(200, 200, 200));
  report::draw_legend(I, {{report::Mark::Cross, report::target_colour(), "target"}}, "legend");
  page.result(cols.front().label());
  page.image("image.png", I, "an image");
  const std::string md = page.write();
  std::printf("report_consumer: %zu columns, first '%s', page %s\n", cols.size(),
              cols.front().label().c_str(), md.c_str());
  return cols.size() == 6 && cols.front().label() == "point_to_point(p1, p5)|left|u [px]" &&
                 std::filesystem::exists(md)
             ? 0
             : 1;
}
