#include <vistask/robots/dynamics/tool_model.hpp>

#include <cmath>

#include <vistask/core/error.hpp>
#include <vistask/robots/dynamics/arm_dynamics_model.hpp>

namespace vistask::robots {

namespace {

bool positive(double x) {
  return std::isfinite(x) && x > 0.0;
}

// A tool's body for collisions: the square prism that fits inside its cylinder of radius r
// and `length` along z_e (FCL's contacts of cylinders are not reliable; a box's are).
CollisionShape body_box(double r, double length) {
  const double side = r * std::sqrt(2.0);
  return CollisionShape::box(vpTranslationVector(side, side, length),
                             vpHomogeneousMatrix(0, 0, 0.5 * length, 0, 0, 0));
}

}  // namespace

void CollisionShape::validate(const std::string& owner) const {
  switch (kind) {
    case Kind::Sphere:
      if (!positive(radius))
        throw Error(owner + ": sphere radius " + std::to_string(radius) + " m must be > 0");
      return;
    case Kind::Box:
      for (unsigned i = 0; i < 3; ++i)
        if (!positive(size[i]))
          throw Error(owner + ": box size " + std::to_string(size[i]) + " m must be > 0");
      return;
    case Kind::Cylinder:
    case Kind::Capsule:
      if (!positive(radius) || !positive(height))
        throw Error(owner + ": " + (kind == Kind::Cylinder ? "cylinder" : "capsule") + " radius " +
                    std::to_string(radius) + " m and height " + std::to_string(height) +
                    " m must be > 0");
      return;
  }
  throw Error(owner + ": unknown collision shape kind");
}

CollisionShape CollisionShape::sphere(double radius, const vpHomogeneousMatrix& pose) {
  CollisionShape s;
  s.kind = Kind::Sphere;
  s.radius = radius;
  s.pose = pose;
  return s;
}

CollisionShape CollisionShape::box(const vpTranslationVector& size,
                                   const vpHomogeneousMatrix& pose) {
  CollisionShape s;
  s.kind = Kind::Box;
  s.size = size;
  s.pose = pose;
  return s;
}

CollisionShape CollisionShape::cylinder(double radius, double height,
                                        const vpHomogeneousMatrix& pose) {
  CollisionShape s;
  s.kind = Kind::Cylinder;
  s.radius = radius;
  s.height = height;
  s.pose = pose;
  return s;
}

CollisionShape CollisionShape::capsule(double radius, double height,
                                       const vpHomogeneousMatrix& pose) {
  CollisionShape s = cylinder(radius, height, pose);
  s.kind = Kind::Capsule;
  return s;
}

void GripperModel::validate(const std::string& owner) const {
  for (unsigned i = 0; i < 3; ++i)
    if (!positive(finger_size[i]))
      throw Error(owner + ": finger size " + std::to_string(finger_size[i]) + " m must be > 0");
  const auto check = [&](const char* what, double x) {
    if (!positive(x))
      throw Error(owner + ": gripper " + what + " " + std::to_string(x) + " must be > 0");
  };
  check("finger_mass", finger_mass);
  check("max_opening", max_opening);
  check("max_force", max_force);
  check("kp", kp);
  check("kd", kd);
  check("grip_force", grip_force);
  if (grip_force >= max_force)
    throw Error(owner + ": gripper grip_force " + std::to_string(grip_force) +
                " N must be below max_force " + std::to_string(max_force) + " N");
  if (!std::isfinite(finger_z)) throw Error(owner + ": gripper finger_z is not finite");
}

void ToolModel::validate() const {
  const std::string who = "tool '" + name + "'";
  LinkInertia body;
  body.mass = mass;
  body.com = com;
  body.inertia = inertia;
  body.validate(who);
  if (shapes.empty()) throw Error(who + " has no collision shape");
  for (const CollisionShape& s : shapes) s.validate(who);
  if (gripper) gripper->validate(who);
}

namespace {

// A straight tool along z_e: a body of `mass` (a uniform cylinder of radius r and `length`)
// ending in a tip sphere of radius `tip` centred on its end; the tool point the sphere's
// far point.
ToolModel tipped_rod(const std::string& name, double mass, double length, double r, double tip) {
  ToolModel t;
  t.name = name;
  const LinkInertia body =
      uniform_cylinder(mass, r, vpTranslationVector(0, 0, 0), vpTranslationVector(0, 0, length));
  t.mass = body.mass;
  t.com = body.com;
  t.inertia = body.inertia;
  t.shapes = {body_box(r, length),
              CollisionShape::sphere(tip, vpHomogeneousMatrix(0, 0, length, 0, 0, 0))};
  t.eMt = vpHomogeneousMatrix(0, 0, length + tip, 0, 0, 0);
  return t;
}

}  // namespace

ToolModel pen_tool() {
  return tipped_rod("pen", 0.05, 0.12, 0.004, 0.005);
}

ToolModel pointing_finger() {
  return tipped_rod("finger", 0.1, 0.08, 0.008, 0.01);
}

}  // namespace vistask::robots

namespace vistask::robots {

ToolModel two_finger_gripper() {
  ToolModel t;
  t.name = "gripper";
  const vpTranslationVector palm(0.13, 0.05, 0.03);
  const LinkInertia body = uniform_box(0.3, palm, vpTranslationVector(0, 0, 0.5 * palm[2]));
  t.mass = body.mass;
  t.com = body.com;
  t.inertia = body.inertia;
  t.shapes = {CollisionShape::box(palm, vpHomogeneousMatrix(0, 0, 0.5 * palm[2], 0, 0, 0))};
  t.gripper = GripperModel{};
  t.eMt = vpHomogeneousMatrix(0, 0, t.gripper->finger_z, 0, 0, 0);
  return t;
}

}  // namespace vistask::robots
