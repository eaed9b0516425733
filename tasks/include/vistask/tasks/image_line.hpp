#pragma once
//! \file image_line.hpp
//! Homogeneous image lines l = (a, b, c), normalised so that a^2 + b^2 = 1: then for a pixel
//! p = (u, v, 1) the product p . l is the signed distance of p from the line, in pixels.

#include <optional>

#include <visp3/core/vpImagePoint.h>

namespace vistask::tasks {

//! An oriented line in the image plane, in pixel coordinates (u right, v down).
class ImageLine {
 public:
  //! The line through pixels `from` and `to`, oriented from `from` to `to`; the signed
  //! distance is positive to the left of that direction in (u, v) coordinates. Returns
  //! nothing when the points are closer than `min_separation_px`.
  static std::optional<ImageLine> through(const vpImagePoint& from, const vpImagePoint& to,
                                          double min_separation_px = 1e-9);

  //! The line through two pixels; throws vistask::Error naming the points when they
  //! coincide (a configuration error, not a per-cycle one).
  static ImageLine through_or_throw(const vpImagePoint& from, const vpImagePoint& to);

  //! Signed distance of pixel p from the line [px].
  double signed_distance(const vpImagePoint& p) const {
    return a_ * p.get_u() + b_ * p.get_v() + c_;
  }

  double a() const { return a_; }
  double b() const { return b_; }
  double c() const { return c_; }
  //! Unit direction (du, dv) of the line.
  double du() const { return -b_; }
  double dv() const { return a_; }

 private:
  ImageLine(double a, double b, double c) : a_(a), b_(b), c_(c) {}
  double a_, b_, c_;
};

}  // namespace vistask::tasks
