#pragma once
//! \file dynamics/wrist_sensor.hpp
//! A six-axis force/torque sensor between an arm's last link and its tool: the true wrench
//! plus seeded Gaussian noise, through a first-order low-pass, sampled at the plant's rate.
//! No DART here; DynamicArm feeds it the contact wrench on its tool every step.

#include <random>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>

namespace vistask::robots {

//! Noise and filtering of a WristSensor.
struct WristSensorParams {
  //! Standard deviation of the noise on each force axis [N], >= 0. 0.05 N: the order of
  //! the resolution of a wrist sensor of the size of ATI's Mini45 (1/16 N).
  double force_noise{0.05};
  //! Standard deviation of the noise on each torque axis [N m], >= 0. 0.0025 N m.
  double torque_noise{0.0025};
  //! Cut-off of the first-order low-pass [Hz], > 0 and below half the sampling rate.
  //! 50 Hz: above the 25–30 Hz of the servo loops that read it, well below 1 kHz.
  double cutoff_hz{50.0};
  //! Seed of the noise.
  unsigned seed{1};
  //! Throws vistask::Error naming the bad value (dt: the sampling period [s]).
  void validate(double dt) const;
};

//! The sensor's state: the filtered reading, advanced one sample at a time.
class WristSensor {
 public:
  //! Throws vistask::Error on invalid params (WristSensorParams::validate).
  WristSensor(WristSensorParams params, double dt);

  //! One sample: the true wrench w (fx, fy, fz, tx, ty, tz) [N, N m] plus noise, low-passed:
  //! y ← y + a (w + n − y), a = dt / (dt + 1 / (2π f_c)). A w that is not 6 finite values
  //! leaves the reading unchanged and returns false.
  bool sample(const vpColVector& w);
  //! The filtered reading (zero before the first sample).
  const vpColVector& reading() const { return y_; }
  //! Back to a zero reading (a tare), the noise stream going on.
  void reset();
  const WristSensorParams& params() const { return params_; }
  //! The filter's coefficient a.
  double alpha() const { return alpha_; }

 private:
  WristSensorParams params_;
  double alpha_;
  std::mt19937 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  vpColVector y_ = vpColVector(6, 0.0);
};

//! The wrench w_a (force, then torque about a's origin, in a's axes) moved to frame b, with
//! aMb the pose of b in a: f_b = R_ba f_a, t_b = R_ba (t_a − p_ab × f_a).
vpColVector change_wrench_frame(const vpColVector& w_a, const vpHomogeneousMatrix& aMb);

}  // namespace vistask::robots
