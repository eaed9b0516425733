#include <vistask/interfaces/display/click_point.hpp>

#include <cmath>

#include <vistask/core/error.hpp>

namespace vistask::interfaces::display {

const char* to_string(ClickStatus status) {
  switch (status) {
    case ClickStatus::Ok:
      return "ok";
    case ClickStatus::OutsideImage:
      return "outside image";
    case ClickStatus::NoDepth:
      return "no depth";
  }
  return "unknown";
}

void ClickLiftParams::validate() const {
  if (!std::isfinite(search_radius_px) || search_radius_px < 0.0)
    throw Error("ClickLiftParams: search_radius_px must be finite and >= 0, got " +
                std::to_string(search_radius_px));
}

ClickPoint lift_click(const perception::OrganisedCloud& cloud, const vpImagePoint& click,
                      const ClickLiftParams& params) {
  params.validate();
  if (cloud.empty() || !cloud.organised())
    throw Error("lift_click: the cloud must be organised and not empty (" +
                std::to_string(cloud.width) + " x " + std::to_string(cloud.height) + ")");
  const double cu = click.get_u();
  const double cv = click.get_v();
  if (!std::isfinite(cu) || !std::isfinite(cv))
    throw Error("lift_click: the click must be finite, got (" + std::to_string(cu) + ", " +
                std::to_string(cv) + ")");

  ClickPoint out;
  const double w = cloud.width;
  const double h = cloud.height;
  if (cu < -0.5 || cv < -0.5 || cu >= w - 0.5 || cv >= h - 0.5) {
    out.status = ClickStatus::OutsideImage;
    return out;
  }
  const int r = static_cast<int>(std::floor(params.search_radius_px));
  const int u0 = static_cast<int>(std::lround(cu));
  const int v0 = static_cast<int>(std::lround(cv));
  double best = params.search_radius_px * params.search_radius_px;
  for (int v = std::max(0, v0 - r); v <= std::min<int>(cloud.height - 1, v0 + r); ++v) {
    for (int u = std::max(0, u0 - r); u <= std::min<int>(cloud.width - 1, u0 + r); ++u) {
      const auto& p = cloud.at(u, v);
      if (!p.valid()) continue;
      // Measured from the nearest integer pixel, so the clicked pixel itself is at 0.
      const double d2 = double(u - u0) * (u - u0) + double(v - v0) * (v - v0);
      if (d2 > best || (out.ok() && d2 == best)) continue;
      best = d2;
      out.status = ClickStatus::Ok;
      out.u = u;
      out.v = v;
      out.offset_px = std::sqrt(d2);
      out.p_k = vpTranslationVector(p.x, p.y, p.z);
    }
  }
  return out;
}

}  // namespace vistask::interfaces::display
