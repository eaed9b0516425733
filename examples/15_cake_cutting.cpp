// 15_cake_cutting — several paths and switching between them (thesis §7.2.3, cake
// cutting), with the Cartesian path fixture of chapter 6 on the dynamic WAM.
//
// The operator clicks a circle and a triangle on the remote RGB-D sensor's image of a
// cake's flat top (fixtures::clicked_path: each lifted along the surface, with normals and
// tool frames R = [ŝ, t̂, −n̂]). The WAM holds a pen (standing for a knife's point) in
// torque mode at 1 kHz, τ = Jᵀ F + g(q) − N D q̇, F the fixture's wrench with Table 6.1's
// gains (side K_pp = 1000 N/m, F₀ = 4 N, tangential K_pt = 15 N s/m), the operator's
// stick held at a constant drive v_d along the path. Half round the circle the operator
// presses the switch button: the fixture's held point x_h leaves the circle for the
// triangle's point nearest the tip at most v_h = 2 cm/s, its frame turning at most 2 rad/s,
// the drive fading out and back over T = 0.2 s (PathSwitchParams). The switch's own change
// of the commanded force per cycle of dt is then at most
//   B = K_pp v_h dt + |F_drive − F_hold| dt / T + |F| ω_h dt
//     ≈ 0.02 + 5 N × 0.005 + 6 N × 0.002 ≈ 0.06 N at 1 kHz: stated as 0.1 N,
// where a switch without a blend steps it by K_pp times the distance (2 cm: 20 N).
//
// Ground truth: the tip's distance to the intended circle (from the touch to the press)
// and triangle (from the switch's end), the wrist sensor's normal force (contact kept: no
// run below 0.5 N for 0.1 s), and the largest per-cycle change of the commanded force
// during the switch: within B in the cycles without a contact event of the simulation
// (the sensor's force jumping by 0.2 N or more), and within the drawing's own largest plus B
// in all of them.
//
// Usage: 15_cake_cutting [--speed M/S] [--report DIR] [--no-report]
// Exit status: 0 when the mean errors are within 1 mm (circle) and 2 mm (triangle), the
// contact is never lost, the pen ends on the triangle (within 2 mm, pressed with more than
// F₀ / 2) and the switch's force step is within the bound; 1 otherwise or when the report
// folder cannot be written.

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <visp3/core/vpImageDraw.h>

#include <vistask/core/error.hpp>
#include <vistask/report/error_plot.hpp>
#include <vistask/report/report.hpp>

#include "common/cake_cutting.hpp"
#include "common/cli.hpp"
#include "common/report_folder.hpp"

using namespace vistask;
using namespace vistask::interfaces::fixtures;

namespace {

constexpr const char* kProgram = "15_cake_cutting";
constexpr double kCircleTolerance = 0.001;
constexpr double kTriangleTolerance = 0.002;
constexpr double kStepBound = 0.1;  // B, the switch's own force step per 1 ms cycle [N]

// Writes the trace and plots it with gnuplot: the drawn line over the truth in the cake's
// axes, and the forces against time. Returns why there is no plot ("" when there is).
std::string write_trace_and_plots(const std::string& dir, const examples::CakeRun& run) {
  {
    std::ofstream f(dir + "/trace.csv");
    f << "time [s],tip x [m],tip y [m],tip z [m],along [m],across [m],contact force [N],"
         "commanded |F| [N],|dF| per cycle [N],s [m],switching,drive,path\n";
    for (const examples::CakeSample& s : run.samples) {
      const vpTranslationVector r = s.tip_w - run.start_w;
      f << s.t << ',' << s.tip_w[0] << ',' << s.tip_w[1] << ',' << s.tip_w[2] << ','
        << r[0] * run.axis_w[0] + r[1] * run.axis_w[1] << ','
        << r[0] * run.across_w[0] + r[1] * run.across_w[1] << ',' << s.contact_n << ','
        << std::sqrt(s.force_w.sumSquare()) << ',' << s.step_n << ',' << s.s_m << ','
        << int(s.switching) << ',' << s.drive << ',' << s.path << '\n';
    }
    std::ofstream g(dir + "/truth.csv");
    g << "along [m],across [m]\n";
    for (const auto* truth : {&run.circle_truth, &run.triangle_truth}) {
      for (const vpTranslationVector& p : *truth) {
        const vpTranslationVector r = p - run.start_w;
        g << r[0] * run.axis_w[0] + r[1] * run.axis_w[1] << ','
          << r[0] * run.across_w[0] + r[1] * run.across_w[1] << '\n';
      }
      g << '\n';
    }
  }
  std::ofstream gp(dir + "/plots.gp");
  gp << "set datafile separator ','\nset terminal pngcairo size 900,500\n"
     << "set output 'drawn.png'\nset size ratio -1\nset xlabel 'along [m]'\n"
     << "set ylabel 'across [m]'\nplot 'truth.csv' every ::1 using 1:2 with lines lw 3 "
     << "lc rgb '#bbbbbb' title 'the paths (truth)', 'trace.csv' every ::1 using 5:6 with "
     << "lines lc rgb '#c02020' title 'the pen'\n"
     << "set output 'force.png'\nset size noratio\nset xlabel 'time [s]'\n"
     << "set ylabel 'force [N]'\nplot 'trace.csv' every ::1 using 1:7 with lines title "
     << "'contact force (wrist sensor)', '' every ::1 using 1:8 with lines title "
     << "'commanded |F|', '' every ::1 using 1:($11*2) with lines title 'switching (x2)'\n";
  gp.close();
  return report::run_gnuplot(dir, "plots.gp");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Cake cutting: a circle and a triangle clicked, the fixture switched midway "
      "(thesis §7.2.3)",
      kProgram};
  examples::show_defaults(app);
  examples::CakeParams p;
  bool no_report = false;
  std::string report_dir = "report_15_cake_cutting";
  app.add_option("--speed", p.speed_m_s, "the operator's drive along the path [m/s]")
      ->check(CLI::Range(0.005, 0.2));
  app.add_option("--report", report_dir, "folder for the image, the plots and the trace");
  app.add_flag("--no-report", no_report, "write no report");
  if (const auto code = examples::parse_command_line(app, argc, argv)) return *code;

  std::optional<report::Report> rep;
  if (!no_report) {
    rep = examples::open_report(kProgram, report_dir, "15_cake_cutting: switching paths");
    if (!rep) return examples::kExitFailure;
  }
  try {
    const examples::CakeRun run = examples::run_cake_cutting(p);
    if (!run.clicked || run.t_press < 0.0 || run.t_switched < 0.0) {
      examples::print_error_line(kProgram, run.why.empty() ? "the switch never ended" : run.why);
      return examples::kExitFailure;
    }
    std::printf("%s: circle of %zu clicks (%.1f mm), triangle of %zu clicks (%.1f mm)\n", kProgram,
                run.circle_clicks.size(), 1000.0 * run.circle.length_m, run.triangle_clicks.size(),
                1000.0 * run.triangle.length_m);

    // The measures, at 100 Hz.
    std::vector<vpTranslationVector> on_circle, on_triangle;
    std::vector<double> force;
    // The contact's own events (DART's contact solver: the sensor's force dips by about 1 N
    // for a cycle or two, here and there along the drawing) move the command through the
    // damping terms; the switch's own step is the largest in cycles without one (the
    // sensor's force within 0.2 N of the cycle before).
    double draw_step = 0.0, switch_step = 0.0, switch_quiet_step = 0.0;
    for (std::size_t i = 0; i < run.samples.size(); ++i) {
      const examples::CakeSample& s = run.samples[i];
      if (s.t < run.t_touch) continue;
      const bool quiet =
          i >= 2 && std::abs(s.contact_n - run.samples[i - 1].contact_n) < 0.2 &&
          std::abs(run.samples[i - 1].contact_n - run.samples[i - 2].contact_n) < 0.2;
      if (quiet && s.t >= run.t_press && s.t <= run.t_switched)
        switch_quiet_step = std::max(switch_quiet_step, s.step_n);
      if (s.t > run.t_touch + 0.3 && s.t < run.t_press) draw_step = std::max(draw_step, s.step_n);
      if (s.t >= run.t_press && s.t <= run.t_switched)
        switch_step = std::max(switch_step, s.step_n);
      if (i % 10 != 9) continue;
      force.push_back(s.contact_n);
      if (s.t < run.t_press) on_circle.push_back(s.tip_w);
      if (s.t > run.t_switched) on_triangle.push_back(s.tip_w);
    }
    const TrajectoryError e_circle = trajectory_error(on_circle, run.circle_truth);
    const TrajectoryError e_triangle = trajectory_error(on_triangle, run.triangle_truth);
    const std::size_t losses = count_contact_losses(force, 100.0);
    const double f_min =
        force.size() > 30 ? *std::min_element(force.begin() + 30, force.end()) : 0.0;
    const double end_off = distance_to_polyline(run.samples.back().tip_w, run.triangle_truth);
    std::printf("  t = %5.2f s  touch\n", run.t_touch);
    std::printf(
        "  t = %5.2f s  the button: the pen half round the circle, %.1f mm from the triangle "
        "(a switch without a blend: a force step of %.1f N)\n",
        run.t_press, run.unblended_step_n / p.fixture.gains.path_k * 1000.0, run.unblended_step_n);
    std::printf(
        "  t = %5.2f s  on the triangle (switched in %.2f s); at the end, t = %5.2f s, the pen "
        "is %.2f mm from it, pressed with %.2f N\n",
        run.t_switched, run.t_switched - run.t_press, run.samples.back().t, 1000.0 * end_off,
        run.samples.back().contact_n);
    std::printf(
        "  error to the circle: mean %.2f mm, sd %.2f mm, max %.2f mm; to the triangle: mean "
        "%.2f mm, sd %.2f mm, max %.2f mm\n",
        1000.0 * e_circle.mean_m, 1000.0 * e_circle.sd_m, 1000.0 * e_circle.max_m,
        1000.0 * e_triangle.mean_m, 1000.0 * e_triangle.sd_m, 1000.0 * e_triangle.max_m);
    std::printf(
        "  force step per 1 ms cycle: drawing %.3f N, switching %.3f N (bound: drawing + "
        "%.1f N), switching without a contact event %.3f N (bound %.1f N); contact: %zu "
        "losses, least %.2f N\n",
        draw_step, switch_step, kStepBound, switch_quiet_step, kStepBound, losses, f_min);

    const bool ok = e_circle.mean_m <= kCircleTolerance &&
                    e_triangle.mean_m <= kTriangleTolerance && losses == 0 && end_off <= 0.002 &&
                    run.samples.back().contact_n > 0.5 * p.fixture.f0_n &&
                    switch_step <= draw_step + kStepBound && switch_quiet_step <= kStepBound;
    char line[240];
    std::snprintf(line, sizeof line,
                  "circle %.2f mm, triangle %.2f mm mean error, switch step %.3f N (bound "
                  "%.3f N), %zu losses of contact",
                  1000.0 * e_circle.mean_m, 1000.0 * e_triangle.mean_m, switch_step,
                  draw_step + kStepBound, losses);
    std::printf("%s: %s, %s\n", kProgram, line, ok ? "done" : "FAILED");

    if (rep) {
      rep->result(line);
      rep->paragraph(
          "The circle and the triangle clicked on the remote sensor's image; the pen draws the "
          "circle with the fixture, the operator presses the switch button half round it, and "
          "the fixture's held point runs to the triangle at 2 cm/s (CartesianFixture::set_path) "
          "with the pen pressed on the cake all the way.");
      vpImage<vpRGBa> I = run.colour;
      const vpHomogeneousMatrix kMw = run.wMk.inverse();
      const auto draw_path = [&](const ClickedPath& path, const vpColor& c) {
        for (std::size_t i = 1; i < path.samples.size(); ++i)
          vpImageDraw::drawLine(I, path.samples[i - 1].pixel, path.samples[i].pixel, c, 1);
      };
      draw_path(run.circle, vpColor::blue);
      draw_path(run.triangle, vpColor::darkGreen);
      for (const auto* clicks : {&run.circle_clicks, &run.triangle_clicks})
        for (const vpImagePoint& c : *clicks) vpImageDraw::drawCross(I, c, 5, vpColor::red, 1);
      for (std::size_t i = 10; i < run.samples.size(); i += 10)
        vpImageDraw::drawLine(
            I, examples::cake_detail::project(kMw, run.cam, run.samples[i - 10].tip_w),
            examples::cake_detail::project(kMw, run.cam, run.samples[i].tip_w), vpColor::black, 1);
      rep->image("clicked.png", I,
                 "The remote sensor's image: the clicks (red), the clicked circle (blue) and "
                 "triangle (green), the pen's line (black)");
      rep->table(
          {"measure", "value"},
          {{"error to the circle, mean / sd / max",
            std::to_string(1000.0 * e_circle.mean_m) + " / " +
                std::to_string(1000.0 * e_circle.sd_m) + " / " +
                std::to_string(1000.0 * e_circle.max_m) + " mm"},
           {"error to the triangle, mean / sd / max",
            std::to_string(1000.0 * e_triangle.mean_m) + " / " +
                std::to_string(1000.0 * e_triangle.sd_m) + " / " +
                std::to_string(1000.0 * e_triangle.max_m) + " mm"},
           {"switch: from the press to the triangle",
            std::to_string(run.t_switched - run.t_press) + " s"},
           {"force step per cycle: drawing / switching / switching without a contact "
            "event",
            std::to_string(draw_step) + " / " + std::to_string(switch_step) + " / " +
                std::to_string(switch_quiet_step) + " N"},
           {"a switch without a blend would step", std::to_string(run.unblended_step_n) + " N"},
           {"losses of contact; least contact force",
            std::to_string(losses) + "; " + std::to_string(f_min) + " N"}});
      const std::string why = write_trace_and_plots(rep->dir(), run);
      rep->file("trace.csv", "the 1 kHz trace: tip, forces, the switch's state");
      if (why.empty()) {
        rep->file("drawn.png", "the pen's line over the paths (the cake's axes)");
        rep->file("force.png", "the contact force and the commanded force against time");
      } else {
        rep->paragraph("No plots: " + why + ".");
      }
      if (!examples::finish_report(kProgram, *rep)) return examples::kExitFailure;
    }
    return ok ? examples::kExitSuccess : examples::kExitFailure;
  } catch (const Error& e) {
    examples::print_error_line(kProgram, e.what());
    return examples::kExitFailure;
  }
}
