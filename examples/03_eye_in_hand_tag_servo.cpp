// 03_eye_in_hand_tag_servo — a Viper850 with a wrist camera servos to a desired view of an
// AprilTag seen in rendered images, three ways on the same scene and start:
//   ibvs  calibrated image-based servoing on the four tag corners: the composed task
//         E = (E_pp(c0, c0*), ..., E_pp(c3, c3*)) (thesis eq. 3.6), with the Jacobian
//         dE/dq = -K L_x cVe eJe (ViSP's interaction matrix of a point at the depth given
//         by the detected tag pose, EYEINHAND_L_cVe_eJe form);
//   uvs   the same task, uncalibrated: exploratory motions, then Broyden (eq. 3.5);
//   pbvs  position-based servoing on the tag pose through the same loop: the Cartesian
//         terms e = (c*t_c, theta u(c*R_c)) (tasks::pose_error) from the detected cMt and
//         the desired c*Mt, with the calibrated Jacobian of ViSP's vpFeatureTranslation /
//         vpFeatureThetaU chained with cVe eJe; the same joint limits and statuses.
// Frames: w world (arm base), e flange, c camera (eMc fixed), t tag (detector's frame).
// Images are rendered (robots::ImageRenderer, grey-level noise), the tag is detected by
// perception::TagDetector. The goal is taught by showing, as on a real robot: the camera is
// put at the desired pose once, and the corners and the tag pose detected in that view
// (averaged over a few frames) are the desired features. The detector's small systematic
// corner error at that pose then cancels at convergence. --goal model uses the exact
// projection of the desired pose instead, and shows that error. The program prints the final corner
// error (detected and noise-free) and the camera's pose error against the desired pose, and writes
// a report folder (--report, checked before the run): report.md with a section per law (its
// stage, error plot, last rendered image with the corner trajectories, labelled trace in
// <law>/). A progress bar per law goes to stderr (plain lines when it is not a terminal).
//
// --eMc FILE mounts the camera where an eye-in-hand calibration put it (a vpPoseVector YAML
// file, as 04_hand_eye_calibration and ViSP's tutorials write eMc): the simulated camera
// sits there, and the calibrated laws use it in cVe.
//
// --dynamics moves the Viper's joints through its dynamic model instead of integrating the
// commanded velocities: link inertias and torque limits in DART, a 1 kHz joint loop under
// the 25 Hz servo step (robots::DynamicJointDrive, docs/dynamics.md). The calibrated laws
// keep the kinematic model's Jacobian. The report then gives each law's inner-loop figures.
//
// Usage: 03_eye_in_hand_tag_servo [--law ibvs|uvs|pbvs|all] [--goal taught|model]
//          [--noise GREY] [--blur PX] [--corner-noise PX] [--eMc FILE] [--dynamics]
//          [--report DIR] [--check PX MM DEG]
//
// Exit status 0 when every law run converged (and, with --check, met the bar), 1 otherwise
// or when the report cannot be written, 2 on a bad command line.

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <map>
#include <optional>
#include <string>

#include <visp3/core/vpImageConvert.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpVelocityTwistMatrix.h>
#include <CLI/CLI.hpp>

#include <vistask/config/pose_file.hpp>
#include <vistask/core/error.hpp>
#include <vistask/core/look_at.hpp>
#include <vistask/core/random.hpp>
#include <vistask/perception/tag_detector.hpp>
#include <vistask/robots/arms/arm_models.hpp>
#include <vistask/robots/arms/kinematics.hpp>
#include <vistask/robots/arms/simulated_arm.hpp>
#include <vistask/robots/cameras/image_renderer.hpp>
#include <vistask/robots/cameras/render_scene.hpp>
#include <vistask/robots/dynamics/dynamic_joint_drive.hpp>
#include <vistask/robots/scenes/hexagon_scene.hpp>
#include <vistask/tasks/cartesian.hpp>
#include <vistask/vs/interaction.hpp>
#include <vistask/vs/servo_loop.hpp>

#include <vistask/report/overlay.hpp>
#include <vistask/report/progress.hpp>
#include <vistask/report/stage_log.hpp>
#include "common/cli.hpp"
#include "common/dynamic_drive.hpp"
#include "common/report_folder.hpp"

using namespace vistask;

namespace {

// Samples per pixel side for the tag raster: 8 x 8 draws edges to 1/64 px.
constexpr int kSupersampling = 8;

struct Options {
  std::string goal = "taught", report = "report_03_eye_in_hand_tag_servo";
  double grey_noise = 2.0, blur = 0.0, corner_noise = 0.0;
  std::optional<vpHomogeneousMatrix> eMc;  // the camera's mount, from --eMc
  bool dynamics = false;                   // the arm through its dynamic model
};

struct Scene {
  robots::Camera camera;
  robots::TagMarker tag;
  robots::BackgroundPlane wall;
  vpHomogeneousMatrix wMc_desired, wMe_start;
  std::array<vpImagePoint, 4> desired_px;
  vpHomogeneousMatrix cdMt;  // desired tag pose, detector's tag frame
};

Scene make_scene(const Options& o) {
  Scene s;
  s.camera.name = "wrist";
  s.camera.intrinsics = vpCameraParameters(600.0, 600.0, 320.0, 240.0);
  s.camera.mount = robots::Mount::EyeInHand;
  s.camera.pose = o.eMc ? *o.eMc : vpHomogeneousMatrix(0.0, 0.0, 0.05, 0.0, 0.0, 0.0);  // eMc
  // A 10 cm tag on a wall facing the robot (document frame: x along the bitmap's columns,
  // y down its rows, z into the wall).
  const vpTranslationVector centre(0.90, 0.05, 0.45);
  vpRotationMatrix wRt;
  const double cols[3][3] = {{0, -1, 0}, {0, 0, -1}, {1, 0, 0}};  // x_t, y_t, z_t in w
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) wRt[i][j] = cols[j][i];
  s.tag.id = 7;
  s.tag.size_m = 0.10;
  s.tag.pose = vpHomogeneousMatrix(centre, wRt);
  s.wall.wMp = vpHomogeneousMatrix(centre + vpTranslationVector(0.002, 0, 0), wRt);
  s.wall.width = 1.2;
  s.wall.height = 1.0;
  // Desired: 0.35 m in front of the tag, looking at it; start: off by 6 cm and 12 degrees.
  s.wMc_desired = look_at(centre - vpTranslationVector(0.35, 0, 0), centre);
  const vpHomogeneousMatrix offset(0.04, -0.03, -0.03, vpMath::rad(6), vpMath::rad(-8),
                                   vpMath::rad(10));
  s.wMe_start = s.wMc_desired * offset * s.camera.pose.inverse();
  s.desired_px =
      *robots::project_tag_corners(s.camera, s.wMc_desired * s.camera.pose.inverse(), s.tag);
  s.cdMt = s.wMc_desired.inverse() * s.tag.pose * robots::visp_tag_frame();
  return s;
}

// The images: grey-level noise and blur of the options, edges drawn to 1/64 px.
robots::RenderParams render_params(const Options& o, unsigned seed) {
  robots::RenderParams rp;
  rp.noise_sigma = o.grey_noise;
  rp.blur_sigma_px = o.blur;
  rp.seed = seed;
  rp.supersampling = kSupersampling;
  return rp;
}

perception::TagDetectorParams detector_params(const Scene& s) {
  perception::TagDetectorParams tp;
  tp.tag_size = s.tag.size_m;
  return tp;
}

// The detection of the scene's tag (by its id) when it is seen exactly once, else null: from
// some poses the detector also decodes a spurious tag in the squares of the wall behind.
perception::TagDetection* find_tag(perception::TagResult& r, int id) {
  if (r.status != perception::DetectStatus::Ok) return nullptr;
  perception::TagDetection* found = nullptr;
  for (perception::TagDetection& t : r.tags) {
    if (t.id != id) continue;
    if (found) return nullptr;
    found = &t;
  }
  return found;
}

// Gaussian noise of sigma [px] on the detected corners, and the tag pose re-estimated from
// the noisy corners (sigma = 0: the detection as it is).
class CornerNoise {
 public:
  CornerNoise(double sigma, unsigned seed) : sigma_(sigma), rng_(seed) {}
  void apply(perception::TagDetection& tag, const vpCameraParameters& cam, double size) {
    if (sigma_ == 0.0) return;
    for (auto& c : tag.corners_px)
      c = vpImagePoint(c.get_i() + rng_.normal(0.0, sigma_), c.get_j() + rng_.normal(0.0, sigma_));
    if (const auto p = perception::tag_pose_from_corners(tag.corners_px, cam, size, tag.cMt))
      tag.cMt = p->cMt;
  }

 private:
  double sigma_;
  Rng rng_;
};

// Teach by showing: the camera at the desired pose, `frames` rendered views; the desired
// corners are the mean of the detected ones, the desired tag pose is estimated from them.
// Throws if the tag is not seen.
void teach_goal(Scene& s, const Options& o, int frames, perception::TagDetector& detector) {
  robots::ImageRenderer renderer(render_params(o, 101));  // not the servo's noise
  detector.reset();
  CornerNoise corner_noise(o.corner_noise, 102);
  vpImage<unsigned char> I;
  const vpHomogeneousMatrix wMe = s.wMc_desired * s.camera.pose.inverse();
  std::array<vpImagePoint, 4> mean{};
  vpHomogeneousMatrix guess;
  for (int k = 0; k < frames; ++k) {
    renderer.render(s.camera, wMe, {}, {s.tag}, s.wall, I);
    perception::TagResult r = detector.detect(I, s.camera.intrinsics);
    perception::TagDetection* tag = find_tag(r, s.tag.id);
    if (!tag) throw vistask::Error("the tag is not seen from the desired pose");
    corner_noise.apply(*tag, s.camera.intrinsics, s.tag.size_m);
    for (int i = 0; i < 4; ++i) mean[i] += tag->corners_px[i] * (1.0 / frames);
    guess = tag->cMt;
  }
  s.desired_px = mean;
  const auto cdMt =
      perception::tag_pose_from_corners(mean, s.camera.intrinsics, s.tag.size_m, guess);
  if (!cdMt) throw vistask::Error("no pose from the taught corners");
  s.cdMt = cdMt->cMt;
}

// The corners of the tag in the detector's frame (perception/tag_detector.hpp).
std::array<vpColVector, 4> corners_t(double size) {
  const double h = size / 2, xy[4][2] = {{-h, -h}, {h, -h}, {h, h}, {-h, h}};
  std::array<vpColVector, 4> out;
  for (int i = 0; i < 4; ++i) {
    out[i].resize(4);
    out[i][0] = xy[i][0];
    out[i][1] = xy[i][1];
    out[i][2] = 0.0;
    out[i][3] = 1.0;
  }
  return out;
}

struct Outcome {
  std::string status;
  std::string cause;  // why it stopped, when it did not converge
  std::size_t iterations{0};
  double rms_detected_px{0}, rms_true_px{0}, dt_mm{0}, dr_deg{0};
  double simulated_s{0};            // the loop's clock at the end
  double wall_s{0};                 // wall-clock time of the servo loop (render, detect, servo)
  double cpu_s{0};                  // CPU time of the servo loop (this thread)
  double render_s{0}, detect_s{0};  // of which rendering and detection (CPU time)
  std::string inner_loop;           // the dynamic arm's figures (--dynamics)
};

// CPU time of this thread [s]: the servo loop's speed on a loaded machine.
double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double pose_errors(const vpHomogeneousMatrix& a, const vpHomogeneousMatrix& b, double& dr_deg) {
  const vpHomogeneousMatrix d = a.inverse() * b;
  dr_deg = vpMath::deg(vpThetaUVector(d.getRotationMatrix()).getTheta());
  return 1e3 * d.getTranslationVector().frobeniusNorm();
}

Outcome run(const std::string& law, const Options& o, report::Report& rep) {
  auto kinematics = robots::viper850();
  Scene scene = make_scene(o);
  // One detector for the teaching and the servo (building one decodes the family's
  // codes into its lookup table, some 30 ms); reset() between them.
  perception::TagDetector detector(detector_params(scene));
  if (o.goal == "taught") teach_goal(scene, o, 40, detector);
  detector.reset();
  const double dt = 0.04;
  robots::SimulatedArm arm(kinematics, vpHomogeneousMatrix(), dt);
  const vpColVector seed = 0.5 * (kinematics->q_min() + kinematics->q_max());
  const auto q0 = robots::solve_ik(*kinematics, scene.wMe_start, seed);
  if (!q0) throw vistask::Error("the start pose is out of reach");
  arm.setPosition(vpRobot::JOINT_STATE, *q0);
  const std::shared_ptr<robots::DynamicJointDrive> drive =
      o.dynamics ? examples::drive_dynamically(arm, "viper850") : nullptr;

  robots::ImageRenderer renderer(render_params(o, 3));
  CornerNoise corner_noise(o.corner_noise, 4);
  vpImage<unsigned char> I;
  vpHomogeneousMatrix cMt;  // last detected pose (detector's tag frame)
  std::array<vpImagePoint, 4> detected{};
  const vpCameraParameters& cam = scene.camera.intrinsics;

  // Render, detect, and fill the views: corners c0..c3.
  Outcome out;
  perception::TagResult r;
  const std::vector<robots::TagMarker> tags{scene.tag};
  auto observe = [&](tasks::Views& views) {
    const double t0 = cpu_seconds();
    renderer.render(scene.camera, arm.wMe(), {}, tags, scene.wall, I);
    const double t1 = cpu_seconds();
    detector.detect(I, cam, r);
    out.render_s += t1 - t0;
    out.detect_s += cpu_seconds() - t1;
    perception::TagDetection* tag = find_tag(r, scene.tag.id);
    if (!tag) return false;
    corner_noise.apply(*tag, cam, scene.tag.size_m);
    cMt = tag->cMt;
    detected = tag->corners_px;
    views = tasks::Views(1);
    for (int i = 0; i < 4; ++i) views[0].set("c" + std::to_string(i), detected[i]);
    return true;
  };
  // Corner c_i onto its taught pixel, a constant target.
  tasks::Task task;
  std::map<std::string, std::size_t> corner_index;
  for (std::size_t i = 0; i < 4; ++i) {
    corner_index["c" + std::to_string(i)] = i;
    task = task && tasks::point_to_target("c" + std::to_string(i),
                                          tasks::Target::fixed(scene.desired_px[i]));
  }

  vs::ServoParams params;
  params.dt = dt;
  params.law.lambda = 1.0;
  params.qdot_max = kinematics->qdot_max();
  params.q_min = kinematics->q_min();
  params.q_max = kinematics->q_max();
  const vs::ArmJacobian eJe = [&arm](vpMatrix& J) {
    arm.get_eJe(J);
    return true;
  };
  if (law == "ibvs") {
    params.law.singular_threshold = params.law.singular_floor;  // plain pseudo-inverse
    const auto corners = corners_t(scene.tag.size_m);
    auto depth = [&cMt, corners, corner_index](std::size_t,
                                               const std::string& f) -> std::optional<double> {
      return (cMt * corners[corner_index.at(f)])[2];
    };
    params.source = vs::JacobianSource::Model;
    params.model = vs::eye_in_hand_model({cam}, depth, scene.camera.pose, eJe);
  } else {
    // Detected tag corners are far less noisy (about 0.05 px) than the 0.3 px of the
    // hexagon trials: short secants are informative here.
    params.broyden.alpha = 0.5;
    params.broyden.min_step = 0.002;
    params.exploration.step = 0.01;
    params.exploration.samples = 1;
    params.stall_steps = 20;
    params.law.singular_threshold = 1e-4;  // the pose of a small planar target is weakly seen
    params.law.max_damping = 1e-4;
    params.law.lambda = 2.0;
  }

  vs::Stage stage(law, task, 0.05, 300);
  if (law == "pbvs") {
    // The pose error e = (c*t_c, θu(c*R_c)) of the detected cMt against the taught c*Mt,
    // through the same loop: the calibrated Jacobian [c*R_c 0; 0 L_θu] cVe eJe, λ = 2,
    // converged when the RMS of each part's 3 rows is below 1.73e-4 (m, rad): each part's
    // norm below 3e-4, as the vpServo loop this replaces stopped on its 6-row norm.
    params.law.singular_threshold = params.law.singular_floor;  // plain pseudo-inverse
    params.law.lambda = 2.0;
    params.source = vs::JacobianSource::Model;
    params.model = vs::eye_in_hand_model({cam}, {}, scene.camera.pose, eJe);
    stage.task = tasks::pose_error("cMt", "c", scene.cdMt);
    stage.tolerance_m = 1.73e-4;
    stage.tolerance_rad = 1.73e-4;
  }
  vs::ServoLoop loop(
      arm,
      [&](tasks::Views& views) {
        if (!observe(views)) return false;
        views.set_pose("cMt", cMt);
        return true;
      },
      params);
  const auto log = std::make_shared<report::StageLog>();
  loop.add_observer(log);
  report::Progress progress("03_eye_in_hand_tag_servo " + law, stage.max_iterations);
  loop.add_observer(std::make_shared<report::ProgressObserver>(progress));
  const auto start = std::chrono::steady_clock::now();
  const double cpu_start = cpu_seconds();
  const vs::StageResult result = loop.run(stage);
  out.cpu_s = cpu_seconds() - cpu_start;
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  progress.finish(vs::to_string(result.status));
  out.status = vs::to_string(result.status);
  out.cause = result.cause.describe();
  out.iterations = result.commands;
  out.simulated_s = loop.time();
  if (drive) out.inner_loop = examples::describe_inner_loop(*drive);
  const vs::Trace& trace = loop.trace();

  // Errors at the end: detected corners, noise-free corners, and the camera pose.
  double sum = 0, sum_true = 0;
  const auto truth = robots::project_tag_corners(scene.camera, arm.wMe(), scene.tag);
  for (int i = 0; i < 4; ++i) {
    sum += vpImagePoint::sqrDistance(detected[i], scene.desired_px[i]);
    if (truth) sum_true += vpImagePoint::sqrDistance((*truth)[i], scene.desired_px[i]);
  }
  out.rms_detected_px = std::sqrt(sum / 4);
  out.rms_true_px = std::sqrt(sum_true / 4);
  out.dt_mm = pose_errors(arm.wMe() * scene.camera.pose, scene.wMc_desired, out.dr_deg);

  // Report: the stage, the plot, the last rendered image with the corner trajectories and
  // the goal, the trace.
  char text[200];
  rep.heading(law);
  std::snprintf(text, sizeof text,
                "%s in %zu iterations: corners %.3f px (detected), %.3f px (true) from the goal; "
                "camera %.2f mm, %.3f deg from the desired pose; %.2f s of simulated time.",
                out.status.c_str(), out.iterations, out.rms_detected_px, out.rms_true_px, out.dt_mm,
                out.dr_deg, out.simulated_s);
  rep.paragraph(text);
  if (drive) rep.paragraph(examples::dynamic_arm_paragraph(*drive));
  rep.stages(*log);
  rep.error_plot(trace, *log, "tag servo, " + law, law + "/error");
  vpImage<vpRGBa> C;
  vpImageConvert::convert(I, C);
  report::FeatureOverlay overlay;
  for (int i = 0; i < 4; ++i) {
    overlay.tracked.push_back("c" + std::to_string(i));
    overlay.desired.emplace_back("c" + std::to_string(i) + "*", scene.desired_px[i]);
  }
  report::draw_feature_overlay(C, trace, 0, overlay, "camera wrist, " + law);
  rep.image(law + "/last.png", C,
            law + ": the last rendered image, the detected corners' paths and their goals");
  rep.trace(trace, *log, {scene.camera.name}, law + "/trace.csv");
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Eye-in-hand servoing to a desired view of a rendered AprilTag"};
  examples::show_defaults(app);
  std::string law = "all";
  Options o;
  std::vector<double> bar;
  app.add_option("--law", law, "ibvs, uvs, pbvs or all")
      ->check(CLI::IsMember({"ibvs", "uvs", "pbvs", "all"}));
  app.add_option("--goal", o.goal,
                 "taught (detected in a view from the desired pose) or model (exact projection)")
      ->check(CLI::IsMember({"taught", "model"}));
  app.add_option("--noise", o.grey_noise, "image noise sigma [grey levels]")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--blur", o.blur, "Gaussian blur sigma [px]")->check(CLI::NonNegativeNumber);
  app.add_option("--corner-noise", o.corner_noise, "noise sigma added to the detected corners [px]")
      ->check(CLI::NonNegativeNumber);
  std::string eMc_path;
  app.add_option("--eMc", eMc_path,
                 "the camera's mount eMc from an eye-in-hand calibration (vpPoseVector YAML, "
                 "t [m], theta-u [rad]; default: 5 cm along the flange's z)");
  app.add_flag("--dynamics", o.dynamics, examples::kDynamicsHelp);
  app.add_option("--report", o.report, "report folder");
  app.add_option("--check", bar,
                 "PX MM DEG: exit 1 unless the true corners are within PX and the camera within "
                 "MM and DEG of the desired pose (without it, exit 1 when a law does not "
                 "converge)")
      ->expected(3);
  if (const auto rc = examples::parse_command_line(app, argc, argv)) return *rc;
  if (!eMc_path.empty()) {
    try {
      o.eMc = config::read_pose_file(eMc_path);
    } catch (const vistask::Error& e) {
      examples::print_error_line("03_eye_in_hand_tag_servo", e.what());
      return examples::kExitFailure;
    }
    const vpPoseVector p(*o.eMc);
    std::printf("eMc from %s: t = (%.5f, %.5f, %.5f) m, theta_u = (%.5f, %.5f, %.5f) rad\n",
                eMc_path.c_str(), p[0], p[1], p[2], p[3], p[4], p[5]);
  }
  auto rep = examples::open_report("03_eye_in_hand_tag_servo", o.report,
                                   std::string("03_eye_in_hand_tag_servo: servoing to a rendered "
                                               "AprilTag") +
                                       (o.dynamics ? ", dynamic arm" : ""));
  if (!rep) return 1;
  bool ok = true;
  std::string summary, speed;  // the servo loops' speed, printed after the laws
  for (const std::string l : {"ibvs", "uvs", "pbvs"}) {
    if (law != "all" && law != l) continue;
    Outcome r;
    try {
      r = run(l, o, *rep);
    } catch (const vistask::Error& e) {  // the tag not seen, the start out of reach
      examples::print_error_line("03_eye_in_hand_tag_servo", l + ": " + e.what());
      return examples::kExitFailure;
    }
    summary += (summary.empty() ? "" : "; ") + l + " " + r.status;
    std::printf(
        "%-4s %-14s %3zu iterations | corners rms %.3f px detected, %.3f px true | "
        "camera pose error %.2f mm, %.3f deg\n",
        l.c_str(), r.status.c_str(), r.iterations, r.rms_detected_px, r.rms_true_px, r.dt_mm,
        r.dr_deg);
    if (!r.cause.empty()) std::printf("     stopped: %s\n", r.cause.c_str());
    if (!r.inner_loop.empty()) std::printf("     dynamic arm: %s\n", r.inner_loop.c_str());
    char line[240];
    std::snprintf(line, sizeof line,
                  "speed %-4s %.2f s simulated in %.3f s CPU (%.1fx real time), %.3f s wall "
                  "(%.1fx); CPU: render %.3f s, detect %.3f s\n",
                  l.c_str(), r.simulated_s, r.cpu_s, r.simulated_s / r.cpu_s, r.wall_s,
                  r.simulated_s / r.wall_s, r.render_s, r.detect_s);
    speed += line;
    ok = ok && r.status == "Converged";
    if (bar.size() == 3) ok = ok && r.rms_true_px < bar[0] && r.dt_mm < bar[1] && r.dr_deg < bar[2];
  }
  std::fputs(speed.c_str(), stdout);
  if (bar.size() == 3) summary += std::string("; check ") + (ok ? "passed" : "FAILED");
  rep->result(summary);
  if (!examples::finish_report("03_eye_in_hand_tag_servo", *rep)) return 1;
  if (bar.size() == 3) std::printf("check: %s\n", ok ? "passed" : "FAILED");
  return ok ? examples::kExitSuccess : examples::kExitFailure;
}
