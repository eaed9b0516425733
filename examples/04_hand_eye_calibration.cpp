// 04_hand_eye_calibration — eye-in-hand and eye-to-hand calibration of a simulated
// Viper850 from rendered AprilTag images.
//
// Frames (ViSP names, aMb = pose of b in a): w robot base / world, e end-effector (flange),
// c camera, t tag (ViSP's detector frame: x right, y up, z out of the printed face).
// - Eye-in-hand: the camera is on the flange at an unknown eMc, a 36h11 tag lies fixed on
//   the table at an unknown wMt. For each pose i: wMt = wMe_i eMc cMt_i (AX = XB with
//   A = eiMej, B = ciMcj, X = eMc), solved by vpHandEyeCalibration.
// - Eye-to-hand: the camera is fixed at an unknown wMc, the tag is on the flange at an
//   unknown eMt. For each pose: wMc cMt_i = wMe_i eMt (AX = ZB), solved by OpenCV's
//   calibrateRobotWorldHandEye.
// The arm is driven through viewpoints from perception::calibration_poses() by inverse
// kinematics; each view is rendered (robots::ImageRenderer, 2 grey levels of sensor
// noise), the tag is detected (perception::TagDetector), and the detected corners are
// perturbed by Gaussian noise of --noise px before the tag pose is re-estimated from them
// (vpPose, virtual visual servoing): that is the "image noise" of the error tables.
//
// The results are written in ViSP's formats, to be read back elsewhere (03 --eMc): eMc.yaml
// (eye-in-hand), wMc.yaml and eMt.yaml (eye-to-hand) as vpPoseVector YAML
// (vpPoseVector::saveYAML: t [m], theta-u [rad]), as ViSP's tutorial-hand-eye-calibration
// writes eMc, and the camera's intrinsics as vpXmlParserCamera XML (camera.xml, camera
// "camera"). The report folder (--report, checked before the run) holds report.md with the
// errors, the last calibration view of each set-up (true and detected corners), and with
// --table the tables; --table shows its progress on stderr (a bar on a terminal, plain
// lines otherwise).
//
//   04_hand_eye_calibration [--noise 0.3] [--poses 12] [--seed 1] [--out DIR]
//                           [--table] [--trials 5] [--report DIR]
// Exit status: 0, or 1 when too few poses are kept or the report cannot be written.

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <visp3/core/vpMath.h>
#include <visp3/core/vpPixelMeterConversion.h>
#include <visp3/core/vpPoint.h>
#include <visp3/core/vpXmlParserCamera.h>
#include <visp3/vision/vpPose.h>
#include <CLI/CLI.hpp>

#include <vistask/config/pose_file.hpp>
#include <vistask/core/error.hpp>
#include <vistask/perception/calibration_poses.hpp>
#include <vistask/perception/hand_eye.hpp>
#include <vistask/perception/tag_detector.hpp>
#include <vistask/robots/arms/arm_models.hpp>
#include <vistask/robots/arms/simulated_arm.hpp>
#include <vistask/robots/cameras/camera.hpp>
#include <vistask/robots/cameras/image_renderer.hpp>
#include <vistask/robots/cameras/render_scene.hpp>
#include <vistask/robots/scenes/hexagon_scene.hpp>

#include <vistask/report/progress.hpp>
#include "common/cli.hpp"
#include "common/hand_eye_bench.hpp"
#include "common/report_folder.hpp"

using namespace vistask;

namespace {

using examples::Bench;
using examples::collect;
using examples::compare;
using examples::Errors;
using examples::tag_pitch;
using examples::tag_size;

struct RunResult {
  Errors eye_in_hand_eMc;
  Errors eye_to_hand_wMc;
  Errors eye_to_hand_eMt;
  vpHomogeneousMatrix eMc, wMc, eMt;  // the estimates
};

// "t = (x, y, z) m, theta_u = (x, y, z) rad", as vistask_detect_tags prints cMt.
std::string pose_text(const vpHomogeneousMatrix& aMb) {
  const vpPoseVector p(aMb);
  char b[160];
  std::snprintf(b, sizeof b, "t = (%.5f, %.5f, %.5f) m, theta_u = (%.5f, %.5f, %.5f) rad", p[0],
                p[1], p[2], p[3], p[4], p[5]);
  return b;
}

void print_refinement(const char* who, const perception::HandEyeRefinement& r) {
  const double f = examples::intrinsics.get_px();
  std::printf(
      "%s, refined on %zu corners (%zu outliers): reprojection rms %.3f -> %.3f px in %u "
      "iterations\n",
      who, r.observations, r.rejected, r.rms_before * f, r.rms_after * f, r.iterations);
}

// The closed forms (vpHandEyeCalibration, Shah), then, with `refine`, the reprojection
// refinement started from them.
RunResult run(double noise_px, unsigned poses, unsigned seed, bool verbose, bool refine = true,
              report::Report* page = nullptr) {
  RunResult out;
  {
    Bench bench(robots::Mount::EyeInHand, noise_px, seed);
    const auto data = collect(bench, poses, seed);
    if (page)
      page->image("eye_in_hand.png", bench.report_view("eye-in-hand, last view"),
                  "eye-in-hand: the last calibration view (rendered without noise), the board's "
                  "corners by the true model and as detected");
    vpHomogeneousMatrix eMc = perception::calibrate_eye_in_hand(data.samples);
    if (verbose) {
      const Errors e = compare(eMc, bench.eMc());
      std::printf("eye-in-hand, vpHandEyeCalibration: error %.3f mm, %.4f deg\n",
                  e.translation_m * 1e3, vpMath::deg(e.rotation_rad));
    }
    if (refine) {
      const perception::EyeInHandRefined fine = perception::refine_eye_in_hand(data.samples, eMc);
      eMc = fine.eMc;
      if (verbose) print_refinement("eye-in-hand", fine.report);
    }
    out.eMc = eMc;
    out.eye_in_hand_eMc = compare(eMc, bench.eMc());
    out.eye_in_hand_eMc.kept = static_cast<unsigned>(data.samples.size());
    if (verbose) {
      const auto rep = perception::eye_in_hand_residuals(data.samples, eMc);
      std::printf("eye-in-hand: %u of %u poses kept (%u unreachable, %u tag not detected)\n",
                  out.eye_in_hand_eMc.kept, data.attempted, data.move_failures, data.not_detected);
      std::printf("  eMc estimated: %s\n", pose_text(eMc).c_str());
      std::printf("  error: %.3f mm, %.4f deg; residual rms %.3f mm, %.4f deg\n",
                  out.eye_in_hand_eMc.translation_m * 1e3,
                  vpMath::deg(out.eye_in_hand_eMc.rotation_rad), rep.rms_translation_m * 1e3,
                  vpMath::deg(rep.rms_rotation_rad));
    }
  }
  {
    Bench bench(robots::Mount::EyeToHand, noise_px, seed);
    const auto data = collect(bench, poses, seed);
    if (page)
      page->image("eye_to_hand.png", bench.report_view("eye-to-hand, last view"),
                  "eye-to-hand: the last calibration view (rendered without noise), the board's "
                  "corners by the true model and as detected");
    perception::EyeToHandResult r = perception::calibrate_eye_to_hand(data.samples);
    if (verbose) {
      const Errors e = compare(r.wMc, bench.wMc());
      std::printf("eye-to-hand, Shah: wMc error %.3f mm, %.4f deg\n", e.translation_m * 1e3,
                  vpMath::deg(e.rotation_rad));
    }
    if (refine) {
      const perception::EyeToHandRefined fine = perception::refine_eye_to_hand(data.samples, r);
      r = fine.calibration;
      if (verbose) print_refinement("eye-to-hand", fine.report);
    }
    out.wMc = r.wMc;
    out.eMt = r.eMt;
    out.eye_to_hand_wMc = compare(r.wMc, bench.wMc());
    out.eye_to_hand_eMt = compare(r.eMt, bench.eMt());
    out.eye_to_hand_wMc.kept = out.eye_to_hand_eMt.kept =
        static_cast<unsigned>(data.samples.size());
    if (verbose) {
      const auto rep = perception::eye_to_hand_residuals(data.samples, r);
      std::printf("eye-to-hand: %u of %u poses kept (%u unreachable, %u tag not detected)\n",
                  out.eye_to_hand_wMc.kept, data.attempted, data.move_failures, data.not_detected);
      std::printf("  wMc estimated: %s\n", pose_text(r.wMc).c_str());
      std::printf("  eMt estimated: %s\n", pose_text(r.eMt).c_str());
      std::printf("  wMc error: %.3f mm, %.4f deg\n", out.eye_to_hand_wMc.translation_m * 1e3,
                  vpMath::deg(out.eye_to_hand_wMc.rotation_rad));
      std::printf("  eMt error: %.3f mm, %.4f deg; residual rms %.3f mm, %.4f deg\n",
                  out.eye_to_hand_eMt.translation_m * 1e3,
                  vpMath::deg(out.eye_to_hand_eMt.rotation_rad), rep.rms_translation_m * 1e3,
                  vpMath::deg(rep.rms_rotation_rad));
    }
  }
  return out;
}

// Mean and maximum over seeds 1..trials of one table row.
std::string table_row(const char* label, double noise_px, unsigned poses, unsigned trials,
                      report::Progress& progress, bool refine = true) {
  double s[6] = {0}, m[6] = {0};
  unsigned refused = 0;
  for (unsigned seed = 1; seed <= trials; ++seed) {
    RunResult r;
    try {
      r = run(noise_px, poses, seed, false, refine);
      progress.advance();
    } catch (const vistask::Error&) {  // too few poses kept
      progress.advance();
      ++refused;
      continue;
    }
    const double v[6] = {
        r.eye_in_hand_eMc.translation_m * 1e3, vpMath::deg(r.eye_in_hand_eMc.rotation_rad),
        r.eye_to_hand_wMc.translation_m * 1e3, vpMath::deg(r.eye_to_hand_wMc.rotation_rad),
        r.eye_to_hand_eMt.translation_m * 1e3, vpMath::deg(r.eye_to_hand_eMt.rotation_rad)};
    for (int k = 0; k < 6; ++k) {
      s[k] += v[k];
      m[k] = std::max(m[k], v[k]);
    }
  }
  const unsigned ok = trials - refused;
  for (double& x : s) x /= ok > 0 ? ok : 1;
  char line[400];
  std::snprintf(
      line, sizeof line,
      "| %s (%u/%u runs) | %.3f / %.3f | %.4f / %.4f | %.3f / %.3f | %.4f / %.4f | %.3f / %.3f | "
      "%.4f / %.4f |\n",
      label, ok, trials, s[0], m[0], s[1], m[1], s[2], m[2], s[3], m[3], s[4], m[4], s[5], m[5]);
  std::fputs(line, stdout);
  std::fflush(stdout);
  return line;
}

// The calibration in ViSP's formats (throws vistask::Error when a file cannot be written).
void write_calibration(const std::string& dir, const RunResult& r) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw vistask::Error("cannot make the folder '" + dir + "': " + ec.message());
  const std::string what = "# 04_hand_eye_calibration, ";
  const std::string units = "; vpPoseVector: t [m], theta-u [rad]";
  config::write_pose_file(dir + "/eMc.yaml", r.eMc,
                          what + "eye-in-hand: the camera c in the end-effector frame e" + units);
  config::write_pose_file(dir + "/wMc.yaml", r.wMc,
                          what + "eye-to-hand: the camera c in the robot base frame w" + units);
  config::write_pose_file(
      dir + "/eMt.yaml", r.eMt,
      what + "eye-to-hand: the tag board t in the end-effector frame e" + units);
  // vpXmlParserCamera::save keeps a camera of the same name already in the file.
  std::filesystem::remove(dir + "/camera.xml", ec);
  vpXmlParserCamera xml;
  if (xml.save(examples::intrinsics, dir + "/camera.xml", "camera", 640, 480,
               "04_hand_eye_calibration's camera") != vpXmlParserCamera::SEQUENCE_OK)
    throw vistask::Error("cannot write '" + dir + "/camera.xml'");
  std::printf("calibration in %s/ (eMc.yaml, wMc.yaml, eMt.yaml, camera.xml)\n", dir.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Hand-eye calibration (eye-in-hand and eye-to-hand) on a simulated Viper850"};
  examples::show_defaults(app);
  double noise_px = 0.3;
  unsigned poses = 12, seed = 1, trials = 5;
  bool table = false;
  std::string out_dir = ".";
  app.add_option("--noise", noise_px, "Gaussian noise on the tag corners [px]")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--poses", poses, "Number of calibration poses")->check(CLI::Range(3u, 100u));
  app.add_option("--seed", seed, "Seed of the poses and the noise");
  app.add_option("--out", out_dir,
                 "Folder of the calibration files (eMc.yaml, wMc.yaml, eMt.yaml, camera.xml)");
  app.add_flag("--table", table, "Print the error tables of docs/performance.md (no files)");
  app.add_option("--trials", trials, "Seeds 1..trials per table row")->check(CLI::Range(1u, 100u));
  std::string report_dir = "report_04_hand_eye_calibration";
  app.add_option("--report", report_dir, "report folder");
  if (const auto rc = examples::parse_command_line(app, argc, argv)) return *rc;
  auto rep = examples::open_report("04_hand_eye_calibration", report_dir,
                                   "04_hand_eye_calibration: hand-eye calibration of a Viper850");

  if (!rep) return 1;
  try {
    if (!table) {
      std::printf("Viper850, tag 36h11 of %.2f m, corner noise %.2f px, %u poses, seed %u\n",
                  tag_size, noise_px, poses, seed);
      const RunResult r = run(noise_px, poses, seed, true, true, &*rep);
      write_calibration(out_dir, r);
      char text[400];
      std::snprintf(
          text, sizeof text,
          "eye-in-hand eMc within %.3f mm, %.4f deg; eye-to-hand wMc within %.3f mm, "
          "%.4f deg, eMt within %.3f mm, %.4f deg (refined, %u poses, %.2f px of "
          "corner noise, seed %u)",
          r.eye_in_hand_eMc.translation_m * 1e3, vpMath::deg(r.eye_in_hand_eMc.rotation_rad),
          r.eye_to_hand_wMc.translation_m * 1e3, vpMath::deg(r.eye_to_hand_wMc.rotation_rad),
          r.eye_to_hand_eMt.translation_m * 1e3, vpMath::deg(r.eye_to_hand_eMt.rotation_rad), poses,
          noise_px, seed);
      rep->result(text);
      return examples::finish_report("04_hand_eye_calibration", *rep) ? 0 : 1;
    }
    report::Progress progress("04_hand_eye_calibration --table", 10 * trials);
    std::string tables;
    const char* header =
        "| %s | eye-in-hand eMc [mm] | eMc [deg] | eye-to-hand wMc [mm] | wMc [deg] | eMt [mm] | "
        "eMt [deg] |\n"
        "|---|---|---|---|---|---|---|\n";
    // Each line goes to stdout and to the report's page.
    auto say = [&tables](const char* fmt, auto... args) {
      char line[400];
      std::snprintf(line, sizeof line, fmt, args...);
      std::fputs(line, stdout);
      tables += line;
    };
    say("Error versus corner noise, 12 poses, refined (mean / max over seeds 1..%u)\n\n", trials);
    say(header, "noise [px]");
    for (double n : {0.0, 0.3, 1.0}) {
      char label[32];
      std::snprintf(label, sizeof label, "%.1f", n);
      tables += table_row(label, n, 12, trials, progress);
    }
    say("\nError versus number of poses, 0.3 px (mean / max over seeds 1..%u)\n\n", trials);
    say(header, "poses");
    for (unsigned k : {5u, 8u, 12u, 15u})
      tables += table_row(std::to_string(k).c_str(), 0.3, k, trials, progress);
    say("\nThe closed forms alone (no refinement), 12 poses (mean / max over seeds 1..%u)\n\n",
        trials);
    say(header, "noise [px]");
    for (double n : {0.0, 0.3, 1.0}) {
      char label[32];
      std::snprintf(label, sizeof label, "%.1f", n);
      tables += table_row(label, n, 12, trials, progress, false);
    }
    progress.finish();
    rep->result("the error tables of docs/performance.md, " + std::to_string(trials) +
                " seeds per row");
    rep->paragraph(tables);
    if (!examples::finish_report("04_hand_eye_calibration", *rep)) return 1;
  } catch (const vistask::Error& e) {
    examples::print_error_line("04_hand_eye_calibration", e.what());
    return examples::kExitFailure;
  }
  return 0;
}
