#pragma once
//! \file display/compliant_tasks.hpp
//! The compliant task selection of thesis §5.2.1.5 and the pulling/pushing and rotating
//! modules of §5.2.2.4 as stages of the servo loop's admittance mode
//! (vs::CommandMode::Admittance), for a velocity-controlled arm holding the object (the
//! grasp of a drawer's handle, or of a lid) with the wrist sensor as the loop's wrench:
//!
//!   pull / push  a hold stage applying `force` along the handle's direction, its own
//!                admittance free along that direction only; it ends when the sensor is
//!                held back by `blocked_fraction` of the force (the end stop, or the
//!                drawer closed), or on the user's "stop", or after max_time;
//!   rotate       the same with `torque` about the lid's normal, free about it only; it
//!                ends on "stop" or max_time (the user repeats it until the lid is loose,
//!                "C) This action could be repeated several times").
//!
//! Both keep the gripper's axis z_c where it is with an exact Cartesian term on the pose
//! `fMc` of the views (the loop's model must give the twist of frame "c", identity for a
//! CAMERA_FRAME command), so align the gripper facing the object before the grasp: a weld
//! made at a tilt keeps the tilt, and a turn about the lid's axis then bends the grasp.
//!
//! The thesis writes both as torque laws (F = K_p1 (v_d − ẋ) + K_p2 (−ẍ), τ = J^T F; the
//! rotation a quaternion PD) with no gains, speeds or forces stated. A set force through an
//! admittance is what a velocity-controlled arm (a Jaco, a Viper, a Franka through ViSP)
//! takes; it slides a drawer of Coulomb friction F_c and viscous b at
//! (force − F_c) / (force_damping + b), and turns a lid at (torque − τ_c) / torque_damping.

#include <string>

#include <visp3/core/vpColVector.h>

#include <vistask/vs/admittance.hpp>
#include <vistask/vs/stage.hpp>

namespace vistask::interfaces::display {

struct CompliantParams {
  //! Pull or push force [N]: 20 N, within what a wheelchair-mounted arm applies (the Jaco's
  //! 25 N continuous payload force) and well past a drawer's 3 N of friction.
  double force{20.0};
  //! Damping along the motion [N s/m]: 200, a 20 N pull slides a 3 N drawer at 8 cm/s.
  double force_damping{200.0};
  //! Turning torque [N m]: 2 N m, past a firmly closed jar's (people open 2 to 5 N m by
  //! hand; the dynamics' jar breaks away at 1.2 N m).
  double torque{2.0};
  //! Damping about the turn [N m s/rad]: 4, a 2 N m turn spins a 1.2 N m lid at 0.2 rad/s.
  double torque_damping{4.0};
  //! Damping of the axes the grasp blocks [N s/m, N m s/rad]: against a constraint that
  //! stiff a low damping rings (the loop gain is about K dt / D, K the arm's stiffness
  //! through its joint loop; the default 40 N s/m rang at ±40 N on the dynamic WAM).
  double blocked_damping{2000.0};
  double blocked_angular_damping{200.0};
  //! Each axis's mass is D dt / step_ratio [kg, kg m²], in (0, 2): 0.8, a stable step.
  double step_ratio{0.8};
  //! The pull or push ends when the sensor holds the tool back by this fraction of the
  //! force, in (0, 1): 0.8 (the friction of a sliding drawer is far below it).
  double blocked_fraction{0.8};
  //! The gripper's axis held within this [rad]; the stage's time limit [s].
  double axis_tolerance_rad{0.01};
  double max_time{10.0};
  //! The user's event that ends a stage ("stop": the user lets go of the button).
  std::string stop_event{"stop"};

  //! Throws vistask::Error naming the bad value.
  void validate() const;
};

//! The admittance of a compliant stage: free along (or, `rotation`, about) the unit
//! direction d_c of the commanded frame, every other axis blocked (CompliantParams's
//! dampings), each mass D dt / step_ratio. Its axes a have x_a along d_c for both
//! translation and rotation. Throws vistask::Error on a zero or non-finite d_c, bad params
//! or dt <= 0.
vs::AdmittanceParams compliant_admittance(const vpColVector& d_c, bool rotation,
                                          const CompliantParams& params, double dt);

//! Pull along d_c (a drawer's handle direction, out of the drawer), or push with -d_c: a
//! hold stage named `name` applying params.force along d_c, keeping the gripper's axis at
//! z_f (z_c now, in f). `sensor` is the loop's wrench sensor (the reading in c), for the
//! "blocked" guard. Throws vistask::Error on bad input.
vs::Stage pull_stage(const std::string& name, const vpColVector& d_c, const vpColVector& z_f,
                     vs::WrenchSensor sensor, const CompliantParams& params, double dt);

//! Rotate about the unit axis n_c (a lid's normal, in c; the opening sense by the right
//! hand): a hold stage applying params.torque about n_c, keeping the gripper's axis at
//! z_f. It ends on params.stop_event or max_time. Throws vistask::Error on bad input.
vs::Stage rotate_stage(const std::string& name, const vpColVector& n_c, const vpColVector& z_f,
                       const CompliantParams& params, double dt);

}  // namespace vistask::interfaces::display
