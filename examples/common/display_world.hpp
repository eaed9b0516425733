#pragma once
//! \file display_world.hpp
//! The display interface's world, for example 10 and the display tests: the pick-and-place
//! tabletop of the simulation (robots::PointingScene) seen by its RGB-D sensor, the objects
//! segmented from the rendered cloud (the scene camera's view), and the simulated WAM
//! servoed by Broyden UVS in the stereo eye-to-hand rig. The interface's seams are wired to
//! it: the reaching stages are the pointing interface's hand-vertical pre-grasp stages
//! (RobotActions), which bring the hand's grasp point to an approach's position with the
//! hand held vertical as at home; reachability is the arm's inverse kinematics, within its
//! joint limits, of that pose (the hand vertical, its grasp point at the approach), the one
//! the stages will take. The approaches' own orientations (ApproachPoint::wMe) are not
//! servoed by these stages.

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <vistask/interfaces/display/display_interface.hpp>
#include <vistask/interfaces/pointing/robot_actions.hpp>
#include <vistask/perception/cloud.hpp>
#include <vistask/perception/tabletop.hpp>
#include <vistask/robots/arms/kinematics.hpp>
#include <vistask/robots/arms/simulated_arm.hpp>
#include <vistask/robots/rgbd/rgbd_sensor.hpp>
#include <vistask/robots/scenes/pointing_scene.hpp>
#include <vistask/vs/servo_loop.hpp>

#include "pointing_servo.hpp"

namespace vistask::examples {

namespace display = interfaces::display;

//! A frame of the scene's sensor with the objects and the plane segmented from it; its
//! colour image (what the user sees) in `colour` when given.
inline display::SceneFrame scene_frame(const robots::PointingScene& scene,
                                       const robots::RgbdScene& world,
                                       vpImage<vpRGBa>* colour = nullptr) {
  robots::RgbdSensor sensor;
  const robots::RgbdFrame f = sensor.render(world, scene.wMk);
  if (colour) *colour = f.colour;
  display::SceneFrame frame;
  frame.cloud = perception::cloud_from_depth(f.depth, f.colour, f.intrinsics);
  frame.wMk = scene.wMk;
  perception::TabletopParams tp;
  tp.up_k = scene.wMk.getRotationMatrix().inverse() * vpTranslationVector(0, 0, 1);
  perception::TabletopSegmenter seg(tp);
  const perception::TabletopResult r = seg.segment(frame.cloud);
  frame.objects = r.objects;
  if (r.status == perception::TabletopStatus::Ok ||
      r.status == perception::TabletopStatus::NoObjects)
    frame.plane = r.plane;
  return frame;
}

struct DisplayWorld {
  robots::PointingScene scene;
  robots::RgbdScene solids;
  vs::ServoParams params;
  robots::SimulatedArm arm;
  vs::ServoLoop loop;
  interfaces::pointing::RobotActions actions;
  display::SceneFrame frame;
  //! The scene view's colour image of `frame`.
  vpImage<vpRGBa> image;
  std::unique_ptr<display::DisplayInterface> ui;

  static robots::PointingScene make_scene(unsigned seed) {
    robots::PointingSceneParams p;
    p.seed = seed;
    return robots::make_pointing_scene(p);
  }
  static interfaces::pointing::RobotActions make_actions(const robots::PointingScene& s) {
    std::vector<tasks::PinholeModel> rig;
    for (const robots::Camera& c : s.rig.cameras()) rig.push_back({c.intrinsics, c.pose});
    interfaces::pointing::ActionParams ap;
    ap.q_home = s.q_home;
    ap.q_min = s.arm->q_min();
    ap.q_max = s.arm->q_max();
    return interfaces::pointing::RobotActions(interfaces::pointing::HandFeatures{}, rig, ap);
  }

  explicit DisplayWorld(display::DisplayParams dp = {}, unsigned seed = 2,
                        display::DisplayHooks extra = {})
      : scene(make_scene(seed)),
        solids(scene.scene),
        params(pointing_servo_params(*scene.arm)),
        arm(scene.arm, vpHomogeneousMatrix(), params.dt),
        loop(
            arm,
            [this](tasks::Views& v) {
              v = scene.rig.project(arm.wMe(), scene.hand_markers);
              return true;
            },
            params),
        actions(make_actions(scene)) {
    arm.setPosition(vpRobot::JOINT_STATE, scene.q_home);
    frame = scene_frame(scene, solids, &image);
    display::DisplayHooks h = std::move(extra);
    if (!h.reachable)
      h.reachable = [this](const display::ApproachPoint& a) { return reachable(a); };
    h.hand_w = [this] { return hand_w(); };
    h.move_to = [this](const display::Waypoint& w) { return to_point(w.p_w); };
    if (!h.finish)
      h.finish = [this](const display::ApproachPoint&, const display::SelectionTarget& t) {
        return to_point(t.point_w + vpTranslationVector(0, 0, 0.05));
      };
    ui = std::make_unique<display::DisplayInterface>(std::move(h), dp);
    ui->update_scene(frame);
    ui->start();
  }

  //! The hand as the stages hold it (vertical, as at home) with its grasp point at p_w.
  vpHomogeneousMatrix hand_pose(const vpTranslationVector& p_w) const {
    vpHomogeneousMatrix wMe = arm.kinematics().fMe(scene.q_home);
    const vpTranslationVector now = wMe * scene.grasp_point_e;
    wMe.insert(wMe.getTranslationVector() + (p_w - now));
    return wMe;
  }
  display::Reach reachable(const display::ApproachPoint& a) const {
    return robots::solve_ik(arm.kinematics(), hand_pose(a.p_w), scene.q_home)
               ? display::Reach::Reachable
               : display::Reach::Unreachable;
  }
  //! The index of an approach in the interface's cursor (it must have one).
  std::size_t approach(display::Approach a) const { return ui->approach_index(a).value(); }
  vpTranslationVector hand_w() const { return scene.hand_point_w("grasp_point", arm.wMe()); }
  //! The pre-grasp stage of the pointing interface with its grasp point at p_w.
  vs::Stage to_point(const vpTranslationVector& p_w) const {
    interfaces::pointing::Candidate c;
    c.top_w = p_w - vpTranslationVector(0, 0, actions.params().approach_height);
    c.centroid_w = c.top_w;
    return actions.pre_grasp(c);
  }

  //! A new frame of the sensor (after objects moved), given to the interface.
  bool refresh() {
    frame = scene_frame(scene, solids, &image);
    return ui->update_scene(frame);
  }

  vpColVector q() {
    vpColVector q;
    arm.getPosition(vpRobot::JOINT_STATE, q);
    return q;
  }
  //! The pixel of the scene view where a point of k projects.
  vpImagePoint pixel_k(const vpTranslationVector& p_k) const {
    const vpCameraParameters& c = *frame.cloud.intrinsics;
    return vpImagePoint(c.get_v0() + c.get_py() * p_k[1] / p_k[2],
                        c.get_u0() + c.get_px() * p_k[0] / p_k[2]);
  }
  //! The pixel of object i's centroid.
  vpImagePoint object_pixel(std::size_t i) const { return pixel_k(frame.objects.at(i).centroid); }
  vpImagePoint pixel_w(const vpTranslationVector& p_w) const {
    return pixel_k(frame.wMk.inverse() * p_w);
  }

  //! Posts an event at the loop's time and steps once.
  vs::StateMachine::StepResult post(display::InputEvent e) {
    e.time = loop.time();
    ui->post(e);
    return ui->step(loop);
  }
  vs::StateMachine::StepResult click(const vpImagePoint& p) {
    return post(display::InputEvent::click(0, p.get_u(), p.get_v()));
  }
  vs::StateMachine::StepResult hover(const vpImagePoint& p) {
    return post(display::InputEvent::hover(0, p.get_u(), p.get_v()));
  }
  //! The joystick held at `magnitude` for `seconds`, one reading per step.
  void hold_stick(double magnitude, double seconds) {
    const double end = loop.time() + seconds - 1e-9;
    while (loop.time() < end) post(display::InputEvent::joystick(0, magnitude));
  }
  //! Steps until the state is `state` (true) or max_steps.
  bool run_until(const std::string& state, int max_steps = 4000) {
    for (int k = 0; k < max_steps; ++k) {
      if (ui->state() == state) return true;
      ui->step(loop);
    }
    return ui->state() == state;
  }
  void steps(int n) {
    for (int k = 0; k < n; ++k) ui->step(loop);
  }
  std::string trace() const {
    std::string s;
    for (const auto& t : ui->history())
      s += t.from + " -" + t.trigger + "-> " + t.to +
           (t.reason.empty() ? "" : " (" + t.reason + ")") + "\n";
    return s + "status: " + ui->status_text() + "\n";
  }
};

}  // namespace vistask::examples
