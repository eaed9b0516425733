#pragma once
//! \file display_compliant_session.hpp
//! The scripted user of the Compliant mode (example 11, study 3): the built-in event
//! script on a CompliantWorld, and a run of it that records what the interface showed, the
//! trace of the pull's force, the turn's torque and the joints, and the robot time of each
//! task (the align and compliant stages as simulated, not the user's waits).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <visp3/core/vpImage.h>

#include <vistask/core/error.hpp>
#include <vistask/interfaces/display/event_script.hpp>
#include <vistask/interfaces/display/view_image.hpp>
#include <vistask/report/error_plot.hpp>

#include "common/display_compliant_world.hpp"

namespace vistask::examples {

//! When the scripted user acts [s of the loop's time]: each wait is what the stage before
//! it takes on the dynamic WAM (measured by example 11), with a margin.
struct SessionTimes {
  double click_handle{0.5};
  double align_handle{1.0};
  double pull{6.5};
  //! 0: no push back (example 11); else when the drawer is pushed closed (study 3).
  double push{0.0};
  //! The cancel that leaves the drawer; the lid's click, toggle and confirm follow it.
  double leave{11.0};
  //! From the lid's confirm (its align) to the first turn. The turns after it are the
  //! user's as they watch the lid (CompliantRun::turn_until_loose).
  double lid_align{8.0};
  //! Offsets of the clicks from the handle's and the lid's centres [px] (study 3's noise).
  double handle_du{0.0}, handle_dv{0.0}, lid_du{0.0}, lid_dv{0.0};
};

//! The built-in session: click the handle, confirm (align), confirm (pull), [confirm
//! (push)], cancel; click the lid, a joystick push (rotate), confirm (align), confirm (the
//! first turn). The clicks are where the user sees the handle's front face and
//! the lid's top in the sensor's image.
inline std::vector<display::InputEvent> compliant_session(const CompliantWorld& w,
                                                          const SessionTimes& t = {}) {
  using display::InputEvent;
  std::vector<InputEvent> ev;
  const vpImagePoint h = w.pixel_f(w.handle_front_f());
  ev.push_back(InputEvent::click(t.click_handle, h.get_u() + t.handle_du, h.get_v() + t.handle_dv));
  ev.push_back(InputEvent::confirm(t.align_handle));
  ev.push_back(InputEvent::confirm(t.pull));
  if (t.push > 0.0) ev.push_back(InputEvent::confirm(t.push));
  ev.push_back(InputEvent::cancel(t.leave));
  const vpImagePoint l = w.pixel_f(w.lid_top_f());
  ev.push_back(InputEvent::click(t.leave + 0.5, l.get_u() + t.lid_du, l.get_v() + t.lid_dv));
  ev.push_back(InputEvent::joystick(t.leave + 1.0, 0.9));
  ev.push_back(InputEvent::joystick(t.leave + 1.5, 0.0));
  ev.push_back(InputEvent::confirm(t.leave + 2.0));
  ev.push_back(InputEvent::confirm(t.leave + 2.0 + t.lid_align));
  return ev;
}

//! One run of a session on a world.
class CompliantRun {
 public:
  struct Frame {
    std::string name, caption;
    vpImage<vpRGBa> image;
  };
  struct Sample {
    double t;
    std::string state;
    double drawer, lid, force, torque;
    vpColVector q;
  };

  CompliantRun(CompliantWorld& w, std::vector<display::InputEvent> events)
      : w_(w), script_(std::move(events)) {}

  //! The user's turns after the script's first: while the lid is not loose (the user sees
  //! it turn against its friction) another confirm `turn_pause` after each turn ends, at
  //! most `max_turns` in all.
  bool turn_until_loose{true};
  int max_turns{6};
  double turn_pause{1.0};
  //! Keep the frames the user saw at each state the session enters (costs a render each).
  bool frames{false};
  //! Robot time [s]: the align stages and the compliant stages, per object.
  double drawer_align{0.0}, drawer_run{0.0}, drawer_push{0.0}, lid_align{0.0}, lid_run{0.0};
  int turns{0};
  //! The lid's robot time until it was loose: its align and its turns up to that step
  //! (negative while it is not).
  double lid_until_loose{-1.0};
  //! How the drawer's pull and push ended ("blocked" at the end stop), per run.
  std::vector<std::string> drawer_exits;
  bool script_finished{false};
  std::vector<Frame> frame_images;
  std::vector<Sample> samples;

  //! Plays the script to its end and `tail` seconds after; `say` gets a line per state
  //! change.
  void play(const std::function<void(const std::string&)>& say, double tail = 5.0) {
    display::DisplayInterface& ui = *w_.ui;
    vs::ServoLoop& loop = *w_.loop;
    std::string last_state = ui.state(), last_status = ui.status_text();
    double entered = loop.time(), next_render = 0.5;
    double end = script_.end_time() + tail;
    double next_turn = -1.0;
    while (loop.time() < end) {
      script_.post_due(ui, loop.time());
      const vs::StateMachine::StepResult r = ui.step(loop);
      if (last_state == "compliant/active" && is_lid(ui)) lid_turning_ += w_.params.dt;
      if (lid_until_loose < 0.0 && w_.lid_loose()) lid_until_loose = lid_align + lid_turning_;
      if (loop.time() >= next_render) {
        w_.render();
        next_render += 0.5;
      }
      samples.push_back({loop.time(), ui.state(), w_.drawer_opening(), w_.lid_angle(),
                         w_.pull_force(), w_.lid_torque(), w_.q()});
      if (turn_until_loose && ui.state() == "compliant/adjust" && is_lid(ui) && turns >= 1 &&
          turns < max_turns && !w_.lid_loose()) {
        if (next_turn < 0.0) next_turn = loop.time() + turn_pause;
        if (loop.time() >= next_turn - 1e-9) {
          ui.post(display::InputEvent::confirm(loop.time()));
          next_turn = -1.0;
        }
      }
      if (next_turn >= 0.0 || (ui.state() == "compliant/active" && is_lid(ui)))
        end = std::max(end, loop.time() + tail);
      if (ui.state() == last_state) {
        if (ui.status_text() != last_status) {
          char text[300];
          std::snprintf(text, sizeof text, "  t = %6.2f s  %-18s    %-18s %s", loop.time(),
                        last_state.c_str(), "", ui.status_text().c_str());
          say(text);
          last_status = ui.status_text();
        }
        continue;
      }
      last_status = ui.status_text();
      const double t = loop.time();
      const bool lid = is_lid(ui);
      const double spent = t - entered;
      if (last_state == "compliant/align") (lid ? lid_align : drawer_align) += spent;
      if (last_state == "compliant/active") {
        if (lid) {
          lid_run += spent;
          ++turns;
        } else {
          (drawer_exits.size() % 2 == 0 ? drawer_run : drawer_push) += spent;
          drawer_exits.push_back(r.stage_result ? r.stage_result->exit_name : "");
        }
      }
      char text[300];
      std::snprintf(text, sizeof text, "  t = %6.2f s  %-18s -> %-18s %s", t, last_state.c_str(),
                    ui.state().c_str(), ui.status_text().c_str());
      say(text);
      last_state = ui.state();
      entered = t;
      if (frames) capture(t);
    }
    script_finished = script_.finished();
  }

  //! Writes the samples as CSV.
  void write_trace(const std::string& path) const {
    std::ofstream out(path);
    out << "time,state,drawer_m,lid_rad,force_N,torque_Nm,q1,q2,q3,q4,q5,q6,q7\n";
    for (const Sample& s : samples) {
      out << s.t << "," << s.state << "," << s.drawer << "," << s.lid << "," << s.force << ","
          << s.torque;
      for (unsigned i = 0; i < s.q.size(); ++i) out << "," << s.q[i];
      out << "\n";
    }
    if (!out) throw Error("cannot write '" + path + "'");
  }

 private:
  //! The selected surface faces up: the lid (the handle faces sideways).
  static bool is_lid(const display::DisplayInterface& ui) {
    return ui.compliant_target() && std::abs(ui.compliant_target()->normal_w[2]) > 0.8;
  }

  void capture(double t) {
    w_.render();
    Frame f;
    f.image = display::render_view(w_.colour(), w_.ui->view());
    char name[64], caption[300];
    std::snprintf(name, sizeof name, "frames/%02zu.png", frame_images.size());
    std::snprintf(caption, sizeof caption, "t = %.2f s: %s (%s)", t, w_.ui->state().c_str(),
                  w_.ui->status_text().c_str());
    f.name = name;
    f.caption = caption;
    frame_images.push_back(std::move(f));
  }

  CompliantWorld& w_;
  display::EventScript script_;
  double lid_turning_{0.0};
};

//! Plots a trace CSV written by CompliantRun::write_trace with gnuplot into dir/stem.png
//! (the script beside it); returns why not, empty on success.
inline std::string plot_trace(const std::string& dir, const std::string& csv,
                              const std::string& stem) {
  const std::string gp = stem + ".gp";
  std::ofstream s(dir + "/" + gp);
  s << "set datafile separator ','\nset terminal pngcairo size 900,700\nset output '" << stem
    << ".png'\nset key autotitle columnhead\nset multiplot layout 2,1\n"
    << "set xlabel 'time [s]'\nset ylabel 'N, N m'\n"
    << "plot '" << csv << "' using 1:5 with lines title 'force along the pull axis [N]', '' "
    << "using 1:6 with lines title 'torque about the lid axis [N m]'\n"
    << "set ylabel 'm, rad'\n"
    << "plot '" << csv << "' using 1:3 with lines title 'drawer [m]', '' using 1:4 with lines "
    << "title 'lid [rad]', '' using 1:13 with lines title 'q7 [rad]'\nunset multiplot\n";
  s.close();
  return report::run_gnuplot(dir, gp, stem + ".png");
}

}  // namespace vistask::examples
