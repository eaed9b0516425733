#pragma once
//! \file overlay.hpp
//! Overlays on camera images: marks labelled with their feature's name, and a legend box
//! that says what each mark and colour is. The image is the caller's (a rendered or a
//! grabbed frame); these only draw on it.

#include <string>
#include <utility>
#include <vector>

#include <visp3/core/vpColor.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpImagePoint.h>
#include <visp3/core/vpRGBa.h>
#include <visp3/core/vpRect.h>

#include <vistask/vs/trace.hpp>

namespace vistask::report {

//! The shapes of marks.
enum class Mark {
  Cross,   //!< a target
  Circle,  //!< a current position
  Square,  //!< a start position
  Line,    //!< a line or a trajectory
  Dot,     //!< a filled disc
};

//! The legend panel's colour: a dark blue that neither grey renderings nor the marks use,
//! so that a test can find the box.
const vpColor& legend_panel_colour();
//! The colours of the trajectories, one per tracked feature in order (cycled).
const std::vector<vpColor>& trajectory_colours();
//! The colour of targets, and of lines through features.
const vpColor& target_colour();
const vpColor& line_colour();

//! One line of a legend: a mark in its colour, and what it stands for.
struct LegendEntry {
  Mark mark{Mark::Cross};
  vpColor colour;
  std::string text;
};

//! Draws a mark of `size` pixels centred at p, clipped to the image.
void draw_mark(vpImage<vpRGBa>& I, Mark mark, const vpImagePoint& p, const vpColor& colour,
               unsigned size = 12, unsigned thickness = 2);
//! The size (height, width) of a text drawn by draw_text [px].
vpImagePoint text_size(const std::string& text);
//! Writes text with its top-left corner at `at` (kept inside the image), on the panel colour.
void draw_text(vpImage<vpRGBa>& I, const std::string& text, const vpImagePoint& at,
               const vpColor& colour);
//! Draws a segment clipped to the image, dotted if asked.
void draw_segment(vpImage<vpRGBa>& I, vpImagePoint a, vpImagePoint b, const vpColor& colour,
                  unsigned thickness = 1, bool dotted = false);

//! Where a legend goes.
enum class Corner { TopLeft, TopRight, BottomLeft, BottomRight };

//! The box draw_legend would draw.
vpRect legend_box(const vpImage<vpRGBa>& I, const std::vector<LegendEntry>& entries,
                  const std::string& title = {}, Corner corner = Corner::TopRight);
//! Draws a legend box (the panel colour, a white title line if given, one line per entry with
//! its mark) in a corner of the image; returns the box drawn.
vpRect draw_legend(vpImage<vpRGBa>& I, const std::vector<LegendEntry>& entries,
                   const std::string& title = {}, Corner corner = Corner::TopRight);

//! What to draw of a servo run in one camera's image.
struct FeatureOverlay {
  //! Features whose trajectory over the trace is drawn, each in its colour of
  //! trajectory_colours(): the path, a square at the start, a circle at the last position,
  //! and the feature's name beside it.
  std::vector<std::string> tracked;
  //! Observed features that are targets (a point-to-point's b): crosses, labelled.
  std::vector<std::string> targets;
  //! Desired positions that are not observations (constant targets), with their names.
  std::vector<std::pair<std::string, vpImagePoint>> desired;
  //! Lines through two observed features, labelled "a-b".
  std::vector<std::pair<std::string, std::string>> lines;
};

//! Draws the overlay from camera `camera` of the trace (its last observation, and the
//! trajectories over every step), the labels, and a legend titled `caption` (each tracked
//! feature's colour, target, start, current, line) in the corner that hides the fewest of the
//! run's observed points. Returns the legend's box.
vpRect draw_feature_overlay(vpImage<vpRGBa>& I, const vs::Trace& trace, std::size_t camera,
                            const FeatureOverlay& overlay, const std::string& caption);

}  // namespace vistask::report
