#pragma once
//! \file dynamics/tool_model.hpp
//! A tool on an arm's flange: its mass, its collision shapes and its tool point, in the
//! arm's end-effector frame e. Values only; DynamicArm::attach_tool makes it a body welded
//! to the last link, behind the wrist sensor.

#include <optional>
#include <string>
#include <vector>

#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/core/vpTranslationVector.h>

namespace vistask::robots {

//! A primitive collision shape.
struct CollisionShape {
  enum class Kind {
    Sphere,    //!< radius
    Box,       //!< size (full extents along x, y, z)
    Cylinder,  //!< radius, height along z, centred on the frame
    Capsule,   //!< radius, height of the cylindrical part along z, centred
  };
  Kind kind{Kind::Sphere};
  double radius{0.0};
  vpTranslationVector size;  //!< Box only [m]
  double height{0.0};
  //! Pose of the shape's frame in the frame it is given in [m].
  vpHomogeneousMatrix pose;
  //! Throws vistask::Error naming the bad dimension (each > 0 and finite).
  void validate(const std::string& owner) const;

  static CollisionShape sphere(double radius, const vpHomogeneousMatrix& pose = {});
  static CollisionShape box(const vpTranslationVector& size, const vpHomogeneousMatrix& pose = {});
  static CollisionShape cylinder(double radius, double height,
                                 const vpHomogeneousMatrix& pose = {});
  static CollisionShape capsule(double radius, double height, const vpHomogeneousMatrix& pose = {});
};

//! Two parallel fingers on a tool, sliding along x_e towards each other, each driven by a
//! position PD with a force limit. An object both fingers squeeze with at least
//! `grip_force` is welded to the palm (DynamicArm::grasped) until the gripper opens: a free
//! object, or the moving part of an articulated one (a drawer by its handle, a lid), which
//! the arm then pulls, pushes or turns through the weld.
struct GripperModel {
  //! Each finger: a box of `finger_size` (x its thickness along the closing direction, y
  //! its width, z its length along z_e), centred at z_e = finger_z, of `finger_mass`.
  vpTranslationVector finger_size{0.012, 0.02, 0.05};
  double finger_z{0.055};
  double finger_mass{0.05};
  //! Largest distance between the fingers' inner faces [m].
  double max_opening{0.09};
  //! Force limit per finger [N], and the PD gains of each finger's position [N/m, N s/m]:
  //! 20 N, the order of a Robotiq 2F-85's 20–235 N at its lowest setting.
  double max_force{20.0};
  double kp{1000.0};
  double kd{20.0};
  //! Normal force of each finger on an object that makes a grasp [N]: 2 N.
  double grip_force{2.0};
  //! Throws vistask::Error starting with `owner` on a bad value.
  void validate(const std::string& owner) const;
};

//! A rigid tool in the end-effector frame e.
struct ToolModel {
  std::string name;
  //! Mass [kg], > 0; centre of mass in e [m]; inertia about it, axes of e [kg m^2].
  double mass{0.0};
  vpTranslationVector com;
  vpMatrix inertia{vpMatrix(3, 3, 0.0)};
  //! The tool's collision shapes, poses in e. At least one.
  std::vector<CollisionShape> shapes;
  //! Pose of the tool point t in e: the pen's tip, the finger's tip, between the fingers.
  vpHomogeneousMatrix eMt;
  //! The fingers of a gripper (none for a pen or a finger).
  std::optional<GripperModel> gripper;
  //! Throws vistask::Error naming the tool and the bad value (mass, inertia, shapes).
  void validate() const;
};

//! A pen: a 0.12 m body of radius 4 mm along z_e whose end is covered by a tip sphere of
//! radius 5 mm, the sphere's far point the tool point (z_e = 0.125 m); 0.05 kg. The
//! sphere is wider than the body so that only the tip touches a surface met within 26°
//! of square. The body's mass is a uniform cylinder's; for collisions it is the square
//! prism inscribed in that cylinder. (FCL's contacts of spheres and boxes are analytic;
//! those of cylinders and capsules came out with wrong normals and phantom contacts in
//! DART 6.12, measured.)
ToolModel pen_tool();
//! A pointing finger: a 0.08 m body of radius 8 mm along z_e ending in a fingertip sphere of
//! radius 10 mm, the tool point its far point (z_e = 0.09 m); 0.1 kg. Collision shapes as
//! the pen's.
ToolModel pointing_finger();
//! A two-finger gripper: a 0.3 kg palm (a box 0.13 x 0.05 x 0.03 m on the flange) and two
//! fingers of GripperModel's defaults, opening 0.09 m; the tool point between the fingers'
//! centres (z_e = 0.055 m).
ToolModel two_finger_gripper();

}  // namespace vistask::robots
