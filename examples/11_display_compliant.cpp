// 11_display_compliant — the display interface's Compliant mode (thesis §5.2.1.5, §5.2.2.4)
// on the dynamic WAM: a drawer opened and a jar's lid turned loose, by a scripted user.
//
// The world (examples/common/display_compliant_world.hpp): the WAM with a two-finger
// gripper under torque control (DART, 1 kHz joint loop behind vpRobot joint velocities at
// 25 Hz), a drawer on a prismatic joint (x_d its opening direction, 0 closed, `travel` at
// its end stop, Coulomb and viscous friction) and a jar's lid on a revolute joint (z_l up;
// it holds below its breakaway torque, turns against it above, and is loose once turned
// past `loose_angle`). The scene's RGB-D sensor k renders the world's bodies at their
// joints' positions; the interface sees only that depth.
//
// The session (a built-in event script, as a study or CI runs one): a click on the
// drawer's handle lifts the pixel through the registered depth, the surface normal n_k is
// PCL's integral-image normal there; confirm: the align stage brings the tool point c to
// the handle, facing it, and closes the fingers on it; confirm: the pull stage applies
// F = 20 N along n's horizontal part through the loop's admittance, free along that axis
// only (M a + D v = w + F, D = 200 N s/m), and ends when the sensor holds it back by 80 %
// of F (the end stop). Cancel lets the user choose again; a click on the lid's top, a
// joystick push toggles the action to rotate, confirm aligns (lets go of the handle, lifts,
// faces the lid from above, takes it at its top face's centre), and a confirm for each turn
// of the wrist, 3 s at τ = 2 N m about the lid's normal (free about it only), until the
// user sees the lid loose.
//
// Ground truth, printed: the drawer's joint at its end stop (within 5 mm of `travel`), and
// the lid loose: its joint turned past loose_angle (0.9 rad here), beyond its breakaway.
//
// Usage: 11_display_compliant [--report DIR | --no-report]
// Exit status: 0 when the drawer is at its end stop and the lid loose, 1 otherwise.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <vistask/core/error.hpp>
#include <vistask/interfaces/display/event_script.hpp>
#include <vistask/report/report.hpp>

#include "common/cli.hpp"
#include "common/display_compliant_session.hpp"
#include "common/display_compliant_world.hpp"
#include "common/report_folder.hpp"

using namespace vistask;
using namespace vistask::interfaces::display;

namespace {

constexpr const char* kProgram = "11_display_compliant";

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The display interface's Compliant mode on the dynamic WAM (thesis ch. 5)",
               kProgram};
  examples::show_defaults(app);
  std::string report_dir = "report_11_display_compliant";
  bool no_report = false;
  app.add_option("--report", report_dir, "report folder");
  app.add_flag("--no-report", no_report, "write no report");
  if (const auto code = examples::parse_command_line(app, argc, argv)) return *code;

  std::optional<report::Report> rep;
  if (!no_report) {
    rep = examples::open_report(kProgram, report_dir, "11_display_compliant");
    if (!rep) return examples::kExitFailure;
  }
  try {
    examples::CompliantWorld w;
    const std::vector<InputEvent> events = examples::compliant_session(w);
    std::printf(
        "%s: %zu events; drawer travel %.3f m, lid breakaway %.2f N m, loose past %.2f rad\n",
        kProgram, events.size(), w.drawer().travel, w.lid().breakaway_torque, w.lid().loose_angle);
    examples::CompliantRun run(w, events);
    run.frames = rep.has_value();
    run.play([](const std::string& line) { std::printf("%s\n", line.c_str()); });

    const double opening = w.drawer_opening();
    const bool drawer_ok = std::abs(opening - w.drawer().travel) < 5e-3;
    const bool lid_ok = w.lid_loose();
    std::printf(
        "ground truth: drawer open %.4f m of %.3f (%s); lid turned %.3f rad, loose past "
        "%.2f rad (%s)\n",
        opening, w.drawer().travel, drawer_ok ? "at its end stop" : "NOT at its end stop",
        w.lid_angle(), w.lid().loose_angle, lid_ok ? "loose" : "NOT loose");
    std::printf(
        "robot time: drawer %.1f s (align %.1f + pull %.1f), lid %.1f s (align %.1f + "
        "%d turns %.1f)\n",
        run.drawer_align + run.drawer_run, run.drawer_align, run.drawer_run,
        run.lid_align + run.lid_run, run.lid_align, run.turns, run.lid_run);
    const bool ok = drawer_ok && lid_ok && run.script_finished;
    std::printf("%s: %s\n", kProgram, ok ? "done" : "FAILED");

    if (rep) {
      rep->result(std::string(ok ? "Done" : "FAILED") + ": the drawer open " +
                  format_value(opening) + " m of " + format_value(w.drawer().travel) +
                  ", the lid turned " + format_value(w.lid_angle()) + " rad (loose past " +
                  format_value(w.lid().loose_angle) + ")");
      rep->paragraph(
          "The display interface in Compliant mode on the dynamic WAM, driven by the built-in "
          "event script: the handle clicked, aligned and grasped, pulled to the drawer's end "
          "stop; the lid clicked, the action toggled to rotate, aligned and turned until "
          "loose. Robot time (the align and compliant stages as simulated): drawer " +
          format_value(run.drawer_align + run.drawer_run) + " s, lid " +
          format_value(run.lid_align + run.lid_run) + " s.");
      rep->heading("The interface as the user saw it");
      rep->paragraph(
          "The overlays of the view model drawn on the sensor's colour image (the "
          "report module's drawing; the vpDisplayX renderer is the window's).");
      for (const examples::CompliantRun::Frame& f : run.frame_images)
        rep->image(f.name, f.image, f.caption);
      rep->heading("Trace");
      const std::string csv = rep->path("trace.csv");
      run.write_trace(csv);
      rep->file("trace.csv",
                "time [s], state, drawer joint [m], lid joint [rad], force along the pull axis "
                "[N], torque about the lid's axis [N m], q1..q7 [rad]");
      const std::string why = examples::plot_trace(rep->dir(), "trace.csv", "trace");
      if (why.empty()) {
        rep->file("trace.png", "the plot of the trace (trace.gp)");
        rep->paragraph(
            "![The force along the pull axis, the torque about the lid's axis and "
            "the objects' joints against time](trace.png)");
      } else
        rep->paragraph("No plot: " + why + ".");
      if (!examples::finish_report(kProgram, *rep)) return examples::kExitFailure;
    }
    return ok ? examples::kExitSuccess : examples::kExitFailure;
  } catch (const Error& e) {
    examples::print_error_line(kProgram, e.what());
    return examples::kExitFailure;
  }
}
