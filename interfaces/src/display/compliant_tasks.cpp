#include <vistask/interfaces/display/compliant_tasks.hpp>

#include <cmath>
#include <utility>

#include <visp3/core/vpRotationMatrix.h>

#include <vistask/core/error.hpp>
#include <vistask/tasks/cartesian.hpp>

namespace vistask::interfaces::display {

namespace {

std::string num(double v) {
  return std::to_string(v);
}

void positive(const char* name, double v) {
  if (!(std::isfinite(v) && v > 0.0))
    throw Error(std::string("CompliantParams::") + name + " must be finite and > 0, got " + num(v));
}

// The unit vector of a 3-vector, naming it when it has no direction.
vpColVector unit(const vpColVector& d, const char* what) {
  if (d.size() != 3 || !std::isfinite(d.frobeniusNorm()) || d.frobeniusNorm() < 1e-9)
    throw Error(std::string(what) + " must be a finite, non-zero 3-vector");
  return d / d.frobeniusNorm();
}

// A rotation whose first column is the unit d.
vpRotationMatrix with_x_along(const vpColVector& d) {
  // The axis of c least aligned with d, made orthogonal to it.
  unsigned k = 0;
  for (unsigned i = 1; i < 3; ++i)
    if (std::abs(d[i]) < std::abs(d[k])) k = i;
  vpColVector e(3, 0.0);
  e[k] = 1.0;
  vpColVector y = e - d * vpColVector::dotProd(e, d);
  y.normalize();
  const vpColVector z = vpColVector::crossProd(d, y);
  vpRotationMatrix R;
  for (unsigned i = 0; i < 3; ++i) R[i][0] = d[i], R[i][1] = y[i], R[i][2] = z[i];
  return R;
}

vs::Stage hold_axis(const std::string& name, const vpColVector& z_f,
                    const CompliantParams& params) {
  vs::Stage stage(name,
                  tasks::axis_alignment("fMc", "c", vpColVector{0.0, 0.0, 1.0},
                                        unit(z_f, "the gripper's axis z_f")),
                  0.5, 1000000);
  stage.tolerance_rad = params.axis_tolerance_rad;
  stage.hold = true;
  stage.max_time = params.max_time;
  stage.exit_events = {params.stop_event};
  return stage;
}

}  // namespace

void CompliantParams::validate() const {
  positive("force", force);
  positive("force_damping", force_damping);
  positive("torque", torque);
  positive("torque_damping", torque_damping);
  positive("blocked_damping", blocked_damping);
  positive("blocked_angular_damping", blocked_angular_damping);
  if (!(step_ratio > 0.0 && step_ratio < 2.0))
    throw Error("CompliantParams::step_ratio must be in (0, 2), got " + num(step_ratio));
  if (!(blocked_fraction > 0.0 && blocked_fraction < 1.0))
    throw Error("CompliantParams::blocked_fraction must be in (0, 1), got " +
                num(blocked_fraction));
  positive("axis_tolerance_rad", axis_tolerance_rad);
  positive("max_time", max_time);
  if (stop_event.empty()) throw Error("CompliantParams::stop_event is empty");
}

vs::AdmittanceParams compliant_admittance(const vpColVector& d_c, bool rotation,
                                          const CompliantParams& params, double dt) {
  params.validate();
  if (!(std::isfinite(dt) && dt > 0.0))
    throw Error("compliant_admittance: dt must be finite and > 0, got " + num(dt));
  vs::AdmittanceParams a;
  a.axes = with_x_along(unit(d_c, rotation ? "the turning axis" : "the pulling direction"));
  for (unsigned i = 0; i < 6; ++i) {
    const bool free = i == (rotation ? 3u : 0u);
    const double blocked = i < 3 ? params.blocked_damping : params.blocked_angular_damping;
    a.damping[i] = free ? (rotation ? params.torque_damping : params.force_damping) : blocked;
    a.mass[i] = a.damping[i] * dt / params.step_ratio;
    a.stiffness[i] = 0.0;
  }
  return a;
}

vs::Stage pull_stage(const std::string& name, const vpColVector& d_c, const vpColVector& z_f,
                     vs::WrenchSensor sensor, const CompliantParams& params, double dt) {
  if (!sensor) throw Error("pull_stage: the wrench sensor is empty");
  const vpColVector d = unit(d_c, "the pulling direction");
  vs::Stage stage = hold_axis(name, z_f, params);
  stage.settings.admittance = compliant_admittance(d, false, params, dt);
  vpColVector w(6, 0.0);
  for (unsigned i = 0; i < 3; ++i) w[i] = params.force * d[i];
  stage.settings.applied_wrench = w;
  const double limit = params.blocked_fraction * params.force;
  stage.guards.push_back(
      {"blocked", [sensor = std::move(sensor), d, limit](const vs::StepSummary&) {
         vpColVector r;
         if (!sensor(r) || r.size() != 6) return false;
         // The world holds the tool back: its force against d.
         return -(r[0] * d[0] + r[1] * d[1] + r[2] * d[2]) > limit;
       }});
  return stage;
}

vs::Stage rotate_stage(const std::string& name, const vpColVector& n_c, const vpColVector& z_f,
                       const CompliantParams& params, double dt) {
  const vpColVector n = unit(n_c, "the turning axis");
  vs::Stage stage = hold_axis(name, z_f, params);
  stage.settings.admittance = compliant_admittance(n, true, params, dt);
  vpColVector w(6, 0.0);
  for (unsigned i = 0; i < 3; ++i) w[3 + i] = params.torque * n[i];
  stage.settings.applied_wrench = w;
  return stage;
}

}  // namespace vistask::interfaces::display
