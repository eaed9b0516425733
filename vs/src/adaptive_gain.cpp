#include <vistask/vs/adaptive_gain.hpp>

#include <cmath>

#include <vistask/core/error.hpp>

#include "detail.hpp"

namespace vistask::vs {

double AdaptiveGain::value(double x) const {
  // Same coefficients as vpAdaptiveGain::initStandard.
  const double a = gain_at_zero - gain_at_infinity;
  if (a == 0.0) return gain_at_infinity;
  const double b = slope_at_zero / a;
  return a * std::exp(-b * x) + gain_at_infinity;
}

void AdaptiveGain::validate() const {
  using detail::num;
  if (!(std::isfinite(gain_at_infinity) && gain_at_infinity > 0.0))
    throw Error("AdaptiveGain::gain_at_infinity = " + num(gain_at_infinity) +
                " must be finite and > 0");
  if (!(std::isfinite(gain_at_zero) && gain_at_zero >= gain_at_infinity))
    throw Error("AdaptiveGain::gain_at_zero = " + num(gain_at_zero) +
                " must be finite and >= gain_at_infinity = " + num(gain_at_infinity));
  if (!(std::isfinite(slope_at_zero) && slope_at_zero >= 0.0))
    throw Error("AdaptiveGain::slope_at_zero = " + num(slope_at_zero) + " must be finite and >= 0");
}

}  // namespace vistask::vs
