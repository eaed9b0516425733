#pragma once
//! \file dot_tracker.hpp
//! Dot tracking with ViSP's vpDot2 that turns images into named image points, keeping each
//! dot's identity across frames and reporting loss.
//!
//! Each named dot is a vpDot2 initialised at a seed pixel inside the dot. Every frame,
//! track() moves each dot with vpDot2::track and reads its centre of gravity (the area
//! centroid of the thresholded blob, in vistask's pixel convention: the top-left pixel
//! centre is (0, 0)). A dot is lost, and stays lost until the next init(), when vpDot2
//! fails (throws), when its cog jumps more than max_jump_px from the last one (vpDot2's
//! search around a vanished dot can latch onto a neighbour: an identity swap), or when it
//! lands on the same blob as another dot, or when its blob touches the image border (a
//! clipped dot's cog is biased; a seed on the background grows to the whole image).

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <visp3/blob/vpDot2.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpImagePoint.h>

namespace vistask::perception {

//! A named image point: a dot's name and its pixel position [px].
using NamedPoint = std::pair<std::string, vpImagePoint>;

//! Configuration of a DotTracker (the vpDot2 setters of the same names).
struct DotTrackerParams {
  //! vpDot2::setGrayLevelPrecision, in (0, 1]: how far from the seed grey the dot's
  //! threshold sits (1: only the seed's grey level).
  double grey_level_precision{0.8};
  //! vpDot2::setSizePrecision, in [0, 1]: how much the dot's size may change between
  //! frames (0: any change).
  double size_precision{0.65};
  //! vpDot2::setEllipsoidShapePrecision, in [0, 1]: how closely the blob must be an
  //! ellipse (0: any shape).
  double ellipsoid_shape_precision{0.65};
  //! vpDot2::setEllipsoidBadPointsPercentage, in [0, 1]: share of ellipse test points
  //! allowed to fail.
  double ellipsoid_bad_points_percentage{0.0};
  //! vpDot2::setMaxSizeSearchDistancePrecision, in (0, 1]: how far around the last
  //! position a lost dot is searched for.
  double max_size_search_distance_precision{0.65};
  //! A dot whose cog moves more than this between two frames is declared lost [px], > 0.
  unsigned max_jump_px{10};
  //! Two tracked dots closer than this are both declared lost [px], >= 0.
  double min_separation_px{2.0};

  //! Throws vistask::Error naming the bad value (outside the ranges above, non-finite).
  void validate() const;
};

//! Result of DotTracker::init or DotTracker::track.
struct TrackResult {
  //! The dots tracked after the call, each with its cog [px], in name order.
  std::vector<NamedPoint> tracked;
  //! Names of the dots not tracked after the call (lost now or earlier, or not
  //! initialised), in name order.
  std::vector<std::string> lost;

  //! True when every dot is tracked.
  bool ok() const { return lost.empty(); }
};

//! A set of named vpDot2 trackers. init() and the constructor validate and may throw;
//! track() and the accessors never throw.
class DotTracker {
 public:
  //! Validates the parameters (throws vistask::Error).
  explicit DotTracker(const DotTrackerParams& params = {});

  //! Forgets every dot, then initialises each named dot at its seed pixel
  //! (vpDot2::initTracking). A dot whose initialisation fails (the seed is outside the
  //! image or not on a dot) is reported lost. Throws vistask::Error on an empty or
  //! repeated name; image problems never throw.
  TrackResult init(const vpImage<unsigned char>& I, const std::vector<NamedPoint>& seeds);

  //! Tracks every dot still tracked in the next image. Never throws.
  TrackResult track(const vpImage<unsigned char>& I);

  //! The cog of a tracked dot [px], or nothing when it is lost or unknown.
  std::optional<vpImagePoint> cog(const std::string& name) const;
  //! Number of dots (tracked or lost) since the last init().
  std::size_t size() const { return dots_.size(); }
  //! The parameters.
  const DotTrackerParams& params() const { return params_; }

 private:
  struct Dot {
    std::string name;
    vpDot2 blob;
    vpImagePoint cog;
    bool tracked{false};
  };
  void configure(vpDot2& blob) const;
  TrackResult result() const;

  DotTrackerParams params_;
  std::vector<Dot> dots_;  // in name order
};

}  // namespace vistask::perception
