#include <vistask/robots/dynamics/dynamic_joint_drive.hpp>

#include <algorithm>
#include <cmath>

#include <vistask/core/error.hpp>

namespace vistask::robots {

void InnerLoopParams::validate(double time_step, unsigned dof) const {
  if (!(bandwidth_hz > 0.0) || !std::isfinite(bandwidth_hz) || bandwidth_hz * time_step > 0.1)
    throw Error(
        "InnerLoopParams::bandwidth_hz must be > 0 and below a tenth of the plant's "
        "rate (got " +
        std::to_string(bandwidth_hz) + " Hz at a " + std::to_string(time_step) + " s step)");
  if (!(damping_ratio > 0.0) || !std::isfinite(damping_ratio))
    throw Error("InnerLoopParams::damping_ratio must be finite and > 0 (got " +
                std::to_string(damping_ratio) + ")");
  if (!(max_lead > 0.0) || !std::isfinite(max_lead))
    throw Error("InnerLoopParams::max_lead must be finite and > 0 (got " +
                std::to_string(max_lead) + " rad)");
  if (min_stiffness.size() != 0 && dof != 0 && min_stiffness.size() != dof)
    throw Error("InnerLoopParams::min_stiffness has " + std::to_string(min_stiffness.size()) +
                " entries for " + std::to_string(dof) + " joints");
  for (unsigned j = 0; j < min_stiffness.size(); ++j)
    if (!(min_stiffness[j] >= 0.0) || !std::isfinite(min_stiffness[j]))
      throw Error("InnerLoopParams::min_stiffness[" + std::to_string(j) +
                  "] must be finite and >= 0 (got " + std::to_string(min_stiffness[j]) + ")");
}

DynamicJointDrive::DynamicJointDrive(ArmDynamicsModel model, InnerLoopParams loop,
                                     DynamicsParams params)
    : arm_(std::move(model), params), loop_(loop) {
  loop_.validate(arm_.params().time_step, arm_.dof());
  q_ref_ = arm_.q();
  t_end_ = arm_.time();
}

void DynamicJointDrive::reset(const vpColVector& q) {
  arm_.set_state(q);
  q_ref_ = q;
  t_end_ = arm_.time();
}

JointDriveState DynamicJointDrive::follow(const vpColVector& qdot_command, double dt) {
  if (qdot_command.size() != arm_.dof())
    throw Error("DynamicJointDrive: the command has " + std::to_string(qdot_command.size()) +
                " entries for " + std::to_string(arm_.dof()) + " joints");
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw Error("DynamicJointDrive: the period must be finite and > 0 (got " + std::to_string(dt) +
                " s)");
  const double h = arm_.params().time_step;
  const vpColVector lo = arm_.model().kinematics.q_min(), hi = arm_.model().kinematics.q_max();
  t_end_ += dt;
  JointDriveState out;
  const double w = 2.0 * 3.14159265358979323846 * loop_.bandwidth_hz;
  const double kp = w * w, kd = 2.0 * loop_.damping_ratio * w;
  const double lead_max = loop_.max_lead;
  const vpColVector& friction = arm_.model().viscous_friction;
  const vpColVector& tau_max = arm_.model().tau_max;
  while (arm_.time() + 0.5 * h < t_end_) {
    const vpColVector q = arm_.q(), qdot = arm_.qdot();
    vpColVector a(arm_.dof());
    for (unsigned j = 0; j < arm_.dof(); ++j) {
      // The reference leads the joint by at most what the loop recovers without
      // overshoot; beyond that, while the torque limits hold the joint back, it waits.
      q_ref_[j] = std::clamp(q_ref_[j] + qdot_command[j] * h, lo[j], hi[j]);
      q_ref_[j] = std::clamp(q_ref_[j], q[j] - lead_max, q[j] + lead_max);
      a[j] = kp * (q_ref_[j] - q[j]) + kd * (qdot_command[j] - qdot[j]);
    }
    // tau = s M a + b: the acceleration is scaled down as a whole (s <= 1) until every
    // torque is within its limit, so that the joints stay decoupled; clipping M a alone
    // would leave the inertial coupling of the clipped joint on the others (a kick on the
    // light wrist when the shoulder saturates).
    const vpMatrix M = arm_.mass_matrix();
    vpColVector Ma = M * a;
    for (unsigned j = 0; j < loop_.min_stiffness.size(); ++j) {
      const double k_f = loop_.min_stiffness[j] - M[j][j] * kp;
      if (k_f <= 0.0) continue;
      const double d_f = 2.0 * loop_.damping_ratio * std::sqrt(k_f * M[j][j]);
      Ma[j] += k_f * (q_ref_[j] - q[j]) + d_f * (qdot_command[j] - qdot[j]);
    }
    vpColVector b = arm_.bias_torque();
    for (unsigned j = 0; j < arm_.dof(); ++j) b[j] += friction[j] * qdot[j];
    double scale = 1.0;
    for (unsigned j = 0; j < arm_.dof(); ++j) {
      const double limit = tau_max[j];
      const double room = Ma[j] > 0.0 ? limit - b[j] : limit + b[j];
      if (std::abs(Ma[j]) * scale > room) scale = std::max(0.0, room / std::abs(Ma[j]));
    }
    if (scale < 1.0) ++scaled_steps_;
    if (arm_.set_torque(Ma * scale + b) == TorqueStatus::Saturated) ++saturated_steps_;
    if (arm_.step() == StepStatus::JointLimit) out.joint_limit_reached = true;
  }
  out.q = arm_.q();
  out.qdot = arm_.qdot();
  return out;
}

}  // namespace vistask::robots
