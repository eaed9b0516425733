// 05_uvs_eye_in_hand_dots — uncalibrated visual servoing on dots tracked in rendered images.
//
// A simulated Viper 850 (frames: w world = f robot base, e end-effector) carries an
// eye-in-hand camera c with a fixed eMc: 5 cm along the flange's z axis, looking along it
// (cRe = I). Four dark discs d0..d3 (radius 1 cm, the corners of a 10 cm square tilted by
// 15 deg) lie on a plane 0.5 m in front of the camera at the goal joints q_goal, fixed in w.
// Each frame is rendered (ImageRenderer: 0.5 px blur, 2 grey levels of seeded noise) and the
// dots are tracked by vpDot2 (perception::DotTracker); their cogs s = (u_k, v_k) in pixels
// are the features. The desired features s* are the cogs tracked in the image rendered at
// q_goal, kept as constant targets d_k* (tasks::Target). The task is
//   E = (E_pt(d0, d0*), ..., E_pt(d3, d3*)),   E_pt(p, t) = t - p   (thesis eq. 3.6),
// eight rows in pixels. Nothing is calibrated: J = dE/dq (8 x 6) starts from exploratory
// joint motions and is updated by Broyden's rule (eq. 3.5); the joints follow
// q_dot = -lambda J^+ E (eq. 3.4), in vpRobot::JOINT_STATE. The start is q_goal plus a
// seeded perturbation of up to 0.12 rad per joint with every dot in view. At the end the
// camera pose wMc is compared with its pose at q_goal: cdMc = (wMc_goal)^-1 wMc.
// The report folder (--report, checked before the run) holds report.md with the stage, the
// labelled trace, the error plot and the last rendered image with the dots' trajectories.
// --dynamics moves the Viper's joints through its dynamic model instead of integrating the
// commanded velocities: link inertias and torque limits in DART, a 1 kHz joint loop under
// the 25 Hz servo step (robots::DynamicJointDrive, docs/dynamics.md).
//
// Usage: 05_uvs_eye_in_hand_dots [--seed N] [--dynamics] [--report DIR]
// Exit status: 0 converged, 1 not converged, the dots not tracked, or the report folder
// cannot be written.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>

#include <visp3/core/vpThetaUVector.h>
#include <CLI/CLI.hpp>

#include <vistask/core/random.hpp>
#include <vistask/perception/dot_tracker.hpp>
#include <vistask/robots/arms/arm_models.hpp>
#include <vistask/robots/arms/simulated_arm.hpp>
#include <vistask/robots/cameras/camera.hpp>
#include <vistask/robots/cameras/image_renderer.hpp>
#include <vistask/robots/scenes/hexagon_scene.hpp>
#include <vistask/tasks/primitives.hpp>
#include <vistask/vs/servo_loop.hpp>

#include <vistask/core/error.hpp>
#include <vistask/report/overlay.hpp>
#include <vistask/report/stage_log.hpp>
#include "common/cli.hpp"
#include "common/dot_views.hpp"
#include "common/dynamic_drive.hpp"
#include "common/report_folder.hpp"

using namespace vistask;

namespace {

// The pixel of a world point seen by the camera with the end-effector at wMe (nothing when
// behind the camera).
bool project(const robots::Camera& cam, const vpHomogeneousMatrix& wMe,
             const vpTranslationVector& p_w, vpImagePoint& ip) {
  const vpTranslationVector p_c = cam.wMc(wMe).inverse() * p_w;
  if (p_c[2] <= 0.01) return false;
  const vpCameraParameters& K = cam.intrinsics;
  ip.set_uv(K.get_u0() + K.get_px() * p_c[0] / p_c[2], K.get_v0() + K.get_py() * p_c[1] / p_c[2]);
  return true;
}

bool all_inside(const robots::Camera& cam, const vpHomogeneousMatrix& wMe,
                const std::vector<robots::DotMarker>& dots, double margin_px) {
  for (const auto& d : dots) {
    vpImagePoint ip;
    if (!project(cam, wMe, d.center, ip) || ip.get_u() < margin_px || ip.get_v() < margin_px ||
        ip.get_u() > cam.width - 1 - margin_px || ip.get_v() > cam.height - 1 - margin_px)
      return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Broyden UVS of an eye-in-hand Viper 850 on four vpDot2-tracked dots"};
  examples::show_defaults(app);
  unsigned seed = 1;
  std::string report_dir = "report_05_uvs_eye_in_hand_dots";
  app.add_option("--seed", seed, "seed of the start perturbation and of the image noise");
  bool dynamics = false;
  app.add_flag("--dynamics", dynamics, examples::kDynamicsHelp);
  app.add_option("--report", report_dir, "report folder");
  if (const auto rc = examples::parse_command_line(app, argc, argv)) return *rc;
  auto rep = examples::open_report("05_uvs_eye_in_hand_dots", report_dir,
                                   std::string("05_uvs_eye_in_hand_dots: Broyden UVS on four "
                                               "tracked dots") +
                                       (dynamics ? ", dynamic arm" : ""));
  if (!rep) return 1;

  const double dt = 0.04;
  const auto arm_model = robots::viper850();
  // A configuration well inside the joint limits: the grasp pose of the hexagon scene.
  const vpColVector q_goal = robots::make_hexagon_scene("viper850").q_goal;

  robots::Camera cam;
  cam.name = "wrist";
  cam.mount = robots::Mount::EyeInHand;
  cam.pose = vpHomogeneousMatrix(0.0, 0.0, 0.05, 0.0, 0.0, 0.0);  // eMc

  // The dots, placed in the goal camera frame and fixed in the world.
  const vpHomogeneousMatrix wMc_goal = cam.wMc(arm_model->fMe(q_goal));
  const vpHomogeneousMatrix cMp(0.0, 0.0, 0.5, vpMath::rad(15.0), vpMath::rad(-10.0), 0.0);
  std::vector<robots::DotMarker> dots;
  const double half = 0.05;
  const double corners[4][2] = {{-half, -half}, {half, -half}, {half, half}, {-half, half}};
  for (int k = 0; k < 4; ++k) {
    robots::DotMarker d;
    d.name = "d" + std::to_string(k);
    d.attachment = robots::Attachment::World;
    const vpHomogeneousMatrix wMp = wMc_goal * cMp;
    d.center = wMp * vpTranslationVector(corners[k][0], corners[k][1], 0.0);
    d.normal = wMp.getRotationMatrix() * vpTranslationVector(0, 0, 1);
    d.radius_m = 0.01;
    dots.push_back(d);
  }

  robots::RenderParams rp;
  rp.noise_sigma = 2.0;
  rp.blur_sigma_px = 0.5;
  rp.seed = seed;
  robots::ImageRenderer renderer(rp);
  vpImage<unsigned char> I;

  // Seeds of the tracker: the projected centres (a user would click them).
  auto seeds_at = [&](const vpHomogeneousMatrix& wMe) {
    std::vector<std::pair<std::string, vpImagePoint>> seeds;
    for (const auto& d : dots) {
      vpImagePoint ip;
      project(cam, wMe, d.center, ip);
      seeds.emplace_back(d.name, vpImagePoint(std::round(ip.get_i()), std::round(ip.get_j())));
    }
    return seeds;
  };

  perception::DotTrackerParams tp;
  tp.max_jump_px = 20;
  perception::DotTracker tracker(tp);

  // The desired features: the dots tracked in the image at q_goal.
  renderer.render(cam, arm_model->fMe(q_goal), dots, {}, std::nullopt, I);
  if (!tracker.init(I, seeds_at(arm_model->fMe(q_goal))).ok()) {
    std::printf("could not track the dots at the goal\n");
    return 1;
  }
  std::map<std::string, tasks::Target> desired;
  std::map<std::string, vpImagePoint> desired_px;
  for (const auto& d : dots) {
    desired_px[d.name] = *tracker.cog(d.name);
    desired.emplace(d.name, tasks::Target::fixed(desired_px[d.name]));
  }

  // The start: q_goal perturbed, with every dot at least 40 px inside the image.
  Rng rng(seed);
  vpColVector q_start;
  for (int attempt = 0;; ++attempt) {
    q_start = q_goal;
    for (unsigned i = 0; i < q_start.size(); ++i) q_start[i] += rng.uniform(-0.12, 0.12);
    if (all_inside(cam, arm_model->fMe(q_start), dots, 40.0)) break;
    if (attempt == 1000) {
      std::printf("no start configuration with every dot in view\n");
      return 1;
    }
  }

  robots::SimulatedArm arm(arm_model, vpHomogeneousMatrix(), dt);
  arm.setPosition(vpRobot::JOINT_STATE, q_start);
  const std::shared_ptr<robots::DynamicJointDrive> drive =
      dynamics ? examples::drive_dynamically(arm, "viper850") : nullptr;
  renderer.render(cam, arm.wMe(), dots, {}, std::nullopt, I);
  if (!tracker.init(I, seeds_at(arm.wMe())).ok()) {
    std::printf("could not track the dots at the start\n");
    return 1;
  }

  vs::ServoParams params;
  params.dt = dt;
  params.law.lambda = 1.0;
  // Image motion per step must stay well within the tracker's max_jump_px.
  params.qdot_max = vpColVector(arm_model->dof(), 0.25);
  params.broyden.alpha = 0.25;
  params.broyden.min_step = 0.02;
  params.exploration.step = 0.008;
  params.exploration.samples = 4;
  params.stall_steps = 15;
  params.q_min = arm_model->q_min();
  params.q_max = arm_model->q_max();

  vs::ServoLoop loop(
      arm,
      [&](tasks::Views& views) {
        renderer.render(cam, arm.wMe(), dots, {}, std::nullopt, I);
        const perception::TrackResult tracked = tracker.track(I);
        views = tasks::Views(1);
        examples::fill_view(tracked, views[0]);
        return true;
      },
      params);
  const auto log = std::make_shared<report::StageLog>();
  loop.add_observer(log);

  vs::Stage stage;
  stage.name = "dots";
  for (const auto& [name, target] : desired)
    stage.task = stage.task && tasks::point_to_target(name, target);
  stage.tolerance_px = 0.2;
  stage.max_iterations = 600;

  double dq_max = 0.0;
  for (unsigned i = 0; i < q_start.size(); ++i)
    dq_max = std::max(dq_max, std::abs(q_start[i] - q_goal[i]));
  std::printf(
      "05_uvs_eye_in_hand_dots: viper850, 4 vpDot2 dots, start %.3f rad from q_goal (largest "
      "joint)\n",
      dq_max);
  const vs::StageResult r = loop.run(stage);
  const vpHomogeneousMatrix cdMc = wMc_goal.inverse() * cam.wMc(arm.wMe());
  const double angle = vpThetaUVector(cdMc.getRotationMatrix()).getTheta();
  std::printf("  %s after %zu iterations, rms(e) = %.3f px\n", vs::to_string(r.status).c_str(),
              r.iterations, r.rms_px);
  if (!r.reason.empty()) std::printf("  stopped: %s\n", r.cause.describe().c_str());
  std::printf("  camera pose error against the goal: %.2f mm, %.3f deg\n",
              1e3 * cdMc.getTranslationVector().frobeniusNorm(), vpMath::deg(angle));
  if (drive) std::printf("  dynamic arm: %s\n", examples::describe_inner_loop(*drive).c_str());

  // Report: the stage, the plot, the last rendered image with the dots' paths, the trace.
  try {
    char text[300];
    std::snprintf(text, sizeof text,
                  "%s after %zu iterations, rms(e) = %.3f px; camera within %.2f mm, %.3f deg "
                  "of its goal pose",
                  vs::to_string(r.status).c_str(), r.iterations, r.rms_px,
                  1e3 * cdMc.getTranslationVector().frobeniusNorm(), vpMath::deg(angle));
    rep->result(text);
    std::snprintf(text, sizeof text,
                  "A Viper850 with an eye-in-hand camera, four vpDot2-tracked dots in rendered "
                  "images (0.5 px blur, 2 grey levels of noise), seed %u; the start is %.3f rad "
                  "from the goal joints (largest joint); %.2f s of simulated time.",
                  seed, dq_max, loop.time());
    rep->paragraph(text);
    if (drive) rep->paragraph(examples::dynamic_arm_paragraph(*drive));
    rep->stages(*log);
    rep->heading("Error");
    rep->error_plot(loop.trace(), *log, "05: UVS on four dots");
    rep->heading("Camera");
    vpImage<vpRGBa> C;
    renderer.render(cam, arm.wMe(), dots, {}, std::nullopt, C);
    report::FeatureOverlay overlay;
    for (const auto& d : dots) {
      overlay.tracked.push_back(d.name);
      overlay.desired.emplace_back(d.name + "*", desired_px.at(d.name));
    }
    report::draw_feature_overlay(C, loop.trace(), 0, overlay, "camera wrist");
    rep->image("camera_wrist.png", C,
               "the wrist camera's last rendered image: each dot's tracked path from its start "
               "and its desired position d_k*");
    rep->heading("Data");
    rep->trace(loop.trace(), *log, {cam.name});
  } catch (const Error& e) {
    std::fprintf(stderr, "05_uvs_eye_in_hand_dots: %s\n", e.what());
    return 1;
  }
  if (!examples::finish_report("05_uvs_eye_in_hand_dots", *rep)) return 1;
  return r.status == vs::ServoStatus::Converged ? 0 : 1;
}
