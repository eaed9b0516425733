#pragma once
//! \file display/view_image.hpp
//! The view model drawn on a view's colour image: what the user sees, for the vpDisplayX
//! window and for reports that keep "the overlays as the user saw them" as PNG images.
//! Only the overlays of the named view are drawn; texts go through the report module's
//! draw_text (light text on its dark blue panel, report::legend_panel_colour()).
//!
//! Pixel geometry, so that a test can read the pixels back. A pixel (u, v) belongs to a disc
//! or a ring when its distance d to the overlay's centre `at` satisfies
//!  - ObjectRing: |d − radius_px| ≤ ring_thickness_px / 2 (default 3 px thick: the pixels
//!    at (u ± r, v) and (u, v ± r) are the ring's colour), the inside left as it was;
//!  - ClickPoint, CursorRing, GraspPoint, Reachability, TrajectoryStep: d ≤ radius_px
//!    (filled discs); a highlighted grasp point or trajectory step also gets a white ring
//!    |d − (radius_px + highlight_gap_px)| ≤ 1;
//!  - TrajectoryStep: consecutive steps (by index) are joined by a 1 px yellow segment;
//!  - ModeLabel: the box [at.u, at.u + width_px) × [at.v, at.v + height_px) filled with its
//!    colour (blue; red when highlighted), the label's text inside it from
//!    (at.u + label_pad_px, at.v + label_pad_px);
//!  - PresetIcon: the box's outline, 2 px (4 px when highlighted), its text below it;
//!  - RobotState, Status, CompliantAction, Distance, Text: the text with its top-left corner
//!    at `at` (the core puts the robot line at (10, height − 24) and the status line at
//!    (10, 10)), moved inside the image when it would leave it; RobotState reads
//!    "robot: <text>". CompliantAction and Distance also put a 2 px cross of 12 px at `at`
//!    and their text 10 px right of and below it.
//!
//! Layers, bottom to top: trajectory segments and steps, object rings, the cursor's ring,
//! grasp points, the click point, the reachability dot (on top of its grasp point: its
//! centre pixel is the dot's colour), preset icons, the mode label, then the texts. Every
//! shape is clipped to the image: an overlay partly or wholly outside draws what falls inside, and
//! one at a non-finite position draws nothing.

#include <string>

#include <visp3/core/vpColor.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpRGBa.h>

#include <vistask/interfaces/display/view_model.hpp>

namespace vistask::interfaces::display {

//! How the overlays are drawn [px].
struct RenderParams {
  //! The thickness of an object ring, centred on its radius [px].
  double ring_thickness_px{3.0};
  //! The gap between a highlighted dot and the white ring around it [px].
  double highlight_gap_px{3.0};
  //! The mode label's text inset from the box's top-left corner [px].
  double label_pad_px{8.0};

  //! Throws vistask::Error naming the bad value (a thickness not positive or not finite, a
  //! negative gap or pad).
  void validate() const;
};

//! The colour an OverlayColour is drawn in: green (0, 200, 0), red (230, 0, 0), blue
//! (0, 90, 255), purple (170, 0, 220), grey (150, 150, 150), white, yellow (255, 220, 0).
vpColor overlay_colour(OverlayColour colour);

enum class RenderStatus {
  Ok,
  EmptyImage,  //!< the image has no pixels: nothing drawn
};
const char* to_string(RenderStatus status);

//! Draws the overlays of `vm` that belong to `view` on I, in place. A per-cycle call: it
//! never throws (the parameters are validated by the caller, or by render_view).
RenderStatus draw_view(vpImage<vpRGBa>& I, const ViewModel& vm,
                       const std::string& view = kSceneView, const RenderParams& params = {});

//! A copy of `image` with the overlays of `vm` that belong to `view`. Throws vistask::Error
//! for an empty image (naming the view and its size) or invalid params.
vpImage<vpRGBa> render_view(const vpImage<vpRGBa>& image, const ViewModel& vm,
                            const std::string& view = kSceneView, const RenderParams& params = {});

}  // namespace vistask::interfaces::display
