// display_compliant_study — study 3 of the display interface (thesis §5.3): the Compliant
// mode's tasks, a drawer opened and closed and a jar's lid turned loose, repeated by the
// scripted user of example 11 on the dynamic WAM, beside the thesis's times for people.
//
// Each trial is one session (examples/common/display_compliant_session.hpp): click the
// handle, align and grasp, pull to the end stop, push it closed, leave it; click the lid,
// toggle to rotate, align and grasp, three turns of 3 s at 2 N m. Randomised per trial,
// seeded by the trial's number:
//   the clicks        each offset from the handle's front face's centre and the lid's top's
//                     centre by N(0, 2 px) per axis (a touch pad's aim);
//   the drawer        its Coulomb friction uniform in [2, 6] N (runners from smooth to
//                     stiff; 20 N pulls it at any of them);
//   the lid           its breakaway torque uniform in [0.8, 1.6] N m (the 2 N m turn breaks
//                     any of them);
//   the arm's start   each joint of the start pose offset uniformly within +-0.05 rad;
//   the sensor noise  its seed.
// Success: the drawer's joint within 5 mm of its end stop after the pull and of 0 after the
// push; the lid turned past its loose angle (0.9 rad). Robot time: the align and compliant
// stages as simulated (the user's waits in between are not counted).
//
// Usage: display_compliant_study [--trials N] [--first-seed S] [--out FILE.md] [--verbose]

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <vistask/core/error.hpp>
#include <vistask/core/random.hpp>
#include <vistask/report/progress.hpp>

#include "common/cli.hpp"
#include "common/display_compliant_session.hpp"
#include "common/display_compliant_world.hpp"

using namespace vistask;

namespace {

constexpr const char* kProgram = "display_compliant_study";

struct Trial {
  bool opened{false}, closed{false}, loose{false};
  double open_s{0.0}, close_s{0.0}, lid_s{0.0};
};

Trial one_trial(std::uint64_t seed, bool verbose) {
  Rng rng(derive_seed(3000, seed));
  examples::CompliantWorldParams wp;
  wp.seed = seed;
  wp.drawer_coulomb = rng.uniform(2.0, 6.0);
  wp.lid_breakaway = rng.uniform(0.8, 1.6);
  for (unsigned i = 0; i < wp.q0.size(); ++i) wp.q0[i] += rng.uniform(-0.05, 0.05);
  examples::CompliantWorld w(wp);
  examples::SessionTimes t;
  t.handle_du = rng.normal(0.0, 2.0), t.handle_dv = rng.normal(0.0, 2.0);
  t.lid_du = rng.normal(0.0, 2.0), t.lid_dv = rng.normal(0.0, 2.0);
  t.push = t.leave;
  t.leave = t.push + 6.0;
  examples::CompliantRun run(w, examples::compliant_session(w, t));
  Trial r;
  double opened_at = -1.0;
  if (verbose)
    std::fprintf(stderr,
                 "trial %llu: drawer friction %.2f N, lid breakaway %.2f N m, clicks (%+.1f, "
                 "%+.1f) and (%+.1f, %+.1f) px\n",
                 static_cast<unsigned long long>(seed), wp.drawer_coulomb, wp.lid_breakaway,
                 t.handle_du, t.handle_dv, t.lid_du, t.lid_dv);
  run.play([&](const std::string& line) {
    if (verbose)
      std::fprintf(stderr, "%s drawer %.4f m lid %.3f rad\n", line.c_str(), w.drawer_opening(),
                   w.lid_angle());
    if (opened_at < 0.0 && run.drawer_exits.size() == 1 && run.drawer_exits[0] == "blocked")
      opened_at = w.drawer_opening();
  });
  r.opened = opened_at >= 0.0 && std::abs(opened_at - w.drawer().travel) < 5e-3;
  r.closed = run.drawer_exits.size() == 2 && std::abs(w.drawer_opening()) < 5e-3;
  r.loose = w.lid_loose();
  r.open_s = run.drawer_align + run.drawer_run;
  r.close_s = run.drawer_push;
  r.lid_s = run.lid_until_loose;
  return r;
}

std::string mean_sd(const std::vector<double>& v) {
  if (v.empty()) return "-";
  double m = 0.0;
  for (double x : v) m += x;
  m /= double(v.size());
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  s = v.size() > 1 ? std::sqrt(s / double(v.size() - 1)) : 0.0;
  char text[64];
  std::snprintf(text, sizeof text, "%.1f ± %.1f s", m, s);
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Study 3: the display interface's Compliant tasks on the dynamic WAM", kProgram};
  examples::show_defaults(app);
  int trials = 7, first_seed = 1;
  std::string out_file;
  bool verbose = false;
  app.add_option("--trials", trials, "repetitions of each task")->check(CLI::Range(1, 1000));
  app.add_option("--first-seed", first_seed, "seed of the first trial")
      ->check(CLI::Range(1, 1 << 30));
  app.add_option("--out", out_file, "also write the table (markdown) here");
  app.add_flag("--verbose", verbose, "each trial's states on stderr");
  if (const auto code = examples::parse_command_line(app, argc, argv)) return *code;

  try {
    report::Progress progress("compliant", std::size_t(trials));
    std::vector<double> open_s, close_s, drawer_s, lid_s;
    int opened = 0, closed = 0, loose = 0;
    for (int k = 0; k < trials; ++k) {
      const Trial r = one_trial(std::uint64_t(first_seed + k), verbose);
      opened += r.opened, closed += r.closed, loose += r.loose;
      if (r.opened) open_s.push_back(r.open_s);
      if (r.closed) close_s.push_back(r.close_s);
      if (r.opened && r.closed) drawer_s.push_back(r.open_s + r.close_s);
      if (r.loose) lid_s.push_back(r.lid_s);
      progress.advance(std::string(r.opened ? "o" : "-") + (r.closed ? "c" : "-") +
                       (r.loose ? "l" : "-"));
    }
    progress.finish();

    std::ostringstream md;
    const auto rate = [trials](int n) { return std::to_string(n) + "/" + std::to_string(trials); };
    md << "| task | success (simulation) | robot time (simulation) | people, interface (thesis) "
          "| people, joystick (thesis) |\n"
       << "|---|---|---|---|---|\n"
       << "| drawer: open, then close | " << rate(int(drawer_s.size())) << " | "
       << mean_sd(drawer_s) << " (open " << mean_sd(open_s) << ", close " << mean_sd(close_s)
       << ") | 76 ± 8 s | 118 ± 9 s |\n"
       << "| jar: lid turned loose | " << rate(loose) << " | " << mean_sd(lid_s)
       << " | 127 ± 20 s | 223 ± 14 s |\n";
    md << "\nRobot time is what the simulation measures: the align and compliant stages (open: "
          "align, grasp and pull to the end stop; close: the push to closed; the lid: align, "
          "grasp and the turns until it was loose). The people's times (one user, 7 "
          "repetitions, thesis §5.3.3.3) include their clicks, their deciding and their fine "
          "alignment by teleoperation.\n";
    std::printf("%s: %d trials from seed %d\n\n%s", kProgram, trials, first_seed, md.str().c_str());
    if (!out_file.empty()) {
      std::ofstream f(out_file);
      f << md.str();
      if (!f) throw Error("cannot write '" + out_file + "'");
    }
    const bool all = opened == trials && closed == trials && loose == trials;
    return all ? examples::kExitSuccess : examples::kExitFailure;
  } catch (const Error& e) {
    examples::print_error_line(kProgram, e.what());
    return examples::kExitFailure;
  }
}
