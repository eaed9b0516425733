// 07_grasp_dialogue — the hexagon grasp of thesis Fig. 3.7B written as a dialogue on
// vs::StateMachine, the way the interfaces write theirs: the robot approaches, asks, and
// grasps only when the user says yes.
//
//   approach --converged--> confirm --yes--> grasp --converged--> done
//       ^                      |               |
//       +---------no-----------+               +--cancel--> approach
//   approach / grasp --failed--> aborted
//
// "approach" and "grasp" are stages of composed image tasks (thesis eq. 3.8 with the
// pre-grasp and the grasp targets), run by Broyden UVS on the simulated WAM with two
// eye-to-hand cameras and 0.1 px of noise. "confirm" is a waiting state: the arm holds
// still until an event arrives. The user is scripted here (--answers, one answer each time
// the robot asks, posted a few steps after it starts waiting); a real front end posts the
// events of a gesture or a click the same way, between steps. Each transition is printed,
// and the report folder (--report, checked before the run) holds report.md with the
// transitions, the stages run, the error plot, both cameras' rendered views and the trace.
// --dynamics moves the WAM's joints through its dynamic model instead of integrating the
// commanded velocities: link inertias and torque limits in DART, a 1 kHz joint loop under
// the 25 Hz servo step (robots::DynamicJointDrive, docs/dynamics.md); while it waits, the
// arm holds against gravity.
//
// Usage: 07_grasp_dialogue [--answers no,yes] [--seed N] [--dynamics] [--report DIR]
// Exit status: 0 grasped, 1 not, or the report folder cannot be written.

#include <cstdio>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <vistask/core/error.hpp>
#include <vistask/report/overlay.hpp>
#include <vistask/report/stage_log.hpp>
#include <vistask/robots/arms/simulated_arm.hpp>
#include <vistask/robots/scenes/hexagon_scene.hpp>
#include <vistask/vs/state_machine.hpp>

#include "common/cli.hpp"
#include "common/dynamic_drive.hpp"
#include "common/hexagon_render.hpp"
#include "common/report_folder.hpp"

using namespace vistask;

int main(int argc, char** argv) {
  CLI::App app{"The hexagon grasp as a dialogue of stages and events"};
  examples::show_defaults(app);
  std::string answers = "no,yes";
  unsigned seed = 1;
  std::string report_dir = "report_07_grasp_dialogue";
  app.add_option("--answers", answers, "the user's answers, in order (yes / no)");
  app.add_option("--seed", seed, "seed of the pixel noise");
  bool dynamics = false;
  app.add_flag("--dynamics", dynamics, examples::kDynamicsHelp);
  app.add_option("--report", report_dir, "report folder");
  if (const auto rc = examples::parse_command_line(app, argc, argv)) return *rc;
  auto rep =
      examples::open_report("07_grasp_dialogue", report_dir,
                            std::string("07_grasp_dialogue: the hexagon grasp as a dialogue") +
                                (dynamics ? ", dynamic arm" : ""));
  if (!rep) return 1;
  std::vector<std::string> script;
  std::stringstream list(answers);
  for (std::string a; std::getline(list, a, ',');) script.push_back(a);

  const robots::HexagonScene scene = robots::make_hexagon_scene("wam");
  vs::ServoParams params;
  params.law.lambda = 3.0;
  params.qdot_max = scene.arm->qdot_max();
  params.q_min = scene.arm->q_min();
  params.q_max = scene.arm->q_max();
  params.broyden.alpha = 0.25;
  params.broyden.min_step = 0.02;
  params.exploration.samples = 4;
  params.exploration.step = 0.01;
  params.stall_steps = 15;
  robots::SimulatedArm arm(scene.arm, vpHomogeneousMatrix(), params.dt);
  arm.setPosition(vpRobot::JOINT_STATE, scene.q_pregrasp);
  const std::shared_ptr<robots::DynamicJointDrive> drive =
      dynamics ? examples::drive_dynamically(arm, "wam") : nullptr;
  robots::NoiseSource noise({0.1, seed});
  vs::ServoLoop loop(
      arm,
      [&](tasks::Views& v) {
        v = scene.rig.project(arm.wMe(), scene.markers, &noise);
        return true;
      },
      params);
  const auto log = std::make_shared<report::StageLog>();
  loop.add_observer(log);

  vs::StateMachine dialogue;
  dialogue.moving("approach", {"approach", scene.approach_task(), 2.0, 300})
      .waiting("confirm")
      .moving("grasp", {"grasp", scene.grasp_task(), 0.25, 300})
      .final_state("done")
      .final_state("aborted")
      .on("approach", "converged", "confirm")
      .on("confirm", "yes", "grasp")
      .on("confirm", "no", "approach")
      .on("grasp", "converged", "done")
      .on("grasp", "cancel", "approach")
      .on("approach", "failed", "aborted")
      .on("grasp", "failed", "aborted");
  dialogue.start("approach");

  std::size_t answered = 0, waited = 0, steps = 0;
  std::vector<std::vector<std::string>> transitions;
  while (!dialogue.finished() && steps < 3000) {
    // The scripted user answers 10 steps (0.4 s) after the robot starts asking.
    if (dialogue.current() == "confirm" && ++waited == 10) {
      waited = 0;
      if (answered == script.size()) break;
      std::printf("  user: %s\n", script[answered].c_str());
      dialogue.post(script[answered++]);
    }
    const vs::StateMachine::StepResult r = dialogue.step(loop);
    ++steps;
    if (r.transition) {
      const std::string how = r.stage_result ? vs::to_string(r.stage_result->status) : "";
      std::printf("%6.2f s  %-8s --%s--> %-8s %s\n", loop.time(), r.transition->from.c_str(),
                  r.transition->trigger.c_str(), r.transition->to.c_str(), how.c_str());
      char t[32];
      std::snprintf(t, sizeof t, "%.2f", loop.time());
      transitions.push_back({t, r.transition->from, r.transition->trigger, r.transition->to, how});
      if (r.stage_result && !r.stage_result->succeeded())
        std::printf("          stopped: %s\n", r.stage_result->cause.describe().c_str());
      if (r.transition->to == "confirm")
        std::printf("  robot: at the pre-grasp pose, gripper points within %.1f mm of it; grasp?\n",
                    1e3 * scene.approach_error_m(arm.wMe()));
    }
  }
  const bool done = dialogue.current() == "done";
  std::printf(
      "07_grasp_dialogue: %s after %zu steps; gripper points within %.2f mm of their grasp goals\n",
      dialogue.current().c_str(), steps, 1e3 * scene.gripper_error_m(arm.wMe()));
  if (drive) std::printf("  dynamic arm: %s\n", examples::describe_inner_loop(*drive).c_str());

  // Report: the transitions, the stages run, the plot, the cameras, the trace.
  try {
    char text[200];
    std::snprintf(text, sizeof text,
                  "%s after %zu steps; gripper points within %.2f mm of their grasp goals",
                  dialogue.current().c_str(), steps, 1e3 * scene.gripper_error_m(arm.wMe()));
    rep->result(text);
    rep->paragraph("The user's answers: " + answers + " (seed " + std::to_string(seed) + ").");
    if (drive) rep->paragraph(examples::dynamic_arm_paragraph(*drive));
    rep->heading("Transitions");
    rep->table({"time [s]", "from", "trigger", "to", "stage status"}, transitions);
    rep->heading("Stages run");
    rep->stages(*log);
    rep->heading("Error");
    rep->error_plot(loop.trace(), *log, "07: the grasp dialogue");
    rep->heading("Cameras");
    std::vector<std::string> cameras;
    for (std::size_t c = 0; c < scene.rig.size(); ++c) cameras.push_back(scene.rig.camera(c).name);
    report::FeatureOverlay overlay;
    overlay.tracked = {"p1", "p2", "p3", "p4"};
    overlay.targets = {"p5", "p6", "p5_pre", "p6_pre"};
    overlay.lines = {{"h1", "h2"}, {"h3", "h4"}};
    for (std::size_t c = 0; c < scene.rig.size(); ++c) {
      vpImage<vpRGBa> I = examples::render_hexagon_view(scene, c, arm.wMe());
      report::draw_feature_overlay(I, loop.trace(), c, overlay, "camera " + cameras[c]);
      rep->image("camera_" + cameras[c] + ".png", I,
                 "camera " + cameras[c] +
                     " at the end: the gripper markers' trajectories over "
                     "every stage, the targets and the bar's edge lines");
    }
    rep->heading("Data");
    rep->trace(loop.trace(), *log, cameras);
  } catch (const Error& e) {
    std::fprintf(stderr, "07_grasp_dialogue: %s\n", e.what());
    return 1;
  }
  if (!examples::finish_report("07_grasp_dialogue", *rep)) return 1;
  return done ? 0 : 1;
}
