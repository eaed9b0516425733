#pragma once
//! \file admittance.hpp
//! An admittance: the twist of a virtual mass-spring-damper driven by a measured wrench,
//!   M a + D v + K x = w,
//! per axis of the commanded frame (forces [N] and torques [N m] in, twist (v [m/s],
//! ω [rad/s]) out). Added to the servo twist in CommandMode::Admittance, it lets a
//! velocity-controlled arm yield to contact (compliant pull and push, path fixtures).

#include <functional>

#include <visp3/core/vpColVector.h>

namespace vistask::vs {

//! Reads the wrench (fx, fy, fz, tx, ty, tz) acting on the commanded frame, expressed in
//! it; false when no reading could be made.
using WrenchSensor = std::function<bool(vpColVector& wrench)>;

struct AdmittanceParams {
  //! Virtual mass and inertia per axis [kg, kg m²], each > 0 (size 6).
  vpColVector mass = vpColVector(6, 2.0);
  //! Damping per axis [N s/m, N m s/rad], each >= 0 (size 6).
  vpColVector damping = vpColVector(6, 40.0);
  //! Stiffness per axis [N/m, N m/rad], each >= 0 (size 6); 0 lets the frame drift with
  //! the wrench (pure damping).
  vpColVector stiffness = vpColVector(6, 0.0);
  //! Throws vistask::Error naming the bad value. With a step dt > 0 [s], also an axis that
  //! the semi-implicit Euler step below would make unstable at that step: stable when
  //! dt D / M < 2 and dt² K / M + 2 dt D / M < 4. (Stable is not enough in contact: against
  //! a stiff environment of stiffness K_e, a loop of gain about K_e dt / D above 1 rings;
  //! give the axes that a contact or a grasp blocks a large D, and an M to match.)
  void validate(double dt = 0.0) const;
};

//! The admittance's state (displacement x and velocity v), stepped by semi-implicit Euler:
//! v ← v + dt M⁻¹ (w − D v − K x), x ← x + dt v.
class Admittance {
 public:
  //! Validates params (throws vistask::Error).
  explicit Admittance(AdmittanceParams params = {});
  //! One step of dt [s] under wrench w (size 6, finite); returns the new twist.
  const vpColVector& step(const vpColVector& w, double dt);
  //! Back to rest (x = v = 0).
  void reset();
  const vpColVector& twist() const { return v_; }
  const vpColVector& displacement() const { return x_; }
  const AdmittanceParams& params() const { return params_; }

 private:
  AdmittanceParams params_;
  vpColVector x_ = vpColVector(6, 0.0), v_ = vpColVector(6, 0.0);
};

}  // namespace vistask::vs
