#include <vistask/robots/dynamics/dynamic_arm.hpp>

#include <cmath>

#include <optional>

#include <dart/dynamics/BodyNode.hpp>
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
    DynamicWorld::State& ws = *world.state();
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
    return skeleton->getGravityForces() -
           to_eigen(model.viscous_friction).cwiseProduct(skeleton->getVelocities());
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
    const LinkInertia& li = m.model.links[i];
    Eigen::Matrix3d I;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) I(r, c) = li.inertia[r][c];
    bp.mInertia =
        dart::dynamics::Inertia(li.mass, Eigen::Vector3d(li.com[0], li.com[1], li.com[2]), I);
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
  Eigen::Matrix3d I;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) I(r, c) = tool.inertia[r][c];
  bp.mInertia =
      dart::dynamics::Inertia(tool.mass, Eigen::Vector3d(tool.com[0], tool.com[1], tool.com[2]), I);
  auto* body =
      m.skeleton->createJointAndBodyNodePair<dart::dynamics::WeldJoint>(m.last, jp, bp).second;
  for (const CollisionShape& shape : tool.shapes) {
    auto* node =
        body->createShapeNodeWith<dart::dynamics::CollisionAspect, dart::dynamics::DynamicsAspect>(
            to_dart(shape));
    node->setRelativeTransform(to_eigen(shape.pose));
  }
  m.tool = tool;
  m.tool_body = body;
  m.sensor.emplace(s);
  m.world.state()->tool = body;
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
  m.skeleton->setForces(tau);
  DynamicWorld::State& ws = *m.world.state();
  ws.step();
  if (m.tool_body) {
    // The contacts' impulse on the tool over the step, in the tool's frame e (DART's spatial
    // order: angular, then linear, about e's origin).
    const Eigen::Vector6d impulse = m.tool_body->getConstraintImpulse();
    for (unsigned i = 0; i < 3; ++i) {
      m.contact_wrench[i] = impulse[static_cast<int>(i) + 3] / ws.params.time_step;
      m.contact_wrench[i + 3] = impulse[static_cast<int>(i)] / ws.params.time_step;
    }
    m.sensor->sample(m.contact_wrench);
  }
  m.at_limit = -1;
  const Eigen::VectorXd q = m.skeleton->getPositions();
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
  return to_visp(impl_->skeleton->getPositions());
}

vpColVector DynamicArm::qdot() const {
  return to_visp(impl_->skeleton->getVelocities());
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
  m.skeleton->setPositions(to_eigen(q));
  m.skeleton->setVelocities(to_eigen(v));
}

vpMatrix DynamicArm::mass_matrix() const {
  const Eigen::MatrixXd& M = impl_->skeleton->getMassMatrix();
  vpMatrix out(static_cast<unsigned>(M.rows()), static_cast<unsigned>(M.cols()));
  for (unsigned r = 0; r < out.getRows(); ++r)
    for (unsigned c = 0; c < out.getCols(); ++c) out[r][c] = M(r, c);
  return out;
}

vpColVector DynamicArm::bias_torque() const {
  return to_visp(impl_->skeleton->getCoriolisAndGravityForces());
}

vpColVector DynamicArm::gravity_torque() const {
  return to_visp(impl_->skeleton->getGravityForces());
}

vpHomogeneousMatrix DynamicArm::fMe() const {
  return to_visp(impl_->last->getWorldTransform() * impl_->last_Me);
}

vpMatrix DynamicArm::fJe() const {
  return world_jacobian(impl_->last, impl_->last_Me.translation(), dof());
}

}  // namespace vistask::robots
