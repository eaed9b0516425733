#pragma once
//! \file display/input_event.hpp
//! What a user of the display interface does, as values (thesis §5.2.1): a click or a
//! hover at a pixel of a named view (the mouse pad of pilot user 2), a joystick sample
//! whose magnitude in any direction is what counts (pilot user 1's single trigger), a
//! mode cycle (a click on the mode label), confirm and cancel. Every event carries the
//! time it happened on the loop's clock [s]; the core holds no clock of its own.

#include <optional>
#include <string>

#include <visp3/core/vpImagePoint.h>

namespace vistask::interfaces::display {

enum class InputKind {
  Click,      //!< a click at `pixel` in `view`
  Hover,      //!< the pointer over `pixel` in `view`, no click
  Joystick,   //!< one joystick sample: its deflection `magnitude`, in any direction
  ModeCycle,  //!< the next mode (the mode label clicked, or a key)
  Confirm,    //!< go on: select the highlighted item, commit, continue a paused trajectory
  Cancel,     //!< stop: the arm stops in the same step, the selection is dropped
};

//! "click", "hover", "joystick", "cycle", "confirm", "cancel": the words of the event file.
const char* to_string(InputKind kind);
//! The kind named by one of those words, none for another.
std::optional<InputKind> input_kind_from_string(const std::string& word);

//! The view of the scene camera (the RGB-D sensor's registered colour image).
inline const std::string kSceneView = "scene";

struct InputEvent {
  InputKind kind{InputKind::Confirm};
  //! When it happened, on the loop's clock [s].
  double time{0.0};
  //! Click and Hover: the view and the pixel (u column, v row) [px].
  std::string view{kSceneView};
  vpImagePoint pixel;
  //! Joystick: the deflection, 0 at rest, 1 at full throw (a button press is 1).
  double magnitude{0.0};

  static InputEvent click(double time, double u, double v, std::string view = kSceneView);
  static InputEvent hover(double time, double u, double v, std::string view = kSceneView);
  static InputEvent joystick(double time, double magnitude);
  static InputEvent cycle(double time) { return simple(InputKind::ModeCycle, time); }
  static InputEvent confirm(double time) { return simple(InputKind::Confirm, time); }
  static InputEvent cancel(double time) { return simple(InputKind::Cancel, time); }
  static InputEvent simple(InputKind kind, double time);
};

}  // namespace vistask::interfaces::display
