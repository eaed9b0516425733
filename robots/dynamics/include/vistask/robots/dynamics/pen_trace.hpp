#pragma once
//! \file dynamics/pen_trace.hpp
//! The line a tool draws: the points where it touched a surface, step after step.

#include <optional>
#include <string>
#include <vector>

#include <visp3/core/vpTranslationVector.h>

#include <vistask/robots/dynamics/dynamic_world.hpp>

namespace vistask::robots {

//! Where the tool touched a surface in one step.
struct TracePoint {
  double time{0.0};             //!< simulated time [s]
  vpTranslationVector point_f;  //!< the mean of the step's contact points [m]
  std::string surface;          //!< the surface touched
};

//! The tool's contact with the world in the last step: the mean of its contact points on
//! the first surface it touches, and that surface; none without contact.
std::optional<TracePoint> tool_contact(const DynamicWorld& world);

//! The drawn line: call record() after every step; a point is kept when the tool touches a
//! surface and has moved at least `spacing` [m] from the last kept point (the first
//! contact is always kept). Lifting the tool for `lift_time` [s] or more ends a stroke:
//! strokes() separates them. A rigid contact that is pressed chatters (found in one step,
//! corrected out of contact in the next); 20 ms without contact is a lift, shorter gaps
//! are chatter.
class PenTrace {
 public:
  //! spacing >= 0 and lift_time >= 0, finite (throws vistask::Error naming them).
  explicit PenTrace(double spacing = 0.0005, double lift_time = 0.02);
  //! Records the last step of `world`; true when a point was kept.
  bool record(const DynamicWorld& world);
  //! Every kept point, in order.
  const std::vector<TracePoint>& points() const { return points_; }
  //! The strokes: runs of points drawn without lifting the tool, as index ranges
  //! [first, last) into points().
  const std::vector<std::pair<std::size_t, std::size_t>>& strokes() const { return strokes_; }
  //! Length of the drawn line [m]: the sum of the strokes' polyline lengths.
  double length() const;

 private:
  double spacing_, lift_time_;
  double last_contact_{-1.0};  // time of the last contact, < 0 before any
  std::vector<TracePoint> points_;
  std::vector<std::pair<std::size_t, std::size_t>> strokes_;
};

}  // namespace vistask::robots
