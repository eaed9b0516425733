// 02_ibvs_four_points — calibrated image-based visual servoing through vistask's API: the
// scenario of ViSP's tutorial-ibvs-4pts.
//
// A free-flying camera (ViSP's vpSimulatorCamera, commanded by its twist v_c) sees four
// points of a square of side 0.2 m in the object plane z_o = 0. The desired view is the
// one from cdMo = (0, 0, 0.75 m, 0, 0, 0); the camera starts at
// cMo = (0.15, -0.1, 1 m, 10 deg, -10 deg, 50 deg). The task stacks one
// point-to-target term per corner, e = p* - p in pixels (thesis eq. 3.6), so de/dv_c = -K L_x with
// L_x the interaction matrix of a point (Chaumette & Hutchinson 2006) at the current depth,
// p* a tasks::Target (the corner's pixel in the desired view, not an observation),
// and the law is v_c = -lambda (de/dv_c)^+ e = -lambda L_x^+ (x - x*), as vpServo's
// EYEINHAND_CAMERA with the current interaction matrix. It stops when the squared error
// sum in normalised coordinates falls below 1e-4. Run with a constant gain (0.5) and with
// ViSP's adaptive gain lambda(0) = 4, lambda(inf) = 0.4, lambda'(0) = 30.
// The report folder (--report, checked before the runs) holds report.md with a section per
// gain: its stage, error plot, the camera's last view (the points rendered as discs) with
// the points' trajectories and goals, and the labelled trace.
//
// Usage: 02_ibvs_four_points [--report DIR]
// Exit status: 0, or 1 when the report folder cannot be written.

#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include <visp3/core/vpMath.h>
#include <visp3/core/vpPoint.h>
#include <CLI/CLI.hpp>

#include <vistask/core/error.hpp>
#include <vistask/report/overlay.hpp>
#include <vistask/report/stage_log.hpp>
#include <vistask/robots/cameras/image_renderer.hpp>
#include <vistask/vs/servo_loop.hpp>

#include "common/cli.hpp"
#include "common/four_points.hpp"
#include "common/report_folder.hpp"

using namespace vistask;

namespace {

// Focal length of the pixel camera [px]; the task runs in pixels, the stop test of the
// tutorial in normalised coordinates: sum (x - x*)^2 < 1e-4 <=> rms_px < f sqrt(1e-4 / 8).
const vpCameraParameters cam(800.0, 800.0, 320.0, 240.0);

// The camera's view of the points at wMc: discs of 1 cm facing it, on a blank background.
vpImage<vpRGBa> render(const vpHomogeneousMatrix& wMc, const vpHomogeneousMatrix& wMo,
                       const std::vector<vpPoint>& points) {
  robots::Camera camera;
  camera.name = "camera";
  camera.intrinsics = cam;
  camera.mount = robots::Mount::EyeInHand;  // the free-flying camera: e = c
  std::vector<robots::DotMarker> dots;
  for (std::size_t i = 0; i < points.size(); ++i) {
    robots::DotMarker d;
    d.name = "p" + std::to_string(i);
    d.center =
        wMo * vpTranslationVector(points[i].get_oX(), points[i].get_oY(), points[i].get_oZ());
    d.normal = wMc.getTranslationVector() - d.center;
    d.radius_m = 0.01;
    dots.push_back(d);
  }
  robots::ImageRenderer renderer;
  vpImage<vpRGBa> I;
  renderer.render(camera, wMc, dots, {}, std::nullopt, I);
  return I;
}

vs::StageResult servo(const std::optional<vs::AdaptiveGain>& adaptive, const std::string& name,
                      report::Report& rep) {
  examples::FourPoints scene(cam);
  vs::ServoParams params = scene.ibvs_params();
  // vpServo's plain pseudo-inverse: no damping until the Jacobian is singular.
  params.law.singular_threshold = params.law.singular_floor;
  params.law.adaptive = adaptive;
  vs::ServoLoop loop(scene.robot(), scene.observe(), params);
  const auto log = std::make_shared<report::StageLog>();
  loop.add_observer(log);
  const vs::StageResult r =
      loop.run({"ibvs", scene.task(), cam.get_px() * std::sqrt(1e-4 / 8.0), 1000});

  // Report: a section per gain, its files in a folder of the gain's name.
  const std::string dir = adaptive ? "adaptive" : "constant";
  rep.heading(name);
  rep.stages(*log);
  rep.error_plot(loop.trace(), *log, "IBVS, " + name, dir + "/error");
  vpImage<vpRGBa> I = render(scene.robot().getPosition(), scene.wMo(), scene.points());
  report::FeatureOverlay overlay;
  for (std::size_t i = 0; i < scene.points().size(); ++i) {
    overlay.tracked.push_back(examples::FourPoints::name(i));
    overlay.desired.emplace_back(examples::FourPoints::name(i) + "*", scene.desired()[i]);
  }
  report::draw_feature_overlay(I, loop.trace(), 0, overlay, "camera, " + name);
  rep.image(dir + "/camera.png", I, name + ": the last view, the points' paths and their goals");
  rep.trace(loop.trace(), *log, {"camera"}, dir + "/trace.csv");
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Calibrated IBVS of a free-flying camera on four points (ViSP's tutorial-ibvs-4pts)"};
  examples::show_defaults(app);
  std::string report_dir = "report_02_ibvs_four_points";
  app.add_option("--report", report_dir, "report folder");
  if (const auto rc = examples::parse_command_line(app, argc, argv)) return *rc;
  auto rep = examples::open_report("02_ibvs_four_points", report_dir,
                                   "02_ibvs_four_points: calibrated IBVS of four points");
  if (!rep) return 1;
  std::string summary;
  // The adaptive gain is evaluated on the command before the gain (m/s, rad/s), as vpServo
  // does, so ViSP's (4, 0.4, 30) carries over although the task's error is in pixels.
  const vs::AdaptiveGain adaptive{4.0, 0.4, 30.0};
  bool ok = true;
  for (const auto& [name, gain] :
       {std::pair<const char*, std::optional<vs::AdaptiveGain>>{"lambda = 0.5", std::nullopt},
        {"adaptive gain (4, 0.4, 30)", adaptive}}) {
    vs::StageResult r;
    try {
      r = servo(gain, name, *rep);
    } catch (const Error& e) {
      std::fprintf(stderr, "02_ibvs_four_points: %s\n", e.what());
      return 1;
    }
    summary += (summary.empty() ? "" : "; ") + std::string(name) + ": " + vs::to_string(r.status) +
               " after " + std::to_string(r.commands) + " iterations";
    std::printf(
        "02_ibvs_four_points, %-27s %-9s after %zu iterations, sum of squared errors %.3e\n", name,
        vs::to_string(r.status).c_str(), r.commands,
        r.e.sumSquare() / (cam.get_px() * cam.get_px()));
    if (!r.reason.empty()) std::printf("  stopped: %s\n", r.cause.describe().c_str());
    ok = ok && r.status == vs::ServoStatus::Converged;
  }
  rep->result(summary);
  const bool written = examples::finish_report("02_ibvs_four_points", *rep);
  return ok && written ? examples::kExitSuccess : examples::kExitFailure;
}
