#pragma once
//! \file rotation.hpp
//! Rotations built from a frame's axes.

#include <visp3/core/vpRotationMatrix.h>
#include <visp3/core/vpTranslationVector.h>

namespace vistask {

//! The rotation aRb whose columns are the axes x_b, y_b, z_b of frame b expressed in a.
//! The axes are taken as given: the caller makes them orthonormal and right-handed
//! (z_b = x_b x y_b).
inline vpRotationMatrix rotation_from_axes(const vpTranslationVector& x_a,
                                           const vpTranslationVector& y_a,
                                           const vpTranslationVector& z_a) {
  vpRotationMatrix aRb;
  for (unsigned r = 0; r < 3; ++r) {
    aRb[r][0] = x_a[r];
    aRb[r][1] = y_a[r];
    aRb[r][2] = z_a[r];
  }
  return aRb;
}

}  // namespace vistask
