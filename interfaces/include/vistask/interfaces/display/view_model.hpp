#pragma once
//! \file display/view_model.hpp
//! What the display interface shows, as data: a list of overlays on the named views, for
//! a front end to draw (the vpDisplayX window, a report's PNG images) or a test to read.
//! Nothing here draws. The colours are the thesis's (Figs 5.3, 5.4, 5.7): detected objects
//! in green rings, the highlighted or selected one in red, the grasp cursor's points blue,
//! the reachability dot green or red, the mode label blue.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <visp3/core/vpImagePoint.h>

#include <vistask/interfaces/display/input_event.hpp>
#include <vistask/interfaces/display/mode.hpp>

namespace vistask::interfaces::display {

enum class OverlayKind {
  ObjectRing,       //!< a detected object (index: its index in the scene's objects)
  ClickPoint,       //!< the 3D point of the last click, projected (the red sphere, Fig. 5.7B)
  CursorRing,       //!< a sphere of the grasp cursor's ring (index: its number from Θ = 0)
  GraspPoint,       //!< an approach of the grasp cursor (index: the approach)
  Reachability,     //!< the dot telling whether the highlighted approach is reachable
  ModeLabel,        //!< the mode's label, a box at the top right; clicking it cycles (1D
                    //!< list: the list's last item, red when highlighted)
  TrajectoryStep,   //!< a waypoint of the step-through trajectory (index: its number)
  CompliantAction,  //!< Compliant: the action offered (text "pull/push" or "rotate")
  RobotState,       //!< what the arm is doing, as text
  Status,           //!< the last refusal or outcome, as text (empty: none)
  PresetIcon,       //!< a stored pose's thumbnail (filled in by the presets)
  Distance,         //!< a measured distance (filled in by the click distances)
  Text,             //!< any other text a decorator adds
};
const char* to_string(OverlayKind kind);

enum class OverlayColour { Green, Red, Blue, Purple, Grey, White, Yellow };
const char* to_string(OverlayColour colour);

struct Overlay {
  OverlayKind kind{OverlayKind::Text};
  OverlayColour colour{OverlayColour::White};
  std::string view{kSceneView};
  //! Centre of a ring or a dot, top-left corner of a box or a text [px].
  vpImagePoint at;
  //! Rings and dots [px].
  double radius_px{0.0};
  //! Boxes [px].
  double width_px{0.0};
  double height_px{0.0};
  std::string text;
  //! Highlighted (the list's current item, the hovered grasp point, the next waypoint).
  bool highlighted{false};
  //! What it stands for: an object, an approach or a waypoint index.
  std::optional<std::size_t> index;
};

struct ViewModel {
  Mode mode{Mode::List};
  //! The interface's state ("click/cursor", "pick/paused", ...).
  std::string state;
  //! What the arm is doing: "still", "moving", "paused", "at the pre-grasp", ...
  std::string robot;
  //! The last status in words (empty when none).
  std::string status;
  std::vector<Overlay> overlays;

  //! The overlays of a kind, in order.
  std::vector<Overlay> of(OverlayKind kind) const;
  //! The first overlay of a kind with this index, if any.
  std::optional<Overlay> find(OverlayKind kind, std::size_t index) const;
};

}  // namespace vistask::interfaces::display
