#pragma once
//! \file look_at.hpp
//! Camera placement by eye, target and up direction.

#include <string>

#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpTranslationVector.h>

#include <vistask/core/error.hpp>
#include <vistask/core/rotation.hpp>

namespace vistask {

namespace detail {
inline std::string to_text(const vpTranslationVector& v) {
  return "(" + format_value(v[0]) + ", " + format_value(v[1]) + ", " + format_value(v[2]) + ")";
}
}  // namespace detail

//! The pose wMc of a camera at eye_w looking at target_w (all in w): z_c points at the
//! target, x_c is right and y_c down in the image (ViSP camera frame), with up_w showing
//! up in the image. Throws vistask::Error when eye and target coincide or up_w is
//! parallel to the viewing direction (or zero).
inline vpHomogeneousMatrix look_at(const vpTranslationVector& eye_w,
                                   const vpTranslationVector& target_w,
                                   const vpTranslationVector& up_w = vpTranslationVector(0, 0, 1)) {
  vpTranslationVector z = target_w - eye_w;
  if (z.frobeniusNorm() < 1e-12) {
    throw Error("look_at: eye " + detail::to_text(eye_w) + " and target " +
                detail::to_text(target_w) + " coincide");
  }
  z /= z.frobeniusNorm();
  // y_c points down in the image, so x_c = y_c x z_c = (-up) x z = z x up.
  vpTranslationVector x = vpTranslationVector::cross(z, up_w);
  if (x.frobeniusNorm() < 1e-9 * up_w.frobeniusNorm() || up_w.frobeniusNorm() < 1e-12) {
    throw Error("look_at: up_w " + detail::to_text(up_w) +
                " is parallel to the viewing direction " + detail::to_text(z) + " (or zero)");
  }
  x /= x.frobeniusNorm();
  const vpTranslationVector y = vpTranslationVector::cross(z, x);
  return vpHomogeneousMatrix(eye_w, rotation_from_axes(x, y, z));
}

}  // namespace vistask
