#pragma once
//! \file path_drawing_report.hpp
//! The report of path drawings (examples/common/path_drawing.hpp): the sensor's image with
//! the clicks and the lifted paths, a table of the measures, per path a plot of the drawn
//! lines over the intended curve (one panel per configuration) and of the normal force
//! against time, and the samples as a CSV trace. The plots are gnuplot scripts beside
//! their data (`cd DIR && gnuplot drawn_line.gp` remakes them); without gnuplot the
//! report says so and keeps the data.

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <visp3/core/vpColor.h>

#include <vistask/report/error_plot.hpp>
#include <vistask/report/overlay.hpp>
#include <vistask/report/report.hpp>

#include "common/path_drawing.hpp"

namespace vistask::examples {

namespace detail {

inline std::string fixed(double v, int digits) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

//! Every sample of every drawing as CSV into `file`: configuration, path, time, the tip in w,
//! its coordinates on the surface (scene.on_paper, named `along` and `across`), the normal
//! force, the distance to the intended curve, the pen's axis to −n̂, the operator's state.
inline void write_drawing_trace(const std::string& file, const std::vector<DrawingResult>& results,
                                const std::vector<PathScene>& scenes, const std::string& along,
                                const std::string& across) {
  std::ofstream csv(file);
  csv << "config,path,time [s],x [m],y [m],z [m]," << along << ',' << across
      << ",normal force [N],error [m],pen to -n [rad],operator\n";
  for (const DrawingResult& r : results) {
    const PathScene* sc = nullptr;
    for (const PathScene& s : scenes)
      if (s.shape == r.shape) sc = &s;
    if (sc == nullptr) continue;
    for (const DrawingSample& s : r.samples) {
      const auto ac = sc->on_paper(s.tip_w);
      csv << to_string(r.config) << ',' << to_string(r.shape) << ',' << s.t << ',' << s.tip_w[0]
          << ',' << s.tip_w[1] << ',' << s.tip_w[2] << ',' << ac.first << ',' << ac.second << ','
          << s.force_n << ',' << s.side_m << ',' << s.tilt_rad << ','
          << interfaces::fixtures::to_string(s.status) << '\n';
    }
  }
}

}  // namespace detail

//! The sensor's image of the first scene with every scene's clicks (crosses) and lifted
//! path (its samples projected back, a line), one colour per path, cropped to the clicks
//! (with a margin of `margin` px) and enlarged `zoom` times (0: the whole image, 1:1).
inline vpImage<vpRGBa> clicked_paths_image(const std::vector<PathScene>& scenes, unsigned zoom = 0,
                                           double margin = 25.0) {
  const vpImage<vpRGBa>& full = scenes.front().colour;
  double i0 = 0.0, j0 = 0.0, scale = 1.0;
  vpImage<vpRGBa> I = full;
  if (zoom > 0) {
    double imin = 1e9, imax = -1e9, jmin = 1e9, jmax = -1e9;
    for (const PathScene& s : scenes)
      for (const vpImagePoint& c : s.clicks) {
        imin = std::min(imin, c.get_i()), imax = std::max(imax, c.get_i());
        jmin = std::min(jmin, c.get_j()), jmax = std::max(jmax, c.get_j());
      }
    i0 = std::max(0.0, imin - margin), j0 = std::max(0.0, jmin - margin);
    const double i1 = std::min(full.getHeight() - 1.0, imax + margin),
                 j1 = std::min(full.getWidth() - 1.0, jmax + margin);
    scale = zoom;
    I.resize(unsigned((i1 - i0 + 1) * zoom), unsigned((j1 - j0 + 1) * zoom));
    for (unsigned i = 0; i < I.getHeight(); ++i)
      for (unsigned j = 0; j < I.getWidth(); ++j)
        I[i][j] = full[unsigned(i0 + i / zoom)][unsigned(j0 + j / zoom)];
  }
  const auto to_image = [&](const vpImagePoint& p) {
    return vpImagePoint((p.get_i() - i0 + 0.5) * scale - 0.5, (p.get_j() - j0 + 0.5) * scale - 0.5);
  };
  const std::vector<vpColor> colours{vpColor::blue, vpColor::red, vpColor::darkGreen};
  std::vector<report::LegendEntry> legend;
  for (std::size_t n = scenes.size(); n-- > 0;) {  // the first path drawn last, on top
    const PathScene& s = scenes[n];
    const vpColor& col = colours[n % colours.size()];
    for (std::size_t k = 1; k < s.path.samples.size(); ++k) {
      vpImagePoint a, b;
      if (s.project(s.path.samples[k - 1].p_w, a) && s.project(s.path.samples[k].p_w, b))
        report::draw_segment(I, to_image(a), to_image(b), col, zoom > 0 ? 2 : 1);
    }
    for (const vpImagePoint& c : s.clicks)
      report::draw_mark(I, report::Mark::Cross, to_image(c), col, zoom > 0 ? 11 : 7, 1);
  }
  for (std::size_t n = 0; n < scenes.size(); ++n)
    legend.push_back({report::Mark::Cross, colours[n % colours.size()],
                      std::string(to_string(scenes[n].shape)) + ": " +
                          std::to_string(scenes[n].clicks.size()) + " clicks"});
  report::draw_legend(I, legend, "clicked", report::Corner::TopRight);
  return I;
}

//! Writes the report's sections for `results` (in scenes × configs order).
inline void write_path_drawing_report(report::Report& rep, const std::vector<PathScene>& scenes,
                                      const std::vector<DrawingResult>& results,
                                      const PathDrawingParams& p, double error_bound_m) {
  rep.paragraph(
      "The operator clicks each path on the remote RGB-D sensor's image of the paper (" +
      std::to_string(p.image_width) + " x " + std::to_string(p.image_height) + " px, " +
      detail::fixed(p.sensor_distance_m, 2) + " m from the path, tilted " +
      detail::fixed(p.sensor_tilt_rad * 180.0 / M_PI, 0) +
      "° from the paper's normal); fixtures::clicked_path lifts the clicks through the depth. "
      "The simulated operator (seed " +
      std::to_string(p.op.seed) +
      ") watches the same image and draws the lifted path with the pen on the dynamic WAM, "
      "in each configuration: uni (gamepad force, no fixture), uni-VF (the Cartesian "
      "fixture, the gamepad giving the drive along the path), bi (the hand on the master "
      "WAM, coupled joint to joint) and bi-VF (bi with the fixture). The error is the drawn "
      "line's (the pen's trace on the paper) distance to the intended curve; the force is "
      "the paper's push on the pen along its normal, from the first touch.");
  rep.image("clicked_paths.png", clicked_paths_image(scenes),
            "The remote sensor's image of the paper with the clicks (crosses) and the lifted "
            "paths' samples projected back (lines)");
  rep.image("clicked_paths_zoom.png", clicked_paths_image(scenes, 4),
            "The same, cropped to the clicks and enlarged 4 times: the clicks are on whole "
            "pixels, as a person clicks");
  std::vector<std::vector<std::string>> rows;
  for (const DrawingResult& r : results)
    rows.push_back(
        {to_string(r.config), to_string(r.shape),
         detail::fixed(1e3 * r.error.mean_m, 2) + " ± " + detail::fixed(1e3 * r.error.sd_m, 2),
         detail::fixed(1e3 * r.error.max_m, 2), std::to_string(r.losses),
         detail::fixed(r.time_s, 2), detail::fixed(r.sparc, 2),
         detail::fixed(r.force_mean_n, 2) + " ± " + detail::fixed(r.force_sd_n, 2),
         r.done ? "yes" : "no"});
  rep.heading("Measures");
  rep.table({"configuration", "path", "error, mean ± sd [mm]", "max [mm]", "losses of contact",
             "time [s]", "SPARC", "normal force [N]", "done"},
            rows);
  rep.paragraph(
      "With the fixture (uni-VF, bi-VF) each drawing must have no loss of contact "
      "and a mean error under " +
      detail::fixed(1e3 * error_bound_m, 1) + " mm.");

  // The trace: every sample of every drawing.
  detail::write_drawing_trace(rep.path("trace.csv"), results, scenes, "along [m]", "across [m]");
  rep.file("trace.csv",
           "every drawing's samples at " + detail::fixed(p.record_hz, 0) +
               " Hz: configuration, path, time, the pen's tip in w, along and across the "
               "path's axis on the paper, the normal force, the tip's distance to the "
               "intended curve, the pen's axis to the surface's −n̂, the operator's state");

  for (const PathScene& sc : scenes) {
    const std::string path = to_string(sc.shape);
    // Data: the intended curve, each configuration's drawn line and force.
    const std::string data = "path_" + path + ".dat";
    std::ofstream d(rep.path(data));
    d << "# the intended curve: along [mm], across [mm]\n";
    for (const vpTranslationVector& x : sc.truth) {
      const auto ac = sc.on_paper(x);
      d << 1e3 * ac.first << ' ' << 1e3 * ac.second << '\n';
    }
    std::vector<std::string> names;
    for (const DrawingResult& r : results) {
      if (r.shape != sc.shape) continue;
      names.push_back(to_string(r.config));
      d << "\n\n# " << to_string(r.config) << ": the drawn line, along [mm], across [mm]\n";
      for (const vpTranslationVector& x : r.drawn_w) {
        const auto ac = sc.on_paper(x);
        d << 1e3 * ac.first << ' ' << 1e3 * ac.second << '\n';
      }
      d << "\n\n# " << to_string(r.config) << ": time [s], normal force [N]\n";
      for (const DrawingSample& s : r.samples) d << s.t << ' ' << s.force_n << '\n';
    }
    d.close();
    const std::string line_stem = "drawn_line_" + path, force_stem = "force_" + path;
    {
      std::ofstream g(rep.path(line_stem + ".gp"));
      g << "set terminal pngcairo size 900," << (names.size() > 2 ? 700 : 380) << "\nset output '"
        << line_stem << ".png'\nset multiplot layout " << (names.size() + 1) / 2 << ","
        << (names.size() > 1 ? 2 : 1) << " title 'the " << path
        << ": drawn (red) over the intended curve (black)'\nset xlabel 'along the path [mm]'\n"
        << "set ylabel 'across [mm]'\nset size ratio -1\nunset key\n";
      for (std::size_t i = 0; i < names.size(); ++i)
        g << "set title '" << names[i] << "'\nplot '" << data
          << "' index 0 with lines lc rgb 'black' lw 2, '' index " << 1 + 2 * i
          << " with lines lc rgb 'red'\n";
      g << "unset multiplot\n";
    }
    {
      std::ofstream g(rep.path(force_stem + ".gp"));
      g << "set terminal pngcairo size 900,400\nset output '" << force_stem
        << ".png'\nset title 'the " << path
        << ": the paper''s push on the pen'\nset xlabel 'time [s]'\nset ylabel 'normal force "
           "[N]'\nset key top left\nplot ";
      for (std::size_t i = 0; i < names.size(); ++i)
        g << (i ? ", " : "") << "'" << data << "' index " << 2 + 2 * i << " with lines title '"
          << names[i] << "'";
      g << "\n";
    }
    for (const std::string& stem : {line_stem, force_stem}) {
      const std::string why = report::run_gnuplot(rep.dir(), stem + ".gp", stem + ".png");
      if (why.empty()) {
        // report::Report::image writes a vpImage; the plot is already a file: link it.
        rep.paragraph("![" + stem + "](" + stem + ".png)");
      } else {
        rep.paragraph("No image of " + stem + ": " + why + ".");
      }
      rep.file(stem + ".gp", "the gnuplot script of " + stem);
    }
    rep.file(data, "the " + path + "'s intended curve, drawn lines and forces (gnuplot blocks)");
  }
}

}  // namespace vistask::examples
