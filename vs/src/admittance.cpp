#include <vistask/vs/admittance.hpp>

#include <cmath>

#include <vistask/core/error.hpp>

#include "detail.hpp"

namespace vistask::vs {

void AdmittanceParams::validate(double dt) const {
  using detail::num;
  const struct {
    const vpColVector& v;
    const char* name;
    bool positive;
  } parts[] = {{mass, "mass", true}, {damping, "damping", false}, {stiffness, "stiffness", false}};
  for (const auto& p : parts) {
    if (p.v.size() != 6)
      throw Error(std::string("AdmittanceParams::") + p.name + " has size " +
                  std::to_string(p.v.size()) + ", it must have 6 (one per twist axis)");
    for (unsigned i = 0; i < 6; ++i)
      if (!std::isfinite(p.v[i]) || (p.positive ? !(p.v[i] > 0.0) : !(p.v[i] >= 0.0)))
        throw Error(std::string("AdmittanceParams::") + p.name + "[" + std::to_string(i) +
                    "] = " + num(p.v[i]) +
                    (p.positive ? " must be finite and > 0" : " must be finite and >= 0"));
  }
  if (!(dt > 0.0)) return;
  for (unsigned i = 0; i < 6; ++i) {
    const double hd = dt * damping[i] / mass[i], h2k = dt * dt * stiffness[i] / mass[i];
    if (hd >= 2.0 || h2k + 2.0 * hd >= 4.0)
      throw Error("AdmittanceParams: axis " + std::to_string(i) + " (mass " + num(mass[i]) +
                  ", damping " + num(damping[i]) + ", stiffness " + num(stiffness[i]) +
                  ") is unstable at a step of " + num(dt) +
                  " s: dt D / M must be < 2 and dt^2 K / M + 2 dt D / M < 4 (raise the mass)");
  }
}

Admittance::Admittance(AdmittanceParams params) : params_(std::move(params)) {
  params_.validate();
}

const vpColVector& Admittance::step(const vpColVector& w, double dt) {
  for (unsigned i = 0; i < 6; ++i) {
    const double a =
        (w[i] - params_.damping[i] * v_[i] - params_.stiffness[i] * x_[i]) / params_.mass[i];
    v_[i] += dt * a;
    x_[i] += dt * v_[i];
  }
  return v_;
}

void Admittance::reset() {
  x_ = 0.0;
  v_ = 0.0;
}

}  // namespace vistask::vs
