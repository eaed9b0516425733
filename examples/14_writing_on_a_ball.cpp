// 14_writing_on_a_ball — drawing a clicked 3D path on a ball with a pen on the dynamic WAM
// (thesis §6.2–§6.3, issue 15's "a 3D path on a ball").
//
// A ball of radius R = 10 cm stands fixed in front of the WAM (robots::DynamicWorld::
// add_ball, Coulomb friction 0.05), its top 5 mm under the pen of example 13's start. The
// remote RGB-D sensor (robots::RgbdSensor, 640 x 480 px, f = 600 px) looks at the top from
// 0.8 m, tilted 30° from the vertical towards the arm's base. The intended curves run over
// the top along the great circle that leaves the base, in arcs on the sphere
// (examples/common/path_drawing.hpp's PathScene::curve on a ball):
//   line      the great circle's arc over 70° (12.2 cm), from 35° before the top to 35°
//             after it: the normal turns through 70° under the path;
//   sinusoid  the same arc with a swing across it along the meridians, 1 cm of arc in
//             amplitude every 4 cm of arc.
// Both are clicked every 5 mm of arc where the curve projects (on whole pixels) and lifted
// by fixtures::clicked_path through the depth, with PCL's integral-image normals oriented
// towards the sensor: samples on the sphere, path frames {n̂, ŝ, t̂} and tool orientations
// R = [ŝ, t̂, −n̂] that turn with its normal. The pen starts 5 mm above the path's start,
// along the ball's normal there (robots::solve_ik). The simulated operator watching the
// sensor's image draws each path (examples/common/path_drawing.hpp's draw_path):
//   uni-VF  the Cartesian fixture in torque mode, τ = Jᵀ F + g(q) − N D q̇, the gamepad
//           giving the drive along t̂ (the default);
//   bi-VF   (--configs) the hand on the master WAM coupled joint to joint, with the
//           fixture's wrench; uni, bi (--configs) without the fixture.
// Ground truth: the intended curve on the sphere. Printed per drawing: the drawn line's
// (the pen's trace on the ball) 3D distance to the intended curve (mean ± sd, max), losses
// of contact (fixtures::count_contact_losses: below 0.5 N for more than 0.1 s after the
// first touch), the time from the first touch to the operator's end, SPARC, the normal
// force along the sphere's normal at the tip (mean ± sd, the touch's first 0.3 s left out)
// and the pen's axis to the sphere's −n̂ (mean, max). Then what the path frames do towards
// the ball's rim, where the sensor sees the surface edge on: the lifted normals' error
// against the incidence, and the clicks past the silhouette and on no depth refused with
// a status naming the click.
//
// Usage: 14_writing_on_a_ball [--seed N] [--paths line,sinusoid] [--configs uni-VF]
//                             [--radius M] [--arc DEG] [--error-bound M] [--depth-noise]
//                             [--report DIR] [--no-report]
// Exit status: 0 when every drawing is complete (the operator done within 15 s, the drawn
// line within 1 cm of arc of the path's end), every drawing with the fixture has no loss of
// contact and a mean error under --error-bound, and the rim's clicks past the silhouette
// and on no depth are refused; 1 otherwise or when the report folder cannot be written.
// The bound, 1 mm, is the clicks' floor: clicked on whole pixels, a path is placed no
// better than half a pixel, and a pixel covers 1.3 mm of the ball where it faces the
// sensor and 3.6 mm at the path's far end (65° of incidence), 1.9 mm on average under the
// path; the clicked line itself lies 0.67 mm from the intended one.

#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <vistask/core/error.hpp>
#include <vistask/report/report.hpp>

#include "common/ball_drawing.hpp"
#include "common/ball_drawing_report.hpp"
#include "common/cli.hpp"
#include "common/path_drawing.hpp"
#include "common/report_folder.hpp"

using namespace vistask;
using namespace vistask::examples;
namespace fx = vistask::interfaces::fixtures;

namespace {

constexpr const char* kProgram = "14_writing_on_a_ball";
// A drawing is complete when the drawn line reaches within this of the path's end [m of
// arc]: example 13's rule (the operator's lead, 1 cm).
constexpr double kEndTolerance = 0.01;

double deg(double rad) {
  return rad * 180.0 / M_PI;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Drawing a clicked 3D path on a ball with the pen on the dynamic WAM (thesis §6.2)",
               kProgram};
  show_defaults(app);
  PathDrawingParams p;
  BallDrawingParams b;
  std::uint64_t seed = 1;
  std::vector<std::string> path_names{"line", "sinusoid"};
  std::vector<std::string> config_names{"uni-VF"};
  double error_bound = 0.001;
  bool no_report = false;
  std::string report_dir = "report_14_writing_on_a_ball";
  app.add_option("--seed", seed, "seed of the operator's tremor (and of the depth noise)");
  app.add_option("--paths", path_names, "the paths to draw: the great circle's arc, the sinusoid")
      ->delimiter(',')
      ->check(CLI::IsMember({"line", "sinusoid"}));
  app.add_option("--configs", config_names, "the configurations")
      ->delimiter(',')
      ->check(CLI::IsMember({"uni", "uni-VF", "bi", "bi-VF"}));
  double arc_deg = b.arc_rad * 180.0 / M_PI;
  app.add_option("--radius", b.radius_m, "the ball's radius [m]")->check(CLI::Range(0.08, 0.15));
  app.add_option("--arc", arc_deg, "the arc the paths span over the ball's top [deg]")
      ->check(CLI::Range(10.0, 100.0));
  app.add_option("--error-bound", error_bound,
                 "the largest mean error of a drawing with the fixture [m]")
      ->check(CLI::PositiveNumber);
  app.add_flag("--depth-noise", b.depth_noise,
               "the sensor's Kinect-like depth noise and missing data (default: exact depth)");
  app.add_option("--report", report_dir, "folder for the images, the plots and the trace");
  app.add_flag("--no-report", no_report, "write no report");
  if (const auto code = parse_command_line(app, argc, argv)) return *code;
  p.op.seed = seed;
  b.depth_seed = seed;
  b.arc_rad = arc_deg * M_PI / 180.0;
  p.friction = b.friction;
  // uni-VF's null-space damping: the start, the pen along the normal 35° before the top,
  // puts the WAM's wrist near its singularity (q6 = -0.2 rad), where example 13's
  // 0.5 N m s/rad made the light wrist oscillate at 500 Hz and the pen hop (5 losses of
  // contact on the line, 16 on the sinusoid, measured); 0.1 does not.
  p.null_damping = 0.1;

  std::optional<report::Report> rep;
  if (!no_report) {
    rep = open_report(kProgram, report_dir, "14_writing_on_a_ball: a clicked path on a ball");
    if (!rep) return kExitFailure;
  }
  try {
    const std::vector<PathShape> shapes = shapes_named(path_names);
    const std::vector<DrawingConfig> configs = configs_named(config_names);

    const vpHomogeneousMatrix fMt0 = path_drawing_start_tip();
    std::vector<PathScene> scenes;
    std::vector<PathFrameCheck> checks;
    for (PathShape s : shapes) {
      scenes.push_back(make_ball_scene(fMt0, s, b));
      const PathScene& sc = scenes.back();
      const fx::TrajectoryError e = fx::trajectory_error(sc.path.points_w(), sc.truth);
      checks.push_back(check_path_frames(sc));
      const PathFrameCheck& f = checks.back();
      std::printf(
          "%s: the %s clicked in %zu clicks, lifted to %.1f mm of path in %zu samples, %.2f mm "
          "(max %.2f) from the intended curve; samples within %.3f mm of the sphere, normals "
          "within %.2f° of its (mean %.2f°), turning through %.1f°; a pixel is %.2f to %.2f mm "
          "(mean %.2f) on the ball under the path\n",
          kProgram, to_string(s), sc.clicks.size(), 1e3 * sc.path.length_m, sc.path.samples.size(),
          1e3 * e.mean_m, 1e3 * e.max_m, 1e3 * f.radial_max_m, deg(f.normal_max_rad),
          deg(f.normal_mean_rad), deg(f.normal_turn_rad), 1e3 * f.pixel_min_m, 1e3 * f.pixel_max_m,
          1e3 * f.pixel_mean_m);
    }

    bool drawings_ok = true;
    std::vector<DrawingResult> results;
    for (const PathScene& sc : scenes)
      for (DrawingConfig c : configs) {
        DrawingResult r = draw_path(c, sc, p);
        const bool complete = r.done && r.touched && r.reached_m >= sc.length_m - kEndTolerance;
        const bool fixture_ok = !has_fixture(c) || (r.losses == 0 && r.error.mean_m <= error_bound);
        const bool ok = complete && fixture_ok;
        drawings_ok = drawings_ok && ok;
        std::printf(
            "  %-8s %-8s error %5.2f ± %4.2f mm (max %5.2f), %zu losses of contact, %.2f s, "
            "SPARC %6.2f, force %.2f ± %.2f N, pen to -n %.2f° (max %.2f°), reached %.1f of "
            "%.1f mm, %s\n",
            to_string(c), to_string(sc.shape), 1e3 * r.error.mean_m, 1e3 * r.error.sd_m,
            1e3 * r.error.max_m, r.losses, r.time_s, r.sparc, r.force_mean_n, r.force_sd_n,
            deg(r.tilt_mean_rad), deg(r.tilt_max_rad), 1e3 * r.reached_m, 1e3 * sc.length_m,
            ok ? "ok" : (!complete ? "NOT COMPLETED" : "OUT OF BOUND"));
        if (!r.note.empty()) std::printf("    note: %s\n", r.note.c_str());
        results.push_back(std::move(r));
      }

    // Towards the rim.
    const RimProbe rim = probe_rim(scenes.front());
    const RimSummary rs = summarise_rim(rim, scenes.front());
    if (rim.to_rim.ok())
      std::printf(
          "rim: clicks from the top to %.0f° of arc towards the far rim (incidence up to "
          "%.1f°): lifted; normals within %.2f° of the sphere's below 60° of incidence, %.2f° "
          "(max) above; samples within %.3f mm of the sphere\n",
          deg(rim.last_ok_rad), deg(rs.incidence_max_rad), deg(rs.normal_max_below_rad),
          deg(rs.normal_max_above_rad), 1e3 * rs.radial_max_m);
    else
      std::printf("rim: clicks from the top to %.0f° of arc towards the far rim: %s\n",
                  deg(rim.last_ok_rad), rim.to_rim.reason.c_str());
    if (rim.at_rim.ok())
      std::printf(
          "rim: one more click on the rim's last pixel: lifted, its last sample's normal %.1f° "
          "from the sphere's at %.1f° of incidence\n",
          deg(rs.rim_normal_error_rad), deg(rs.rim_incidence_rad));
    else
      std::printf("rim: one more click on the rim's last pixel: %s\n", rim.at_rim.reason.c_str());
    std::printf("rim: one more click past the silhouette: %s\n",
                rim.past_rim.ok() ? "lifted" : rim.past_rim.reason.c_str());
    std::printf("rim: a click on no depth: %s\n",
                rim.no_depth.ok() ? "lifted" : rim.no_depth.reason.c_str());
    // Refused, naming the click: the one past the silhouette and the one on no depth.
    const bool rim_ok = !rim.past_rim.ok() && rim.past_rim.click &&
                        rim.no_depth.status == fx::PathStatus::NoDepth && rim.no_depth.click &&
                        *rim.no_depth.click == 0;
    const bool all_ok = drawings_ok && rim_ok;

    char line[240];
    std::snprintf(line, sizeof line,
                  "%zu drawings on the ball, %s (the fixture's: no loss of contact, mean error "
                  "under %.1f mm); the rim's clicks %s",
                  results.size(), drawings_ok ? "all completed" : "NOT all completed or in bound",
                  1e3 * error_bound, rim_ok ? "refused as stated" : "NOT refused as stated");
    std::printf("%s: %s, %s\n", kProgram, line, all_ok ? "done" : "FAILED");
    if (rep) {
      rep->result(line);
      write_ball_drawing_report(*rep, scenes, checks, results, rim, p, b, error_bound);
      if (!finish_report(kProgram, *rep)) return kExitFailure;
    }
    return all_ok ? kExitSuccess : kExitFailure;
  } catch (const Error& e) {
    print_error_line(kProgram, e.what());
    return kExitFailure;
  }
}
