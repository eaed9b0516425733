#pragma once
// The shared state behind DynamicWorld handles (DART types; not installed).

#include <functional>
#include <string>
#include <vector>

#include <dart/dynamics/BodyNode.hpp>
#include <dart/dynamics/Skeleton.hpp>
#include <dart/simulation/World.hpp>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>

#include <vistask/robots/dynamics/arm_dynamics_model.hpp>
#include <vistask/robots/dynamics/dynamic_world.hpp>
#include <vistask/robots/dynamics/tool_model.hpp>

namespace vistask::robots {

struct DynamicWorld::State {
  explicit State(const DynamicsParams& p);
  DynamicsParams params;
  dart::simulation::WorldPtr world;
  std::vector<std::string> surfaces;
  // An articulated object: its one-joint skeleton and what its friction does.
  struct Object {
    std::string name;
    dart::dynamics::SkeletonPtr skeleton;
    dart::dynamics::BodyNode* body{nullptr};
    dart::dynamics::Joint* joint{nullptr};
    bool lid{false};
    bool free{false};
    double loose_angle{0.0}, loose_friction{0.0};
    bool loose{false};
  };
  std::vector<Object> objects;
  // The body of an arm's tool, when one is attached (its name in contacts: "tool").
  dart::dynamics::BodyNode* tool{nullptr};
  // Its fingers (a gripper's), named "tool" in contacts too.
  std::vector<dart::dynamics::BodyNode*> fingers;
  bool has_arm{false};
  double max_depth{0.0};

  // Steps the world once and records the deepest contact.
  void step();
  // The name of a contact's body: "tool" for the tool body, else its skeleton's name.
  std::string name_of(const dart::dynamics::BodyNode* body) const;
  void add_surface(const std::string& name, const dart::dynamics::ShapePtr& shape,
                   const vpHomogeneousMatrix& fMs, double friction);
  // Throws when `name` is taken by a surface or an object, or is empty or "tool".
  void check_name(const std::string& name) const;
  Object& object(const std::string& name);
  const Object& object(const std::string& name) const;
};

// ViSP <-> Eigen.
Eigen::Isometry3d to_eigen(const vpHomogeneousMatrix& M);
vpHomogeneousMatrix to_visp(const Eigen::Isometry3d& T);
Eigen::VectorXd to_eigen(const vpColVector& v);
vpColVector to_visp(const Eigen::VectorXd& e);
// DART's inertia of a body.
dart::dynamics::Inertia to_dart(const LinkInertia& l);
// A DART shape of a collision shape.
dart::dynamics::ShapePtr to_dart(const CollisionShape& s);

}  // namespace vistask::robots
