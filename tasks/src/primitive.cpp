#include <vistask/tasks/primitive.hpp>

#include <algorithm>
#include <cmath>

namespace vistask::tasks {

std::string to_string(EvalStatus s) {
  switch (s) {
    case EvalStatus::Ok:
      return "ok";
    case EvalStatus::FeatureMissing:
      return "feature missing";
    case EvalStatus::Degenerate:
      return "degenerate";
    case EvalStatus::TargetMissing:
      return "target missing";
    case EvalStatus::TargetInvalid:
      return "target invalid";
    case EvalStatus::PoseMissing:
      return "pose missing";
    case EvalStatus::JointsMissing:
      return "joints missing";
    case EvalStatus::NotAvailable:
      return "not available";
    case EvalStatus::CallableThrew:
      return "callable threw";
  }
  return "unknown";
}

std::string EvalResult::message() const {
  if (ok()) return "ok";
  std::string s = to_string(status);
  if (!feature.empty()) s += ": '" + feature + "'";
  if (status == EvalStatus::FeatureMissing || status == EvalStatus::Degenerate ||
      status == EvalStatus::TargetMissing || status == EvalStatus::TargetInvalid ||
      status == EvalStatus::CallableThrew)
    s += " in camera " + std::to_string(camera);
  if (!term.empty()) s += " (" + term + ")";
  if (!detail.empty()) s += ": " + detail;
  return s;
}

std::string Primitive::component_name(std::size_t k) const {
  return std::to_string(k);
}

std::size_t Primitive::constrained_dof(std::size_t camera_count) const {
  return space() == Space::Image ? rows() * camera_count : rows();
}

EvalResult Primitive::error_gradient(const EvalContext& ctx, const std::string& feature,
                                     double* d) const {
  const std::size_t n = rows();
  std::fill(d, d + 2 * n, 0.0);
  if (space() != Space::Image) return EvalResult::with(EvalStatus::NotAvailable, name());
  const vpImagePoint* p = ctx.view().find(feature);
  if (p == nullptr) {
    const auto names = features();
    if (std::find(names.begin(), names.end(), feature) == names.end()) return {};
    return EvalResult::missing(feature);
  }
  constexpr double h = 1e-3;  // px
  Views probe = ctx.views;
  const EvalContext pctx{probe, ctx.camera, ctx.time, ctx.q};
  std::vector<double> plus(n), minus(n);
  for (int axis = 0; axis < 2; ++axis) {
    const double du = axis == 0 ? h : 0.0, dv = axis == 1 ? h : 0.0;
    probe[ctx.camera].set(feature, vpImagePoint(p->get_v() + dv, p->get_u() + du));
    if (auto r = evaluate(pctx, plus.data()); !r.ok()) return r;
    probe[ctx.camera].set(feature, vpImagePoint(p->get_v() - dv, p->get_u() - du));
    if (auto r = evaluate(pctx, minus.data()); !r.ok()) return r;
    for (std::size_t i = 0; i < n; ++i) d[2 * i + axis] = (plus[i] - minus[i]) / (2.0 * h);
  }
  return {};
}

EvalResult Primitive::twist_jacobian(const EvalContext&, double*) const {
  return EvalResult::with(EvalStatus::NotAvailable, name());
}

EvalResult Primitive::joint_jacobian(const EvalContext&, double*) const {
  return EvalResult::with(EvalStatus::NotAvailable, name());
}

EvalResult Primitive::error_rate(const EvalContext&, double* de_dt) const {
  std::fill(de_dt, de_dt + rows(), 0.0);
  return {};
}

}  // namespace vistask::tasks
