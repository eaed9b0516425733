#pragma once
//! \file ball_drawing_report.hpp
//! The report of example 14 (writing on a ball, examples/common/ball_drawing.hpp): the
//! sensor's image with the clicks and the lifted paths, how the lifted paths sit on the
//! sphere, the measures, per path a plot of the drawn lines over the intended curve in the
//! ball's arcs (along the great circle, across it) with their 3D error along the path, the
//! normal force and the pen's tilt to the sphere's normal against time, the rim probe, and
//! the samples as a CSV trace. Plots are gnuplot scripts beside their data.

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <vistask/report/error_plot.hpp>
#include <vistask/report/report.hpp>

#include "common/ball_drawing.hpp"
#include "common/path_drawing.hpp"
#include "common/path_drawing_report.hpp"

namespace vistask::examples {

namespace detail {
inline double degrees(double rad) {
  return rad * 180.0 / M_PI;
}
//! Runs a gnuplot script and links its image in the report, or says why not.
inline void plot_into(report::Report& rep, const std::string& stem, const std::string& what) {
  const std::string why = report::run_gnuplot(rep.dir(), stem + ".gp", stem + ".png");
  if (why.empty())
    rep.paragraph("![" + what + "](" + stem + ".png)");
  else
    rep.paragraph("No image of " + stem + ": " + why + ".");
  rep.file(stem + ".gp", "the gnuplot script of " + stem);
}
}  // namespace detail

//! Writes the report's sections: `results` in scenes × configs order, `checks` one per
//! scene (check_path_frames), `rim` the rim probe of the first scene.
inline void write_ball_drawing_report(report::Report& rep, const std::vector<PathScene>& scenes,
                                      const std::vector<PathFrameCheck>& checks,
                                      const std::vector<DrawingResult>& results,
                                      const RimProbe& rim, const PathDrawingParams& p,
                                      const BallDrawingParams& b, double error_bound_m) {
  using detail::degrees;
  using detail::fixed;
  rep.paragraph(
      "A ball of radius " + fixed(1e3 * b.radius_m, 0) +
      " mm stands fixed in front of the WAM. The operator clicks each path on the remote "
      "RGB-D sensor's image of it (" +
      std::to_string(b.image_width) + " x " + std::to_string(b.image_height) +
      " px, f = " + fixed(b.focal_px, 0) + " px, " + fixed(b.sensor_distance_m, 2) +
      " m from the ball's top, "
      "tilted " +
      fixed(degrees(b.sensor_tilt_rad), 0) + "° from the vertical towards the arm's base; " +
      (b.depth_noise ? "Kinect-like depth noise" : "exact depth") + "), every " +
      fixed(1e3 * b.click_step_m, 0) +
      " mm of arc where the intended curve projects; fixtures::clicked_path lifts the clicks "
      "through the depth, with the integral-image normals towards the sensor. The line is the "
      "great circle's arc over " +
      fixed(degrees(b.arc_rad), 0) +
      "°, centred on the ball's top and running away from the base; the sinusoid swings "
      "across it along the meridians, " +
      fixed(1e3 * b.amplitude_m, 0) + " mm of arc every " + fixed(1e3 * b.wavelength_m, 0) +
      " mm. The simulated operator (seed " + std::to_string(p.op.seed) +
      ") draws each path with the pen on the dynamic WAM. The error is the 3D distance of the "
      "drawn line (the pen's trace on the ball) to the intended curve; the force is the "
      "ball's push on the pen along the sphere's normal at the tip, from the first touch.");
  rep.image("clicked_paths.png", clicked_paths_image(scenes),
            "The remote sensor's image of the ball with the clicks (crosses) and the lifted "
            "paths' samples projected back (lines)");
  rep.image("clicked_paths_zoom.png", clicked_paths_image(scenes, 3),
            "The same, cropped to the clicks and enlarged 3 times");

  rep.heading("The lifted paths on the sphere");
  std::vector<std::vector<std::string>> rows;
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    const PathScene& s = scenes[i];
    const PathFrameCheck& f = checks[i];
    const interfaces::fixtures::TrajectoryError e =
        interfaces::fixtures::trajectory_error(s.path.points_w(), s.truth);
    rows.push_back(
        {to_string(s.shape), std::to_string(s.clicks.size()), std::to_string(s.path.samples.size()),
         fixed(1e3 * s.path.length_m, 1),
         fixed(1e3 * e.mean_m, 2) + " (" + fixed(1e3 * e.max_m, 2) + ")",
         fixed(1e3 * f.radial_max_m, 3),
         fixed(degrees(f.normal_mean_rad), 2) + " (" + fixed(degrees(f.normal_max_rad), 2) + ")",
         fixed(degrees(f.normal_turn_rad), 1),
         fixed(1e3 * f.pixel_min_m, 2) + " to " + fixed(1e3 * f.pixel_max_m, 2)});
  }
  rep.table({"path", "clicks", "samples", "length [mm]", "to the intended curve, mean (max) [mm]",
             "to the sphere, max [mm]", "normal to the sphere's, mean (max) [°]",
             "normal's turn [°]", "a pixel on the ball [mm]"},
            rows);

  rows.clear();
  for (const DrawingResult& r : results)
    rows.push_back(
        {to_string(r.config), to_string(r.shape),
         fixed(1e3 * r.error.mean_m, 2) + " ± " + fixed(1e3 * r.error.sd_m, 2),
         fixed(1e3 * r.error.max_m, 2), std::to_string(r.losses), fixed(r.time_s, 2),
         fixed(r.sparc, 2), fixed(r.force_mean_n, 2) + " ± " + fixed(r.force_sd_n, 2),
         fixed(degrees(r.tilt_mean_rad), 2) + " (" + fixed(degrees(r.tilt_max_rad), 2) + ")",
         fixed(1e3 * r.reached_m, 1), r.done ? "yes" : "no"});
  rep.heading("Measures");
  rep.table({"configuration", "path", "error, mean ± sd [mm]", "max [mm]", "losses of contact",
             "time [s]", "SPARC", "normal force [N]", "pen to −n̂, mean (max) [°]",
             "reached [mm of arc]", "done"},
            rows);
  rep.paragraph(
      "With the fixture each drawing must have no loss of contact and a mean error "
      "under " +
      fixed(1e3 * error_bound_m, 1) + " mm.");

  detail::write_drawing_trace(rep.path("trace.csv"), results, scenes, "along [m of arc]",
                              "across [m of arc]");
  rep.file("trace.csv",
           "every drawing's samples at " + fixed(p.record_hz, 0) +
               " Hz: configuration, path, time, the pen's tip in w, its arcs along and across "
               "the great circle, the normal force, the tip's 3D distance to the intended "
               "curve, the pen's axis to the sphere's −n̂, the operator's state");

  for (const PathScene& sc : scenes) {
    const std::string path = to_string(sc.shape), data = "ball_" + path + ".dat";
    std::ofstream d(rep.path(data));
    d << "# the intended curve: along [mm of arc], across [mm of arc]\n";
    for (const vpTranslationVector& x : sc.truth) {
      const auto ac = sc.on_paper(x);
      d << 1e3 * ac.first << ' ' << 1e3 * ac.second << '\n';
    }
    std::vector<std::string> names;
    for (const DrawingResult& r : results) {
      if (r.shape != sc.shape) continue;
      names.push_back(to_string(r.config));
      d << "\n\n# " << to_string(r.config)
        << ": the drawn line, along [mm of arc], across [mm of arc], 3D error [mm]\n";
      for (const vpTranslationVector& x : r.drawn_w) {
        const auto ac = sc.on_paper(x);
        d << 1e3 * ac.first << ' ' << 1e3 * ac.second << ' '
          << 1e3 * interfaces::fixtures::distance_to_polyline(x, sc.truth) << '\n';
      }
      d << "\n\n# " << to_string(r.config) << ": time [s], normal force [N], pen to -n [deg]\n";
      for (const DrawingSample& s : r.samples)
        d << s.t << ' ' << s.force_n << ' ' << degrees(s.tilt_rad) << '\n';
    }
    d.close();
    const std::string line_stem = "ball_drawn_line_" + path, time_stem = "ball_force_" + path;
    {
      std::ofstream g(rep.path(line_stem + ".gp"));
      g << "set terminal pngcairo size 1000," << 300 * names.size() + 60 << "\nset output '"
        << line_stem << ".png'\nset multiplot layout " << names.size() << ",2 title 'the " << path
        << " on the ball: drawn (red) over the intended curve (black)'\nunset key\n";
      for (std::size_t i = 0; i < names.size(); ++i)
        g << "set title '" << names[i]
          << "'\nset xlabel 'along the great circle [mm of arc]'\nset ylabel 'across [mm of "
             "arc]'\nplot '"
          << data << "' index 0 with lines lc rgb 'black' lw 2, '' index " << 1 + 2 * i
          << " using 1:2 with lines lc rgb 'red'\nset title '" << names[i]
          << ": 3D distance to the intended curve'\nset ylabel 'error [mm]'\nplot '" << data
          << "' index " << 1 + 2 * i << " using 1:3 with lines lc rgb 'red'\n";
      g << "unset multiplot\n";
    }
    {
      std::ofstream g(rep.path(time_stem + ".gp"));
      g << "set terminal pngcairo size 900,640\nset output '" << time_stem
        << ".png'\nset multiplot layout 2,1 title 'the " << path
        << " on the ball'\nset xlabel 'time [s]'\nset key top left\nset ylabel 'normal force "
           "[N]'\nplot ";
      for (std::size_t i = 0; i < names.size(); ++i)
        g << (i ? ", " : "") << "'" << data << "' index " << 2 + 2 * i
          << " using 1:2 with lines title '" << names[i] << "'";
      g << "\nset ylabel 'pen to -n [deg]'\nplot ";
      for (std::size_t i = 0; i < names.size(); ++i)
        g << (i ? ", " : "") << "'" << data << "' index " << 2 + 2 * i
          << " using 1:3 with lines title '" << names[i] << "'";
      g << "\nunset multiplot\n";
    }
    detail::plot_into(rep, line_stem, "the drawn lines of the " + path);
    detail::plot_into(rep, time_stem, "the normal force and the pen's tilt on the " + path);
    rep.file(data, "the " + path + "'s intended curve, drawn lines, forces and tilts");
  }

  rep.heading("Towards the rim");
  const RimSummary rs = summarise_rim(rim, scenes.front());
  rep.paragraph(
      "Clicks every 5° of arc from the ball's top along the great circle beyond the path's "
      "end, towards the far rim, up to " +
      fixed(degrees(rim.last_ok_rad), 0) + "°: " +
      (rim.to_rim.ok()
           ? "lifted (the sensor's ray at up to " + fixed(degrees(rs.incidence_max_rad), 1) +
                 "° to the sphere's normal). The lifted normals stay within " +
                 fixed(degrees(rs.normal_max_below_rad), 2) +
                 "° of the sphere's below 60° of incidence and within " +
                 fixed(degrees(rs.normal_max_above_rad), 2) + "° above it; the samples within " +
                 fixed(1e3 * rs.radial_max_m, 3) + " mm of the sphere"
           : rim.to_rim.reason) +
      ". One more click on the rim's last pixel with depth: " +
      (rim.at_rim.ok()
           ? "lifted, its last sample's normal " + fixed(degrees(rs.rim_normal_error_rad), 1) +
                 "° from the sphere's at " + fixed(degrees(rs.rim_incidence_rad), 1) +
                 "° of incidence"
           : rim.at_rim.reason) +
      ". One more click past the silhouette, on the table behind: " +
      (rim.past_rim.ok() ? std::string("lifted") : rim.past_rim.reason) +
      ". A click on no depth: " +
      (rim.no_depth.ok() ? std::string("lifted") : rim.no_depth.reason) + ".");
  {
    std::ofstream d(rep.path("rim.dat"));
    d << "# incidence [deg], the lifted normal's error to the sphere's [deg], distance to the "
         "sphere [mm]\n";
    for (const RimSample& r : rim.samples)
      d << degrees(r.incidence_rad) << ' ' << degrees(r.normal_error_rad) << ' '
        << 1e3 * r.radial_error_m << '\n';
    std::ofstream g(rep.path("rim.gp"));
    g << "set terminal pngcairo size 800,400\nset output 'rim.png'\nset title 'towards the rim: "
         "the lifted normals against the sensor''s incidence'\nset xlabel 'incidence [deg]'\n"
         "set ylabel 'normal error [deg]'\nunset key\nplot 'rim.dat' using 1:2 with points pt 7\n";
  }
  detail::plot_into(rep, "rim", "the rim probe's normals");
  rep.file("rim.dat", "the rim probe's samples");
}

}  // namespace vistask::examples
