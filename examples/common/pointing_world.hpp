#pragma once
//! \file pointing_world.hpp
//! The simulated world of the pointing examples and studies: the pick-and-place scene with
//! its arm, rig and RGB-D sensor, a simulated person with a skeleton tracker, and the
//! person's side of the dialogue (PersonAgent). The robot's side is the library's
//! (interfaces/pointing); this file only stands in for the hardware and the human.
//!
//! The person: wants objects moved into containers, points at each (raising the other
//! hand to select, SEPO), and answers the robot's pointing with Yes or No by reading which
//! object the robot's finger points at (robots::DecisionModel). The person reacts to what
//! the robot shows: its pointing held still (the dialogue's "ask"), its hand reaching for an
//! object (pre_grasp, grasp: once the hand is over an object, a No if it is not the one
//! wanted), its waiting for a drop location ("wait_drop"), its return home. The nod
//! (acknowledge) over the object just confirmed is let go on: it points where the
//! answered pointing did.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <vistask/core/skeleton.hpp>
#include <vistask/interfaces/pointing/pick_and_place.hpp>
#include <vistask/interfaces/pointing/robot_actions.hpp>
#include <vistask/perception/cloud.hpp>
#include <vistask/robots/arms/simulated_arm.hpp>
#include <vistask/robots/cameras/pixel_noise.hpp>
#include <vistask/robots/people/decision_model.hpp>
#include <vistask/robots/people/person.hpp>
#include <vistask/robots/people/skeleton_tracker.hpp>
#include <vistask/robots/rgbd/rgbd_sensor.hpp>
#include <vistask/robots/scenes/pointing_scene.hpp>
#include <vistask/vs/servo_loop.hpp>

namespace vistask::examples {

struct PointingWorldParams {
  robots::PointingSceneParams scene;
  robots::PersonParams person;
  robots::SkeletonTrackerParams tracker;
  //! Pixel noise of the rig's feature detection [px].
  double pixel_noise_px{0.1};
  //! Error of the estimated calibration of the vision system (the sensor and the rig,
  //! calibrated to each other) to the robot: its pose in w moved by a translation of this
  //! length and a rotation of this angle, about seeded random axes [m, rad].
  double calibration_error_m{0.0};
  double calibration_error_rad{0.0};
  std::uint64_t seed{1};
};

//! The hardware and the scene.
class PointingWorld {
 public:
  explicit PointingWorld(const PointingWorldParams& params);
  PointingWorld(const PointingWorld&) = delete;
  PointingWorld& operator=(const PointingWorld&) = delete;

  //! The skeleton the tracker sees now (the loop's time).
  Skeleton skeleton();
  //! The RGB-D cloud of the scene and the person now, in k.
  perception::OrganisedCloud cloud();
  //! The RGB-D frame of the scene and the person now, rendered by a copy of the sensor: the
  //! sensor's own frames (and so their noise) are left as they are, so that looking does not
  //! change a run.
  robots::RgbdFrame frame() const;
  //! The robot's actions in this set-up, through the estimated rig.
  interfaces::pointing::RobotActions actions() const;
  //! Closes and opens the hand on the scene's objects (the dialogue's gripper hooks).
  bool close_gripper();
  void open_gripper();
  //! The id of the object in the hand (0: none).
  std::uint16_t held() const;

  //! A hand in the place of the kinematic attach (`gripper`): the dynamic arm's gripper of
  //! 08 --dynamics (dynamic_pointing.hpp), whose objects are bodies of a dynamic world.
  class Hand {
   public:
    virtual ~Hand() = default;
    //! Closes the hand; the id of the object it holds among `graspable`, or none.
    virtual std::optional<std::uint16_t> close(const std::vector<std::uint16_t>& graspable) = 0;
    //! Opens the hand; the id of the container the object it held landed in (0: the
    //! table, or anywhere else), none when it held nothing.
    virtual std::optional<std::uint16_t> open() = 0;
    //! The id of the object in the hand (0: none).
    virtual std::uint16_t held() const = 0;
    //! Writes the solids' poses now into `solids` (before each observation of the rig).
    virtual void follow(robots::RgbdScene& solids) = 0;
  };

  robots::PointingScene scene;
  //! The solids as they are now (the held object moves with the hand).
  robots::RgbdScene solids;
  vs::ServoParams servo;
  robots::SimulatedArm arm;
  robots::NoiseSource noise;
  vs::ServoLoop loop;
  robots::KinematicGrasp gripper;
  //! When set, the hand used in the place of `gripper`.
  std::shared_ptr<Hand> hand;
  robots::SimulatedPerson person;
  robots::SkeletonTracker tracker;
  robots::RgbdSensor sensor;
  //! The estimated calibration: the sensor's pose and the rig's cameras.
  vpHomogeneousMatrix wMk_estimated;
  std::vector<tasks::PinholeModel> rig_estimated;
  //! What the hand took and where it put it (ids; 0 for the table).
  std::optional<std::uint16_t> last_held, last_landed;

 private:
  robots::RgbdScene scene_now() const;
};

//! One wish of the person: an object into a container (ids of the scene).
struct Wish {
  std::uint16_t object{0};
  std::uint16_t container{0};
};

//! What became of a wish.
struct WishResult {
  Wish wish;
  //! The object placed was the one wanted, in the container wanted.
  bool success{false};
  //! The object the robot picked (0: none).
  std::uint16_t picked{0};
  //! Where it landed (0: the table, or none).
  std::uint16_t landed{0};
  //! Robot offers answered (Yes or No), pointings made, misreads by the person.
  int offers{0};
  int pointings{0};
  int misreads{0};
  //! From the first pointing to the object's release [s].
  double time{0.0};
  bool finished{false};
};

//! The person's side of the dialogue.
class PersonAgent {
 public:
  PersonAgent(PointingWorld& world, std::vector<Wish> wishes, robots::DecisionParams decisions,
              int max_pointings = 4);
  //! Acts for the current time, seeing the robot in the dialogue's state.
  void act(const interfaces::pointing::PickAndPlaceDialogue& dialogue);
  bool done() const { return next_ >= wishes_.size() && (!finish_ || finished_); }
  //! Once every wish is done, perform the Finish gesture (the pizza's "finish pizza"), and
  //! again while the dialogue stays in initial, until the dialogue has finished.
  void finish_when_done() { finish_ = true; }
  const std::vector<WishResult>& results() const { return results_; }

 private:
  enum class Phase { Calibrating, Idle, Raised, Lowered, Waiting, Answering, Finishing };
  void point(const vpTranslationVector& target_w, double t);

  PointingWorld& world_;
  std::vector<Wish> wishes_;
  std::vector<WishResult> results_;
  robots::DecisionModel decisions_;
  int max_pointings_;
  std::size_t next_{0};
  Phase phase_{Phase::Calibrating};
  double phase_t_{0.0};
  vpTranslationVector target_w_;
  std::size_t seen_history_{0};
  std::size_t placed_seen_{0};
  bool wish_started_{false};
  bool finish_{false}, finished_{false};
  bool reach_checked_{false};
  //! 1 + the history index of the last entry into "ask", and of the one answered (0: none).
  std::size_t last_ask_{0}, answered_ask_{0};
  //! The hand is over an object when the grasp point is within this horizontal distance of
  //! its centre [m]: 5 cm, half the least distance between two objects' centres (footprint
  //! radii of at least 2.5 cm and a 5 cm gap), so that the hand is over one object at most.
  static constexpr double kOverObject = 0.05;
};

}  // namespace vistask::examples
