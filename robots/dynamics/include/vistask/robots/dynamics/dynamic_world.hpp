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

//! A drawer: a box on a prismatic joint along the x axis of its frame d, from closed (0) to
//! open (`travel`, its end stop), with Coulomb and viscous friction, and a handle bar in
//! front of its face (+x) that a fingertip can hook behind.
struct DrawerParams {
  //! Pose of the closed drawer's frame d in f (its centre; x_d the opening direction).
  vpHomogeneousMatrix fMd;
  //! Extents of the drawer's box [m] and its mass [kg].
  vpTranslationVector size{0.3, 0.4, 0.12};
  double mass{1.5};
  //! Travel to the end stop [m], > 0.
  double travel{0.25};
  //! Coulomb friction [N] and viscous friction [N s/m] of the slide, >= 0. A drawer on
  //! plain wooden runners: 3 N to start it, 5 N s/m more per m/s.
  double coulomb{3.0};
  double viscous{5.0};
  //! The handle: a bar of `handle_size` whose inner face is `handle_gap` [m] in front of the
  //! drawer's face, centred on it.
  vpTranslationVector handle_size{0.02, 0.12, 0.02};
  double handle_gap{0.03};
};

//! A jar lid on a revolute joint about the z axis of its frame l: it holds until the
//! torque about the axis passes `breakaway_torque`, turns against that Coulomb friction,
//! and comes loose (its friction falls to `loose_friction`) once turned by `loose_angle`
//! in the opening (positive) direction. The lid is a box of `size`: a gripper's box fingers
//! on a cylinder would meet FCL's general convex test, which is not checked (a sphere on a
//! cylinder is exact, add_cylinder).
struct JarLidParams {
  vpHomogeneousMatrix fMl;
  vpTranslationVector size{0.08, 0.08, 0.02};
  double mass{0.05};
  //! 1.2 N m: a jar that needs a firm grip (people open lids of 2 to 5 N m by hand).
  double breakaway_torque{1.2};
  //! A turn and a half: a jar's thread.
  double loose_angle{3.0 * 3.14159265358979323846};
  double loose_friction{0.0};
  //! Viscous friction of the thread [N m s/rad].
  double viscous{0.01};
};

//! A turntable (thesis §6.3.2): a square platter (a box, `size`) on a revolute joint about
//! the z axis of its frame, with viscous and Coulomb friction.
struct TurntableParams {
  vpHomogeneousMatrix fMt;
  vpTranslationVector size{0.3, 0.3, 0.02};
  double mass{1.0};
  double coulomb{0.02};  //!< [N m]
  double viscous{0.05};  //!< [N m s/rad]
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
  //! A fixed cylinder of `radius` and `length` [m] with flat caps, its axis z_c, centred at
  //! the origin of its frame c (fMc its pose). Its contacts are FCL's exact sphere-cylinder
  //! ones (point, radial normal, depth). Throws vistask::Error naming the bad value (radius
  //! and length > 0, fMc a pose, friction >= 0, the name taken).
  void add_cylinder(const std::string& name, const vpHomogeneousMatrix& fMc, double radius,
                    double length, double friction = 0.5);
  //! The names of the surfaces, in the order they were added.
  std::vector<std::string> surfaces() const;

  //! Articulated objects, each with a unique name among the surfaces and objects. Throws
  //! vistask::Error naming the bad value (sizes, masses, travel > 0; frictions >= 0).
  void add_drawer(const std::string& name, const DrawerParams& params);
  void add_jar_lid(const std::string& name, const JarLidParams& params);
  void add_turntable(const std::string& name, const TurntableParams& params);
  //! A free box of `mass` [kg] and `size` [m] at fMo, lying on what is under it; a
  //! gripper can grasp it.
  void add_box(const std::string& name, double mass, const vpTranslationVector& size,
               const vpHomogeneousMatrix& fMo, double friction = 0.8);
  //! The object's joint: the drawer's opening [m], the lid's and turntable's angle [rad],
  //! and its rate. Throws vistask::Error naming an unknown object or a free box.
  double joint_position(const std::string& name) const;
  double joint_velocity(const std::string& name) const;
  //! Pose of the object's moving body in f.
  vpHomogeneousMatrix object_pose(const std::string& name) const;
  //! True once the lid has come loose (false for other objects).
  bool loose(const std::string& name) const;
  //! A force [N] on the object's body at its origin, and a torque [N m], in f, for the next
  //! step only (a hand, a test).
  void apply_wrench(const std::string& name, const vpTranslationVector& force_f,
                    const vpTranslationVector& torque_f);

  //! Steps a world without an arm (with one, the arm's step() steps it; throws
  //! vistask::Error then).
  void step();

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
