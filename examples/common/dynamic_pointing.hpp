#pragma once
//! \file dynamic_pointing.hpp
//! `--dynamics` of the pointing pick and place (08): the arm's joints moved by its dynamic
//! model (dynamic_drive.hpp) and the kinematic attach (robots::KinematicGrasp) replaced by
//! a two-finger gripper whose grasp is the DynamicArm's weld. The scene's objects and
//! containers are free boxes of the arm's DynamicWorld standing on the table (a plane at
//! the table top): a box keeps a box's extents; a cylinder becomes the box of its diameter
//! and height, and a sphere the cube of its diameter, because FCL's contacts on cylinders
//! (and DART's own detector, which has none) are not to be trusted (docs/dynamics.md). The
//! RGB-D scene follows the bodies through a robots::SceneView, so that the perception sees
//! where the objects really are, boxes all. (The stereo rig observes the hand's markers
//! only; nothing of its scene is on an object.) Only examples that link vistask::dynamics
//! include this header.

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <vistask/core/error.hpp>
#include <vistask/robots/dynamics/dynamic_world.hpp>
#include <vistask/robots/dynamics/scene_view.hpp>
#include <vistask/robots/dynamics/tool_model.hpp>

#include "common/dynamic_drive.hpp"
#include "common/pointing_world.hpp"

namespace vistask::examples {

//! The gripper of the pointing hand: two_finger_gripper() (its palm on the flange) with its
//! fingers centred on the scene's grasp point (z_e = 0.14 m, where the servoing brings the
//! object) and opening 0.12 m, the kinematic hand's span (KinematicGrasp): the scene's
//! widest object, 8 by 8 cm and 11.3 cm across its diagonal, fits between the open fingers
//! at any heading.
inline robots::ToolModel pointing_gripper(const robots::PointingScene& scene) {
  robots::ToolModel t = robots::two_finger_gripper();
  t.gripper->finger_z = scene.grasp_point_e[2];
  t.gripper->max_opening = 0.12;
  t.eMt = vpHomogeneousMatrix(scene.grasp_point_e, vpRotationMatrix());
  return t;
}

//! The box a solid of the pointing scene becomes in the dynamic world (full extents [m]).
inline vpTranslationVector dynamic_extents(const robots::SceneSolid& s) {
  switch (s.shape) {
    case robots::Shape::Box:
      return {s.size[0], s.size[1], s.size[2]};
    case robots::Shape::Cylinder:
      return {s.size[0], s.size[0], s.size[2]};
    case robots::Shape::Sphere:
      return {s.size[0], s.size[0], s.size[0]};
    default:
      throw Error("dynamic_extents: solid " + std::to_string(s.id) +
                  " is not an object the hand can take (a box, cylinder or sphere)");
  }
}

//! Where an object rests in the dynamic world.
struct Placement {
  //! Its centre in w [m].
  vpTranslationVector at;
  //! The container whose footprint holds its centre, resting above the container's floor
  //! (0: none).
  std::uint16_t container{0};
  //! Horizontal distance of its centre from that container's centre [m].
  double from_centre{0.0};
};

//! The dynamic hand (PointingWorld::Hand): closing drives the fingers shut and waits, the
//! arm holding still, until the weld holds an object (at most `grasp_wait`); opening drives
//! them open and waits while the object falls and settles (`drop_wait`), then reads where
//! it landed from the DynamicWorld.
class DynamicHand : public PointingWorld::Hand {
 public:
  //! Masses [kg]: an object 0.2 kg (a small box of wood or a full cup), a container 1 kg
  //! (it does not slide when an object lands in it).
  static constexpr double kObjectMass = 0.2;
  static constexpr double kContainerMass = 1.0;
  //! Longest waits [s]: the fingers close from 0.12 m in about 0.3 s; a dropped object
  //! falls its 5 to 10 cm in 0.15 s and stops rocking within half a second.
  static constexpr double kGraspWait = 1.0;
  static constexpr double kDropWait = 0.8;

  //! Puts `world.arm` on the dynamic model of the arm named `arm` with pointing_gripper(),
  //! builds the table, the objects and the containers in its world and binds them to the
  //! RGB-D scene's solids of the same ids. Throws vistask::Error naming an arm without a
  //! dynamic model.
  DynamicHand(PointingWorld& world, const std::string& arm)
      : world_(world),
        drive_(drive_dynamically(world.arm, arm)),
        bodies_(drive_->arm().world()),
        view_(bodies_) {
    drive_->arm().attach_tool(pointing_gripper(world.scene));
    const robots::PointingScene& s = world.scene;
    bodies_.add_plane("table", vpHomogeneousMatrix(s.table_centre_w, vpRotationMatrix()), 0.8, 0.8);
    const auto add = [&](std::uint16_t id, const std::string& kind, double mass) {
      const robots::SceneSolid& solid = s.solid(id);
      const std::string name = kind + "_" + std::to_string(id);
      bodies_.add_box(name, mass, dynamic_extents(solid), solid.wMo);
      view_.add_body(name, id, solid.colour);
      names_[name] = id;
      bodies_of_[id] = name;
    };
    for (std::uint16_t id : s.object_ids) add(id, "object", kObjectMass);
    for (std::uint16_t id : s.container_ids) add(id, "container", kContainerMass);
    follow(world.solids);
  }

  std::optional<std::uint16_t> close(const std::vector<std::uint16_t>& graspable) override {
    robots::DynamicArm& arm = drive_->arm();
    arm.set_gripper_opening(0.0);
    for (double t = 0.0; t < kGraspWait && arm.grasped().empty(); t += world_.servo.dt)
      world_.loop.hold();
    follow(world_.solids);
    const auto it = names_.find(arm.grasped());
    held_ = 0;
    if (it != names_.end())
      for (std::uint16_t id : graspable)
        if (id == it->second) held_ = id;
    if (held_ == 0) return std::nullopt;
    return held_;
  }

  std::optional<std::uint16_t> open() override {
    robots::DynamicArm& arm = drive_->arm();
    arm.set_gripper_opening(arm.tool().gripper->max_opening);
    const std::uint16_t id = held_;
    held_ = 0;
    for (double t = 0.0; t < kDropWait; t += world_.servo.dt) world_.loop.hold();
    follow(world_.solids);
    if (id == 0) return std::nullopt;
    return placement(id).container;
  }

  std::uint16_t held() const override { return held_; }

  void follow(robots::RgbdScene& solids) override { view_.update(solids); }

  //! Where the object `id` rests now, from the DynamicWorld.
  Placement placement(std::uint16_t id) const {
    const robots::PointingScene& s = world_.scene;
    Placement p;
    p.at = bodies_.object_pose(bodies_of_.at(id)).getTranslationVector();
    for (std::uint16_t c : s.container_ids) {
      const vpHomogeneousMatrix wMc = bodies_.object_pose(bodies_of_.at(c));
      const vpTranslationVector local = wMc.inverse() * p.at;
      const vpTranslationVector half = dynamic_extents(s.solid(c)) * 0.5;
      if (std::abs(local[0]) <= half[0] && std::abs(local[1]) <= half[1] && local[2] > 0.0) {
        p.container = c;
        p.from_centre = std::hypot(local[0], local[1]);
      }
    }
    return p;
  }

  //! One line on where the object `id` rests, for the program's output.
  std::string describe_placement(std::uint16_t id) const {
    const Placement p = placement(id);
    char text[200];
    if (p.container != 0)
      std::snprintf(text, sizeof text,
                    "object %u rests at (%.3f, %.3f, %.3f) m, inside container %u's footprint "
                    "(%.1f mm from its centre)",
                    id, p.at[0], p.at[1], p.at[2], p.container, 1e3 * p.from_centre);
    else
      std::snprintf(text, sizeof text,
                    "object %u rests at (%.3f, %.3f, %.3f) m, in no container's footprint", id,
                    p.at[0], p.at[1], p.at[2]);
    return text;
  }

  const robots::DynamicJointDrive& drive() const { return *drive_; }
  const robots::DynamicWorld& bodies() const { return bodies_; }

 private:
  PointingWorld& world_;
  std::shared_ptr<robots::DynamicJointDrive> drive_;
  robots::DynamicWorld bodies_;
  robots::SceneView view_;
  //! Body names to scene ids and back.
  std::map<std::string, std::uint16_t> names_;
  std::map<std::uint16_t, std::string> bodies_of_;
  std::uint16_t held_{0};
};

}  // namespace vistask::examples
