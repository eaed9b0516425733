#include <vistask/robots/dynamics/dynamic_world.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>

#include <fcl/geometry/shape/cylinder.h>
#include <dart/collision/CollisionObject.hpp>
#include <dart/collision/fcl/FCLCollisionDetector.hpp>
#include <dart/collision/fcl/FCLCollisionObject.hpp>
#include <dart/constraint/ConstraintSolver.hpp>
#include <dart/dynamics/BoxShape.hpp>
#include <dart/dynamics/CapsuleShape.hpp>
#include <dart/dynamics/CylinderShape.hpp>
#include <dart/dynamics/FreeJoint.hpp>
#include <dart/dynamics/PrismaticJoint.hpp>
#include <dart/dynamics/RevoluteJoint.hpp>
#include <dart/dynamics/ShapeNode.hpp>
#include <dart/dynamics/SphereShape.hpp>
#include <dart/dynamics/WeldJoint.hpp>

#include <vistask/core/error.hpp>

#include "world_state.hpp"

namespace vistask::robots {

Eigen::Isometry3d to_eigen(const vpHomogeneousMatrix& M) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = M[r][c];
    T.translation()[r] = M[r][3];
  }
  return T;
}

vpHomogeneousMatrix to_visp(const Eigen::Isometry3d& T) {
  vpHomogeneousMatrix M;
  for (unsigned r = 0; r < 3; ++r) {
    for (unsigned c = 0; c < 3; ++c) M[r][c] = T.linear()(r, c);
    M[r][3] = T.translation()[r];
  }
  return M;
}

Eigen::VectorXd to_eigen(const vpColVector& v) {
  Eigen::VectorXd e(v.size());
  for (unsigned i = 0; i < v.size(); ++i) e[i] = v[i];
  return e;
}

vpColVector to_visp(const Eigen::VectorXd& e) {
  vpColVector v(static_cast<unsigned>(e.size()));
  for (unsigned i = 0; i < v.size(); ++i) v[i] = e[i];
  return v;
}

dart::dynamics::Inertia to_dart(const LinkInertia& l) {
  Eigen::Matrix3d I;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) I(r, c) = l.inertia[r][c];
  return dart::dynamics::Inertia(l.mass, Eigen::Vector3d(l.com[0], l.com[1], l.com[2]), I);
}

dart::dynamics::ShapePtr to_dart(const CollisionShape& s) {
  using K = CollisionShape::Kind;
  switch (s.kind) {
    case K::Sphere:
      return std::make_shared<dart::dynamics::SphereShape>(s.radius);
    case K::Box:
      return std::make_shared<dart::dynamics::BoxShape>(
          Eigen::Vector3d(s.size[0], s.size[1], s.size[2]));
    case K::Cylinder:
      return std::make_shared<dart::dynamics::CylinderShape>(s.radius, s.height);
    case K::Capsule:
      return std::make_shared<dart::dynamics::CapsuleShape>(s.radius, s.height);
  }
  throw Error("unknown collision shape kind");
}

namespace {

// FCL's analytic cylinder for a CylinderShape. DART 6.12's FCL detector turns every
// cylinder into a mesh of 16 slices and 16 stacks, even in PRIMITIVE mode, and FCL 0.7's
// sphere-triangle test, which a sphere meets a mesh with, gives a contact a negative depth
// (so DART's constraint never pushes the sphere back out) and, inside the facet's plane, a
// normal pointing into the mesh: a pen's tip pressed on such a mesh sank 5 mm into it, on
// DART's mesh and on finer ones alike (64 to 1024 slices, measured). FCL's sphere-cylinder
// test (sphere_cylinder-inl.h) is exact: the contact point half the depth inside the
// surface, the normal radial (or along the axis on a cap). Only CylinderShapes take this
// path; every other shape is DART's as before.
class AnalyticCylinderObject : public dart::collision::FCLCollisionObject {
 public:
  AnalyticCylinderObject(dart::collision::CollisionDetector* detector,
                         const dart::dynamics::ShapeFrame* frame,
                         const std::shared_ptr<::fcl::CollisionGeometryd>& geometry)
      : FCLCollisionObject(detector, frame, geometry) {}
  void refresh(const std::shared_ptr<::fcl::CollisionGeometryd>& geometry) {
    mFCLCollisionObject = std::make_unique<::fcl::CollisionObjectd>(geometry);
    mFCLCollisionObject->setUserData(this);
  }
};

std::shared_ptr<::fcl::CollisionGeometryd> analytic_cylinder(const dart::dynamics::Shape& shape) {
  const auto& c = static_cast<const dart::dynamics::CylinderShape&>(shape);
  return std::make_shared<::fcl::Cylinderd>(c.getRadius(), c.getHeight());
}

bool is_cylinder(const dart::dynamics::ConstShapePtr& shape) {
  return shape && shape->getType() == dart::dynamics::CylinderShape::getStaticType();
}

class AnalyticCylinderFCL : public dart::collision::FCLCollisionDetector {
 public:
  static std::shared_ptr<AnalyticCylinderFCL> create() {
    return std::shared_ptr<AnalyticCylinderFCL>(new AnalyticCylinderFCL());
  }
  std::shared_ptr<dart::collision::CollisionDetector> cloneWithoutCollisionObjects()
      const override {
    return create();
  }

 protected:
  std::unique_ptr<dart::collision::CollisionObject> createCollisionObject(
      const dart::dynamics::ShapeFrame* frame) override {
    if (is_cylinder(frame->getShape()))
      return std::make_unique<AnalyticCylinderObject>(this, frame,
                                                      analytic_cylinder(*frame->getShape()));
    return FCLCollisionDetector::createCollisionObject(frame);
  }
  void refreshCollisionObject(dart::collision::CollisionObject* object) override {
    if (auto* c = dynamic_cast<AnalyticCylinderObject*>(object))
      c->refresh(analytic_cylinder(*object->getShape()));
    else
      FCLCollisionDetector::refreshCollisionObject(object);
  }
};

}  // namespace

void DynamicsParams::validate() const {
  if (!(time_step > 0.0) || !std::isfinite(time_step))
    throw Error("DynamicsParams::time_step must be finite and > 0 (got " +
                std::to_string(time_step) + " s)");
  for (unsigned i = 0; i < 3; ++i)
    if (!std::isfinite(gravity_f[i])) throw Error("DynamicsParams::gravity_f is not finite");
  if (!(max_penetration > 0.0) || !std::isfinite(max_penetration))
    throw Error("DynamicsParams::max_penetration must be finite and > 0 (got " +
                std::to_string(max_penetration) + " m)");
}

DynamicWorld::State::State(const DynamicsParams& p) : params(p) {
  world = dart::simulation::World::create("vistask");
  world->setTimeStep(p.time_step);
  world->setGravity(Eigen::Vector3d(p.gravity_f[0], p.gravity_f[1], p.gravity_f[2]));
  // FCL with its analytic primitives: a sphere rests on a box at its radius (FCL's meshes of
  // primitives would sink it by their facets); cylinders too (AnalyticCylinderFCL). DART warns on
  // std::cerr that FCL's primitives were incomplete before FCL 0.4; Debian 12 has FCL 0.7, and the
  // warning is kept off the program's output.
  auto detector = AnalyticCylinderFCL::create();
  std::ostringstream sink;
  std::streambuf* const err = std::cerr.rdbuf(sink.rdbuf());
  detector->setPrimitiveShapeType(dart::collision::FCLCollisionDetector::PRIMITIVE);
  std::cerr.rdbuf(err);
  world->getConstraintSolver()->setCollisionDetector(detector);
}

void DynamicWorld::State::step() {
  world->step();
  max_depth = 0.0;
  for (const dart::collision::Contact& c : world->getLastCollisionResult().getContacts())
    max_depth = std::max(max_depth, c.penetrationDepth);
  // A lid turned past its thread comes loose.
  for (Object& o : objects)
    if (o.lid && !o.loose && o.joint->getPosition(0) >= o.loose_angle) {
      o.loose = true;
      o.joint->setCoulombFriction(0, o.loose_friction);
    }
}

void DynamicWorld::State::check_name(const std::string& name) const {
  if (name.empty() || name == "tool")
    throw Error("DynamicWorld: a surface or object cannot be named '" + name + "'");
  const bool surface = std::find(surfaces.begin(), surfaces.end(), name) != surfaces.end();
  const bool object =
      std::any_of(objects.begin(), objects.end(), [&](const Object& o) { return o.name == name; });
  if (surface || object)
    throw Error("DynamicWorld: a surface or object named '" + name + "' is already in the world");
}

DynamicWorld::State::Object& DynamicWorld::State::object(const std::string& name) {
  for (Object& o : objects)
    if (o.name == name) return o;
  throw Error("DynamicWorld: no object named '" + name + "'");
}

const DynamicWorld::State::Object& DynamicWorld::State::object(const std::string& name) const {
  return const_cast<State*>(this)->object(name);
}

std::string DynamicWorld::State::name_of(const dart::dynamics::BodyNode* body) const {
  if (body == nullptr) return "?";
  if (body == tool || std::find(fingers.begin(), fingers.end(), body) != fingers.end())
    return "tool";
  return body->getSkeleton()->getName();
}

void DynamicWorld::State::add_surface(const std::string& name,
                                      const dart::dynamics::ShapePtr& shape,
                                      const vpHomogeneousMatrix& fMs, double friction) {
  check_name(name);
  if (!(friction >= 0.0) || !std::isfinite(friction))
    throw Error("DynamicWorld: surface '" + name + "': friction " + std::to_string(friction) +
                " must be finite and >= 0");
  auto skeleton = dart::dynamics::Skeleton::create(name);
  dart::dynamics::WeldJoint::Properties jp;
  jp.mT_ParentBodyToJoint = to_eigen(fMs);
  auto* body = skeleton->createJointAndBodyNodePair<dart::dynamics::WeldJoint>(nullptr, jp).second;
  auto* node =
      body->createShapeNodeWith<dart::dynamics::CollisionAspect, dart::dynamics::DynamicsAspect>(
          shape);
  node->getDynamicsAspect()->setFrictionCoeff(friction);
  skeleton->setMobile(false);
  world->addSkeleton(skeleton);
  surfaces.push_back(name);
}

DynamicWorld::DynamicWorld(DynamicsParams params)
    : state_((params.validate(), std::make_shared<State>(params))) {}

const DynamicsParams& DynamicWorld::params() const {
  return state_->params;
}

double DynamicWorld::time() const {
  return state_->world->getTime();
}

namespace {

void check_positive(const std::string& what, const std::string& name, double x) {
  if (!(x > 0.0) || !std::isfinite(x))
    throw Error("DynamicWorld: surface '" + name + "': " + what + " " + std::to_string(x) +
                " m must be finite and > 0");
}

// A pose: finite, its rotation orthonormal with determinant 1.
void check_pose(const std::string& what, const std::string& name, const vpHomogeneousMatrix& M) {
  for (unsigned r = 0; r < 4; ++r)
    for (unsigned c = 0; c < 4; ++c)
      if (!std::isfinite(M[r][c]))
        throw Error("DynamicWorld: surface '" + name + "': " + what + " is not finite");
  const vpRotationMatrix R = M.getRotationMatrix();
  const double det = R[0][0] * (R[1][1] * R[2][2] - R[1][2] * R[2][1]) -
                     R[0][1] * (R[1][0] * R[2][2] - R[1][2] * R[2][0]) +
                     R[0][2] * (R[1][0] * R[2][1] - R[1][1] * R[2][0]);
  if (!M.isAnHomogeneousMatrix(1e-9) || !(std::abs(det - 1.0) < 1e-9))
    throw Error("DynamicWorld: surface '" + name + "': " + what +
                " is not a pose (its rotation is not orthonormal with determinant 1)");
}

}  // namespace

void DynamicWorld::add_plane(const std::string& name, const vpHomogeneousMatrix& fMs, double size_x,
                             double size_y, double friction) {
  check_positive("size_x", name, size_x);
  check_positive("size_y", name, size_y);
  const double thickness = 0.02;
  const auto box =
      std::make_shared<dart::dynamics::BoxShape>(Eigen::Vector3d(size_x, size_y, thickness));
  // The box's centre half its thickness below the plane z_s = 0.
  state_->add_surface(name, box, fMs * vpHomogeneousMatrix(0, 0, -0.5 * thickness, 0, 0, 0),
                      friction);
}

void DynamicWorld::add_ball(const std::string& name, const vpTranslationVector& centre_f,
                            double radius, double friction) {
  check_positive("radius", name, radius);
  state_->add_surface(name, std::make_shared<dart::dynamics::SphereShape>(radius),
                      vpHomogeneousMatrix(centre_f, vpRotationMatrix()), friction);
}

void DynamicWorld::add_cylinder(const std::string& name, const vpHomogeneousMatrix& fMc,
                                double radius, double length, double friction) {
  check_positive("radius", name, radius);
  check_positive("length", name, length);
  check_pose("fMc", name, fMc);
  state_->add_surface(name, std::make_shared<dart::dynamics::CylinderShape>(radius, length), fMc,
                      friction);
}

std::vector<std::string> DynamicWorld::surfaces() const {
  return state_->surfaces;
}

namespace {

void check_box(const std::string& what, const vpTranslationVector& size) {
  for (unsigned i = 0; i < 3; ++i)
    if (!(size[i] > 0.0) || !std::isfinite(size[i]))
      throw Error(what + " " + std::to_string(size[i]) + " m must be finite and > 0");
}

void check_value(const std::string& what, double x, bool strictly_positive) {
  if (!std::isfinite(x) || x < 0.0 || (strictly_positive && x == 0.0))
    throw Error(what + " = " + std::to_string(x) + " must be finite and " +
                (strictly_positive ? "> 0" : ">= 0"));
}

dart::dynamics::Inertia box_inertia(double mass, const vpTranslationVector& size) {
  return to_dart(uniform_box(mass, size));
}

void add_box_shape(dart::dynamics::BodyNode* body, const vpTranslationVector& size,
                   const vpHomogeneousMatrix& pose, double friction) {
  auto* node =
      body->createShapeNodeWith<dart::dynamics::CollisionAspect, dart::dynamics::DynamicsAspect>(
          std::make_shared<dart::dynamics::BoxShape>(Eigen::Vector3d(size[0], size[1], size[2])));
  node->setRelativeTransform(to_eigen(pose));
  node->getDynamicsAspect()->setFrictionCoeff(friction);
}

// A one-joint skeleton: a body on a joint of type J along or about `axis` at fMj.
template <class J>
std::pair<J*, dart::dynamics::BodyNode*> one_joint(const dart::dynamics::SkeletonPtr& skeleton,
                                                   const vpHomogeneousMatrix& fMj,
                                                   const Eigen::Vector3d& axis,
                                                   const dart::dynamics::Inertia& inertia) {
  typename J::Properties jp;
  jp.mName = skeleton->getName() + "_joint";
  jp.mAxis = axis;
  jp.mT_ParentBodyToJoint = to_eigen(fMj);
  dart::dynamics::BodyNode::Properties bp;
  bp.mName = skeleton->getName();
  bp.mInertia = inertia;
  return skeleton->createJointAndBodyNodePair<J>(nullptr, jp, bp);
}

}  // namespace

void DynamicWorld::add_drawer(const std::string& name, const DrawerParams& p) {
  state_->check_name(name);
  const std::string who = "DrawerParams of '" + name + "':";
  check_box(who + " size", p.size);
  check_box(who + " handle_size", p.handle_size);
  check_value(who + " mass", p.mass, true);
  check_value(who + " travel", p.travel, true);
  check_value(who + " coulomb", p.coulomb, false);
  check_value(who + " viscous", p.viscous, false);
  check_value(who + " handle_gap", p.handle_gap, true);
  auto skeleton = dart::dynamics::Skeleton::create(name);
  auto [joint, body] = one_joint<dart::dynamics::PrismaticJoint>(
      skeleton, p.fMd, Eigen::Vector3d::UnitX(), box_inertia(p.mass, p.size));
  joint->setPositionLowerLimit(0, 0.0);
  joint->setPositionUpperLimit(0, p.travel);
  joint->setLimitEnforcement(true);
  joint->setCoulombFriction(0, p.coulomb);
  joint->setDampingCoefficient(0, p.viscous);
  add_box_shape(body, p.size, vpHomogeneousMatrix(), 0.5);
  const double x = 0.5 * p.size[0] + p.handle_gap + 0.5 * p.handle_size[0];
  add_box_shape(body, p.handle_size, vpHomogeneousMatrix(x, 0, 0, 0, 0, 0), 0.5);
  state_->world->addSkeleton(skeleton);
  state_->objects.push_back({name, skeleton, body, joint});
}

void DynamicWorld::add_jar_lid(const std::string& name, const JarLidParams& p) {
  state_->check_name(name);
  const std::string who = "JarLidParams of '" + name + "':";
  check_box(who + " size", p.size);
  check_value(who + " mass", p.mass, true);
  check_value(who + " breakaway_torque", p.breakaway_torque, false);
  check_value(who + " loose_angle", p.loose_angle, true);
  check_value(who + " loose_friction", p.loose_friction, false);
  check_value(who + " viscous", p.viscous, false);
  auto skeleton = dart::dynamics::Skeleton::create(name);
  auto [joint, body] = one_joint<dart::dynamics::RevoluteJoint>(
      skeleton, p.fMl, Eigen::Vector3d::UnitZ(), box_inertia(p.mass, p.size));
  joint->setCoulombFriction(0, p.breakaway_torque);
  joint->setDampingCoefficient(0, p.viscous);
  add_box_shape(body, p.size, vpHomogeneousMatrix(), 0.8);
  state_->world->addSkeleton(skeleton);
  State::Object o{name, skeleton, body, joint};
  o.lid = true;
  o.loose_angle = p.loose_angle;
  o.loose_friction = p.loose_friction;
  state_->objects.push_back(o);
}

void DynamicWorld::add_turntable(const std::string& name, const TurntableParams& p) {
  state_->check_name(name);
  const std::string who = "TurntableParams of '" + name + "':";
  check_box(who + " size", p.size);
  check_value(who + " mass", p.mass, true);
  check_value(who + " coulomb", p.coulomb, false);
  check_value(who + " viscous", p.viscous, false);
  auto skeleton = dart::dynamics::Skeleton::create(name);
  auto [joint, body] = one_joint<dart::dynamics::RevoluteJoint>(
      skeleton, p.fMt, Eigen::Vector3d::UnitZ(), box_inertia(p.mass, p.size));
  joint->setCoulombFriction(0, p.coulomb);
  joint->setDampingCoefficient(0, p.viscous);
  add_box_shape(body, p.size, vpHomogeneousMatrix(), 0.5);
  state_->world->addSkeleton(skeleton);
  state_->objects.push_back({name, skeleton, body, joint});
}

void DynamicWorld::add_box(const std::string& name, double mass, const vpTranslationVector& size,
                           const vpHomogeneousMatrix& fMo, double friction) {
  state_->check_name(name);
  const std::string who = "box '" + name + "':";
  check_box(who + " size", size);
  check_value(who + " mass", mass, true);
  check_value(who + " friction", friction, false);
  auto skeleton = dart::dynamics::Skeleton::create(name);
  dart::dynamics::FreeJoint::Properties jp;
  jp.mName = name + "_joint";
  dart::dynamics::BodyNode::Properties bp;
  bp.mName = name;
  bp.mInertia = box_inertia(mass, size);
  auto [joint, body] =
      skeleton->createJointAndBodyNodePair<dart::dynamics::FreeJoint>(nullptr, jp, bp);
  add_box_shape(body, size, vpHomogeneousMatrix(), friction);
  joint->setTransform(to_eigen(fMo));
  state_->world->addSkeleton(skeleton);
  State::Object o{name, skeleton, body, joint};
  o.free = true;
  state_->objects.push_back(o);
}

namespace {

const dart::dynamics::Joint* one_dof_joint(const DynamicWorld::State& s, const std::string& name) {
  const auto& o = s.object(name);
  if (o.free)
    throw Error("DynamicWorld: '" + name + "' is a free body with no joint (object_pose)");
  return o.joint;
}

}  // namespace

double DynamicWorld::joint_position(const std::string& name) const {
  return one_dof_joint(*state_, name)->getPosition(0);
}

double DynamicWorld::joint_velocity(const std::string& name) const {
  return one_dof_joint(*state_, name)->getVelocity(0);
}

vpHomogeneousMatrix DynamicWorld::object_pose(const std::string& name) const {
  return to_visp(state_->object(name).body->getWorldTransform());
}

bool DynamicWorld::loose(const std::string& name) const {
  return state_->object(name).loose;
}

void DynamicWorld::apply_wrench(const std::string& name, const vpTranslationVector& force_f,
                                const vpTranslationVector& torque_f) {
  dart::dynamics::BodyNode* body = state_->object(name).body;
  body->addExtForce(Eigen::Vector3d(force_f[0], force_f[1], force_f[2]), Eigen::Vector3d::Zero(),
                    false, true);
  body->addExtTorque(Eigen::Vector3d(torque_f[0], torque_f[1], torque_f[2]), false);
}

void DynamicWorld::step() {
  if (state_->has_arm)
    throw Error("DynamicWorld::step: the world has an arm; step the arm (DynamicArm::step)");
  state_->step();
}

std::vector<ContactPoint> DynamicWorld::contacts() const {
  std::vector<ContactPoint> out;
  for (const dart::collision::Contact& c : state_->world->getLastCollisionResult().getContacts()) {
    ContactPoint p;
    const auto body = [](const dart::collision::CollisionObject* o) {
      return o->getShapeFrame()->asShapeNode()->getBodyNodePtr().get();
    };
    p.body_a = state_->name_of(body(c.collisionObject1));
    p.body_b = state_->name_of(body(c.collisionObject2));
    for (unsigned i = 0; i < 3; ++i) {
      p.point_f[i] = c.point[static_cast<int>(i)];
      p.normal_f[i] = c.normal[static_cast<int>(i)];
    }
    p.depth = c.penetrationDepth;
    out.push_back(p);
  }
  return out;
}

double DynamicWorld::max_depth() const {
  return state_->max_depth;
}

}  // namespace vistask::robots
