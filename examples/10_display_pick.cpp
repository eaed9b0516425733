// 10_display_pick — pick and place through the display-based selection interface (thesis
// ch. 5, §5.2.1 to §5.2.2.3) on a random tabletop.
//
// The scene camera is the RGB-D sensor of robots::PointingScene; its cloud (in the sensor
// frame k, of pose wMk in the arm's base frame w, z_w up) is segmented into objects on the
// table. The interface (interfaces::display::DisplayInterface) shows them in green rings;
// around a selection it shows the grasp cursor's ring and its right, left, top and front
// approaches, and, under the pointer, whether the WAM reaches an approach (its inverse
// kinematics within the joint limits: a green or red dot). A simulated user watches the
// screen and acts half a second after what they wait for appears:
//   1. 1D list: a spasm of short jerks does nothing; deliberate pushes highlight the second
//      object from the left (objects to pick: the containers are skipped) and a 2 s dwell
//      selects it; three pushes highlight its
//      right, left, then top approach and a dwell commits it; the arm reaches the approach
//      by Broyden UVS (the pointing interface's hand-vertical stages in the stereo
//      eye-to-hand rig); a push runs the grasp and the hand closes;
//   2. three mode cycles to General Place, a click on a free spot of the table, a click on
//      the top approach; the trajectory is stepped through, one confirm per step; at the
//      approach a confirm lowers the object and the hand opens;
//   3. three cycles to 2D click: a click on the rightmost object to pick snaps to its centroid,
//      then its top approach, the grasp, and a place as in 2.
// Ground truth is printed: the object the hand closed on against the scene solid under
// the selected object, and where a placed object landed against the clicked point.
//
// Usage: 10_display_pick [--seed N] [--events FILE] [--write-events FILE] [--report DIR]
//   --events FILE        run these events instead of the simulated user
//   --write-events FILE  write the events the user gave (replaying them gives the same run)
// The report folder (report_10_display_pick by default: report.md, the interface's frames
// as the user saw them at each selection, commit, approach, grasp and place, the stages
// and the trace) is checked before the run.
// Exit status: 0 when every commit was reached within 1 cm, every pick closed on the
// selected object and every place landed within 3 cm of the clicked point (and the
// simulated user made both picks and places), 1 otherwise or on a bad event file or report
// folder.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <vistask/core/error.hpp>
#include <vistask/interfaces/display/event_script.hpp>
#include <vistask/interfaces/display/view_image.hpp>
#include <vistask/interfaces/pointing/selection.hpp>
#include <vistask/report/stage_log.hpp>

#include "common/cli.hpp"
#include "common/display_world.hpp"
#include "common/report_folder.hpp"

using namespace vistask;
using namespace vistask::interfaces::display;

namespace {

constexpr const char* kProgram = "10_display_pick";

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// The top centre of a scene solid where it is now (objects move when placed).
vpTranslationVector top_now(const examples::DisplayWorld& w, std::uint16_t id) {
  const vpTranslationVector moved = w.solids.find(id)->wMo.getTranslationVector() -
                                    w.scene.scene.find(id)->wMo.getTranslationVector();
  return w.scene.top_w(id) + moved;
}

// The scene solid among `ids` whose top centre is nearest to top_w, and how far.
std::pair<std::uint16_t, double> nearest_solid(const examples::DisplayWorld& w,
                                               const std::vector<std::uint16_t>& ids,
                                               const vpTranslationVector& top_w) {
  std::pair<std::uint16_t, double> best{0, std::numeric_limits<double>::infinity()};
  for (std::uint16_t id : ids) {
    const double d = (top_now(w, id) - top_w).frobeniusNorm();
    if (d < best.second) best = {id, d};
  }
  return best;
}

// Whether the rig sees every hand marker with the hand's grasp point at p_w (the stages
// servo on them; a place the rig cannot see the hand at is one the user would not pick).
bool rig_sees_hand_at(const examples::DisplayWorld& w, const vpTranslationVector& p_w) {
  const tasks::Views v = w.scene.rig.project(w.hand_pose(p_w), w.scene.hand_markers);
  for (std::size_t c = 0; c < v.camera_count(); ++c)
    if (v[c].size() != w.scene.hand_markers.size()) return false;
  return true;
}

// A free spot of the table for a place: the point of a grid over the table, in the sensor's
// view, reached by the arm and seen by the rig on the way down, farthest from every solid's
// axis (up to 0.15 m: beyond that, the nearest to the table's middle).
vpTranslationVector free_spot(const examples::DisplayWorld& w) {
  std::vector<std::uint16_t> ids = w.scene.object_ids;
  ids.insert(ids.end(), w.scene.container_ids.begin(), w.scene.container_ids.end());
  const double width = w.frame.cloud.width, height = w.frame.cloud.height;
  vpTranslationVector best;
  double best_d = -1.0;
  for (double x = 0.2; x <= 0.8; x += 0.02)
    for (double y = -0.4; y <= 0.4; y += 0.02) {
      const vpTranslationVector p(x, y, w.scene.table_z);
      const vpImagePoint px = w.pixel_w(p);
      if (px.get_u() < 20 || px.get_u() > width - 20 || px.get_v() < 40 || px.get_v() > height - 40)
        continue;
      ApproachPoint above;
      above.p_w = p + vpTranslationVector(0, 0, 0.25);
      if (w.reachable(above) != Reach::Reachable) continue;
      if (!rig_sees_hand_at(w, p + vpTranslationVector(0, 0, 0.10)) ||
          !rig_sees_hand_at(w, above.p_w))
        continue;
      double d = std::numeric_limits<double>::infinity();
      for (std::uint16_t id : ids) {
        const vpTranslationVector t = top_now(w, id);
        d = std::min(d, std::hypot(t[0] - x, t[1] - y));
      }
      // Objects moved since the scene was made: the detected ones, where they are now.
      for (const perception::TabletopObject& o : w.frame.objects) {
        const vpTranslationVector c = w.frame.wMk * o.centroid;
        d = std::min(d, std::hypot(c[0] - x, c[1] - y));
      }
      // Clear by 0.15 m is clear enough: then the nearer to the table's middle, the better.
      d = std::min(d, 0.15) - 1e-3 * std::hypot(x - 0.5, y);
      if (d > best_d) {
        best_d = d;
        best = p;
      }
    }
  if (best_d < 0.0) throw Error("no free spot of the table is in view and in reach");
  return best;
}

// Whether detected object i is an object to pick, not a container (the user sees which is
// which).
bool pickable(const examples::DisplayWorld& w, std::size_t i) {
  std::vector<std::uint16_t> ids = w.scene.object_ids;
  ids.insert(ids.end(), w.scene.container_ids.begin(), w.scene.container_ids.end());
  const vpTranslationVector top_w = w.frame.wMk * w.frame.objects[i].top_centroid;
  const std::uint16_t id = nearest_solid(w, ids, top_w).first;
  return std::find(w.scene.object_ids.begin(), w.scene.object_ids.end(), id) !=
         w.scene.object_ids.end();
}

// The rightmost object to pick on the screen.
std::size_t rightmost_object(const examples::DisplayWorld& w) {
  const std::vector<std::size_t> order = w.ui->list_order();
  for (auto i = order.rbegin(); i != order.rend(); ++i)
    if (pickable(w, *i)) return *i;
  throw Error("no object to pick is in view");
}

// How many pushes highlight the second object to pick from the left (the first when there
// is one).
int pushes_to_second_object(const examples::DisplayWorld& w) {
  const std::vector<std::size_t> order = w.ui->list_order();
  int seen = 0, last = -1;
  for (std::size_t k = 0; k < order.size(); ++k)
    if (pickable(w, order[k])) {
      last = int(k);
      if (++seen == 2) break;
    }
  if (last < 0) throw Error("no object to pick is in view");
  return last + 1;
}

// The simulated user: a list of steps, each waiting for a state (and a condition), then
// giving its events a reaction time later; and a standing rule, a confirm at each pause of a
// stepped trajectory.
struct SimulatedUser {
  struct Step {
    std::string what;
    std::function<bool(const examples::DisplayWorld&)> ready;
    std::function<std::vector<InputEvent>(const examples::DisplayWorld&, double)> act;
  };
  //! Seconds between what the user waits for appearing and their first input: a choice
  //! reaction with a look at the screen, about 0.5 s.
  double reaction{0.5};
  std::vector<Step> steps;
  std::size_t next{0};
  std::vector<InputEvent> pending, given;
  std::string last_state;

  bool done() const { return next == steps.size() && pending.empty(); }
  void cycle(examples::DisplayWorld& w) {
    const double t = w.loop.time();
    const std::string& state = w.ui->state();
    if (state != last_state && ends_with(state, "/paused") && pending.empty())
      pending.push_back(InputEvent::confirm(t + reaction));
    last_state = state;
    if (pending.empty() && next < steps.size() && steps[next].ready(w)) {
      std::printf("  t = %6.2f s  user: %s\n", t, steps[next].what.c_str());
      pending = steps[next].act(w, t + reaction);
      ++next;
    }
    while (!pending.empty() && pending.front().time <= t + 1e-9) {
      w.ui->post(pending.front());
      given.push_back(pending.front());
      pending.erase(pending.begin());
    }
  }
};

void push(std::vector<InputEvent>& ev, double t) {
  ev.push_back(InputEvent::joystick(t, 0.9));
  ev.push_back(InputEvent::joystick(t + 0.5, 0.0));
}

std::function<bool(const examples::DisplayWorld&)> in(std::string state) {
  return [state](const examples::DisplayWorld& w) { return w.ui->state() == state; };
}

// Hover on an approach, then click it (its dot shows green or red under the pointer first).
std::function<std::vector<InputEvent>(const examples::DisplayWorld&, double)> commit_top() {
  return [](const examples::DisplayWorld& w, double t) {
    const vpImagePoint p = w.pixel_w(w.ui->cursor()[w.approach(Approach::Top)].p_w);
    return std::vector<InputEvent>{InputEvent::hover(t, p.get_u() + 3.0, p.get_v()),
                                   InputEvent::click(t + 1.0, p.get_u(), p.get_v())};
  };
}

std::vector<InputEvent> cycles(double t, int n) {
  std::vector<InputEvent> ev;
  for (int k = 0; k < n; ++k) ev.push_back(InputEvent::cycle(t + 0.5 * k));
  return ev;
}

// A place (General Place from `mode_cycles` cycles away): the free spot clicked, its top
// approach, and a confirm at the approach to put the object down.
void add_place(SimulatedUser& u, int mode_cycles, std::vector<vpTranslationVector>& spots,
               const std::function<bool()>& holding) {
  u.steps.push_back(
      {"holding: the mode label to General Place",
       [holding](const examples::DisplayWorld& w) {
         return holding() && ends_with(w.ui->state(), "/idle");
       },
       [mode_cycles](const examples::DisplayWorld&, double t) { return cycles(t, mode_cycles); }});
  u.steps.push_back({"a click on a free spot of the table", in("place/idle"),
                     [&spots](const examples::DisplayWorld& w, double t) {
                       spots.push_back(free_spot(w));
                       const vpImagePoint p = w.pixel_w(spots.back());
                       return std::vector<InputEvent>{InputEvent::click(t, p.get_u(), p.get_v())};
                     }});
  u.steps.push_back({"the top approach of the place", in("place/cursor"), commit_top()});
  u.steps.push_back({"at the approach: confirm, put it down", in("place/reached"),
                     [](const examples::DisplayWorld&, double t) {
                       return std::vector<InputEvent>{InputEvent::confirm(t)};
                     }});
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Pick and place through the display-based selection interface (thesis ch. 5)",
               kProgram};
  examples::show_defaults(app);
  unsigned seed = 2;
  std::string events_file, write_file, report_dir = "report_10_display_pick";
  app.add_option("--seed", seed, "seed of the tabletop");
  app.add_option("--events", events_file, "an event file to run instead of the simulated user");
  app.add_option("--write-events", write_file, "write the events the user gave here");
  app.add_option("--report", report_dir, "folder for the frames, the stages and the trace");
  if (const auto code = examples::parse_command_line(app, argc, argv)) return *code;

  std::optional<report::Report> rep =
      examples::open_report(kProgram, report_dir, "10_display_pick: pick and place by display");
  if (!rep) return examples::kExitFailure;
  try {
    // The grasp: the pointing interface's grasp stage down from the top approach; the place:
    // the grasp point at the General Place target (10 cm above the clicked point), where the
    // hand opens and the object drops onto the table.
    examples::DisplayWorld* world = nullptr;
    DisplayHooks extra;
    extra.finish = [&world](const ApproachPoint&, const SelectionTarget& t) {
      if (t.object_k)
        return world->actions.grasp(
            interfaces::pointing::candidate(*t.object_k, *t.object_index, world->frame.wMk));
      return world->to_point(t.point_w);
    };
    examples::DisplayWorld w({}, seed, extra);
    world = &w;
    const auto log = std::make_shared<report::StageLog>();
    w.loop.add_observer(log);
    if (!w.frame.plane || w.frame.objects.size() < 2) {
      examples::print_error_line(kProgram, "the tabletop has no plane or fewer than 2 objects");
      return examples::kExitFailure;
    }
    std::printf("%s: %zu objects on the table, %s first\n", kProgram, w.frame.objects.size(),
                to_string(w.ui->mode()));

    robots::KinematicGrasp hand;
    std::vector<vpTranslationVector> spots;
    SimulatedUser user;
    std::optional<EventScript> script;
    if (events_file.empty()) {
      const std::function<bool()> holding = [&hand] { return hand.holding(); };
      const std::function<bool()> empty = [&hand] { return !hand.holding(); };
      user.steps.push_back({"a spasm, then pushes to the second object from the left",
                            in("list/idle"), [](const examples::DisplayWorld& dw, double t) {
                              std::vector<InputEvent> ev;
                              for (int k = 0; k < 5; ++k) {
                                ev.push_back(InputEvent::joystick(t + 0.2 * k, 1.0));
                                ev.push_back(InputEvent::joystick(t + 0.1 + 0.2 * k, 0.0));
                              }
                              const int n = pushes_to_second_object(dw);
                              for (int k = 0; k < n; ++k) push(ev, t + 1.5 + k);
                              return ev;
                            }});
      user.steps.push_back({"three pushes: right, left, top", in("list/cursor"),
                            [](const examples::DisplayWorld&, double t) {
                              std::vector<InputEvent> ev;
                              for (int k = 0; k < 3; ++k) push(ev, t + k);
                              return ev;
                            }});
      user.steps.push_back({"at the approach: a push, grasp", in("list/reached"),
                            [](const examples::DisplayWorld&, double t) {
                              std::vector<InputEvent> ev;
                              push(ev, t);
                              return ev;
                            }});
      add_place(user, 3, spots, holding);
      user.steps.push_back({"placed: the mode label to 2D click",
                            [empty](const examples::DisplayWorld& dw) {
                              return empty() && dw.ui->state() == "place/idle";
                            },
                            [](const examples::DisplayWorld&, double t) { return cycles(t, 3); }});
      user.steps.push_back({"a click on the rightmost object (not a container)", in("click/idle"),
                            [](const examples::DisplayWorld& dw, double t) {
                              const vpImagePoint p = dw.object_pixel(rightmost_object(dw));
                              return std::vector<InputEvent>{
                                  InputEvent::click(t, p.get_u(), p.get_v())};
                            }});
      user.steps.push_back({"its top approach", in("click/cursor"), commit_top()});
      user.steps.push_back({"at the approach: confirm, grasp", in("click/reached"),
                            [](const examples::DisplayWorld&, double t) {
                              return std::vector<InputEvent>{InputEvent::confirm(t)};
                            }});
      add_place(user, 2, spots, holding);
    } else {
      script.emplace(read_event_file(events_file));
    }

    // The report's frames: the scene view with the overlays as the user saw them.
    int frames = 0;
    const auto frame = [&](const std::string& what) {
      char name[64], caption[200];
      std::snprintf(name, sizeof name, "frames/%02d_%s.png", frames++,
                    w.ui->state().substr(w.ui->state().find('/') + 1).c_str());
      std::snprintf(caption, sizeof caption, "t = %.2f s, %s: %s", w.loop.time(),
                    w.ui->state().c_str(), what.c_str());
      rep->image(name, render_view(w.image, w.ui->view()), caption);
    };
    int picked = 0, right_picks = 0, placed = 0, good_places = 0, reached = 0, good_reaches = 0;
    std::optional<SelectionTarget> finishing;
    std::string last_state, last_status;
    double end = 600.0;
    if (script) end = script->end_time() + 60.0;
    while (w.loop.time() < end) {
      if (script)
        script->post_due(*w.ui, w.loop.time());
      else
        user.cycle(w);
      w.ui->step(w.loop);
      if (hand.holding()) hand.follow(w.solids, w.arm.wMe());
      const std::string state = w.ui->state();
      if (state == last_state) continue;
      const std::string from = last_state;
      last_state = state;
      const double t = w.loop.time();
      if (ends_with(state, "/cursor") || ends_with(state, "/cursor_browse"))
        frame("the grasp cursor around the selection");
      if (ends_with(state, "/move") && !ends_with(from, "/paused") && !ends_with(from, "/advance"))
        frame("committed: the reachability dot on the approach, the trajectory");
      if (ends_with(state, "/reached")) {
        frame("at the approach");
        ++reached;
        const ApproachPoint& a = w.ui->cursor().at(*w.ui->committed_approach());
        const double err = (w.hand_w() - a.p_w).frobeniusNorm();
        good_reaches += err < 0.01 ? 1 : 0;
        std::printf("  t = %6.2f s  %-13s at the %s approach: the hand %.1f mm from it\n", t,
                    to_string(w.ui->mode()), to_string(a.approach), 1000.0 * err);
      }
      if (ends_with(state, "/finish")) finishing = w.ui->target();
      if (ends_with(from, "/finish") && ends_with(state, "/idle") &&
          w.ui->status() == DisplayStatus::Finished && finishing) {
        if (finishing->object_k) {
          const vpTranslationVector top_w = w.frame.wMk * finishing->object_k->top_centroid;
          const std::uint16_t expected = nearest_solid(w, w.scene.object_ids, top_w).first;
          ++picked;
          if (hand.close(w.scene, w.solids, w.arm.wMe(), w.scene.object_ids)) {
            right_picks += hand.held() == expected ? 1 : 0;
            if (hand.held() == expected)
              std::printf("  t = %6.2f s  grasped scene solid %u, the selected object\n", t,
                          unsigned(hand.held()));
            else
              std::printf("  t = %6.2f s  grasped scene solid %u, not the selected object (%u)\n",
                          t, unsigned(hand.held()), unsigned(expected));
          } else {
            std::printf("  t = %6.2f s  the hand closed on nothing\n", t);
          }
        } else if (hand.holding()) {
          const std::uint16_t id = hand.held();
          std::vector<std::uint16_t> supports = w.scene.object_ids;
          supports.insert(supports.end(), w.scene.container_ids.begin(),
                          w.scene.container_ids.end());
          supports.erase(std::remove(supports.begin(), supports.end(), id), supports.end());
          hand.open(w.solids, w.scene, supports);
          const vpTranslationVector at = w.solids.find(id)->wMo.getTranslationVector();
          const vpTranslationVector clicked = w.frame.wMk * w.ui->last_click()->p_k;
          const double d = std::hypot(at[0] - clicked[0], at[1] - clicked[1]);
          ++placed;
          good_places += d < 0.03 ? 1 : 0;
          std::printf("  t = %6.2f s  placed scene solid %u %.1f cm from the clicked point\n", t,
                      unsigned(id), 100.0 * d);
        }
        finishing.reset();
        w.refresh();
        frame(hand.holding() ? "grasped: the hand holds the object" : "placed");
      } else if (!w.ui->status_text().empty() && w.ui->status_text() != last_status &&
                 w.ui->status() != DisplayStatus::Reached) {
        std::printf("  t = %6.2f s  %-13s %s (%s)\n", t, to_string(w.ui->mode()),
                    w.ui->status_text().c_str(), state.c_str());
      }
      last_status = w.ui->status_text();
      if (!script && user.done() && placed == 2) break;
    }

    if (!write_file.empty()) {
      std::ofstream out(write_file);
      out << "# " << kProgram << " --seed " << seed << ": time [s], event, arguments\n";
      for (const InputEvent& e : script ? script->events() : user.given)
        out << format_event(e) << "\n";
      if (!out) throw Error("cannot write '" + write_file + "'");
    }
    const bool ok = reached > 0 && good_reaches == reached && right_picks == picked &&
                    good_places == placed &&
                    (script ? script->finished() : picked == 2 && placed == 2);
    char line[240];
    std::snprintf(line, sizeof line,
                  "%d of %d commits reached within 1 cm, %d of %d picks the selected object, "
                  "%d of %d places within 3 cm, in %.1f s, trigger steps %zu",
                  good_reaches, reached, right_picks, picked, good_places, placed, w.loop.time(),
                  w.ui->trigger().steps());
    std::printf("%s: %s, %s\n", kProgram, line, ok ? "done" : "FAILED");
    rep->result(line);
    rep->stages(*log);
    std::vector<std::string> cameras;
    for (const robots::Camera& c : w.scene.rig.cameras()) cameras.push_back(c.name);
    rep->trace(w.loop.trace(), *log, cameras);
    if (!examples::finish_report(kProgram, *rep)) return examples::kExitFailure;
    return ok ? examples::kExitSuccess : examples::kExitFailure;
  } catch (const Error& e) {
    examples::print_error_line(kProgram, e.what());
    return examples::kExitFailure;
  }
}
