#pragma once
//! \file joystick_user.hpp
//! A simulated user of a Jaco-style joystick, the thesis's control condition in the
//! orientation task of §5.3.3.1 ("Direct teleoperation through JACO's built in Cartesian
//! controller driven by a joystick"): the joystick drives one mode at a time, translation
//! (x, y, z of the hand), wrist (rotations about x, y, z through the hand's point) or the
//! fingers, and a button press switches the mode. The thesis gives no model of the user
//! (thesis-interfaces.md §4.12: "A joystick baseline needs a model of mode switching; the
//! thesis gives none"); this one states each of its values, and none is fitted to the
//! thesis's results.
//!
//! The arm is a real robots::SimulatedArm commanded in Cartesian velocity: the twist of a
//! frame p on the hand (e's axes, its origin at the hand's point, e.g. the grasp point)
//! through the arm's Jacobian pseudo-inverse, within its joint speed and position limits,
//! one sampling step per command. Translations are along the base frame's axes (x_w, y_w,
//! z_w) and rotations about them through p, as the Jaco's Cartesian controller takes its
//! commands in its base frame.
//!
//! The control policy (an idealised user):
//!   in the current mode, take the axis with the largest remaining error; if it is out of
//!   tolerance, deflect the stick along it (one input, after a reaction time) and hold it
//!   at full deflection, easing off in the last step so that it stops on the target (no
//!   overshoot); then the next axis of the mode; when every axis of the mode is within
//!   tolerance and another mode's is not, press the mode button (a mode switch) and go on
//!   there. Done when the position and the orientation are both within tolerance.
//! Errors: position p_target − p, in w; orientation θu of wRp_target · wRpᵀ, in w. An
//! axis is within tolerance when its component is within tolerance / √3, so that all three
//! together are within the tolerance. A real user overshoots, hesitates, looks for the
//! right mode and corrects; this one does none of that, so its times and counts are a
//! lower bound for a person following the same policy.

#include <cstddef>
#include <string>

#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpTranslationVector.h>

#include <vistask/robots/arms/simulated_arm.hpp>

namespace vistask::examples {

enum class JoystickMode {
  Translation,  //!< x, y, z of the hand's point, in w
  Wrist,        //!< rotations about x_w, y_w, z_w through the hand's point
  Fingers,      //!< one axis: open / close
};
//! "translation", "wrist", "fingers".
const char* to_string(JoystickMode mode);

struct JoystickUserParams {
  //! Full deflection's linear speed [m/s]: 0.20 m/s, the JACO2's maximum linear arm speed
  //! in Kinova's specifications (KINOVA JACO2 assistive robotic arm, technical
  //! specifications: "maximum linear arm speed 20 cm/s").
  double linear_speed{0.20};
  //! Full deflection's angular speed [rad/s]: 48 deg/s, the JACO2's wrist actuators' speed
  //! limit (the kinova-ros README's 48 deg/s for joints 4-6, as robots::kinova_jaco()
  //! states): the hand cannot turn faster than its wrist joints do.
  double angular_speed{48.0 * 3.14159265358979323846 / 180.0};
  //! The reaction before each deflection and each mode switch [s]: 0.24 s, the Model Human
  //! Processor's simple reaction, perceive + decide + move = 100 + 70 + 70 ms (Card, Moran
  //! and Newell, The Psychology of Human-Computer Interaction, 1983, ch. 2).
  double reaction_s{0.24};
  //! A button press and release [s]: 0.2 s, the Keystroke-Level Model's BB, 0.1 s each
  //! (Card, Moran and Newell, CACM 23(7), 1980; Kieras, Using the Keystroke-Level Model to
  //! Estimate Execution Times, 1993). A mode switch costs reaction_s + button_s with the
  //! arm still. The KLM's mental preparation M (1.35 s) before a command is left out.
  double button_s{0.20};
  //! A finger action (close or open) once the stick is deflected in the finger mode [s]:
  //! 1.0 s, chosen; the study charges the same to the interface's side.
  double finger_time_s{1.0};
  //! Done when the hand's point is within this of its target [m] and its orientation
  //! within tolerance_rad [rad]: 1 cm, the bound example 10 checks the interface's reaches
  //! against, and 5 deg, chosen (a hand turned that little still closes on the object).
  double tolerance_m{0.01};
  double tolerance_rad{5.0 * 3.14159265358979323846 / 180.0};
  //! The user gives up after this much robot time in one drive_to [s], or when an axis
  //! makes no progress for stall_steps steps (a joint limit, a singularity).
  double max_time_s{300.0};
  unsigned stall_steps{10};

  //! Throws vistask::Error naming the bad value.
  void validate() const;
};

enum class JoystickStatus {
  Moved,     //!< the arm moved one step
  BadInput,  //!< a deflection not finite or outside [-1, 1], or an axis the mode lacks:
             //!< refused, the arm held still
  Limited,   //!< the arm moved, but a joint reached its position limit
};
//! "moved", "bad input", "limited".
const char* to_string(JoystickStatus status);

//! The arm under the joystick: the device, without a user.
class JoystickArm {
 public:
  //! `point_e`: the hand's point in e (the origin of p). Throws vistask::Error on invalid
  //! params.
  JoystickArm(robots::SimulatedArm& arm, const vpTranslationVector& point_e,
              const JoystickUserParams& params = {});

  //! The mode button: true when the mode changed (a switch).
  bool set_mode(JoystickMode mode);
  JoystickMode mode() const { return mode_; }
  //! One sampling step with the stick deflected along `axis` (0, 1, 2 in translation and
  //! wrist; 0 in fingers, which moves no joint) by `deflection` in [-1, 1]. Never throws:
  //! bad input is refused with BadInput and the arm stays still (zero velocity).
  JoystickStatus deflect(unsigned axis, double deflection);
  //! One step with the stick at rest: zero velocity.
  void hold();

  //! The pose of p in w.
  vpHomogeneousMatrix wMp() const;
  //! The arm's sampling step [s].
  double dt() const { return arm_.getSamplingTime(); }
  robots::SimulatedArm& arm() { return arm_; }
  const JoystickUserParams& params() const { return params_; }

 private:
  void command(const vpColVector& v_w);

  robots::SimulatedArm& arm_;
  vpHomogeneousMatrix eMp_;
  JoystickUserParams params_;
  JoystickMode mode_{JoystickMode::Translation};
};

//! What a run (or the sum of runs) took.
struct JoystickRun {
  //! Within tolerance at the end.
  bool reached{false};
  //! Deflection onsets (one per axis driven from rest, one per finger action).
  std::size_t inputs{0};
  //! Mode button presses.
  std::size_t mode_switches{0};
  //! Time the arm moved [s], and the user's reactions and button presses with the arm
  //! still [s].
  double robot_time_s{0.0};
  double user_time_s{0.0};
  //! The final errors: position [m] and orientation [rad].
  double position_error_m{0.0};
  double rotation_error_rad{0.0};
  //! Why it ended: "reached", "time limit", "stalled on <mode> axis <i>", "bad target".
  std::string status;

  double task_time_s() const { return robot_time_s + user_time_s; }
  //! Adds another run's counts and times; reached and the errors become the other's.
  JoystickRun& operator+=(const JoystickRun& other);
};

//! Position error (target − now, in w) and orientation error (θu of
//! wRp_target · wRp_nowᵀ, in w) between two poses of p.
void pose_error(const vpHomogeneousMatrix& wMp_target, const vpHomogeneousMatrix& wMp_now,
                vpTranslationVector& e_position, vpTranslationVector& e_rotation);

//! The user with the policy of the file comment.
class JoystickUser {
 public:
  //! Throws vistask::Error on invalid params.
  JoystickUser(robots::SimulatedArm& arm, const vpTranslationVector& point_e,
               const JoystickUserParams& params = {});

  //! Drives p to wMp_target (in w) by the policy. Never throws: a target that is not
  //! finite ends at once with status "bad target".
  JoystickRun drive_to(const vpHomogeneousMatrix& wMp_target);
  //! Closes or opens the fingers: a switch to the finger mode (unless in it), one input,
  //! finger_time_s of robot time.
  JoystickRun finger_action();
  //! All runs so far.
  const JoystickRun& total() const { return total_; }
  JoystickMode mode() const { return stick_.mode(); }
  const JoystickArm& stick() const { return stick_; }

 private:
  //! The mode switch with its cost, when `mode` is not the current one.
  void switch_to(JoystickMode mode, JoystickRun& run);

  JoystickArm stick_;
  JoystickRun total_;
};

}  // namespace vistask::examples
