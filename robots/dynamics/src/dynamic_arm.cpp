#include <vistask/robots/dynamics/dynamic_arm.hpp>

#include <cmath>

#include <algorithm>
#include <optional>

#include <dart/collision/CollisionObject.hpp>
#include <dart/constraint/ConstraintSolver.hpp>
#include <dart/constraint/WeldJointConstraint.hpp>
#include <dart/dynamics/BodyNode.hpp>
#include <dart/dynamics/BoxShape.hpp>
#include <dart/dynamics/PrismaticJoint.hpp>
#include <dart/dynamics/RevoluteJoint.hpp>
#include <dart/dynamics/ShapeNode.hpp>
#include <dart/dynamics/Skeleton.hpp>
#include <dart/dynamics/WeldJoint.hpp>
#include <dart/simulation/World.hpp>

#include <vistask/core/error.hpp>

#include "world_state.hpp"

namespace vistask::robots {

namespace {

// The geometric Jacobian of the point `offset` of `body` (in its frame), rows v then omega in
// the world frame (DART's rows are angular, then linear).
vpMatrix world_jacobian(const dart::dynamics::BodyNode* body, const Eigen::Vector3d& offset,
                        unsigned dof) {
  const dart::math::Jacobian J = body->getWorldJacobian(offset);
  vpMatrix out(6, dof);
  for (unsigned c = 0; c < dof; ++c)
    for (unsigned r = 0; r < 3; ++r) {
      out[r][c] = J(r + 3, c);
      out[r + 3][c] = J(r, c);
    }
  return out;
}

void check_no_arm(const DynamicWorld& world, const std::string& arm) {
  if (world.state()->has_arm)
    throw Error(arm + ": the world already has an arm (one arm per world)");
}

vpHomogeneousMatrix rz(double theta) {
  return vpHomogeneousMatrix(0, 0, 0, 0, 0, theta);
}

}  // namespace

std::string to_string(TorqueStatus s) {
  switch (s) {
    case TorqueStatus::Applied:
      return "Applied";
    case TorqueStatus::Saturated:
      return "Saturated";
    case TorqueStatus::Rejected:
      return "Rejected";
  }
  return "?";
}

std::string to_string(StepStatus s) {
  switch (s) {
    case StepStatus::Ok:
      return "Ok";
    case StepStatus::JointLimit:
      return "JointLimit";
    case StepStatus::Penetration:
      return "Penetration";
  }
  return "?";
}

struct DynamicArm::Impl {
  Impl(ArmDynamicsModel m, DynamicWorld w) : model(std::move(m)), world(std::move(w)) {}
  // The world outlives the arm (other handles may hold it): the arm leaves it.
  ~Impl() {
    release();
    DynamicWorld::State& ws = *world.state();
    ws.fingers.clear();
    if (skeleton) ws.world->removeSkeleton(skeleton);
    ws.has_arm = false;
    ws.tool = nullptr;
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  ArmDynamicsModel model;
  DynamicWorld world;
  dart::dynamics::SkeletonPtr skeleton;
  std::optional<ToolModel> tool;
  dart::dynamics::BodyNode* tool_body{nullptr};
  std::optional<WristSensor> sensor;
  vpColVector contact_wrench = vpColVector(6, 0.0);
  // The gripper: its finger joints (closing by s >= 0 each), the target of s, the fingers'
  // normal forces, and the grasp weld with the object it holds.
  std::vector<dart::dynamics::PrismaticJoint*> fingers;
  double finger_target{0.0};
  std::pair<double, double> finger_force{0.0, 0.0};
  std::shared_ptr<dart::constraint::WeldJointConstraint> weld;
  std::string held;

  // The fingers' PD forces into the skeleton's force vector.
  void apply_gripper(Eigen::VectorXd& forces) const {
    if (fingers.empty()) return;
    const GripperModel& g = *tool->gripper;
    for (auto* joint : fingers) {
      const double f =
          g.kp * (finger_target - joint->getPosition(0)) - g.kd * joint->getVelocity(0);
      forces[static_cast<Eigen::Index>(joint->getIndexInSkeleton(0))] =
          std::clamp(f, -g.max_force, g.max_force);
    }
  }

  // After a step: the fingers' normal forces, and a weld when both squeeze one object.
  void update_grasp() {
    if (fingers.empty()) return;
    DynamicWorld::State& ws = *world.state();
    const double dt = ws.params.time_step;
    double normal[2] = {0.0, 0.0};
    for (int i = 0; i < 2; ++i) {
      // The constraint impulse on the finger, in its frame: the object pushes it back
      // against its closing axis (the joint's axis, in the finger's frame too).
      const Eigen::Vector6d impulse =
          fingers[static_cast<std::size_t>(i)]->getChildBodyNode()->getConstraintImpulse();
      const Eigen::Vector3d axis = fingers[static_cast<std::size_t>(i)]->getAxis();
      normal[i] = std::max(0.0, -impulse.tail<3>().dot(axis) / dt);
    }
    finger_force = {normal[0], normal[1]};
    if (weld || finger_target <= 0.0) return;
    const GripperModel& g = *tool->gripper;
    if (normal[0] < g.grip_force || normal[1] < g.grip_force) return;
    // The object both fingers touch: a free one, or the moving part of an articulated one
    // (a drawer's handle, a lid), which the weld then closes a loop through.
    const auto body_of = [](const dart::collision::CollisionObject* o) {
      return o->getShapeFrame()->asShapeNode()->getBodyNodePtr().get();
    };
    for (const DynamicWorld::State::Object& o : ws.objects) {
      bool touch[2] = {false, false};
      for (const dart::collision::Contact& c : ws.world->getLastCollisionResult().getContacts()) {
        const auto* a = body_of(c.collisionObject1);
        const auto* b = body_of(c.collisionObject2);
        for (int i = 0; i < 2; ++i) {
          const auto* finger = fingers[static_cast<std::size_t>(i)]->getChildBodyNode();
          touch[i] = touch[i] || (a == finger && b == o.body) || (b == finger && a == o.body);
        }
      }
      if (touch[0] && touch[1]) {
        weld = std::make_shared<dart::constraint::WeldJointConstraint>(tool_body, o.body);
        ws.world->getConstraintSolver()->addConstraint(weld);
        held = o.name;
        return;
      }
    }
  }

  void release() {
    if (!weld) return;
    world.state()->world->getConstraintSolver()->removeConstraint(weld);
    weld.reset();
    held.clear();
  }
  dart::dynamics::BodyNode* last{nullptr};
  Eigen::Isometry3d last_Me{Eigen::Isometry3d::Identity()};
  Eigen::VectorXd tau;
  bool holding{false};
  std::vector<unsigned> saturated;
  int at_limit{-1};

  void check_q(const vpColVector& q, const std::string& what) const {
    const unsigned n = model.kinematics.dof();
    if (q.size() != n)
      throw Error(model.kinematics.name() + ": " + what + " has " + std::to_string(q.size()) +
                  " entries for " + std::to_string(n) + " joints");
    const vpColVector lo = model.kinematics.q_min(), hi = model.kinematics.q_max();
    for (unsigned j = 0; j < n; ++j)
      if (!std::isfinite(q[j]) || q[j] < lo[j] || q[j] > hi[j])
        throw Error(model.kinematics.name() + ": " + what + " of joint " + std::to_string(j + 1) +
                    " is " + std::to_string(q[j]) + " rad, outside [" + std::to_string(lo[j]) +
                    ", " + std::to_string(hi[j]) + "]");
  }

  Eigen::VectorXd hold_torque() const {
    const unsigned n = model.kinematics.dof();
    return skeleton->getGravityForces().head(n) -
           to_eigen(model.viscous_friction).cwiseProduct(skeleton->getVelocities().head(n));
  }
};

DynamicArm::DynamicArm(ArmDynamicsModel model, DynamicsParams params, const vpColVector& q0)
    : DynamicArm(DynamicWorld(params), std::move(model), q0) {}

DynamicArm::DynamicArm(DynamicWorld world, ArmDynamicsModel model, const vpColVector& q0)
    : impl_((model.validate(), check_no_arm(world, model.kinematics.name()),
             std::make_unique<Impl>(std::move(model), std::move(world)))) {
  Impl& m = *impl_;
  DynamicWorld::State& ws = *m.world.state();
  const DhKinematics& kin = m.model.kinematics;
  const unsigned n = kin.dof();

  m.skeleton = dart::dynamics::Skeleton::create(kin.name());
  dart::dynamics::BodyNode* parent = nullptr;
  vpHomogeneousMatrix parent_Mjoint = kin.fM0();  // from the parent body (or f) to joint i
  for (unsigned i = 0; i < n; ++i) {
    const DhJoint& dh = kin.joints()[i];
    // T_i = Rz(offset) Rz(q) [Tz(d) Tx(a) Rx(alpha)]: the joint frame is the parent's DH
    // frame turned by the offset; the child's frame i is the rest of T_i.
    const vpHomogeneousMatrix joint_Mchild = kin.link_transform(i, -dh.theta_offset);
    dart::dynamics::RevoluteJoint::Properties jp;
    jp.mName = "joint" + std::to_string(i + 1);
    jp.mAxis = Eigen::Vector3d::UnitZ();
    jp.mT_ParentBodyToJoint = to_eigen(parent_Mjoint * rz(dh.theta_offset));
    jp.mT_ChildBodyToJoint = to_eigen(joint_Mchild).inverse();
    dart::dynamics::BodyNode::Properties bp;
    bp.mName = "link" + std::to_string(i + 1);
    bp.mInertia = to_dart(m.model.links[i]);
    auto pair =
        m.skeleton->createJointAndBodyNodePair<dart::dynamics::RevoluteJoint>(parent, jp, bp);
    dart::dynamics::RevoluteJoint* joint = pair.first;
    joint->setActuatorType(dart::dynamics::Joint::FORCE);
    joint->setPositionLowerLimit(0, dh.q_min);
    joint->setPositionUpperLimit(0, dh.q_max);
    joint->setLimitEnforcement(true);
    joint->setForceLowerLimit(0, -m.model.tau_max[i]);
    joint->setForceUpperLimit(0, m.model.tau_max[i]);
    joint->setDampingCoefficient(0, m.model.viscous_friction[i]);
    joint->setCoulombFriction(0, m.model.coulomb_friction[i]);
    parent = pair.second;
    parent_Mjoint = vpHomogeneousMatrix();
  }
  m.last = parent;
  m.last_Me = to_eigen(kin.flange_Me());

  ws.world->addSkeleton(m.skeleton);
  ws.has_arm = true;

  vpColVector q = q0;
  if (q.size() == 0) q = 0.5 * (kin.q_min() + kin.q_max());
  set_state(q);
  m.tau = Eigen::VectorXd::Zero(n);
}

DynamicArm::~DynamicArm() = default;
DynamicArm::DynamicArm(DynamicArm&&) noexcept = default;
DynamicArm& DynamicArm::operator=(DynamicArm&&) noexcept = default;

const ArmDynamicsModel& DynamicArm::model() const {
  return impl_->model;
}
const DynamicsParams& DynamicArm::params() const {
  return impl_->world.params();
}

DynamicWorld DynamicArm::world() const {
  return impl_->world;
}

void DynamicArm::attach_tool(const ToolModel& tool, const WristSensorParams& sensor) {
  Impl& m = *impl_;
  if (m.tool)
    throw Error(m.model.kinematics.name() + ": a tool ('" + m.tool->name +
                "') is already attached");
  tool.validate();
  WristSensor s(sensor, params().time_step);
  dart::dynamics::WeldJoint::Properties jp;
  jp.mName = "tool_mount";
  jp.mT_ParentBodyToJoint = m.last_Me;
  dart::dynamics::BodyNode::Properties bp;
  bp.mName = "tool";
  LinkInertia tool_body;
  tool_body.mass = tool.mass;
  tool_body.com = tool.com;
  tool_body.inertia = tool.inertia;
  bp.mInertia = to_dart(tool_body);
  auto* body =
      m.skeleton->createJointAndBodyNodePair<dart::dynamics::WeldJoint>(m.last, jp, bp).second;
  for (const CollisionShape& shape : tool.shapes) {
    auto* node =
        body->createShapeNodeWith<dart::dynamics::CollisionAspect, dart::dynamics::DynamicsAspect>(
            to_dart(shape));
    node->setRelativeTransform(to_eigen(shape.pose));
  }
  if (tool.gripper) {
    const GripperModel& g = *tool.gripper;
    for (int side = 0; side < 2; ++side) {
      // The finger at +x_e closes along -x_e, the other along +x_e; s = 0 is wide open.
      const double sign = side == 0 ? 1.0 : -1.0;
      dart::dynamics::PrismaticJoint::Properties fp;
      fp.mName = side == 0 ? "finger_1" : "finger_2";
      fp.mAxis = Eigen::Vector3d(-sign, 0.0, 0.0);
      fp.mT_ParentBodyToJoint = to_eigen(vpHomogeneousMatrix(
          sign * 0.5 * (g.max_opening + g.finger_size[0]), 0, g.finger_z, 0, 0, 0));
      dart::dynamics::BodyNode::Properties fb;
      fb.mName = fp.mName;
      fb.mInertia = to_dart(uniform_box(g.finger_mass, g.finger_size));
      auto pair =
          m.skeleton->createJointAndBodyNodePair<dart::dynamics::PrismaticJoint>(body, fp, fb);
      pair.first->setActuatorType(dart::dynamics::Joint::FORCE);
      pair.first->setPositionLowerLimit(0, 0.0);
      pair.first->setPositionUpperLimit(0, 0.5 * g.max_opening);
      pair.first->setLimitEnforcement(true);
      auto* node = pair.second->createShapeNodeWith<dart::dynamics::CollisionAspect,
                                                    dart::dynamics::DynamicsAspect>(
          std::make_shared<dart::dynamics::BoxShape>(
              Eigen::Vector3d(g.finger_size[0], g.finger_size[1], g.finger_size[2])));
      node->getDynamicsAspect()->setFrictionCoeff(1.0);
      m.fingers.push_back(pair.first);
      m.world.state()->fingers.push_back(pair.second);
    }
  }
  m.tool = tool;
  m.tool_body = body;
  m.sensor.emplace(s);
  m.world.state()->tool = body;
}

namespace {

const GripperModel& gripper_of(const std::optional<ToolModel>& tool, const std::string& arm) {
  if (!tool || !tool->gripper) throw Error(arm + ": no gripper is attached");
  return *tool->gripper;
}

}  // namespace

void DynamicArm::set_gripper_opening(double opening) {
  Impl& m = *impl_;
  const GripperModel& g = gripper_of(m.tool, m.model.kinematics.name());
  if (!(opening >= 0.0 && opening <= g.max_opening))
    throw Error(m.model.kinematics.name() + ": gripper opening " + std::to_string(opening) +
                " m outside [0, " + std::to_string(g.max_opening) + "]");
  // Wider than the fingers are now: the hand opens, and lets go.
  if (opening > gripper_opening() + 1e-4) m.release();
  m.finger_target = 0.5 * (g.max_opening - opening);
}

double DynamicArm::gripper_opening() const {
  const Impl& m = *impl_;
  const GripperModel& g = gripper_of(m.tool, m.model.kinematics.name());
  return g.max_opening - m.fingers[0]->getPosition(0) - m.fingers[1]->getPosition(0);
}

std::pair<double, double> DynamicArm::finger_forces() const {
  return impl_->finger_force;
}

std::string DynamicArm::grasped() const {
  return impl_->held;
}

bool DynamicArm::has_tool() const {
  return impl_->tool.has_value();
}

const ToolModel& DynamicArm::tool() const {
  if (!impl_->tool) throw Error(impl_->model.kinematics.name() + ": no tool is attached");
  return *impl_->tool;
}

vpHomogeneousMatrix DynamicArm::fMt() const {
  return impl_->tool ? fMe() * impl_->tool->eMt : fMe();
}

vpMatrix DynamicArm::fJt() const {
  const Impl& m = *impl_;
  const Eigen::Vector3d offset =
      (m.last_Me * to_eigen(m.tool ? m.tool->eMt : vpHomogeneousMatrix())).translation();
  return world_jacobian(m.last, offset, dof());
}

vpColVector DynamicArm::contact_wrench_e() const {
  return impl_->contact_wrench;
}

vpColVector DynamicArm::sensor_wrench_e() const {
  return impl_->sensor ? impl_->sensor->reading() : vpColVector(6, 0.0);
}

std::function<bool(vpColVector&)> DynamicArm::wrench_sensor(const vpHomogeneousMatrix& eMx) const {
  const Impl* m = impl_.get();
  return [m, eMx](vpColVector& w) {
    if (!m->sensor) return false;
    w = change_wrench_frame(m->sensor->reading(), eMx);
    return true;
  };
}
unsigned DynamicArm::dof() const {
  return impl_->model.kinematics.dof();
}

TorqueStatus DynamicArm::set_torque(const vpColVector& tau) {
  Impl& m = *impl_;
  const unsigned n = dof();
  if (tau.size() != n)
    throw Error(m.model.kinematics.name() + ": torque has " + std::to_string(tau.size()) +
                " entries for " + std::to_string(n) + " joints");
  m.saturated.clear();
  for (unsigned j = 0; j < n; ++j)
    if (!std::isfinite(tau[j])) {
      m.holding = true;
      return TorqueStatus::Rejected;
    }
  m.holding = false;
  m.tau = to_eigen(tau);
  for (unsigned j = 0; j < n; ++j) {
    const double limit = m.model.tau_max[j];
    if (std::abs(m.tau[j]) > limit) {
      m.tau[j] = std::copysign(limit, m.tau[j]);
      m.saturated.push_back(j);
    }
  }
  return m.saturated.empty() ? TorqueStatus::Applied : TorqueStatus::Saturated;
}

vpColVector DynamicArm::applied_torque() const {
  return to_visp(impl_->holding ? impl_->hold_torque() : impl_->tau);
}

std::vector<unsigned> DynamicArm::saturated_joints() const {
  return impl_->saturated;
}

StepStatus DynamicArm::step() {
  Impl& m = *impl_;
  Eigen::VectorXd tau = m.holding ? m.hold_torque() : m.tau;
  const Eigen::VectorXd limit = to_eigen(m.model.tau_max);
  tau = tau.cwiseMax(-limit).cwiseMin(limit);
  Eigen::VectorXd forces =
      Eigen::VectorXd::Zero(static_cast<Eigen::Index>(m.skeleton->getNumDofs()));
  forces.head(dof()) = tau;
  m.apply_gripper(forces);
  m.skeleton->setForces(forces);
  DynamicWorld::State& ws = *m.world.state();
  ws.step();
  if (m.tool_body) {
    // The contacts' impulse on the tool over the step, in the tool's frame e (DART's spatial
    // order: angular, then linear, about e's origin).
    Eigen::Vector6d impulse = m.tool_body->getConstraintImpulse();
    // The fingers' contacts reach the palm through their joints: their impulses, moved to
    // e (a torque about e's origin is R tau_F + p x R f_F).
    const Eigen::Isometry3d world_Me = m.tool_body->getWorldTransform();
    for (auto* joint : m.fingers) {
      const dart::dynamics::BodyNode* finger = joint->getChildBodyNode();
      const Eigen::Isometry3d eMF = world_Me.inverse() * finger->getWorldTransform();
      const Eigen::Vector6d i_F = finger->getConstraintImpulse();
      const Eigen::Vector3d f = eMF.linear() * i_F.tail<3>();
      impulse.head<3>() += eMF.linear() * i_F.head<3>() + eMF.translation().cross(f);
      impulse.tail<3>() += f;
    }
    for (unsigned i = 0; i < 3; ++i) {
      m.contact_wrench[i] = impulse[static_cast<int>(i) + 3] / ws.params.time_step;
      m.contact_wrench[i + 3] = impulse[static_cast<int>(i)] / ws.params.time_step;
    }
    m.sensor->sample(m.contact_wrench);
  }
  m.at_limit = -1;
  m.update_grasp();
  const Eigen::VectorXd q = m.skeleton->getPositions().head(dof());
  const double tolerance = 1e-6;
  for (unsigned j = 0; j < dof(); ++j) {
    const DhJoint& dh = m.model.kinematics.joints()[j];
    if (q[j] <= dh.q_min + tolerance || q[j] >= dh.q_max - tolerance) {
      m.at_limit = static_cast<int>(j);
      break;
    }
  }
  if (ws.max_depth > ws.params.max_penetration) return StepStatus::Penetration;
  return m.at_limit < 0 ? StepStatus::Ok : StepStatus::JointLimit;
}

int DynamicArm::joint_at_limit() const {
  return impl_->at_limit;
}

double DynamicArm::time() const {
  return impl_->world.time();
}

vpColVector DynamicArm::q() const {
  return to_visp(impl_->skeleton->getPositions().head(impl_->model.kinematics.dof()));
}

vpColVector DynamicArm::qdot() const {
  return to_visp(impl_->skeleton->getVelocities().head(impl_->model.kinematics.dof()));
}

void DynamicArm::set_state(const vpColVector& q, const vpColVector& qdot) {
  Impl& m = *impl_;
  m.check_q(q, "q");
  vpColVector v = qdot.size() == 0 ? vpColVector(dof(), 0.0) : qdot;
  if (v.size() != dof())
    throw Error(m.model.kinematics.name() + ": qdot has " + std::to_string(v.size()) +
                " entries for " + std::to_string(dof()) + " joints");
  for (unsigned j = 0; j < dof(); ++j)
    if (!std::isfinite(v[j]))
      throw Error(m.model.kinematics.name() + ": qdot of joint " + std::to_string(j + 1) +
                  " is not finite");
  Eigen::VectorXd positions = m.skeleton->getPositions(), velocities = m.skeleton->getVelocities();
  positions.head(dof()) = to_eigen(q);
  velocities.head(dof()) = to_eigen(v);
  m.skeleton->setPositions(positions);
  m.skeleton->setVelocities(velocities);
}

vpMatrix DynamicArm::mass_matrix() const {
  const unsigned n = dof();
  const Eigen::MatrixXd M = impl_->skeleton->getMassMatrix().topLeftCorner(n, n);
  vpMatrix out(static_cast<unsigned>(M.rows()), static_cast<unsigned>(M.cols()));
  for (unsigned r = 0; r < out.getRows(); ++r)
    for (unsigned c = 0; c < out.getCols(); ++c) out[r][c] = M(r, c);
  return out;
}

vpColVector DynamicArm::bias_torque() const {
  return to_visp(impl_->skeleton->getCoriolisAndGravityForces().head(dof()));
}

vpColVector DynamicArm::gravity_torque() const {
  return to_visp(impl_->skeleton->getGravityForces().head(dof()));
}

vpHomogeneousMatrix DynamicArm::fMe() const {
  return to_visp(impl_->last->getWorldTransform() * impl_->last_Me);
}

vpMatrix DynamicArm::fJe() const {
  return world_jacobian(impl_->last, impl_->last_Me.translation(), dof());
}

}  // namespace vistask::robots
