// 01_hexagon_grasp — the grasp of thesis Fig. 3.7B by uncalibrated visual servoing.
//
// A simulated arm carries a gripper with markers p1..p4; two fixed cameras (eye-to-hand,
// frames cl, cr with poses wMc) watch it and a hexagonal bar with face points p5, p6 and
// edge lines L1 = (h1, h2), L2 = (h3, h4). The task is thesis eq. 3.8, over both views,
//   E = (E_pp(p1, p5), E_pp(p3, p6), E_pl(p2, L1), E_pl(p4, L2)),
// with E_pp = target - point (eq. 3.6) and E_pl = p . l (eq. 3.7), in pixels. It runs as a
// sequence: approach (targets p5_pre, p6_pre set back along the approach direction), then
// close the gap. Nothing is calibrated: the visual-motor Jacobian J = dE/dq starts from
// exploratory motions (one joint at a time) and is updated by Broyden's rule (eq. 3.5);
// the joints follow q_dot = -lambda J^+ E (eq. 3.4). The gripper points' 3D goals are
// known in simulation, so the program checks that image convergence meant 3D convergence.
// --scene FILE reads the arm, the scene and the stages from a YAML file instead
// (vistask/config/scene_file.hpp); examples/scenes/hexagon.yaml holds the built-in run on
// the WAM, so a copy of it is the place to change the scene or the task. The report folder
// (--report, checked before the run) holds report.md with the stages, the labelled trace,
// the error plot and each camera's rendered view with the trajectories; --no-report makes no
// folder, writes nothing and runs no gnuplot.
// --dynamics moves the same arm's joints through its dynamic model instead of integrating the
// commanded velocities: link inertias and torque limits in DART, a 1 kHz joint loop under
// the 25 Hz servo step (robots::DynamicJointDrive, docs/dynamics.md); the free-flying camera
// has none. The report then gives the inner loop's figures.
//
// Usage: 01_hexagon_grasp [--arm wam|jaco|viper850|camera | --scene FILE] [--dynamics]
//                         [--noise PX] [--seed N] [--report DIR] [--no-report]
// Exit status: 0 converged, 1 not converged or the report folder cannot be written, 2 on a
// bad command line (--dynamics with --arm camera among them).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include <visp3/robot/vpSimulatorCamera.h>
#include <CLI/CLI.hpp>

#include <vistask/config/scene_file.hpp>
#include <vistask/core/error.hpp>
#include <vistask/robots/arms/simulated_arm.hpp>
#include <vistask/robots/dynamics/dynamic_joint_drive.hpp>
#include <vistask/robots/scenes/hexagon_scene.hpp>
#include <vistask/vs/servo_loop.hpp>

#include <vistask/report/overlay.hpp>
#include <vistask/report/stage_log.hpp>
#include "common/cli.hpp"
#include "common/dynamic_drive.hpp"
#include "common/hexagon_render.hpp"
#include "common/report_folder.hpp"

using namespace vistask;

int main(int argc, char** argv) {
  CLI::App app{"Hexagon grasp (thesis Fig. 3.7B) by Broyden UVS in two eye-to-hand cameras"};
  examples::show_defaults(app);
  std::string arm = "wam", report = "report_01_hexagon_grasp", scene_path;
  double noise_px = 0.1;
  unsigned seed = 1;
  bool dynamics = false, no_report = false;
  auto* o_arm =
      app.add_option("--arm", arm, "wam, jaco, viper850, or camera (a free-flying gripper)")
          ->check(CLI::IsMember({"wam", "jaco", "viper850", "camera"}));
  app.add_option("--scene", scene_path,
                 "YAML file of the arm, the scene and the stages (examples/scenes/hexagon.yaml)")
      ->excludes(o_arm);
  app.add_option("--noise", noise_px, "pixel noise sigma [px]")->check(CLI::NonNegativeNumber);
  app.add_option("--seed", seed, "seed of the pixel noise");
  app.add_flag("--dynamics", dynamics, examples::kDynamicsHelp);
  app.add_option("--report", report, "report folder");
  app.add_flag("--no-report", no_report, "write no report (no folder, no gnuplot)");
  if (const auto rc = examples::parse_command_line(app, argc, argv)) return *rc;
  if (dynamics && arm == "camera") {
    examples::print_error_line("01_hexagon_grasp",
                               "--dynamics: the free-flying camera has no dynamic model; use "
                               "--arm wam, jaco or viper850 (see --help)");
    return examples::kExitUsage;
  }
  std::optional<report::Report> rep;
  if (!no_report) {
    rep = examples::open_report("01_hexagon_grasp", report,
                                "01_hexagon_grasp on " + arm + (dynamics ? ", dynamic" : ""));
    if (!rep) return 1;
  }

  const double dt = 0.04;
  // The scene and its stages: built in (approach to 2 px, then close the gap to 0.25 px RMS),
  // or from the file.
  std::optional<config::HexagonSceneFile> file;
  try {
    if (!scene_path.empty()) {
      file = config::read_hexagon_scene_file(scene_path);
      arm = file->arm;
    } else {
      file = config::HexagonSceneFile{
          arm, robots::make_hexagon_scene(arm == "camera" ? "wam" : arm), {}};
      file->sequence.then({"approach", file->scene.approach_task(), 2.0, 300})
          .then({"grasp", file->scene.grasp_task(), 0.25, 300});
    }
  } catch (const Error& e) {
    examples::print_error_line("01_hexagon_grasp", e.what());
    return examples::kExitFailure;
  }
  const robots::HexagonScene& scene = file->scene;
  const vs::Sequence& sequence = file->sequence;
  robots::NoiseSource noise({noise_px, seed});

  // The robot: a simulated arm in joint-velocity mode, or ViSP's free-flying camera body
  // (commanded by twists in its own frame) carrying the gripper.
  std::unique_ptr<robots::SimulatedArm> sim_arm;
  std::unique_ptr<vpSimulatorCamera> sim_body;
  std::shared_ptr<robots::DynamicJointDrive> drive;  // --dynamics
  vpRobot* robot = nullptr;
  vs::ServoParams params;
  params.dt = dt;
  params.law.lambda = 3.0;
  // The task fixes the gripper's 6-DOF pose, so Ĵ has rank 6 even on the 7-joint WAM: the
  // loop takes that rank from the task (tasks::Task::rank).
  // Against pixel noise: Broyden secants over at least 0.02 rad of motion with forgetting
  // factor 0.25, exploratory columns averaged over 4 frames, and a fresh exploration when
  // the error stops falling for 15 steps.
  params.broyden.alpha = 0.25;
  params.broyden.min_step = 0.02;
  params.exploration.samples = 4;
  params.stall_steps = 15;
  if (arm == "camera") {
    sim_body = std::make_unique<vpSimulatorCamera>();
    sim_body->setSamplingTime(dt);
    sim_body->setPosition(scene.arm->fMe(scene.q_pregrasp));
    params.mode = vs::CommandMode::CameraTwist;
    params.exploration.step = 0.005;
    params.broyden.min_step = 0.005;
    params.qdot_max = vpColVector(6, 0.5);
    robot = sim_body.get();
  } else {
    sim_arm = std::make_unique<robots::SimulatedArm>(scene.arm, vpHomogeneousMatrix(), dt);
    sim_arm->setPosition(vpRobot::JOINT_STATE, scene.q_pregrasp);
    if (dynamics) {
      try {
        drive = examples::drive_dynamically(*sim_arm, arm);
      } catch (const Error& e) {
        examples::print_error_line("01_hexagon_grasp", e.what());
        return examples::kExitFailure;
      }
    }
    params.qdot_max = scene.arm->qdot_max();
    params.exploration.steps.resize(scene.arm->dof());
    for (unsigned i = 0; i < scene.arm->dof(); ++i)
      params.exploration.steps[i] = std::min(0.03, 0.9 * params.qdot_max[i] * dt);
    params.q_min = scene.arm->q_min();
    params.q_max = scene.arm->q_max();
    robot = sim_arm.get();
  }
  auto wMe = [&] { return sim_arm ? sim_arm->wMe() : sim_body->getPosition(); };

  const std::vector<robots::Marker> markers = scene.markers;
  vs::ServoLoop loop(
      *robot,
      [&](tasks::Views& views) {
        views = scene.rig.project(wMe(), markers, &noise);
        return true;
      },
      params);
  const auto log = std::make_shared<report::StageLog>();
  loop.add_observer(log);

  sequence.validate(scene.feature_names());
  std::printf("01_hexagon_grasp on %s, %zu cameras, %.2f px noise, task decidability: %s\n",
              arm.c_str(), scene.rig.size(), noise_px,
              tasks::to_string(sequence.decidability()).c_str());
  bool ok = true;
  for (std::size_t i = 0; i < sequence.size() && ok; ++i) {
    const vs::StageResult r = loop.run(sequence[i]);
    const double err_3d = i == 0 ? scene.approach_error_m(wMe()) : scene.gripper_error_m(wMe());
    std::printf(
        "  stage %-8s %-10s %3zu iterations, rms(e) = %.3f px, gripper points within %.2f mm of "
        "their 3D goals\n",
        sequence[i].name.c_str(), vs::to_string(r.status).c_str(), r.iterations, r.rms_px,
        1e3 * err_3d);
    // The final error of each camera's rows (the rows' metadata names the camera).
    const std::vector<tasks::RowInfo> rows = sequence[i].task.row_info(scene.rig.size());
    for (std::size_t c = 0; c < scene.rig.size(); ++c) {
      double sum = 0.0, worst = 0.0;
      std::size_t n = 0;
      for (unsigned k = 0; k < r.e.size(); ++k)
        if (rows[k].camera == c) {
          sum += r.e[k] * r.e[k];
          worst = std::max(worst, std::abs(r.e[k]));
          ++n;
        }
      std::printf("      camera %-5s rms %.3f px, largest row %.3f px\n",
                  scene.rig.camera(c).name.c_str(), n ? std::sqrt(sum / n) : 0.0, worst);
    }
    if (r.status != vs::ServoStatus::Converged) {
      std::printf("  stopped: %s\n", r.cause.describe().c_str());
      ok = false;
    }
  }
  if (drive) std::printf("  dynamic arm: %s\n", examples::describe_inner_loop(*drive).c_str());
  if (!rep) return ok ? 0 : 1;

  // Report: the stages, the labelled trace, the plot, and each camera's rendered view.
  try {
    char text[200];
    std::snprintf(text, sizeof text, "%s; gripper points within %.2f mm of their grasp goals",
                  ok ? "converged" : "not converged", 1e3 * scene.gripper_error_m(wMe()));
    rep->result(text);
    std::snprintf(text, sizeof text,
                  "Broyden UVS of the hexagon grasp (thesis Fig. 3.7B) on %s in two eye-to-hand "
                  "cameras, %.2f px of pixel noise, seed %u; %.2f s of simulated time.",
                  arm.c_str(), noise_px, seed, loop.time());
    rep->paragraph(text);
    if (drive) rep->paragraph(examples::dynamic_arm_paragraph(*drive));
    rep->stages(*log);
    rep->heading("Error");
    rep->error_plot(loop.trace(), *log, "hexagon grasp on " + arm);
    rep->heading("Cameras");
    std::vector<std::string> cameras;
    for (std::size_t c = 0; c < scene.rig.size(); ++c) cameras.push_back(scene.rig.camera(c).name);
    report::FeatureOverlay overlay;
    overlay.tracked = {"p1", "p2", "p3", "p4"};
    overlay.targets = {"p5", "p6", "p5_pre", "p6_pre"};
    overlay.lines = {{"h1", "h2"}, {"h3", "h4"}};
    for (std::size_t c = 0; c < scene.rig.size(); ++c) {
      vpImage<vpRGBa> I = examples::render_hexagon_view(scene, c, wMe());
      report::draw_feature_overlay(I, loop.trace(), c, overlay, "camera " + cameras[c]);
      rep->image("camera_" + cameras[c] + ".png", I,
                 "camera " + cameras[c] +
                     " at the end: the gripper markers' trajectories, the "
                     "targets and the bar's edge lines");
    }
    rep->heading("Data");
    rep->trace(loop.trace(), *log, cameras);
  } catch (const Error& e) {
    std::fprintf(stderr, "01_hexagon_grasp: %s\n", e.what());
    return 1;
  }
  if (!examples::finish_report("01_hexagon_grasp", *rep)) return 1;
  return ok ? 0 : 1;
}
