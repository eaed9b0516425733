#include <vistask/robots/arms/simulated_arm.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <utility>

#include <visp3/core/vpPoseVector.h>
#include <visp3/core/vpRotationMatrix.h>
#include <visp3/core/vpVelocityTwistMatrix.h>

#include <vistask/core/error.hpp>

namespace vistask::robots {

namespace {

std::string frame_name(vpRobot::vpControlFrameType frame) {
  switch (frame) {
    case vpRobot::REFERENCE_FRAME:
      return "REFERENCE_FRAME";
    case vpRobot::JOINT_STATE:
      return "JOINT_STATE";
    case vpRobot::END_EFFECTOR_FRAME:
      return "END_EFFECTOR_FRAME";
    case vpRobot::CAMERA_FRAME:
      return "CAMERA_FRAME";
    case vpRobot::MIXT_FRAME:
      return "MIXT_FRAME";
  }
  return "frame " + std::to_string(static_cast<int>(frame));
}

[[noreturn]] void unsupported(const char* call, vpRobot::vpControlFrameType frame) {
  throw Error(std::string("SimulatedArm::") + call + ": unsupported frame " + frame_name(frame));
}

void check_size(const char* call, const vpColVector& v, unsigned expected) {
  if (v.size() != expected) {
    throw Error(std::string("SimulatedArm::") + call + ": vector of size " +
                std::to_string(v.size()) + ", expected " + std::to_string(expected));
  }
}

// [R 0; 0 R] for mapping twists between frames.
vpMatrix block_rotation(const vpRotationMatrix& R) {
  vpMatrix R6(6, 6, 0.0);
  for (unsigned r = 0; r < 3; ++r) {
    for (unsigned c = 0; c < 3; ++c) R6[r][c] = R6[r + 3][c + 3] = R[r][c];
  }
  return R6;
}

}  // namespace

SimulatedArm::SimulatedArm(std::shared_ptr<const ArmKinematics> kinematics,
                           const vpHomogeneousMatrix& wMf, double sampling_time)
    : kinematics_(std::move(kinematics)), wMf_(wMf) {
  if (!kinematics_) throw Error("SimulatedArm: kinematics is null");
  if (!wMf_.isAnHomogeneousMatrix()) throw Error("SimulatedArm: wMf is not a rigid transform");
  setSamplingTime(sampling_time);
  const unsigned n = kinematics_->dof();
  nDof = static_cast<int>(n);
  eJeAvailable = 1;
  fJeAvailable = 1;
  const vpColVector lo = kinematics_->q_min(), hi = kinematics_->q_max();
  q_initial_.resize(n);
  for (unsigned i = 0; i < n; ++i) {
    q_initial_[i] = (lo[i] <= 0.0 && 0.0 <= hi[i]) ? 0.0 : 0.5 * (lo[i] + hi[i]);
  }
  init();
}

void SimulatedArm::init() {
  q_ = q_initial_;
  q_last_displacement_ = q_;
  qdot_ = vpColVector(kinematics_->dof(), 0.0);
  joint_limit_reached_ = false;
  velocity_saturated_ = false;
  if (drive_) drive_->reset(q_);
}

void SimulatedArm::set_joint_drive(std::shared_ptr<JointDrive> drive) {
  drive_ = std::move(drive);
  if (drive_) drive_->reset(q_);
  qdot_ = vpColVector(kinematics_->dof(), 0.0);
}

void SimulatedArm::setSamplingTime(const double& delta_t) {
  if (!(delta_t > 0.0) || !std::isfinite(delta_t)) {
    throw Error("SimulatedArm: sampling time = " + std::to_string(delta_t) + " s is not positive");
  }
  vpRobotSimulator::setSamplingTime(delta_t);
}

void SimulatedArm::get_fJe(vpMatrix& J_fe) {
  J_fe = kinematics_->fJe(q_);
}

void SimulatedArm::get_eJe(vpMatrix& J_ee) {
  const vpRotationMatrix eRf = fMe().getRotationMatrix().inverse();
  J_ee = block_rotation(eRf) * kinematics_->fJe(q_);
}

vpHomogeneousMatrix SimulatedArm::fMe() const {
  return kinematics_->fMe(q_);
}

tasks::JointLimits SimulatedArm::joint_limits() const {
  return {kinematics_->q_min(), kinematics_->q_max(), kinematics_->qdot_max()};
}

vpHomogeneousMatrix SimulatedArm::wMe() const {
  return wMf_ * fMe();
}

void SimulatedArm::getDisplacement(const vpRobot::vpControlFrameType frame, vpColVector& d) {
  if (frame != vpRobot::JOINT_STATE) unsupported("getDisplacement", frame);
  d = q_ - q_last_displacement_;
  q_last_displacement_ = q_;
}

void SimulatedArm::getPosition(const vpRobot::vpControlFrameType frame, vpColVector& position) {
  switch (frame) {
    case vpRobot::JOINT_STATE:
      position = q_;
      return;
    case vpRobot::REFERENCE_FRAME:
      position = vpPoseVector(fMe());
      return;
    default:
      unsupported("getPosition", frame);
  }
}

void SimulatedArm::setPosition(const vpRobot::vpControlFrameType frame, const vpColVector& q) {
  if (frame != vpRobot::JOINT_STATE) unsupported("setPosition", frame);
  const unsigned n = kinematics_->dof();
  check_size("setPosition", q, n);
  const vpColVector lo = kinematics_->q_min(), hi = kinematics_->q_max();
  for (unsigned i = 0; i < n; ++i) {
    if (!(lo[i] <= q[i] && q[i] <= hi[i])) {
      std::ostringstream os;
      os << "SimulatedArm::setPosition: joint " << i << " q = " << q[i] << " outside [" << lo[i]
         << ", " << hi[i] << "]";
      throw Error(os.str());
    }
  }
  q_ = q;
  qdot_ = vpColVector(n, 0.0);
  joint_limit_reached_ = false;
  velocity_saturated_ = false;
  if (drive_) drive_->reset(q_);
}

void SimulatedArm::set_eMc(const vpHomogeneousMatrix& eMc) {
  if (!eMc.isAnHomogeneousMatrix())
    throw Error(
        "SimulatedArm::set_eMc: eMc is not a rigid transform (a rotation and a finite "
        "translation)");
  eMc_ = eMc;
}

vpRobot::vpRobotStateType SimulatedArm::setRobotState(const vpRobot::vpRobotStateType state) {
  if (state != vpRobot::STATE_VELOCITY_CONTROL) qdot_ = vpColVector(kinematics_->dof(), 0.0);
  return vpRobot::setRobotState(state);
}

void SimulatedArm::setVelocity(const vpRobot::vpControlFrameType frame, const vpColVector& vel) {
  const unsigned n = kinematics_->dof();
  vpColVector qdot;
  switch (frame) {
    case vpRobot::JOINT_STATE:
      check_size("setVelocity", vel, n);
      qdot = vel;
      break;
    case vpRobot::REFERENCE_FRAME:
      check_size("setVelocity", vel, 6);
      qdot = kinematics_->fJe(q_).pseudoInverse() * vel;
      break;
    case vpRobot::END_EFFECTOR_FRAME: {
      check_size("setVelocity", vel, 6);
      vpMatrix J_ee;
      get_eJe(J_ee);
      qdot = J_ee.pseudoInverse() * vel;
      break;
    }
    case vpRobot::CAMERA_FRAME: {
      check_size("setVelocity", vel, 6);
      vpMatrix J_ee;
      get_eJe(J_ee);
      qdot = (vpVelocityTwistMatrix(eMc_.inverse()) * J_ee).pseudoInverse() * vel;
      break;
    }
    default:
      unsupported("setVelocity", frame);
  }
  if (getRobotState() != vpRobot::STATE_VELOCITY_CONTROL) return;
  step(qdot);
}

void SimulatedArm::step(const vpColVector& qdot_command) {
  const unsigned n = kinematics_->dof();
  const vpColVector vmax = kinematics_->qdot_max();
  // Non-finite commands are treated as no motion rather than poisoning the state.
  vpColVector qdot = qdot_command;
  for (unsigned i = 0; i < n; ++i) {
    if (!std::isfinite(qdot[i])) qdot = vpColVector(n, 0.0);
  }
  double scale = 1.0;
  for (unsigned i = 0; i < n; ++i) scale = std::max(scale, std::abs(qdot[i]) / vmax[i]);
  velocity_saturated_ = scale > 1.0;
  if (velocity_saturated_) qdot /= scale;

  const double dt = getSamplingTime();
  if (drive_) {
    JointDriveState state = drive_->follow(qdot, dt);
    q_ = std::move(state.q);
    qdot_ = std::move(state.qdot);
    joint_limit_reached_ = state.joint_limit_reached;
    return;
  }
  const vpColVector lo = kinematics_->q_min(), hi = kinematics_->q_max();
  joint_limit_reached_ = false;
  for (unsigned i = 0; i < n; ++i) {
    const double next = q_[i] + qdot[i] * dt;
    const double clamped = std::min(hi[i], std::max(lo[i], next));
    if (clamped != next) joint_limit_reached_ = true;
    q_[i] = clamped;
  }
  qdot_ = qdot;
}

}  // namespace vistask::robots
