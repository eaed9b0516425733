#pragma once
//! \file stage.hpp
//! Stages as data: a task, its tolerances per unit, the guards that end it (converged, an
//! iteration or time limit, a user predicate, an external event) and optional per-stage
//! settings (gain, Jacobian source). A Sequence runs stages in order (approach, then close
//! the gap); vs::StateMachine runs named stages with transitions.

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <visp3/core/vpColVector.h>

#include <vistask/tasks/task.hpp>
#include <vistask/vs/step_summary.hpp>

namespace vistask::vs {

enum class JacobianSource;

//! A named exit condition of a stage, over the summary of each step.
struct Guard {
  std::string name;
  std::function<bool(const StepSummary&)> when;
};

//! Settings a stage may override for its duration; unset keeps the loop's.
struct StageSettings {
  //! Constant gain λ [1/s].
  std::optional<double> gain;
  //! Where the Jacobian comes from.
  std::optional<JacobianSource> source;
  //! CommandMode::Admittance: the wrench w_d (fx, fy, fz, tx, ty, tz) [N, N m] that the
  //! commanded frame applies to what it touches, in that frame, for the stage's duration:
  //! the admittance is driven by the measured wrench plus w_d, M a + D v + K x = w + w_d.
  //! Free, the frame moves along w_d at |w_d| / D; against a drawer's friction it slides
  //! at (|w_d| - F_c) / (D + b); blocked (an end stop, a surface) it presses with w_d, which
  //! the sensor then reads back as -w_d. A stage that sets it on a loop in another mode is
  //! stopped (RobotError): no other mode could apply it.
  std::optional<vpColVector> applied_wrench;
};

struct Stage {
  Stage() = default;
  //! The common case: a named task with a pixel tolerance and an iteration budget.
  Stage(std::string name_, tasks::Task task_, double tolerance_px_ = 0.5,
        std::size_t max_iterations_ = 300)
      : name(std::move(name_)),
        task(std::move(task_)),
        tolerance_px(tolerance_px_),
        max_iterations(max_iterations_) {}

  //! Name for reports, e.g. "approach".
  std::string name;
  //! The task of this stage.
  tasks::Task task;
  //! Convergence when the RMS of the pixel rows is below this [px] (and of the rows of
  //! every other unit below its tolerance).
  double tolerance_px{0.5};
  //! Iterations allowed before the stage gives up (IterationLimit).
  std::size_t max_iterations{300};
  //! Tolerances of the rows in metres, radians and newtons. A stage whose task has rows of
  //! a unit without a tolerance, in a level that judges convergence, is refused.
  std::optional<double> tolerance_m, tolerance_rad, tolerance_N;
  //! Levels that must be within tolerance for convergence (the first by default: lower
  //! levels act in its null-space and may be left unsatisfied).
  std::size_t converge_levels{1};
  //! True: reaching the tolerances does not end the stage, which keeps holding its task
  //! (while an applied wrench pulls, or a target moves) until an event, a limit or a guard
  //! ends it. Such a stage needs one of max_time, guards or exit_events besides
  //! max_iterations.
  bool hold{false};
  //! Time allowed [s] (TimeLimit); unset means none.
  std::optional<double> max_time;
  //! User exit conditions, checked after every step in order; the first that holds ends
  //! the stage with exit Guard and its name.
  std::vector<Guard> guards;
  //! External events (ServoLoop::post) that end the stage, e.g. "cancel".
  std::vector<std::string> exit_events;
  //! Per-stage settings.
  StageSettings settings;

  //! The tolerance of a unit, if any.
  std::optional<double> tolerance(tasks::Unit u) const;
  //! Throws vistask::Error naming the stage and the bad value: an empty task, a bad
  //! tolerance, rows of a unit without tolerance, no iterations, a bad gain or time limit.
  void validate() const;
};

class Sequence {
 public:
  Sequence() = default;
  explicit Sequence(std::vector<Stage> stages);
  //! Appends a stage (validated); returns *this for chaining.
  Sequence& then(Stage stage);

  const std::vector<Stage>& stages() const { return stages_; }
  std::size_t size() const { return stages_.size(); }
  const Stage& operator[](std::size_t i) const { return stages_.at(i); }
  //! The strongest calibration any stage needs.
  tasks::Decidability decidability() const;
  //! Validates every stage's task against the known features (throws vistask::Error).
  void validate(const std::vector<std::string>& known) const;

 private:
  std::vector<Stage> stages_;
};

}  // namespace vistask::vs
