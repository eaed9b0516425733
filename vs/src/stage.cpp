#include <vistask/vs/stage.hpp>

#include <cmath>

#include <vistask/core/error.hpp>

#include "detail.hpp"

namespace vistask::vs {

std::optional<double> Stage::tolerance(tasks::Unit u) const {
  switch (u) {
    case tasks::Unit::Pixel:
      return tolerance_px;
    case tasks::Unit::Metre:
      return tolerance_m;
    case tasks::Unit::Radian:
      return tolerance_rad;
    case tasks::Unit::Newton:
      return tolerance_N;
  }
  return std::nullopt;
}

void Stage::validate() const {
  using detail::num;
  const std::string who = "stage '" + name + "'";
  if (task.empty()) throw Error(who + ": the task is empty");
  const tasks::Unit units[] = {tasks::Unit::Pixel, tasks::Unit::Metre, tasks::Unit::Radian,
                               tasks::Unit::Newton};
  for (tasks::Unit u : units) {
    const auto t = tolerance(u);
    if (t && !(std::isfinite(*t) && *t > 0.0))
      throw Error(who + ": tolerance_" + tasks::to_string(u) + " " + num(*t) +
                  " must be finite and positive");
  }
  for (std::size_t l = 0; l < task.level_count() && l < converge_levels; ++l)
    for (const tasks::Term& term : task.level(l))
      if (!tolerance(term.primitive->unit()))
        throw Error(who + ": the term " + term.primitive->name() + " has rows in " +
                    tasks::to_string(term.primitive->unit()) + " but the stage sets no tolerance_" +
                    tasks::to_string(term.primitive->unit()));
  if (max_iterations == 0) throw Error(who + ": max_iterations must be at least 1");
  if (converge_levels == 0 || converge_levels > task.level_count())
    throw Error(who + ": converge_levels = " + std::to_string(converge_levels) +
                " must be in [1, " + std::to_string(task.level_count()) + "], the task's levels");
  if (max_time && !(std::isfinite(*max_time) && *max_time > 0.0))
    throw Error(who + ": max_time = " + num(*max_time) + " must be finite and > 0");
  if (hold && !max_time && guards.empty() && exit_events.empty())
    throw Error(who + ": a hold stage needs max_time, a guard or an exit event to end it");
  for (const Guard& g : guards)
    if (!g.when) throw Error(who + ": guard '" + g.name + "' has no condition");
  if (settings.gain && !(std::isfinite(*settings.gain) && *settings.gain > 0.0))
    throw Error(who + ": settings.gain = " + num(*settings.gain) + " must be finite and > 0");
  if (settings.applied_wrench) {
    const vpColVector& w = *settings.applied_wrench;
    if (w.size() != 6)
      throw Error(who + ": settings.applied_wrench has " + std::to_string(w.size()) +
                  " entries, not 6 (fx, fy, fz, tx, ty, tz)");
    for (unsigned i = 0; i < 6; ++i)
      if (!std::isfinite(w[i]))
        throw Error(who + ": settings.applied_wrench[" + std::to_string(i) + "] = " + num(w[i]) +
                    " is not finite");
  }
}

Sequence::Sequence(std::vector<Stage> stages) {
  for (auto& s : stages) then(std::move(s));
}

Sequence& Sequence::then(Stage stage) {
  stage.validate();
  stages_.push_back(std::move(stage));
  return *this;
}

tasks::Decidability Sequence::decidability() const {
  tasks::Decidability d = tasks::Decidability::Projective;
  for (const auto& s : stages_) d = tasks::strongest(d, s.task.decidability());
  return d;
}

void Sequence::validate(const std::vector<std::string>& known) const {
  for (const auto& s : stages_) {
    try {
      s.task.validate(known);
    } catch (const Error& e) {
      throw Error("stage '" + s.name + "': " + e.what());
    }
  }
}

}  // namespace vistask::vs
