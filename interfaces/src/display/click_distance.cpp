#include <vistask/interfaces/display/click_distance.hpp>

#include <cmath>
#include <limits>

#include <vistask/core/error.hpp>

namespace vistask::interfaces::display {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double distance(const vpTranslationVector& a, const vpTranslationVector& b) {
  return (a - b).frobeniusNorm();
}

}  // namespace

void ClickDistanceParams::validate() const {
  lift.validate();
  for (unsigned i = 0; i < 3; ++i)
    if (!std::isfinite(reference_k[i]))
      throw Error("ClickDistanceParams: reference_k must be finite, got (" +
                  format_value(reference_k[0]) + ", " + format_value(reference_k[1]) + ", " +
                  format_value(reference_k[2]) + ")");
}

ClickDistance click_distance(const perception::OrganisedCloud& cloud, const vpImagePoint& click,
                             const ClickDistanceParams& params) {
  params.validate();
  ClickDistance out;
  out.point = lift_click(cloud, click, params.lift);
  out.distance_m = out.ok() ? distance(out.point.p_k, params.reference_k) : kNaN;
  return out;
}

const char* to_string(TwoClickStatus status) {
  switch (status) {
    case TwoClickStatus::Ok:
      return "ok";
    case TwoClickStatus::FirstOutsideImage:
      return "first click: outside image";
    case TwoClickStatus::FirstNoDepth:
      return "first click: no depth";
    case TwoClickStatus::SecondOutsideImage:
      return "second click: outside image";
    case TwoClickStatus::SecondNoDepth:
      return "second click: no depth";
  }
  return "unknown";
}

TwoClickDistance two_click_distance(const perception::OrganisedCloud& cloud,
                                    const vpImagePoint& first, const vpImagePoint& second,
                                    const ClickDistanceParams& params) {
  params.validate();
  TwoClickDistance out;
  out.first = lift_click(cloud, first, params.lift);
  out.second = lift_click(cloud, second, params.lift);
  out.distance_m = kNaN;
  if (out.first.status == ClickStatus::OutsideImage) {
    out.status = TwoClickStatus::FirstOutsideImage;
  } else if (out.first.status == ClickStatus::NoDepth) {
    out.status = TwoClickStatus::FirstNoDepth;
  } else if (out.second.status == ClickStatus::OutsideImage) {
    out.status = TwoClickStatus::SecondOutsideImage;
  } else if (out.second.status == ClickStatus::NoDepth) {
    out.status = TwoClickStatus::SecondNoDepth;
  } else {
    out.status = TwoClickStatus::Ok;
    out.distance_m = distance(out.first.p_k, out.second.p_k);
  }
  return out;
}

}  // namespace vistask::interfaces::display
