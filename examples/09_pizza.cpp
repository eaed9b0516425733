// 09_pizza — the pizza application of thesis §4.5 (Figs 4.18-4.20): ingredients lie on a
// cooking table beside a pizza tray and an oven. The person points at an ingredient, the
// robot points back and the person confirms; the robot picks it and pours it onto the tray.
// This repeats as often as the person wants. The Finish gesture (both hands above the head,
// held for a second: gestures.hpp) has the robot put the tray, with what is on it, into the
// oven.
//
// The same library parts as 08 (filter, gestures, selector, the pick-and-place dialogue of
// image tasks): the tray is the dialogue's fixed drop, and the tray into the oven its finish
// move. Both are located once by the selector at the start (the tray before anything is on
// it). The simulated world is 08's; the tray is 12 cm square and 3 cm high, the oven a
// 18 cm box 12 cm high, and the hand opens to 16 cm (a Barrett hand opens wider).
//
// Usage: 09_pizza [--arm wam|jaco|viper850] [--ingredients N] [--seed N] [--report DIR]
// The report folder (report_09_pizza by default: report.md, the timeline, the trace and the
// images of examples/common/pointing_report.hpp) is checked before the run.
// Exit status: 0 the pizza made, 1 otherwise or when the report cannot be written.

#include <cstdio>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include <vistask/core/error.hpp>
#include <vistask/interfaces/pointing/gestures.hpp>
#include <vistask/interfaces/pointing/one_euro_filter.hpp>
#include <vistask/interfaces/pointing/pick_and_place.hpp>
#include <vistask/interfaces/pointing/selector.hpp>

#include "common/cli.hpp"
#include "common/pointing_report.hpp"
#include "common/pointing_session.hpp"
#include "common/pointing_world.hpp"

using namespace vistask;
using namespace vistask::interfaces::pointing;

namespace {

// The second container becomes the oven, the first the tray.
void kitchen(examples::PointingWorld& world) {
  for (robots::RgbdScene* s : {&world.scene.scene, &world.solids})
    for (robots::SceneSolid& solid : s->solids) {
      vpTranslationVector p = solid.wMo.getTranslationVector();
      if (solid.id == world.scene.container_ids[0]) solid.size = {{0.12, 0.12, 0.03}};
      if (solid.id == world.scene.container_ids[1]) solid.size = {{0.18, 0.18, 0.12}};
      if (solid.id == world.scene.container_ids[0] || solid.id == world.scene.container_ids[1]) {
        p[2] = world.scene.table_z + 0.5 * solid.size[2];
        solid.wMo = vpHomogeneousMatrix(p, solid.wMo.getRotationMatrix());
      }
    }
  world.gripper = robots::KinematicGrasp(0.16);
}

// The container the selector found nearest to a solid of the scene, as a candidate.
std::optional<Candidate> located(const PointingSelector& selector, const robots::SceneSolid& s) {
  std::optional<Candidate> best;
  double d_best = 0.10;
  for (std::size_t i = 0; i < selector.containers().size(); ++i) {
    const Candidate c = candidate(selector.containers()[i], i, selector.wMk());
    const double d = (c.centroid_w - s.wMo.getTranslationVector()).frobeniusNorm();
    if (d < d_best) d_best = d, best = c;
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The pizza: ingredients pointed at and poured onto the tray, then into the oven"};
  examples::show_defaults(app);
  examples::PointingWorldParams wp;
  int ingredients = 2;
  std::string report_dir = "report_09_pizza";
  app.add_option("--arm", wp.scene.arm, "wam, jaco or viper850")
      ->check(CLI::IsMember({"wam", "jaco", "viper850"}));
  app.add_option("--ingredients", ingredients, "ingredients to add, 1 to 4")
      ->check(CLI::Range(1, 4));
  app.add_option("--seed", wp.seed, "seed of the scene, the person and the sensors");
  app.add_option("--report", report_dir, "folder for the timeline, the trace and the images");
  if (const auto rc = examples::parse_command_line(app, argc, argv)) return *rc;
  wp.scene.seed = wp.person.aiming.seed = wp.tracker.seed = wp.seed;
  examples::PointingWorld world(wp);
  kitchen(world);
  const std::uint16_t tray = world.scene.container_ids[0], oven = world.scene.container_ids[1];

  examples::PointingSession session(world);
  std::optional<examples::PointingReport> report;
  try {
    report.emplace(report_dir, "09_pizza", world, session.gesture_params().user);
  } catch (const Error& e) {
    std::fprintf(stderr, "09_pizza: %s\n", e.what());
    return 1;
  }
  session.attach(*report);
  session.set_skeleton(world.skeleton());
  session.selector().update(world.cloud(), world.wMk_estimated, &session.skeleton());
  const std::optional<Candidate> tray_c = located(session.selector(), *world.solids.find(tray));
  const std::optional<Candidate> oven_c = located(session.selector(), *world.solids.find(oven));
  if (!tray_c || !oven_c) {
    std::fprintf(stderr, "09_pizza: the selector found no %s\n", tray_c ? "oven" : "tray");
    return 1;
  }
  DialogueHooks hooks = session.hooks();
  hooks.fixed_drop = tray_c;
  hooks.finish = DialogueHooks::FinishMove{*tray_c, *oven_c};
  PickAndPlaceDialogue dialogue(world.actions(), hooks);
  dialogue.start();

  std::vector<examples::Wish> wishes;
  for (int i = 0; i < ingredients; ++i) wishes.push_back({world.scene.object_ids[i], tray});
  examples::PersonAgent person(world, wishes, {});
  person.finish_when_done();
  while (!dialogue.finished() && world.loop.time() < 300.0) {
    person.act(dialogue);
    const bool reporting = session.step(dialogue);
    session.print_transitions(dialogue);
    if (!reporting) break;
  }
  // Ground truth: the ingredients on the tray, the tray on the oven.
  const robots::SceneSolid& t = *world.solids.find(tray);
  const robots::SceneSolid& o = *world.solids.find(oven);
  auto on = [](const robots::SceneSolid& top, const robots::SceneSolid& base) {
    const vpTranslationVector local = base.wMo.inverse() * top.wMo.getTranslationVector();
    return std::abs(local[0]) <= 0.5 * base.size[0] && std::abs(local[1]) <= 0.5 * base.size[1] &&
           local[2] > 0.0;
  };
  int on_tray = 0;
  for (const examples::Wish& w : wishes) on_tray += on(*world.solids.find(w.object), t);
  const bool in_oven = on(t, o);
  std::printf("09_pizza: %d of %d ingredients on the tray, the tray %s the oven, dialogue %s\n",
              on_tray, ingredients, in_oven ? "in" : "not in",
              dialogue.finished() ? "finished" : "not finished");
  try {
    if (!session.report_error().empty()) throw Error(session.report_error());
    char result[160];
    std::snprintf(result, sizeof result,
                  "%d of %d ingredients on the tray, the tray %s the oven, dialogue %s", on_tray,
                  ingredients, in_oven ? "in" : "not in",
                  dialogue.finished() ? "finished" : "not finished");
    const std::string page = report->write(dialogue, result);
    std::printf("report: %s (%zu images)\n", page.c_str(), report->images());
  } catch (const Error& e) {
    std::fprintf(stderr, "09_pizza: %s\n", e.what());
    return 1;
  }
  return on_tray == ingredients && in_oven && dialogue.finished() ? 0 : 1;
}
