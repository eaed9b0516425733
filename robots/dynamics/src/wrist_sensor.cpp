#include <vistask/robots/dynamics/wrist_sensor.hpp>

#include <cmath>
#include <string>

#include <visp3/core/vpMath.h>

#include <vistask/core/error.hpp>

namespace vistask::robots {

void WristSensorParams::validate(double dt) const {
  if (!(std::isfinite(force_noise) && force_noise >= 0.0))
    throw Error("WristSensorParams::force_noise = " + std::to_string(force_noise) +
                " N must be finite and >= 0");
  if (!(std::isfinite(torque_noise) && torque_noise >= 0.0))
    throw Error("WristSensorParams::torque_noise = " + std::to_string(torque_noise) +
                " N m must be finite and >= 0");
  if (!(std::isfinite(dt) && dt > 0.0))
    throw Error("WristSensor: the sampling period " + std::to_string(dt) + " s must be > 0");
  if (!(std::isfinite(cutoff_hz) && cutoff_hz > 0.0 && cutoff_hz < 0.5 / dt))
    throw Error("WristSensorParams::cutoff_hz = " + std::to_string(cutoff_hz) +
                " Hz must be > 0 and below half the sampling rate (" + std::to_string(0.5 / dt) +
                " Hz)");
}

WristSensor::WristSensor(WristSensorParams params, double dt)
    : params_((params.validate(dt), params)),
      alpha_(dt / (dt + 1.0 / (2.0 * M_PI * params.cutoff_hz))),
      rng_(params.seed) {}

bool WristSensor::sample(const vpColVector& w) {
  if (w.size() != 6) return false;
  for (unsigned i = 0; i < 6; ++i)
    if (!std::isfinite(w[i])) return false;
  for (unsigned i = 0; i < 6; ++i) {
    const double sigma = i < 3 ? params_.force_noise : params_.torque_noise;
    const double x = w[i] + sigma * normal_(rng_);
    y_[i] += alpha_ * (x - y_[i]);
  }
  return true;
}

void WristSensor::reset() {
  y_ = 0.0;
}

vpColVector change_wrench_frame(const vpColVector& w_a, const vpHomogeneousMatrix& aMb) {
  if (w_a.size() != 6)
    throw Error("change_wrench_frame: the wrench has " + std::to_string(w_a.size()) +
                " entries, not 6");
  const vpRotationMatrix aRb = aMb.getRotationMatrix();
  const vpTranslationVector p = aMb.getTranslationVector();
  const vpColVector f{w_a[0], w_a[1], w_a[2]};
  vpColVector t{w_a[3], w_a[4], w_a[5]};
  // Torque about b's origin, still in a's axes: t - p x f.
  t[0] -= p[1] * f[2] - p[2] * f[1];
  t[1] -= p[2] * f[0] - p[0] * f[2];
  t[2] -= p[0] * f[1] - p[1] * f[0];
  const vpRotationMatrix bRa = aRb.t();
  vpColVector out(6);
  for (unsigned r = 0; r < 3; ++r) {
    out[r] = bRa[r][0] * f[0] + bRa[r][1] * f[1] + bRa[r][2] * f[2];
    out[r + 3] = bRa[r][0] * t[0] + bRa[r][1] * t[1] + bRa[r][2] * t[2];
  }
  return out;
}

}  // namespace vistask::robots
