#pragma once
//! \file step_summary.hpp
//! What one servo step did, as stage guards, observers and traces see it.

#include <cstddef>
#include <string>

#include <visp3/core/vpColVector.h>

#include <vistask/tasks/primitive.hpp>
#include <vistask/tasks/unit.hpp>
#include <vistask/tasks/views.hpp>
#include <vistask/vs/servo_status.hpp>
#include <vistask/vs/stop_cause.hpp>

namespace vistask::vs {

struct StepSummary {
  //! Step count of the loop (0-based, across stages).
  std::size_t iteration{0};
  //! Steps taken in the current stage, this one included.
  std::size_t stage_iteration{0};
  //! Index of the stage in its sequence, and its name.
  std::size_t stage{0};
  std::string stage_name;
  //! Loop time at the start of the step, and time spent in the stage [s].
  double time{0.0};
  double stage_time{0.0};
  ServoStatus status{ServoStatus::Running};
  //! Why the step stopped, when it did not run: the evaluation that failed, the joint on
  //! its limit, ... as fields (status Running when it ran or converged) ...
  StopCause cause;
  //! ... and in words, cause.describe() (empty when Running or Converged).
  std::string reason;
  //! The evaluation result of the task (Ok when evaluated).
  tasks::EvalResult eval;
  //! True when the task was evaluated (e holds its rows).
  bool evaluated{false};
  //! RMS of the rows of each unit, over the levels that judge convergence.
  tasks::PerUnit<double> rms;
  //! RMS of the pixel rows [px] (rms[Pixel]).
  double rms_px{0.0};
  //! True when every unit is within its tolerance.
  bool converged{false};
  //! q read at the start of the step, the command sent, the task error.
  const vpColVector* q{nullptr};
  const vpColVector* qdot{nullptr};
  const vpColVector* e{nullptr};
  //! The observations of the step.
  const tasks::Views* views{nullptr};
};

}  // namespace vistask::vs
