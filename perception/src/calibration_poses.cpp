#include <vistask/perception/calibration_poses.hpp>

#include <cmath>
#include <string>

#include <visp3/core/vpRotationMatrix.h>
#include <visp3/core/vpTranslationVector.h>

#include <vistask/core/error.hpp>
#include <vistask/core/random.hpp>
#include <vistask/core/rotation.hpp>

namespace vistask::perception {

void CalibrationPoseParams::validate() const {
  if (count < 1) throw Error("CalibrationPoseParams::count must be at least 1, got 0");
  if (!std::isfinite(radius) || radius <= 0.0)
    throw Error("CalibrationPoseParams::radius must be positive, got " + std::to_string(radius));
  if (!std::isfinite(max_tilt_rad) || max_tilt_rad < 0.0 || max_tilt_rad >= M_PI / 2)
    throw Error("CalibrationPoseParams::max_tilt_rad must be in [0, pi/2), got " +
                std::to_string(max_tilt_rad));
  if (!std::isfinite(max_roll_rad) || max_roll_rad < 0.0 || max_roll_rad > M_PI)
    throw Error("CalibrationPoseParams::max_roll_rad must be in [0, pi], got " +
                std::to_string(max_roll_rad));
  if (!std::isfinite(radius_jitter) || radius_jitter < 0.0 || radius_jitter >= 1.0)
    throw Error("CalibrationPoseParams::radius_jitter must be in [0, 1), got " +
                std::to_string(radius_jitter));
}

std::vector<vpHomogeneousMatrix> calibration_poses(const vpHomogeneousMatrix& look_target_w,
                                                   const CalibrationPoseParams& params) {
  params.validate();
  Rng rng(params.seed);
  auto unit = [&rng] { return rng.uniform(-1.0, 1.0); };
  const double golden_angle = M_PI * (3.0 - std::sqrt(5.0));
  const double azimuth0 = M_PI * unit();
  const vpRotationMatrix wRo = look_target_w.getRotationMatrix();
  const vpTranslationVector o_w = look_target_w.getTranslationVector();
  const double cos_max = std::cos(params.max_tilt_rad);

  std::vector<vpHomogeneousMatrix> poses;
  poses.reserve(params.count);
  for (unsigned k = 0; k < params.count; ++k) {
    // Fibonacci spiral on the cap: equal areas per point, so evenly spread directions.
    const double cos_tilt = 1.0 - (1.0 - cos_max) * (k + 0.5) / params.count;
    const double sin_tilt = std::sqrt(std::max(0.0, 1.0 - cos_tilt * cos_tilt));
    const double azimuth = azimuth0 + golden_angle * k;
    const vpTranslationVector d_o(sin_tilt * std::cos(azimuth), sin_tilt * std::sin(azimuth),
                                  cos_tilt);
    const vpTranslationVector d_w = wRo * d_o;  // from the target towards the viewpoint
    const double r = params.radius * (1.0 + params.radius_jitter * unit());
    const double roll = params.max_roll_rad * unit();

    // z_v towards the target, x_v the target's x made orthogonal to z_v.
    const vpTranslationVector z = d_w * -1.0;
    const vpTranslationVector x_o(wRo[0][0], wRo[1][0], wRo[2][0]);
    const double x_dot_z = x_o[0] * z[0] + x_o[1] * z[1] + x_o[2] * z[2];
    vpTranslationVector x = x_o - z * x_dot_z;
    x = x * (1.0 / x.frobeniusNorm());
    const vpTranslationVector y = vpTranslationVector::cross(z, x);
    // theta-u: roll about z_v
    const vpRotationMatrix wRv = rotation_from_axes(x, y, z) * vpRotationMatrix(0.0, 0.0, roll);
    poses.emplace_back(o_w + d_w * r, wRv);
  }
  return poses;
}

}  // namespace vistask::perception
