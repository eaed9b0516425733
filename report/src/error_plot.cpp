#include <vistask/report/error_plot.hpp>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <vistask/core/error.hpp>
#include <vistask/tasks/unit.hpp>

namespace vistask::report {

namespace {

constexpr tasks::Unit kUnits[] = {tasks::Unit::Pixel, tasks::Unit::Metre, tasks::Unit::Radian,
                                  tasks::Unit::Newton};
// One colour per unit: the RMS line and its tolerance lines.
const char* const kUnitColours[] = {"#1f4e9c", "#2a8a2a", "#c2571a", "#7b3fa0"};

// A string in gnuplot's single quotes.
std::string gp_quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

std::string tolerance_text(double v, tasks::Unit u) {
  char b[64];
  std::snprintf(b, sizeof b, "%g %s", v, tasks::to_string(u).c_str());
  return b;
}

}  // namespace

// Spawned directly, not through two shells (`command -v`, then `cd && gnuplot`), which cost a
// fork and an exec each.
std::string run_gnuplot(const std::string& dir, const std::string& script,
                        const std::string& image) {
  posix_spawn_file_actions_t actions;
  if (posix_spawn_file_actions_init(&actions) != 0) return "gnuplot could not be started";
  std::string why;
  if (posix_spawn_file_actions_addchdir_np(&actions, dir.c_str()) != 0 ||
      posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0) != 0)
    why = "gnuplot could not be started";
  pid_t pid = 0;
  if (why.empty()) {
    std::string name = "gnuplot", arg = script;
    char* argv[] = {name.data(), arg.data(), nullptr};
    const int rc = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv, ::environ);
    if (rc == ENOENT)
      why = "gnuplot is not installed";
    else if (rc != 0)
      why = "gnuplot could not be started";
  }
  posix_spawn_file_actions_destroy(&actions);
  if (!why.empty()) return why;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return "gnuplot failed on " + script;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return "gnuplot failed on " + script;
  if (!image.empty() && !std::filesystem::exists(dir + "/" + image))
    return "gnuplot failed on " + script;
  return "";
}

ErrorPlot write_error_plot(const vs::Trace& trace, const StageLog& log, const std::string& dir,
                           const std::string& title, const std::string& stem) {
  ErrorPlot out;
  out.data = stem + ".dat";
  out.script = stem + ".gp";
  const std::string png = stem + ".png";
  const std::filesystem::path folder(dir);

  // The data: the RMS of each unit's rows per step.
  tasks::PerUnit<bool> present;
  {
    const std::string path = (folder / out.data).string();
    std::ofstream d(path);
    if (!d) throw Error("cannot write the plot data '" + path + "'");
    d.precision(10);
    d << "# step time_s rms_px rms_m rms_rad rms_N\n";
    for (std::size_t i = 0; i < trace.size(); ++i) {
      const vs::TraceRow& r = trace[i];
      tasks::PerUnit<double> sum;
      tasks::PerUnit<std::size_t> n;
      const StageLog::Span* span = log.span_of(i);
      if (span && r.e.size() > 0) {
        const auto rows = span->stage.task.row_info(r.views.camera_count());
        if (rows.size() == r.e.size())
          for (std::size_t k = 0; k < rows.size(); ++k) {
            const double e = r.e[static_cast<unsigned>(k)];
            sum[rows[k].unit] += e * e;
            ++n[rows[k].unit];
          }
      }
      d << i << ' ' << r.time;
      for (tasks::Unit u : kUnits) {
        const double rms = n[u] ? std::sqrt(sum[u] / n[u]) : 0.0;
        // Zero has no place on a log scale: it is left out like a missing value.
        if (n[u] && rms > 0.0 && std::isfinite(rms)) {
          d << ' ' << rms;
          present[u] = true;
        } else {
          d << " ?";
        }
      }
      d << '\n';
    }
    d.flush();
    if (!d) throw Error("writing the plot data '" + path + "' failed");
  }

  // The script: relative names only.
  {
    const std::string path = (folder / out.script).string();
    std::ofstream g(path);
    if (!g) throw Error("cannot write the plot script '" + path + "'");
    g << "# " << title << ": the RMS of the error rows per unit and step. Run it from its folder:\n"
      << "#   gnuplot " << out.script << "\n"
      << "set terminal pngcairo size 960,560 font 'sans,10'\n"
      << "set output " << gp_quoted(png) << "\n"
      << "set title " << gp_quoted(title) << "\n"
      << "set xlabel 'step'\nset ylabel 'RMS of the error rows (unit in the key)'\n"
      << "set logscale y\nset grid\nset datafile missing '?'\n"
      << "set key outside right top box\n";
    int tag = 1;
    for (const StageLog::Span& s : log.spans()) {
      const std::size_t end = s.result ? s.end_step : log.steps();
      if (end <= s.first_step) continue;
      g << "set arrow " << tag++ << " from " << s.first_step << ", graph 0 to " << s.first_step
        << ", graph 1 nohead dt 2 lw 1 lc rgb '#606060'\n";
      g << "set label " << tag++ << ' ' << gp_quoted(s.stage.name) << " at " << s.first_step
        << ", graph 0.97 offset 0.6,0 left front textcolor rgb '#303030'\n";
      int drawn = 0;  // tolerance labels of this stage, stacked upwards
      for (std::size_t k = 0; k < 4; ++k) {
        const tasks::Unit u = kUnits[k];
        const auto tol = s.stage.tolerance(u);
        if (!tol || !present[u] || !(*tol > 0.0)) continue;
        g << "set arrow " << tag++ << " from " << s.first_step << ", " << *tol << " to " << end - 1
          << ", " << *tol << " nohead dt 3 lw 2 lc rgb '" << kUnitColours[k] << "'\n";
        g << "set label " << tag++ << ' ' << gp_quoted("tolerance " + tolerance_text(*tol, u))
          << " at " << end - 1 << ", " << *tol << " right offset 0," << 0.7 + 1.2 * drawn++
          << " front textcolor rgb '" << kUnitColours[k] << "'\n";
      }
    }
    std::string plots;
    for (std::size_t k = 0; k < 4; ++k) {
      if (!present[kUnits[k]]) continue;
      plots += std::string(plots.empty() ? "" : ", \\\n     ") + gp_quoted(out.data) +
               " using 1:" + std::to_string(3 + k) + " with lines lw 2 lc rgb '" + kUnitColours[k] +
               "' title " + gp_quoted("RMS(e) [" + tasks::to_string(kUnits[k]) + "]");
    }
    // Key entries for the marks drawn as arrows.
    plots += std::string(plots.empty() ? "" : ", \\\n     ") +
             "NaN with lines dt 3 lw 2 lc rgb '#303030' title 'tolerance', \\\n"
             "     NaN with lines dt 2 lw 1 lc rgb '#606060' title 'stage change'";
    if (!present[tasks::Unit::Pixel] && !present[tasks::Unit::Metre] &&
        !present[tasks::Unit::Radian] && !present[tasks::Unit::Newton])
      g << "unset logscale y\nset yrange [0:1]\n";
    g << "plot " << plots << "\n";
    g.flush();
    if (!g) throw Error("writing the plot script '" + path + "' failed");
  }

  std::error_code ec;
  std::filesystem::remove(folder / png, ec);
  out.why_not = run_gnuplot(dir, out.script);
  if (out.why_not.empty() && !std::filesystem::exists(folder / png))
    out.why_not = "gnuplot failed on " + out.script;
  if (!out.why_not.empty()) return out;
  out.image = png;
  return out;
}

}  // namespace vistask::report
