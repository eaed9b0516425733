// 13_path_fixture — drawing a clicked path with a pen on the dynamic WAM, in the four
// configurations of the path-fixture study (thesis §6.2–§6.3, Fig. 6.2).
//
// The operator clicks a line and a sinusoid on the remote RGB-D sensor's image of a sheet
// of paper; fixtures::clicked_path lifts the clicks through the depth into 3D paths with
// normals and tool frames. The simulated operator (fixtures/operator_model.hpp: reaction
// delay, crossover bandwidth, tremor, depth seen compressed in the sensor's image) then
// draws each path with a pen on the WAM (examples/common/path_drawing.hpp):
//   uni     the gamepad's deflection a force on the pen, no fixture;
//   uni-VF  the Cartesian fixture (side, normal, tangential, orientation laws, Table 6.1),
//           the gamepad giving only the drive along the path;
//   bi      the hand on the 7-joint master, coupled joint to joint to the WAM, no fixture;
//   bi-VF   the same with the fixture's wrench on the WAM, felt through the coupling.
// Printed per configuration and path: the drawn line's error to the intended curve
// (fixtures::trajectory_error, mean ± sd and max), losses of contact
// (fixtures::count_contact_losses), the time from the first touch to the end, SPARC, and
// the normal force.
//
// Usage: 13_path_fixture [--seed N] [--paths line,sinusoid] [--configs uni,uni-VF,bi,bi-VF]
//                        [--length M] [--error-bound M] [--report DIR] [--no-report]
// Exit status: 0 when every drawing is completed (the operator reaches the path's end,
// the drawn line within 1 cm of it) and every drawing with the fixture (uni-VF, bi-VF)
// has no loss of contact and a mean error under --error-bound (2 mm); 1 otherwise or when
// the report folder cannot be written.

#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <vistask/core/error.hpp>
#include <vistask/report/overlay.hpp>
#include <vistask/report/report.hpp>

#include "common/cli.hpp"
#include "common/path_drawing.hpp"
#include "common/path_drawing_report.hpp"
#include "common/report_folder.hpp"

using namespace vistask;
using namespace vistask::examples;

namespace {

constexpr const char* kProgram = "13_path_fixture";
// A drawing is complete when the drawn line reaches within this of the path's end [m]:
// 1 cm, the operator's own rule for a pen stopped short of the end (max_lead_m). With the
// fixture the drive stalls short of it on the paper's friction, where the operator asks
// for less than mu F0 / K_pt = 2.7 cm/s (their aim within 7 mm of the end).
constexpr double kEndTolerance = 0.01;

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Drawing a clicked line and sinusoid on the dynamic WAM, uni, uni-VF, bi, bi-VF "
      "(thesis §6.2–§6.3)",
      kProgram};
  show_defaults(app);
  PathDrawingParams p;
  std::uint64_t seed = 1;
  std::vector<std::string> path_names{"line", "sinusoid"};
  std::vector<std::string> config_names{"uni", "uni-VF", "bi", "bi-VF"};
  double error_bound = 0.002;
  bool no_report = false;
  std::string report_dir = "report_13_path_fixture";
  app.add_option("--seed", seed, "seed of the operator's tremor");
  app.add_option("--paths", path_names, "the paths to draw")
      ->delimiter(',')
      ->check(CLI::IsMember({"line", "sinusoid"}));
  app.add_option("--configs", config_names, "the configurations")
      ->delimiter(',')
      ->check(CLI::IsMember({"uni", "uni-VF", "bi", "bi-VF"}));
  app.add_option("--length", p.length_m, "the paths' extent along their axis [m]")
      ->check(CLI::Range(0.02, 0.15));
  app.add_option("--error-bound", error_bound,
                 "the largest mean error of a drawing with the fixture [m]")
      ->check(CLI::PositiveNumber);
  app.add_option("--report", report_dir, "folder for the images, the plots and the trace");
  app.add_flag("--no-report", no_report, "write no report");
  if (const auto code = parse_command_line(app, argc, argv)) return *code;
  p.op.seed = seed;

  std::optional<report::Report> rep;
  if (!no_report) {
    rep = open_report(kProgram, report_dir, "13_path_fixture: drawing a clicked path");
    if (!rep) return kExitFailure;
  }
  try {
    const std::vector<PathShape> shapes = shapes_named(path_names);
    const std::vector<DrawingConfig> configs = configs_named(config_names);

    const vpHomogeneousMatrix fMt0 = path_drawing_start_tip();
    std::vector<PathScene> scenes;
    for (PathShape s : shapes) {
      scenes.push_back(make_path_scene(fMt0, s, p));
      const PathScene& sc = scenes.back();
      const interfaces::fixtures::TrajectoryError e =
          interfaces::fixtures::trajectory_error(sc.path.points_w(), sc.truth);
      std::printf(
          "%s: the %s clicked in %zu clicks, lifted to %.1f mm of path in %zu samples, "
          "%.2f mm (max %.2f) from the intended curve\n",
          kProgram, to_string(s), sc.clicks.size(), 1e3 * sc.path.length_m, sc.path.samples.size(),
          1e3 * e.mean_m, 1e3 * e.max_m);
    }

    bool all_ok = true;
    std::vector<DrawingResult> results;
    for (const PathScene& sc : scenes)
      for (DrawingConfig c : configs) {
        DrawingResult r = draw_path(c, sc, p);
        const bool complete = r.done && r.touched && r.reached_m >= sc.length_m - kEndTolerance;
        const bool fixture_ok = !has_fixture(c) || (r.losses == 0 && r.error.mean_m <= error_bound);
        const bool ok = complete && fixture_ok;
        all_ok = all_ok && ok;
        std::printf(
            "  %-8s %-8s error %5.2f ± %4.2f mm (max %5.2f), %zu losses of contact, %.2f s, "
            "SPARC %6.2f, force %.2f ± %.2f N, reached %.1f of %.1f mm, %s\n",
            to_string(c), to_string(sc.shape), 1e3 * r.error.mean_m, 1e3 * r.error.sd_m,
            1e3 * r.error.max_m, r.losses, r.time_s, r.sparc, r.force_mean_n, r.force_sd_n,
            1e3 * r.reached_m, 1e3 * sc.length_m,
            ok ? "ok" : (!complete ? "NOT COMPLETED" : "OUT OF BOUND"));
        if (!r.note.empty()) std::printf("    note: %s\n", r.note.c_str());
        results.push_back(std::move(r));
      }
    char line[200];
    std::snprintf(line, sizeof line,
                  "%zu drawings, %s (the fixture's: no loss of contact, mean error under %.1f mm)",
                  results.size(), all_ok ? "all completed" : "NOT all completed or in bound",
                  1e3 * error_bound);
    std::printf("%s: %s, %s\n", kProgram, line, all_ok ? "done" : "FAILED");
    if (rep) {
      rep->result(line);
      write_path_drawing_report(*rep, scenes, results, p, error_bound);
      if (!finish_report(kProgram, *rep)) return kExitFailure;
    }
    return all_ok ? kExitSuccess : kExitFailure;
  } catch (const Error& e) {
    print_error_line(kProgram, e.what());
    return kExitFailure;
  }
}
