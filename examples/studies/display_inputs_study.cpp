// display_inputs_study — the display interface's inputs per task beside a joystick user's
// (thesis ch. 5, §5.3.3.1; issue 14, study 2).
//
// Tasks, on a random tabletop of the display world (examples/common/display_world.hpp: the
// pick-and-place scene, its RGB-D sensor k, the WAM servoed by Broyden UVS in the stereo
// eye-to-hand rig):
//   right, top, front  the orientation task: from home, the hand to the object's right, top
//                      or front approach of the grasp cursor (grasp_cursor.hpp), one object
//                      per tabletop with all three reachable;
//   pick and place     the same object from its top approach, the fingers closed, then put
//                      at a container: clicked in General Place (2D click), selected from
//                      the list (1D list: a single-trigger user cannot click), the fingers
//                      opened.
// Conditions:
//   interface, 2D click  the real DisplayInterface fed the events a user would give: a click
//                        on the object, a click on the approach; for the place, two clicks
//                        on the mode label (2D click -> General Pick -> General Place), a
//                        click on the container, a click on the approach, a confirm per
//                        step of the step-through trajectory, a confirm to finish;
//   interface, 1D list   the same with joystick pushes: pushes until the object's ring is
//                        red, the 2 s dwell, pushes until the approach is highlighted, the
//                        dwell; a push at the pre-grasp finishes;
//   joystick user        examples/common/joystick_user.hpp, on its own WAM from the same
//                        home, to the poses the interface's hand reached (its grasp point
//                        and orientation), within 1 cm and 5 deg, with a finger action where
//                        the interface closes or opens the hand;
//   joystick, cursor's orientation  the same user to the approach's own gripper pose
//                        (ApproachPoint::wMe: z_e at the object), which the display world's
//                        stages do not servo (they keep the hand vertical).
// Counted: inputs (clicks, pushes, confirms; deflection onsets and finger actions for the
// joystick), mode switches (mode-label clicks; the joystick's mode button), robot time (the
// arm moving) and task time (the clock from the start to the end of the task, the user's
// modelled input times included). The user's times on the interface's side are the
// Keystroke-Level Model's (Card, Moran and Newell, CACM 23(7), 1980): a click is P + BB =
// 1.1 + 0.2 s (point with a mouse, press and release), a confirm a reaction and BB, 0.24 +
// 0.2 s; a push a reaction of 0.24 s (Card, Moran and Newell 1983) then the stick held 0.4
// s, past the trigger's 0.3 s hold. The finger action takes the same 1 s on both sides.
// The time ratio is the time saved, 1 − T_interface / T_joystick, the thesis's "faster by"
// (Fig. 5.10: control group 63, 75, 70 %; pilot user 73, 89, 81 %, right, top, front).
//
// Usage: display_inputs_study [--trials N] [--first-seed S] [--out FILE.md] [--verbose]
// Exit status: 0 when every condition succeeded at least once, 1 otherwise.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <visp3/core/vpThetaUVector.h>

#include <vistask/core/error.hpp>
#include <vistask/core/random.hpp>
#include <vistask/report/progress.hpp>
#include <vistask/robots/arms/kinematics.hpp>

#include "common/cli.hpp"
#include "common/display_world.hpp"
#include "common/joystick_user.hpp"

using namespace vistask;
namespace display = vistask::interfaces::display;
using display::Approach;
using display::InputEvent;

namespace {

constexpr const char* kProgram = "display_inputs_study";

// ---- the interface user's times (file comment) --------------------------------------------

struct UserTimes {
  double click_s{1.1 + 0.2};
  double confirm_s{0.24 + 0.2};
  double push_reaction_s{0.24};
  double push_hold_s{0.4};
  double push_magnitude{0.9};
};

struct Stats {
  std::vector<double> v;
  void add(double x) { v.push_back(x); }
  double mean() const {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? 0.0 : s / double(v.size());
  }
  double sd() const {
    if (v.size() < 2) return 0.0;
    const double m = mean();
    double s = 0;
    for (double x : v) s += (x - m) * (x - m);
    return std::sqrt(s / double(v.size() - 1));
  }
};

enum class Task { Right, Top, Front, PickPlace };
const char* name(Task t) {
  switch (t) {
    case Task::Right:
      return "right";
    case Task::Top:
      return "top";
    case Task::Front:
      return "front";
    case Task::PickPlace:
      return "pick and place";
  }
  return "?";
}
Approach approach_of(Task t) {
  return t == Task::Right ? Approach::Right : t == Task::Front ? Approach::Front : Approach::Top;
}

enum class Condition { Click, List, Joystick, JoystickOriented };
const char* name(Condition c) {
  switch (c) {
    case Condition::Click:
      return "interface, 2D click";
    case Condition::List:
      return "interface, 1D list";
    case Condition::Joystick:
      return "joystick user";
    case Condition::JoystickOriented:
      return "joystick user, cursor's orientation";
  }
  return "?";
}

// One run of a task in one condition.
struct Outcome {
  bool ok{false};
  std::size_t inputs{0}, switches{0};
  double robot_s{0.0}, task_s{0.0};
  //! Why it failed (the table's words), and the interface's state and status then.
  std::string why, detail;
  // Where the hand's point p (the grasp point, e's axes) was at each target the interface
  // reached, in order; "finger" marks a finger action between them.
  std::vector<std::optional<vpHomogeneousMatrix>> targets;
  // The approach's own pose at each reached target (for the cursor's orientation).
  std::vector<std::optional<vpHomogeneousMatrix>> approach_poses;
  // The interface arm's joints at each target (seeds for the inverse kinematics).
  std::vector<vpColVector> joints;
  // The largest distance of the hand's grasp point from the committed approach's point at a
  // pre-grasp [m]; the largest rotation of the hand there from its home orientation, and
  // the largest angle of its approach axis z_e from home's [rad].
  double hand_error_m{0.0};
  double hand_turn_rad{0.0};
  double hand_tilt_rad{0.0};
};

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// A scripted user of the real interface, counting what it gives and what the arm does.
class InterfaceSession {
 public:
  InterfaceSession(Condition c, unsigned seed, const UserTimes& times)
      : world_(params(c), seed), times_(times) {
    start_ = world_.loop.time();
    home_R_ = world_.arm.wMe().getRotationMatrix();
  }

  examples::DisplayWorld& world() { return world_; }
  display::DisplayInterface& ui() { return *world_.ui; }

  // One cycle of the interface; the arm's time counted when the state moves it.
  void step(std::optional<InputEvent> e = std::nullopt) {
    const std::string before = ui().state();
    const double t = world_.loop.time();
    if (e) {
      e->time = t;
      ui().post(*e);
    }
    ui().step(world_.loop);
    if (ends_with(before, "/move") || ends_with(before, "/finish"))
      out_.robot_s += world_.loop.time() - t;
  }
  void wait(double seconds) {
    const double end = world_.loop.time() + seconds - 1e-9;
    while (world_.loop.time() < end) step();
  }
  // Steps until the state satisfies `done` (true), or `max_s` of the clock passed.
  bool run_until(const std::function<bool(const std::string&)>& done, double max_s = 120.0) {
    const double end = world_.loop.time() + max_s;
    while (!done(ui().state())) {
      if (world_.loop.time() > end) return false;
      step();
    }
    return true;
  }
  bool run_until_state(const std::string& state, double max_s = 120.0) {
    return run_until([&](const std::string& s) { return s == state; }, max_s);
  }

  void click(const vpImagePoint& p) {
    wait(times_.click_s);
    step(InputEvent::hover(0, p.get_u(), p.get_v()));
    step(InputEvent::click(0, p.get_u(), p.get_v()));
    ++out_.inputs;
  }
  void click_label() {
    click(vpImagePoint(12.0, world_.frame.cloud.width - 40.0));
    ++out_.switches;
  }
  void confirm() {
    wait(times_.confirm_s);
    step(InputEvent::confirm(0));
    ++out_.inputs;
  }
  void push() {
    wait(times_.push_reaction_s);
    const double end = world_.loop.time() + times_.push_hold_s - 1e-9;
    while (world_.loop.time() < end) step(InputEvent::joystick(0, times_.push_magnitude));
    step(InputEvent::joystick(0, 0.0));
    ++out_.inputs;
  }
  // Pushes until `highlighted` (at most `max` pushes).
  bool push_until(const std::function<bool()>& highlighted, int max = 20) {
    for (int k = 0; k < max && !highlighted(); ++k) push();
    return highlighted();
  }

  // The hand's point p and the committed approach's pose, at a target the hand reached.
  void record_target() {
    vpHomogeneousMatrix eMp;
    eMp.insert(world_.scene.grasp_point_e);
    out_.targets.push_back(world_.arm.wMe() * eMp);
    out_.joints.push_back(world_.arm.q());
    if (ends_with(ui().state(), "/reached")) {
      const display::ApproachPoint& a = ui().cursor().at(*ui().committed_approach());
      out_.approach_poses.push_back(a.wMe);
      out_.hand_error_m = std::max(out_.hand_error_m, (world_.hand_w() - a.p_w).frobeniusNorm());
      const vpRotationMatrix R = world_.arm.wMe().getRotationMatrix();
      const vpThetaUVector turn(R * home_R_.inverse());
      out_.hand_turn_rad = std::max(out_.hand_turn_rad, turn.getTheta());
      const double c = vpColVector::dotProd(R.getCol(2), home_R_.getCol(2));
      out_.hand_tilt_rad = std::max(out_.hand_tilt_rad, std::acos(std::clamp(c, -1.0, 1.0)));
    } else {
      out_.approach_poses.push_back(std::nullopt);
    }
  }
  void record_finger(double finger_s) {
    // One input after a reaction, the fingers' time; the arm is still meanwhile, so the
    // clock is advanced by stepping the interface.
    wait(times_.push_reaction_s);
    const double t = world_.loop.time();
    wait(finger_s);
    out_.robot_s += world_.loop.time() - t;
    ++out_.inputs;
    out_.targets.push_back(std::nullopt);
    out_.approach_poses.push_back(std::nullopt);
    out_.joints.push_back(world_.arm.q());
  }

  Outcome finish(bool ok, const std::string& why = {}) {
    out_.ok = ok;
    out_.why = ok ? "" : why;
    out_.detail = ok ? "" : ui().state() + ": " + ui().status_text();
    out_.task_s = world_.loop.time() - start_;
    return out_;
  }

 private:
  static display::DisplayParams params(Condition c) {
    display::DisplayParams p;
    if (c == Condition::Click) {
      // The 2D click user's own mode first: the cycle as it is, from 2D click on.
      std::vector<display::Mode> cycle = p.cycle;
      const auto it = std::find(cycle.begin(), cycle.end(), display::Mode::Click);
      std::rotate(cycle.begin(), it, cycle.end());
      p.cycle = cycle;
    }
    return p;
  }

  examples::DisplayWorld world_;
  UserTimes times_;
  Outcome out_;
  double start_{0.0};
  vpRotationMatrix home_R_;
};

// The tabletop of a trial: the object (all three orientation approaches reachable) and the
// container to place it at.
struct Trial {
  unsigned seed{1};
  std::size_t object{0};
  std::uint16_t container{0};
  vpTranslationVector container_top_w;
};

std::optional<std::size_t> approach_index(const display::DisplayInterface& ui, Approach a) {
  for (std::size_t i = 0; i < ui.cursor().size(); ++i)
    if (ui.cursor()[i].approach == a) return i;
  return std::nullopt;
}

std::optional<Trial> make_trial(unsigned seed, const UserTimes& times) {
  InterfaceSession s(Condition::Click, seed, times);
  examples::DisplayWorld& w = s.world();
  if (!w.frame.plane || w.frame.objects.empty() || w.scene.container_ids.empty())
    return std::nullopt;
  Rng rng(derive_seed(seed, 14));
  std::vector<std::size_t> order(w.frame.objects.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), rng);
  for (std::size_t i : order) {
    // Not a container: the objects to pick stand apart from the containers' tops.
    const vpTranslationVector c_w = w.frame.wMk * w.frame.objects[i].centroid;
    bool container = false;
    for (std::uint16_t id : w.scene.container_ids) {
      vpTranslationVector d = w.scene.top_w(id) - c_w;
      d[2] = 0.0;
      container = container || d.frobeniusNorm() < 0.05;
    }
    if (container) continue;
    s.step(InputEvent::click(0, w.object_pixel(i).get_u(), w.object_pixel(i).get_v()));
    s.run_until([](const std::string& st) { return st != "click/snap"; }, 1.0);
    bool good = s.ui().state() == "click/cursor" && s.ui().selected_object() == i;
    for (Approach a : {Approach::Right, Approach::Top, Approach::Front}) {
      const auto k = approach_index(s.ui(), a);
      good = good && k && s.ui().reachability().at(*k) == display::Reach::Reachable;
    }
    s.step(InputEvent::cancel(0));
    if (!good) continue;
    Trial t;
    t.seed = seed;
    t.object = i;
    t.container = w.scene.container_ids[rng.below(std::uint32_t(w.scene.container_ids.size()))];
    t.container_top_w = w.scene.top_w(t.container);
    return t;
  }
  return std::nullopt;
}

// The object of frame `w` nearest to the container's top (the 1D list's item for it).
std::optional<std::size_t> container_object(const examples::DisplayWorld& w, const Trial& t) {
  std::optional<std::size_t> best;
  double d_best = 0.06;
  for (std::size_t i = 0; i < w.frame.objects.size(); ++i) {
    vpTranslationVector d = w.frame.wMk * w.frame.objects[i].top_centroid - t.container_top_w;
    if (d.frobeniusNorm() < d_best) d_best = d.frobeniusNorm(), best = i;
  }
  return best;
}

// Selects `object` and commits `approach` in the session's mode; true once the hand is at
// the pre-grasp.
bool select_and_reach(InterfaceSession& s, Condition c, std::size_t object, Approach approach,
                      std::string& why) {
  display::DisplayInterface& ui = s.ui();
  const std::string p = c == Condition::Click ? "click/" : "list/";
  if (c == Condition::Click) {
    s.click(s.world().object_pixel(object));
    if (!s.run_until([](const std::string& st) { return st != "click/snap"; }, 1.0) ||
        ui.state() != "click/cursor" || ui.selected_object() != object) {
      why = "the click did not select the object";
      return false;
    }
    const auto k = approach_index(ui, approach);
    if (!k) {
      why = "no such approach";
      return false;
    }
    s.click(s.world().pixel_w(ui.cursor()[*k].p_w));
  } else {
    if (!s.push_until([&] { return ui.highlighted_object() == object; })) {
      why = "the pushes did not reach the object";
      return false;
    }
    if (!s.run_until_state("list/cursor", 10.0)) {
      why = "the dwell did not select";
      return false;
    }
    const auto k = approach_index(ui, approach);
    if (!k) {
      why = "no such approach";
      return false;
    }
    if (!s.push_until([&] { return ui.highlighted_approach() == k; })) {
      why = "the pushes did not reach the approach";
      return false;
    }
  }
  if (!s.run_until(
          [&](const std::string& st) { return st == p + "reached" || ends_with(st, "/idle"); })) {
    why = "the reach did not end";
    return false;
  }
  if (ui.state() != p + "reached") {
    why = "the reach failed";
    return false;
  }
  s.record_target();
  return true;
}

Outcome run_interface(Task task, Condition c, const Trial& t, const UserTimes& times,
                      double finger_s) {
  InterfaceSession s(c, t.seed, times);
  display::DisplayInterface& ui = s.ui();
  std::string why;
  if (!select_and_reach(s, c, t.object, approach_of(task), why)) return s.finish(false, why);
  if (task != Task::PickPlace) return s.finish(true);

  // The grasp: the finish stage, then the fingers.
  const std::string p = c == Condition::Click ? "click/" : "list/";
  if (c == Condition::Click)
    s.confirm();
  else
    s.push();
  if (!s.run_until_state(p + "idle") || ui.status() != display::DisplayStatus::Finished)
    return s.finish(false, "the grasp did not finish");
  s.record_target();
  s.record_finger(finger_s);

  // The place.
  if (c == Condition::Click) {
    s.click_label();
    s.click_label();
    if (ui.mode() != display::Mode::GeneralPlace) return s.finish(false, "not in General Place");
    vpImagePoint at = s.world().pixel_w(t.container_top_w);
    s.click(at);
    if (!s.run_until([](const std::string& st) { return st != "place/lift"; }, 1.0) ||
        ui.state() != "place/cursor")
      return s.finish(false, "the place click was refused");
    const auto k = approach_index(ui, Approach::Top);
    if (!k || ui.reachability().at(*k) != display::Reach::Reachable)
      return s.finish(false, "the place's top approach is not reachable");
    s.click(s.world().pixel_w(ui.cursor()[*k].p_w));
    // The step-through trajectory: a confirm at each pause.
    for (int guard = 0; guard < 100; ++guard) {
      if (!s.run_until([](const std::string& st) {
            return st == "place/paused" || st == "place/reached" || ends_with(st, "/idle") ||
                   st == "place/cursor";
          }))
        return s.finish(false, "the place trajectory did not end");
      if (ui.state() != "place/paused") break;
      s.confirm();
    }
    if (ui.state() != "place/reached") return s.finish(false, "the place was not reached");
    s.record_target();
    s.confirm();
    if (!s.run_until_state("place/idle") || ui.status() != display::DisplayStatus::Finished)
      return s.finish(false, "the place did not finish");
  } else {
    const std::optional<std::size_t> box = container_object(s.world(), t);
    if (!box) return s.finish(false, "the container is not in the list");
    if (!select_and_reach(s, c, *box, Approach::Top, why)) return s.finish(false, why);
    s.push();
    if (!s.run_until_state("list/idle") || ui.status() != display::DisplayStatus::Finished)
      return s.finish(false, "the place did not finish");
  }
  s.record_target();
  s.record_finger(finger_s);
  return s.finish(true);
}

// The hand's orientation R turned by the smallest rotation that takes its approach axis z
// onto the approach's own (z of wMe): the approach's direction, the hand's roll about it
// kept as near as it was.
vpRotationMatrix aligned(const vpRotationMatrix& R, const vpHomogeneousMatrix& wMe) {
  const vpColVector z = R.getCol(2), d = wMe.getRotationMatrix().getCol(2);
  const vpColVector axis = vpColVector::crossProd(z, d);
  const double s = axis.frobeniusNorm(), c = vpColVector::dotProd(z, d);
  if (s < 1e-9) return R;  // already along it (antiparallel cannot come from these stages)
  const double angle = std::atan2(s, c);
  const vpThetaUVector tu(angle * axis[0] / s, angle * axis[1] / s, angle * axis[2] / s);
  return vpRotationMatrix(tu) * R;
}

// The joystick user from the same home to the interface's targets (or to the approaches'
// own poses).
Outcome run_joystick(const Outcome& interface, bool oriented, unsigned seed,
                     const examples::JoystickUserParams& jp) {
  Outcome out;
  const robots::PointingScene scene = examples::DisplayWorld::make_scene(seed);
  const vs::ServoParams sp = examples::pointing_servo_params(*scene.arm);
  robots::SimulatedArm arm(scene.arm, vpHomogeneousMatrix(), sp.dt);
  arm.setPosition(vpRobot::JOINT_STATE, scene.q_home);
  examples::JoystickUser user(arm, scene.grasp_point_e, jp);
  bool ok = true;
  for (std::size_t i = 0; i < interface.targets.size() && ok; ++i) {
    if (!interface.targets[i]) {
      user.finger_action();
      continue;
    }
    vpHomogeneousMatrix target = *interface.targets[i];
    if (oriented) {
      if (!interface.approach_poses[i]) {
        out.why = "no approach pose";
        return out;
      }
      target.insert(aligned(target.getRotationMatrix(), *interface.approach_poses[i]));
      vpHomogeneousMatrix eMp;
      eMp.insert(scene.grasp_point_e);
      const vpHomogeneousMatrix wMe = target * eMp.inverse();
      if (!robots::solve_ik(*scene.arm, wMe, scene.q_home) &&
          !robots::solve_ik(*scene.arm, wMe, interface.joints[i])) {
        out.why = "the approach's orientation is out of the arm's reach";
        return out;
      }
    }
    const examples::JoystickRun r = user.drive_to(target);
    ok = r.reached;
    if (!ok) out.why = r.status;
  }
  const examples::JoystickRun& total = user.total();
  out.ok = ok;
  out.inputs = total.inputs;
  out.switches = total.mode_switches;
  out.robot_s = total.robot_time_s;
  out.task_s = total.task_time_s();
  return out;
}

struct Cell {
  Stats inputs, switches, robot, task, hand_error, hand_turn, hand_tilt;
  int ok{0}, runs{0};
  std::map<std::string, int> failures;
  void add(const Outcome& o) {
    ++runs;
    if (!o.ok) {
      ++failures[o.why];
      return;
    }
    ++ok;
    inputs.add(double(o.inputs));
    switches.add(double(o.switches));
    robot.add(o.robot_s);
    task.add(o.task_s);
    hand_error.add(o.hand_error_m);
    hand_turn.add(o.hand_turn_rad);
    hand_tilt.add(o.hand_tilt_rad);
  }
};

std::string pm(const Stats& s, int decimals) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f ± %.*f", decimals, s.mean(), decimals, s.sd());
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "The display interface's inputs per task beside a simulated joystick user's "
      "(thesis §5.3.3.1)",
      kProgram};
  examples::show_defaults(app);
  int trials = 10, first_seed = 1;
  std::string out_file;
  bool verbose = false;
  app.add_option("--trials", trials, "random tabletops (seeded)")->check(CLI::PositiveNumber);
  app.add_option("--first-seed", first_seed, "the first tabletop's seed")
      ->check(CLI::PositiveNumber);
  app.add_option("--out", out_file, "write the table to this Markdown file");
  app.add_flag("--verbose", verbose, "print each run");
  if (const auto code = examples::parse_command_line(app, argc, argv)) return *code;

  try {
    const UserTimes times;
    examples::JoystickUserParams jp;
    const std::vector<Task> tasks = {Task::Right, Task::Top, Task::Front, Task::PickPlace};
    std::map<Task, std::map<Condition, Cell>> cells;
    int tables = 0;
    report::Progress progress(kProgram, std::size_t(trials));
    for (int k = 0; k < trials; ++k) {
      const unsigned seed = unsigned(first_seed + k);
      const std::optional<Trial> trial = make_trial(seed, times);
      if (!trial) {
        progress.advance("seed " + std::to_string(seed) + ": no object with all approaches");
        continue;
      }
      ++tables;
      const auto say = [](unsigned sd, Task task, Condition c, const Outcome& o) {
        const std::string why =
            o.why.empty() ? "" : ": " + o.why + (o.detail.empty() ? "" : " (" + o.detail + ")");
        std::fprintf(stderr,
                     "seed %u %s %s: %s, %zu inputs, %zu switches, %.1f s robot, %.1f s task%s\n",
                     sd, name(task), name(c), o.ok ? "ok" : "FAILED", o.inputs, o.switches,
                     o.robot_s, o.task_s, why.c_str());
      };
      for (Task task : tasks) {
        std::optional<Outcome> reference;
        for (Condition c : {Condition::Click, Condition::List}) {
          const Outcome o = run_interface(task, c, *trial, times, jp.finger_time_s);
          cells[task][c].add(o);
          if (o.ok && !reference) reference = o;
          if (verbose) say(seed, task, c, o);
        }
        for (Condition c : {Condition::Joystick, Condition::JoystickOriented}) {
          if (c == Condition::JoystickOriented && task == Task::PickPlace) continue;
          Outcome o;
          if (reference)
            o = run_joystick(*reference, c == Condition::JoystickOriented, seed, jp);
          else
            o.why = "no interface run to follow";
          cells[task][c].add(o);
          if (verbose) say(seed, task, c, o);
        }
      }
      progress.advance("seed " + std::to_string(seed));
    }
    progress.finish();

    std::ostringstream md;
    md << "Produced by `" << kProgram << " --trials " << trials
       << (first_seed != 1 ? " --first-seed " + std::to_string(first_seed) : "") << "`: " << tables
       << " of " << trials
       << " tabletops had an object whose right, top and front approaches are all reachable. "
          "Mean ± sd over the successful runs; time saved is 1 − T / T_joystick on the mean "
          "times (the thesis's \"faster by\"), against the joystick user to the interface's "
          "poses.\n\n"
       << "| task | condition | success | inputs | mode switches | robot time [s] | task time "
          "[s] | time saved vs joystick, task (robot) time |\n"
       << "|---|---|---|---|---|---|---|---|\n";
    bool every = true;
    std::ostringstream summary;
    for (Task task : tasks) {
      const Cell& joy = cells[task][Condition::Joystick];
      for (Condition c :
           {Condition::Click, Condition::List, Condition::Joystick, Condition::JoystickOriented}) {
        if (c == Condition::JoystickOriented && task == Task::PickPlace) continue;
        const Cell& cell = cells[task][c];
        if (c != Condition::JoystickOriented) every = every && cell.ok > 0;
        std::string saved = "";
        if ((c == Condition::Click || c == Condition::List) && cell.ok > 0 && joy.ok > 0) {
          char b[64];
          std::snprintf(b, sizeof b, "%.0f %% (%.0f %%)",
                        100.0 * (1.0 - cell.task.mean() / joy.task.mean()),
                        100.0 * (1.0 - cell.robot.mean() / joy.robot.mean()));
          saved = b;
          summary << name(task) << " " << (c == Condition::Click ? "click" : "list") << " " << b
                  << "; ";
        }
        std::string failures;
        for (const auto& [why, n] : cell.failures)
          failures += (failures.empty() ? "; " : ", ") + why + ": " + std::to_string(n);
        const bool any = cell.ok > 0;
        md << "| " << name(task) << " | " << name(c) << " | " << cell.ok << "/" << cell.runs
           << failures << " | " << (any ? pm(cell.inputs, 1) : "-") << " | "
           << (any ? pm(cell.switches, 1) : "-") << " | " << (any ? pm(cell.robot, 1) : "-")
           << " | " << (any ? pm(cell.task, 1) : "-") << " | " << saved << " |\n";
      }
    }

    {
      // The interface's hand at its pre-grasps: the joystick user's targets.
      Stats err, turn, tilt;
      for (Task task : tasks)
        for (Condition c : {Condition::Click, Condition::List})
          for (std::size_t i = 0; i < cells[task][c].hand_error.v.size(); ++i) {
            err.add(cells[task][c].hand_error.v[i]);
            turn.add(cells[task][c].hand_turn.v[i]);
            tilt.add(cells[task][c].hand_tilt.v[i]);
          }
      char b[600];
      std::snprintf(b, sizeof b,
                    "\nThe interface's hand at its pre-grasps (the joystick user's targets): "
                    "its grasp point %.1f ± %.1f mm from the approach's point; the hand turned "
                    "%.0f ± %.0f deg from its home orientation, its approach axis %.1f ± %.1f "
                    "deg from vertical (the stages hold the axis vertical and leave the turn "
                    "about it free: the joystick user matches that turn with the wrist).\n",
                    1000 * err.mean(), 1000 * err.sd(), turn.mean() * 180 / M_PI,
                    turn.sd() * 180 / M_PI, tilt.mean() * 180 / M_PI, tilt.sd() * 180 / M_PI);
      md << b;
    }

    // The anchor: the thesis's ratios (Fig. 5.10) and mean times saved (the midpoints of
    // Table 5.1's 95 % intervals, thesis-interfaces.md §4.8.2, inferred) give people's mean
    // times, T_joystick = saved / ratio and T_interface = T_joystick - saved (the mean of the
    // paired differences over the ratio of the means: a rough reading).
    struct Anchor {
      Task task;
      double ratio, pilot, saved_s;
    };
    const std::vector<Anchor> anchors = {{Task::Right, 0.63, 0.73, 0.5 * (1.06 + 19.37)},
                                         {Task::Top, 0.75, 0.89, 0.5 * (8.74 + 34.05)},
                                         {Task::Front, 0.70, 0.81, 0.5 * (9.09 + 27.66)}};
    md << "\nBeside the thesis (§5.3.3.1, control group of 8; Fig. 5.10's ratios, Table 5.1's "
          "interval midpoints as the mean time saved). \"Joystick time for the thesis's "
          "ratio\": what the joystick user would need for the thesis's ratio to hold against "
          "the model's 2D click interface; \"extra per action\": that time's excess over the "
          "model's, per joystick input or mode switch.\n\n"
       << "| task | thesis: time saved, control (pilot) | thesis: people's joystick / "
          "interface time [s] (inferred) | model: joystick / 2D click time [s] | model: "
          "time saved | joystick time for the thesis's ratio [s] | extra per action [s] |\n"
       << "|---|---|---|---|---|---|---|\n";
    for (const Anchor& a : anchors) {
      const Cell& joy = cells[a.task][Condition::Joystick];
      const Cell& click = cells[a.task][Condition::Click];
      const double people_joy = a.saved_s / a.ratio;
      char row[512];
      if (joy.ok > 0 && click.ok > 0) {
        const double needed = click.task.mean() / (1.0 - a.ratio);
        const double actions = joy.inputs.mean() + joy.switches.mean();
        std::snprintf(row, sizeof row,
                      "| %s | %.0f %% (%.0f %%) | %.1f / %.1f | %.1f / %.1f | %.0f %% | %.1f | "
                      "%.1f |\n",
                      name(a.task), 100 * a.ratio, 100 * a.pilot, people_joy,
                      people_joy - a.saved_s, joy.task.mean(), click.task.mean(),
                      100.0 * (1.0 - click.task.mean() / joy.task.mean()), needed,
                      (needed - joy.task.mean()) / std::max(1.0, actions));
      } else {
        std::snprintf(row, sizeof row, "| %s | %.0f %% (%.0f %%) | %.1f / %.1f | - | - | - | - |\n",
                      name(a.task), 100 * a.ratio, 100 * a.pilot, people_joy,
                      people_joy - a.saved_s);
      }
      md << row;
    }
    std::printf("%s: %d tabletops; time saved, task (robot) time: %s\n", kProgram, tables,
                summary.str().c_str());
    std::printf("\n%s", md.str().c_str());
    if (!out_file.empty()) {
      std::ofstream f(out_file);
      f << md.str();
      if (!f) throw Error("cannot write '" + out_file + "'");
    }
    return every ? examples::kExitSuccess : examples::kExitFailure;
  } catch (const Error& e) {
    examples::print_error_line(kProgram, e.what());
    return examples::kExitFailure;
  }
}
