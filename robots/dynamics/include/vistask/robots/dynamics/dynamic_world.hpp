#pragma once
//! \file dynamics/dynamic_world.hpp
//! The world a DynamicArm lives in: gravity, the time step, and the fixed surfaces its tool
//! can touch, with the contacts of the last step. DART stays inside the implementation.

#include <memory>
#include <string>
#include <vector>

#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpTranslationVector.h>

namespace vistask::robots {

//! Simulation settings of a world.
struct DynamicsParams {
  //! Integration step [s], > 0. 1 kHz: the rate of the WAM's and most torque controllers.
  double time_step{0.001};
  //! Gravity in the base frame f [m/s^2] (f's z up).
  vpTranslationVector gravity_f{0.0, 0.0, -9.81};
  //! Deepest contact penetration a step may leave [m], > 0. DART's contacts are rigid and
  //! corrected over steps, so a resting contact penetrates by much less than a millimetre;
  //! 2 mm means the contact model is no longer to be trusted (a tool driven into a
  //! surface faster than the correction), and the step says so (StepStatus::Penetration).
  double max_penetration{0.002};
  //! Throws vistask::Error naming the bad value.
  void validate() const;
};

//! One contact of the last step, in the base frame f. The forces are not given per contact:
//! the wrench the contacts exert on the tool is DynamicArm::contact_wrench_e (DART's
//! per-contact force estimates do not add up to the impulse it applies).
struct ContactPoint {
  //! The two bodies, by name: the tool ("tool") or the surface's name.
  std::string body_a, body_b;
  //! Contact point [m] and unit normal, pointing from b into a.
  vpTranslationVector point_f, normal_f;
  //! Penetration depth [m], >= 0.
  double depth{0.0};
};

//! A world: a handle, copies share the same world. Its arm (at most one, DynamicArm)
//! steps it; surfaces are fixed bodies with a Coulomb friction coefficient.
class DynamicWorld {
 public:
  //! Throws vistask::Error on invalid params.
  explicit DynamicWorld(DynamicsParams params = {});

  const DynamicsParams& params() const;
  //! Simulated time [s].
  double time() const;

  //! A plane surface: the face z_s = 0 of a box below it, of extent size_x by size_y and
  //! 0.02 m thick, in the frame s (fMs its pose; any tilt). Names are unique; throws
  //! vistask::Error naming the bad value (sizes > 0, friction >= 0, the name taken).
  void add_plane(const std::string& name, const vpHomogeneousMatrix& fMs, double size_x,
                 double size_y, double friction = 0.5);
  //! A fixed ball of `radius` [m] centred at centre_f.
  void add_ball(const std::string& name, const vpTranslationVector& centre_f, double radius,
                double friction = 0.5);
  //! The names of the surfaces, in the order they were added.
  std::vector<std::string> surfaces() const;

  //! The contacts of the last step.
  std::vector<ContactPoint> contacts() const;
  //! The deepest penetration of the last step [m] (0 without contact).
  double max_depth() const;

  struct State;
  //! The shared state (the implementation's).
  const std::shared_ptr<State>& state() const { return state_; }

 private:
  std::shared_ptr<State> state_;
};

}  // namespace vistask::robots
