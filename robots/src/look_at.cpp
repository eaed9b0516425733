#include <vistask/robots/look_at.hpp>

#include <visp3/core/vpRotationMatrix.h>

#include <vistask/core/error.hpp>

namespace vistask::robots {

vpHomogeneousMatrix look_at(const vpTranslationVector& eye_w, const vpTranslationVector& target_w,
                            const vpTranslationVector& up_w) {
  vpTranslationVector z = target_w - eye_w;
  if (z.frobeniusNorm() < 1e-12) throw Error("look_at: eye and target coincide");
  z /= z.frobeniusNorm();
  // y_c points down in the image, so x_c = y_c x z_c = (-up) x z = z x up.
  vpTranslationVector x = vpTranslationVector::cross(z, up_w);
  if (x.frobeniusNorm() < 1e-9 * up_w.frobeniusNorm() || up_w.frobeniusNorm() < 1e-12) {
    throw Error("look_at: up_w is parallel to the viewing direction (or zero)");
  }
  x /= x.frobeniusNorm();
  const vpTranslationVector y = vpTranslationVector::cross(z, x);
  vpRotationMatrix wRc;
  for (unsigned r = 0; r < 3; ++r) {
    wRc[r][0] = x[r];
    wRc[r][1] = y[r];
    wRc[r][2] = z[r];
  }
  return vpHomogeneousMatrix(eye_w, wRc);
}

}  // namespace vistask::robots
