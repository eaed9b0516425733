#include <vistask/robots/dynamics/pen_trace.hpp>

#include <cmath>

#include <vistask/core/error.hpp>

namespace vistask::robots {

std::optional<TracePoint> tool_contact(const DynamicWorld& world) {
  TracePoint out;
  std::size_t n = 0;
  vpTranslationVector sum(0, 0, 0);
  for (const ContactPoint& c : world.contacts()) {
    const bool a = c.body_a == "tool", b = c.body_b == "tool";
    if (a == b) continue;  // not the tool, or the tool on itself
    const std::string& other = a ? c.body_b : c.body_a;
    if (n == 0) out.surface = other;
    if (other != out.surface) continue;
    sum = sum + c.point_f;
    ++n;
  }
  if (n == 0) return std::nullopt;
  out.time = world.time();
  out.point_f = sum * (1.0 / static_cast<double>(n));
  return out;
}

PenTrace::PenTrace(double spacing, double lift_time) : spacing_(spacing), lift_time_(lift_time) {
  if (!(spacing >= 0.0) || !std::isfinite(spacing))
    throw Error("PenTrace: spacing " + std::to_string(spacing) + " m must be finite and >= 0");
  if (!(lift_time >= 0.0) || !std::isfinite(lift_time))
    throw Error("PenTrace: lift_time " + std::to_string(lift_time) + " s must be finite and >= 0");
}

bool PenTrace::record(const DynamicWorld& world) {
  const std::optional<TracePoint> p = tool_contact(world);
  if (!p) return false;
  const bool lifted = last_contact_ < 0.0 || p->time - last_contact_ > lift_time_ + 1e-12;
  last_contact_ = p->time;
  if (lifted) {
    // A new stroke.
    strokes_.emplace_back(points_.size(), points_.size() + 1);
    points_.push_back(*p);
    return true;
  }
  if ((p->point_f - points_.back().point_f).frobeniusNorm() < spacing_) return false;
  points_.push_back(*p);
  strokes_.back().second = points_.size();
  return true;
}

double PenTrace::length() const {
  double sum = 0.0;
  for (const auto& [first, last] : strokes_)
    for (std::size_t i = first + 1; i < last; ++i)
      sum += (points_[i].point_f - points_[i - 1].point_f).frobeniusNorm();
  return sum;
}

}  // namespace vistask::robots
