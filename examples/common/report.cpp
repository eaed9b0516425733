#include "report.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <visp3/core/vpImage.h>
#include <visp3/core/vpImageDraw.h>
#include <visp3/io/vpImageIo.h>

#include <vistask/core/error.hpp>
#include <vistask/tasks/image_line.hpp>

namespace vistask::examples {

void make_directory(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error("cannot create the report folder '" + dir + "': " + ec.message());
}

bool write_error_plot(const vs::Trace& trace, const std::string& dir, const std::string& title) {
  const std::string data = dir + "/error.dat";
  {
    std::ofstream out(data);
    if (!out) throw Error("cannot write '" + data + "'");
    out << "# iteration stage rms_px norm_e\n";
    for (const auto& row : trace.rows())
      if (row.e.size() > 0)
        out << row.iteration << ' ' << row.stage << ' ' << row.rms_px << ' ' << row.norm_e << '\n';
  }
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) return false;
  const std::string script = dir + "/error.gp";
  {
    std::ofstream gp(script);
    gp << "set terminal pngcairo size 800,500\n"
       << "set output '" << dir << "/error.png'\n"
       << "set title '" << title << "'\n"
       << "set xlabel 'iteration'\nset ylabel 'error [px]'\nset logscale y\nset grid\n"
       << "plot '" << data << "' using 1:3 with lines lw 2 title 'rms(e)', "
       << "'' using 1:4 with lines lw 1 title '||e||'\n";
  }
  return std::system(("gnuplot '" + script + "' 2>/dev/null").c_str()) == 0;
}

namespace {

// The segment of an image line inside a w x h image, if any.
bool clip_line(const tasks::ImageLine& l, double w, double h, vpImagePoint& a, vpImagePoint& b) {
  // Points of the line at the four borders, kept when inside the image.
  std::vector<vpImagePoint> pts;
  auto add = [&](double u, double v) {
    if (u >= -0.5 && u <= w + 0.5 && v >= -0.5 && v <= h + 0.5) pts.emplace_back(v, u);
  };
  if (std::abs(l.b()) > 1e-12) {
    add(0, -(l.a() * 0 + l.c()) / l.b());
    add(w, -(l.a() * w + l.c()) / l.b());
  }
  if (std::abs(l.a()) > 1e-12) {
    add(-(l.b() * 0 + l.c()) / l.a(), 0);
    add(-(l.b() * h + l.c()) / l.a(), h);
  }
  if (pts.size() < 2) return false;
  a = pts.front();
  b = pts.back();
  return true;
}

}  // namespace

void write_camera_image(const vs::Trace& trace, std::size_t index, const robots::Camera& camera,
                        const Overlay& overlay, const std::string& path) {
  vpImage<vpRGBa> image(camera.height, camera.width, vpRGBa(235, 235, 235));
  if (!trace.empty()) {
    for (const auto& name : overlay.tracked) {
      const vpImagePoint* prev = nullptr;
      for (const auto& row : trace.rows()) {
        if (index >= row.views.camera_count()) continue;
        const vpImagePoint* p = row.views[index].find(name);
        if (p && prev) vpImageDraw::drawLine(image, *prev, *p, vpColor::red, 1);
        if (p) prev = p;
      }
    }
    const tasks::CameraView& last = trace.rows().back().views[index];
    for (const auto& [a, b] : overlay.lines) {
      const vpImagePoint *pa = last.find(a), *pb = last.find(b);
      if (!pa || !pb) continue;
      vpImagePoint s, t;
      if (auto l = tasks::ImageLine::through(*pa, *pb);
          l && clip_line(*l, camera.width, camera.height, s, t))
        vpImageDraw::drawLine(image, s, t, vpColor::blue, 1);
    }
    for (const auto& name : overlay.targets)
      if (const vpImagePoint* p = last.find(name))
        vpImageDraw::drawCross(image, *p, 12, vpColor::darkGreen, 2);
    for (const auto& name : overlay.tracked)
      if (const vpImagePoint* p = last.find(name))
        vpImageDraw::drawCircle(image, *p, 4, vpColor::red, 2);
  }
  try {
    vpImageIo::write(image, path);
  } catch (const std::exception& e) {
    throw Error("cannot write the image '" + path + "': " + e.what());
  }
}

}  // namespace vistask::examples
