// 08_pointing_pick_and_place — the spatial pointing interface of thesis chapter 4: a
// person points at an object on the table (raising the other hand to select), the robot
// points back at what it understood and the person answers Yes or No, then the robot picks
// the object and drops it in the container the person points at.
//
// The person, the skeleton tracker, the Kinect and the arm are simulated (the world, in
// examples/common/pointing_world.hpp); everything else is the library: the One Euro filter,
// the gesture machine, the selection through the cloud's octree, and the dialogue of
// composed image tasks run by Broyden UVS in a stereo eye-to-hand rig. Each transition of
// the dialogue is printed with its cause; the report (--report DIR) has report.md, the timeline, a
// per-cycle trace and the sensor's images at each selection and each question
// (examples/common/pointing_report.hpp).
//
// --dynamics runs the arm on its dynamic model (DART) with a two-finger gripper whose grasp
// is a weld, the objects and containers bodies standing on the table that the RGB-D sensor
// sees where they are (examples/common/dynamic_pointing.hpp); it then also prints the inner
// loop's figures and where each object rests in the dynamic world.
//
// Usage: 08_pointing_pick_and_place [--arm wam|jaco|viper850] [--line] [--no-feedback]
//                                   [--seed N] [--objects N] [--dynamics] [--report DIR]
// The report folder (report_08_pointing_pick_and_place by default) is checked before the run.
// Exit status: 0 every object placed, 1 otherwise or when the report cannot be written.

#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <vistask/core/error.hpp>
#include <vistask/interfaces/pointing/gestures.hpp>
#include <vistask/interfaces/pointing/one_euro_filter.hpp>
#include <vistask/interfaces/pointing/pick_and_place.hpp>
#include <vistask/interfaces/pointing/selector.hpp>

#include "common/cli.hpp"
#include "common/dynamic_pointing.hpp"
#include "common/pointing_report.hpp"
#include "common/pointing_session.hpp"
#include "common/pointing_world.hpp"

using namespace vistask;
using namespace vistask::interfaces::pointing;

int main(int argc, char** argv) {
  CLI::App app{"Pointing pick and place: a person points, the robot confirms, picks and places"};
  examples::show_defaults(app);
  examples::PointingWorldParams wp;
  bool line = false, no_feedback = false, dynamics = false;
  int moves = 2;
  std::string report_dir = "report_08_pointing_pick_and_place";
  app.add_option("--arm", wp.scene.arm, "wam, jaco or viper850")
      ->check(CLI::IsMember({"wam", "jaco", "viper850"}));
  app.add_flag("--line", line, "objects on a line from the person (else spread)");
  app.add_flag("--no-feedback", no_feedback, "pick the first interpretation (no confirmation)");
  app.add_option("--seed", wp.seed, "seed of the scene, the person and the sensors");
  app.add_option("--objects", moves, "objects to move, 1 to 4")->check(CLI::Range(1, 4));
  app.add_flag("--dynamics", dynamics,
               std::string(examples::kDynamicsHelp) +
                   "; the hand grasps by the gripper's weld, the objects are bodies");
  app.add_option("--report", report_dir, "folder for the timeline, the trace and the images");
  if (const auto rc = examples::parse_command_line(app, argc, argv)) return *rc;
  wp.scene.seed = wp.person.aiming.seed = wp.tracker.seed = wp.seed;
  wp.scene.arrangement = line ? robots::Arrangement::Line : robots::Arrangement::Normal;
  examples::PointingWorld world(wp);
  std::shared_ptr<examples::DynamicHand> dynamic_hand;
  if (dynamics) {
    dynamic_hand = std::make_shared<examples::DynamicHand>(world, wp.scene.arm);
    world.hand = dynamic_hand;
  }

  // The library's side: filter -> gestures -> dialogue, its selections through the cloud.
  examples::PointingSession session(world);
  std::optional<examples::PointingReport> report;
  try {
    report.emplace(report_dir, "08_pointing_pick_and_place", world, session.gesture_params().user);
  } catch (const Error& e) {
    std::fprintf(stderr, "08_pointing_pick_and_place: %s\n", e.what());
    return 1;
  }
  session.attach(*report);
  const DialogueHooks hooks = session.hooks();
  DialogueParams dp;
  dp.feedback = !no_feedback;
  PickAndPlaceDialogue dialogue(world.actions(), hooks, dp);
  dialogue.start();

  // The person wants the first objects in alternate containers.
  std::vector<examples::Wish> wishes;
  for (int i = 0; i < moves; ++i)
    wishes.push_back({world.scene.object_ids[i], world.scene.container_ids[i % 2]});
  examples::PersonAgent person(world, wishes, {});
  while (!person.done() && world.loop.time() < 240.0) {
    person.act(dialogue);
    const bool reporting = session.step(dialogue);
    session.print_transitions(dialogue);
    if (!reporting) break;
  }
  int ok = 0;
  for (const examples::WishResult& r : person.results()) {
    std::printf("object %u -> container %u: %s (picked %u, landed on %u, %d offers, %.1f s)\n",
                r.wish.object, r.wish.container, r.success ? "placed" : "failed", r.picked,
                r.landed, r.offers, r.time);
    ok += r.success;
  }
  std::printf("08_pointing_pick_and_place: %d of %d placed\n", ok, moves);
  std::string result = std::to_string(ok) + " of " + std::to_string(moves) + " objects placed";
  if (dynamic_hand) {
    std::printf("  dynamic arm: %s\n",
                examples::describe_inner_loop(dynamic_hand->drive()).c_str());
    result += ". " + examples::dynamic_arm_paragraph(dynamic_hand->drive());
    for (const examples::WishResult& r : person.results()) {
      if (r.picked == 0) continue;
      const std::string where = dynamic_hand->describe_placement(r.picked);
      std::printf("  dynamic world: %s\n", where.c_str());
      result += " In the dynamic world, " + where + ".";
    }
  }
  try {
    if (!session.report_error().empty()) throw Error(session.report_error());
    const std::string page = report->write(dialogue, result);
    std::printf("report: %s (%zu images)\n", page.c_str(), report->images());
  } catch (const Error& e) {
    std::fprintf(stderr, "08_pointing_pick_and_place: %s\n", e.what());
    return 1;
  }
  return ok == moves ? 0 : 1;
}
