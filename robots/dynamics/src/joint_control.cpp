#include <vistask/robots/dynamics/joint_control.hpp>

#include <cmath>
#include <string>

#include <vistask/core/error.hpp>

namespace vistask::robots {

void JointPdGains::validate(unsigned dof) const {
  if (kp.size() != dof || kd.size() != dof)
    throw Error("JointPdGains: kp has " + std::to_string(kp.size()) + " and kd " +
                std::to_string(kd.size()) + " entries for " + std::to_string(dof) + " joints");
  for (unsigned j = 0; j < dof; ++j)
    if (!(kp[j] >= 0.0) || !(kd[j] >= 0.0) || !std::isfinite(kp[j]) || !std::isfinite(kd[j]))
      throw Error("JointPdGains: joint " + std::to_string(j + 1) + " has kp " +
                  std::to_string(kp[j]) + ", kd " + std::to_string(kd[j]) +
                  " (must be finite and >= 0)");
}

JointPdGains barrett_wam_joint_gains() {
  JointPdGains g{vpColVector(7), vpColVector(7)};
  const double kp[] = {900, 2500, 600, 500, 50, 50, 8};
  const double kd[] = {10, 20, 5, 2, 0.5, 0.5, 0.05};
  for (unsigned j = 0; j < 7; ++j) {
    g.kp[j] = kp[j];
    g.kd[j] = kd[j];
  }
  return g;
}

vpColVector gravity_compensation(const DynamicArm& arm) {
  return arm.gravity_torque();
}

vpColVector joint_pd(const DynamicArm& arm, const JointPdGains& gains, const vpColVector& q_d,
                     const vpColVector& qdot_d) {
  const unsigned n = arm.dof();
  gains.validate(n);
  const vpColVector v_d = qdot_d.size() == 0 ? vpColVector(n, 0.0) : qdot_d;
  if (q_d.size() != n || v_d.size() != n)
    throw Error("joint_pd: q_d has " + std::to_string(q_d.size()) + " and qdot_d " +
                std::to_string(v_d.size()) + " entries for " + std::to_string(n) + " joints");
  for (unsigned j = 0; j < n; ++j)
    if (!std::isfinite(q_d[j]) || !std::isfinite(v_d[j]))
      throw Error("joint_pd: the set point of joint " + std::to_string(j + 1) + " is not finite");
  const vpColVector q = arm.q(), qdot = arm.qdot();
  vpColVector tau = arm.gravity_torque();
  for (unsigned j = 0; j < n; ++j)
    tau[j] += gains.kp[j] * (q_d[j] - q[j]) + gains.kd[j] * (v_d[j] - qdot[j]);
  return tau;
}

}  // namespace vistask::robots
