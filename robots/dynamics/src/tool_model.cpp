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

void ToolModel::validate() const {
  const std::string who = "tool '" + name + "'";
  LinkInertia body;
  body.mass = mass;
  body.com = com;
  body.inertia = inertia;
  body.validate(who);
  if (shapes.empty()) throw Error(who + " has no collision shape");
  for (const CollisionShape& s : shapes) s.validate(who);
}

ToolModel pen_tool() {
  ToolModel t;
  t.name = "pen";
  const double length = 0.12, r = 0.004, tip = 0.005;
  const LinkInertia body =
      uniform_cylinder(0.05, r, vpTranslationVector(0, 0, 0), vpTranslationVector(0, 0, length));
  t.mass = body.mass;
  t.com = body.com;
  t.inertia = body.inertia;
  t.shapes = {body_box(r, length),
              CollisionShape::sphere(tip, vpHomogeneousMatrix(0, 0, length, 0, 0, 0))};
  t.eMt = vpHomogeneousMatrix(0, 0, length + tip, 0, 0, 0);
  return t;
}

ToolModel pointing_finger() {
  ToolModel t;
  t.name = "finger";
  const double length = 0.08, r = 0.008, tip = 0.01;
  const LinkInertia body =
      uniform_cylinder(0.1, r, vpTranslationVector(0, 0, 0), vpTranslationVector(0, 0, length));
  t.mass = body.mass;
  t.com = body.com;
  t.inertia = body.inertia;
  t.shapes = {body_box(r, length),
              CollisionShape::sphere(tip, vpHomogeneousMatrix(0, 0, length, 0, 0, 0))};
  t.eMt = vpHomogeneousMatrix(0, 0, length + tip, 0, 0, 0);
  return t;
}

}  // namespace vistask::robots
