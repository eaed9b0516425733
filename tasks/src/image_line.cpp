#include <vistask/tasks/image_line.hpp>

#include <cmath>
#include <sstream>

#include <vistask/core/error.hpp>

namespace vistask::tasks {

std::optional<ImageLine> ImageLine::through(const vpImagePoint& from, const vpImagePoint& to,
                                            double min_separation_px) {
  // l = p_from x p_to in homogeneous pixel coordinates (u, v, 1), then scaled so that the
  // normal (a, b) has unit length.
  const double du = to.get_u() - from.get_u();
  const double dv = to.get_v() - from.get_v();
  const double length = std::hypot(du, dv);
  if (!std::isfinite(length) || !(length > min_separation_px)) return std::nullopt;
  const double a = dv / length;
  const double b = -du / length;
  const double c = -(a * from.get_u() + b * from.get_v());
  return ImageLine(a, b, c);
}

ImageLine ImageLine::through_or_throw(const vpImagePoint& from, const vpImagePoint& to) {
  if (auto line = through(from, to)) return *line;
  std::ostringstream msg;
  msg << "ImageLine: the points (u=" << from.get_u() << ", v=" << from.get_v()
      << ") and (u=" << to.get_u() << ", v=" << to.get_v()
      << ") coincide or are not finite; no line passes "
      << "through them";
  throw Error(msg.str());
}

}  // namespace vistask::tasks
