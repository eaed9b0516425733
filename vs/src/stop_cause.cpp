#include <vistask/vs/stop_cause.hpp>

#include <vistask/vs/exploration.hpp>

#include "detail.hpp"

namespace vistask::vs {

namespace {

std::string body(const StopCause& c) {
  using detail::num;
  switch (c.status) {
    case ServoStatus::Running:
    case ServoStatus::Converged:
      return {};
    case ServoStatus::FeaturesLost:
      return !c.eval.ok() ? c.eval.message() : c.detail;
    case ServoStatus::CallableThrew:
      if (!c.eval.ok()) return c.eval.message();
      return c.callable.empty() ? c.detail : c.callable + " threw: " + c.message;
    case ServoStatus::JointLimit:
      if (!c.detail.empty() || !c.joint) return c.detail;
      return "joint " + std::to_string(*c.joint) + " at " + num(c.joint_value) + " rad is on its " +
             (c.upper_limit ? "upper" : "lower") + " limit " + num(c.joint_limit) +
             " rad and the command pushes outward";
    case ServoStatus::Singular: {
      const double ratio = c.sigma_max > 0.0 ? c.sigma_min / c.sigma_max : 0.0;
      return (c.detail.empty() ? std::string("the Jacobian") : c.detail) +
             " is singular: sigma_min / sigma_max = " + num(ratio) + " below the floor " +
             num(c.singular_floor) + " (sigma_min " + num(c.sigma_min) + ", sigma_max " +
             num(c.sigma_max) + ")";
    }
    case ServoStatus::IterationLimit:
      return "no convergence in " + std::to_string(c.max_iterations) + " iterations";
    case ServoStatus::TimeLimit:
      return "no convergence in " + num(c.max_time) + " s";
    case ServoStatus::Stopped:
      if (!c.guard.empty()) return "guard '" + c.guard + "'";
      if (!c.event.empty()) return "event '" + c.event + "'";
      return c.detail;
    case ServoStatus::RobotError:
    case ServoStatus::SensorError:
    case ServoStatus::EmptyTask:
    case ServoStatus::NoFeatures:
      return c.detail;
  }
  return c.detail;
}

}  // namespace

std::string StopCause::describe() const {
  std::string text = body(*this);
  if (exploration)
    text = "exploration: " + to_string(*exploration) + (text.empty() ? "" : ": " + text);
  return text;
}

}  // namespace vistask::vs
