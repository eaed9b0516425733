#pragma once
//! \file servo_state.hpp
//! The servo loop's per-cycle state, in one small object that owns nothing else: what the
//! loop read, evaluated and commanded last, the start of the current secant, and the stage
//! it is in. Everything that never changes (parameters, the task) lives elsewhere.

#include <cstddef>
#include <string>

#include <visp3/core/vpColVector.h>

#include <vistask/tasks/task.hpp>
#include <vistask/vs/exploration.hpp>
#include <vistask/vs/jacobian_estimator.hpp>
#include <vistask/vs/stop_cause.hpp>
#include <vistask/vs/uvs_law.hpp>

namespace vistask::vs {

struct ServoState {
  //! Steps taken so far (across stages).
  std::size_t step{0};
  //! The joint readout, error, error rate and command of the last step.
  vpColVector q, e, de_dt, qdot;
  //! The observations of the last step.
  tasks::Views views;
  //! True when e holds the last step's evaluation.
  bool evaluated{false};
  //! RMS of e's rows of each unit, over the levels that judge convergence (when evaluated).
  tasks::PerUnit<double> rms;
  //! The last evaluation result.
  tasks::EvalResult eval;
  //! Why the last step stopped, as fields (status Running when it ran) ...
  StopCause cause;
  //! ... and in words, cause.describe() (empty when it ran).
  std::string reason;

  //! The start of the current secant: q and e there, the task, and ∫ ∂e/∂t dt since.
  bool has_prev{false};
  tasks::Task prev_task;
  vpColVector q_prev, e_prev, target_motion;
  //! ∂e/∂t of the previous step and its time (for the trapezoid of target_motion).
  vpColVector de_dt_prev;
  double t_prev{0.0};

  //! Stall watch: the best error norm of the current task and steps since it improved.
  double best_rms{0.0};
  std::size_t steps_since_progress{0};

  //! The stage being run: index, name, steps in it and loop time at its start.
  std::size_t stage{0};
  std::string stage_name;
  std::size_t stage_iteration{0};
  double stage_start{0.0};

  //! Diagnostics of the last step.
  UvsResult law;
  UpdateStatus update{UpdateStatus::SkippedInvalidInput};
  bool explored{false};
  ExplorationStatus exploration{ExplorationStatus::Ok};
  //! Why the last exploration stopped (empty when Ok), and its cause.
  std::string exploration_reason;
  StopCause exploration_cause;
};

}  // namespace vistask::vs
