// 10_display_selection — a scripted session of the display-based selection interface
// (thesis ch. 5, §5.2.1) on the simulated tabletop.
//
// The scene camera is the RGB-D sensor of robots::PointingScene; its cloud (in the sensor
// frame k, of pose wMk in the arm's base frame w, z_w up) is segmented into objects on the
// table. The interface (interfaces::display::DisplayInterface) is fed an event file, as a
// study or CI would: in the 1D list mode two deliberate joystick pushes highlight the
// second object from the left, a spasm of short jerks does nothing, a dwell of 2 s selects
// the object, two more pushes highlight its top approach and a dwell commits it; the WAM
// reaches it by Broyden UVS (the pointing interface's hand-vertical stages in the stereo
// eye-to-hand rig), and a push finishes. Then a click on the mode label cycles to 2D click,
// a click on another object snaps to its centroid (the click lifted through the registered
// depth), a hover shows its top approach's reachability dot (the arm's IK) and a click
// commits it. The program prints each selection against ground truth: the scene solid
// nearest to the selected centroid and how far the hand's grasp point ended from the
// committed point.
//
// Usage: 10_display_selection [--seed N] [--events FILE] [--write-events FILE]
//   --events FILE        run these events instead of the built-in session
//   --write-events FILE  write the built-in session's event file, and run it
// Exit status: 0 when every commit of the session ends with the hand within 1 cm of its
// point (and the built-in session made its two), 1 otherwise or on a bad event file.

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <vistask/core/error.hpp>
#include <vistask/interfaces/display/event_script.hpp>

#include "common/cli.hpp"
#include "common/display_world.hpp"

using namespace vistask;
using namespace vistask::interfaces::display;

namespace {

constexpr const char* kProgram = "10_display_selection";

void push(std::vector<InputEvent>& ev, double t) {
  ev.push_back(InputEvent::joystick(t, 0.9));
  ev.push_back(InputEvent::joystick(t + 0.5, 0.0));
}

// The built-in session, written from the scene the user sees.
std::vector<InputEvent> built_in_session(const examples::DisplayWorld& w) {
  std::vector<InputEvent> ev;
  // 1D list: a spasm (0.1 s jerks), two pushes, the dwell; two pushes, the dwell.
  for (int k = 0; k < 5; ++k) {
    ev.push_back(InputEvent::joystick(0.2 + 0.2 * k, 1.0));
    ev.push_back(InputEvent::joystick(0.3 + 0.2 * k, 0.0));
  }
  push(ev, 1.5);
  push(ev, 2.5);
  push(ev, 6.0);
  push(ev, 7.0);
  // The hand reaches the approach by about 17 s; a push then finishes.
  push(ev, 25.0);
  // 2D click: the mode label, then the rightmost object, its top approach.
  const std::vector<std::size_t> order = w.ui->list_order();
  const std::size_t right = order.back();
  const double width = w.frame.cloud.width;
  ev.push_back(InputEvent::click(35.0, width - 40.0, 12.0));
  const vpImagePoint o = w.object_pixel(right);
  ev.push_back(InputEvent::click(36.0, o.get_u(), o.get_v()));
  SelectionTarget t;
  t.object_k = w.frame.objects[right];
  t.point_w = w.frame.wMk * w.frame.objects[right].centroid;
  t.normal_w = w.frame.wMk.getRotationMatrix() * w.frame.plane->normal;
  const vpImagePoint top = w.pixel_w(w.cursor(t).at(1).p_w);
  ev.push_back(InputEvent::hover(37.0, top.get_u() + 3.0, top.get_v()));
  ev.push_back(InputEvent::click(38.0, top.get_u(), top.get_v()));
  return ev;
}

// The scene solid (object or container) whose top centre is nearest to p_w, and how far.
std::pair<std::uint16_t, double> nearest_solid(const robots::PointingScene& s,
                                               const vpTranslationVector& top_w) {
  std::pair<std::uint16_t, double> best{0, std::numeric_limits<double>::infinity()};
  std::vector<std::uint16_t> ids = s.object_ids;
  ids.insert(ids.end(), s.container_ids.begin(), s.container_ids.end());
  for (std::uint16_t id : ids) {
    const double d = (s.top_w(id) - top_w).frobeniusNorm();
    if (d < best.second) best = {id, d};
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"A scripted session of the display-based selection interface (thesis ch. 5)",
               kProgram};
  examples::show_defaults(app);
  unsigned seed = 2;
  std::string events_file, write_file;
  app.add_option("--seed", seed, "seed of the tabletop");
  app.add_option("--events", events_file, "an event file to run instead of the built-in one");
  app.add_option("--write-events", write_file, "write the built-in session's event file here");
  if (const auto code = examples::parse_command_line(app, argc, argv)) return *code;

  try {
    examples::DisplayWorld w({}, seed);
    if (!w.frame.plane || w.frame.objects.size() < 2) {
      examples::print_error_line(kProgram, "the tabletop has no plane or fewer than 2 objects");
      return examples::kExitFailure;
    }
    std::vector<InputEvent> events =
        events_file.empty() ? built_in_session(w) : read_event_file(events_file);
    if (!write_file.empty()) {
      std::ofstream out(write_file);
      out << "# " << kProgram << " --seed " << seed << ": time [s], event, arguments\n";
      for (const InputEvent& e : events) out << format_event(e) << "\n";
      if (!out) throw Error("cannot write '" + write_file + "'");
    }
    std::printf("%s: %zu objects on the table, %zu events, modes %s first\n", kProgram,
                w.frame.objects.size(), events.size(), to_string(w.ui->mode()));

    EventScript script(events);
    int reached = 0, good = 0;
    std::string last_state, last_status;
    const double end = script.end_time() + 30.0;
    while (w.loop.time() < end) {
      script.post_due(*w.ui, w.loop.time());
      w.ui->step(w.loop);
      const std::string& state = w.ui->state();
      const bool entered = state != last_state;
      last_state = state;
      if (entered && state.size() > 8 && state.compare(state.size() - 8, 8, "/reached") == 0) {
        ++reached;
        const ApproachPoint& a = w.ui->cursor().at(*w.ui->committed_approach());
        const double err = (w.hand_w() - a.p_w).frobeniusNorm();
        good += err < 0.01 ? 1 : 0;
        const SelectionTarget& t = *w.ui->target();
        std::printf("  t = %5.2f s  %-13s ", w.loop.time(), to_string(w.ui->mode()));
        if (t.object_index) {
          const vpTranslationVector top_w = w.frame.wMk * t.object_k->top_centroid;
          const auto [id, d] = nearest_solid(w.scene, top_w);
          std::printf("object %zu (scene solid %u, its top %.1f cm away)", *t.object_index,
                      unsigned(id), 100.0 * d);
        } else {
          std::printf("point (%.3f, %.3f, %.3f) m", t.point_w[0], t.point_w[1], t.point_w[2]);
        }
        std::printf(", %s approach: the hand %.1f mm from it\n", to_string(a.approach),
                    1000.0 * err);
      } else if (w.ui->status_text() != last_status && w.ui->status() != DisplayStatus::Reached) {
        std::printf("  t = %5.2f s  %-13s %s (%s)\n", w.loop.time(), to_string(w.ui->mode()),
                    w.ui->status_text().c_str(), state.c_str());
      }
      last_status = w.ui->status_text();
    }
    const bool ok = script.finished() && reached > 0 && good == reached &&
                    (!events_file.empty() || reached == 2);
    std::printf("%s: %d of %d commits reached within 1 cm, trigger steps %zu, %s\n", kProgram, good,
                reached, w.ui->trigger().steps(), ok ? "done" : "FAILED");
    return ok ? examples::kExitSuccess : examples::kExitFailure;
  } catch (const Error& e) {
    examples::print_error_line(kProgram, e.what());
    return examples::kExitFailure;
  }
}
