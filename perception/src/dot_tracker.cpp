#include <vistask/perception/dot_tracker.hpp>

#include <algorithm>
#include <cmath>
#include <exception>
#include <set>

#include <vistask/core/error.hpp>

namespace vistask::perception {

namespace {

void check_range(const char* name, double value, double lo, bool lo_open, double hi) {
  const bool ok = std::isfinite(value) && (lo_open ? value > lo : value >= lo) && value <= hi;
  if (!ok)
    throw Error(std::string("DotTrackerParams: ") + name + " = " + format_value(value) +
                " is outside " + (lo_open ? "(" : "[") + format_value(lo) + ", " +
                format_value(hi) + "]");
}

bool inside(const vpImage<unsigned char>& I, const vpImagePoint& p) {
  return std::isfinite(p.get_u()) && std::isfinite(p.get_v()) && p.get_u() >= 0.0 &&
         p.get_v() >= 0.0 && p.get_u() <= I.getWidth() - 1.0 && p.get_v() <= I.getHeight() - 1.0;
}

//! A blob is a whole dot when its bounding box stays off the image border: a blob clipped
//! by the border has a biased cog, and a seed on the background grows to the whole image.
bool whole(const vpImage<unsigned char>& I, const vpDot2& blob) {
  const vpRect box = blob.getBBox();
  return box.getLeft() > 0.0 && box.getTop() > 0.0 && box.getRight() < I.getWidth() - 1.0 &&
         box.getBottom() < I.getHeight() - 1.0;
}

}  // namespace

void DotTrackerParams::validate() const {
  check_range("grey_level_precision", grey_level_precision, 0.0, true, 1.0);
  check_range("size_precision", size_precision, 0.0, false, 1.0);
  check_range("ellipsoid_shape_precision", ellipsoid_shape_precision, 0.0, false, 1.0);
  check_range("ellipsoid_bad_points_percentage", ellipsoid_bad_points_percentage, 0.0, false, 1.0);
  check_range("max_size_search_distance_precision", max_size_search_distance_precision, 0.0, true,
              1.0);
  if (max_jump_px == 0) throw Error("DotTrackerParams: max_jump_px = 0 must be positive");
  if (!std::isfinite(min_separation_px) || min_separation_px < 0.0)
    throw Error("DotTrackerParams: min_separation_px = " + format_value(min_separation_px) +
                " must be finite and >= 0");
}

DotTracker::DotTracker(const DotTrackerParams& params) : params_(params) {
  params_.validate();
}

void DotTracker::configure(vpDot2& blob) const {
  blob.setGraphics(false);
  blob.setComputeMoments(false);
  blob.setGrayLevelPrecision(params_.grey_level_precision);
  blob.setSizePrecision(params_.size_precision);
  blob.setEllipsoidShapePrecision(params_.ellipsoid_shape_precision);
  blob.setEllipsoidBadPointsPercentage(params_.ellipsoid_bad_points_percentage);
  blob.setMaxSizeSearchDistancePrecision(params_.max_size_search_distance_precision);
}

TrackResult DotTracker::init(const vpImage<unsigned char>& I,
                             const std::vector<NamedPoint>& seeds) {
  std::set<std::string> names;
  for (const auto& s : seeds) {
    if (s.first.empty()) throw Error("DotTracker::init: empty dot name");
    if (!names.insert(s.first).second)
      throw Error("DotTracker::init: dot name '" + s.first + "' repeated");
  }
  dots_.clear();
  dots_.reserve(seeds.size());
  for (const auto& s : seeds) {
    Dot d;
    d.name = s.first;
    configure(d.blob);
    if (I.getSize() > 0 && inside(I, s.second)) {
      try {
        d.blob.initTracking(I, s.second);
        d.cog = d.blob.getCog();
        d.tracked = inside(I, d.cog) && whole(I, d.blob);
      } catch (...) {
        d.tracked = false;
      }
    }
    dots_.push_back(std::move(d));
  }
  std::sort(dots_.begin(), dots_.end(), [](const Dot& a, const Dot& b) { return a.name < b.name; });
  return result();
}

TrackResult DotTracker::track(const vpImage<unsigned char>& I) {
  if (I.getSize() == 0) {
    for (Dot& d : dots_) d.tracked = false;
    return result();
  }
  const double max_jump = static_cast<double>(params_.max_jump_px);
  for (Dot& d : dots_) {
    if (!d.tracked) continue;
    try {
      d.blob.track(I);
      const vpImagePoint cog = d.blob.getCog();
      if (!inside(I, cog) || !whole(I, d.blob) || vpImagePoint::distance(cog, d.cog) > max_jump) {
        d.tracked = false;
      } else {
        d.cog = cog;
      }
    } catch (...) {
      d.tracked = false;
    }
  }
  // Two dots on one blob: one of them has swapped identity, and which cannot be told.
  for (std::size_t i = 0; i < dots_.size(); ++i) {
    for (std::size_t j = i + 1; j < dots_.size(); ++j) {
      if (!dots_[i].tracked && !dots_[j].tracked) continue;
      if (dots_[i].tracked && dots_[j].tracked &&
          vpImagePoint::distance(dots_[i].cog, dots_[j].cog) < params_.min_separation_px) {
        dots_[i].tracked = false;
        dots_[j].tracked = false;
      }
    }
  }
  return result();
}

std::optional<vpImagePoint> DotTracker::cog(const std::string& name) const {
  for (const Dot& d : dots_)
    if (d.name == name && d.tracked) return d.cog;
  return std::nullopt;
}

TrackResult DotTracker::result() const {
  TrackResult r;
  for (const Dot& d : dots_) {
    if (d.tracked)
      r.tracked.emplace_back(d.name, d.cog);
    else
      r.lost.push_back(d.name);
  }
  return r;
}

}  // namespace vistask::perception
