#pragma once
//! \file stop_cause.hpp
//! Why a servo step or a stage stopped, as fields a program can act on (which feature in
//! which camera, which joint at which value against which limit, the singular value, the
//! guard, the callable and its message) and in words (StopCause::describe()).

#include <cstddef>
#include <optional>
#include <string>

#include <vistask/tasks/primitive.hpp>
#include <vistask/vs/servo_status.hpp>

namespace vistask::vs {

enum class ExplorationStatus;

//! The cause of a terminal status. Only the fields of the status it explains are set; the
//! others keep their defaults. Running and Converged have no cause (status is then
//! Running or Converged and nothing else is set).
struct StopCause {
  //! The status this explains.
  ServoStatus status{ServoStatus::Running};

  //! FeaturesLost and CallableThrew of an evaluation: the evaluation that failed. Its
  //! `feature` names the feature (or target, pose, term), `camera` the camera it was
  //! missing in (image terms), `term` the term, `detail` an exception's message.
  tasks::EvalResult eval;
  //! FeaturesLost and NoFeatures: the number of cameras the observation held (the
  //! cameras the failing evaluation was run on).
  std::size_t cameras{0};

  //! JointLimit (and an exploration that could not move a joint): the joint, 0-based.
  std::optional<std::size_t> joint;
  //! JointLimit: the joint's value [rad] when the loop stopped ...
  double joint_value{0.0};
  //! ... and the limit it sits on [rad]: q_max when upper_limit, else q_min (in an
  //! exploration, the limit that left no room for the exploratory step).
  double joint_limit{0.0};
  bool upper_limit{false};

  //! Singular: the smallest and largest singular values of Ĵ the law saw (σ_rank for a
  //! task of lower rank than Ĵ's size), in the units of Ĵ, and the floor of σ_min/σ_max
  //! (UvsParams::singular_floor) that the ratio fell below.
  double sigma_min{0.0};
  double sigma_max{0.0};
  double singular_floor{0.0};

  //! Stopped: the guard (Stage::guards) or the external event (ServoLoop::post) that ended
  //! the stage; one of them is set.
  std::string guard;
  std::string event;

  //! CallableThrew: the callable that threw ("the observation callable", "the wrench
  //! sensor", "guard 'near'", "an observer's on_step", "the step", or the evaluation's
  //! term) and the exception's message.
  std::string callable;
  std::string message;

  //! IterationLimit: the stage's max_iterations; TimeLimit: its max_time [s].
  std::size_t max_iterations{0};
  double max_time{0.0};

  //! Set when the stop came from the exploratory motions (which status they ended with).
  std::optional<ExplorationStatus> exploration;

  //! What the fields above do not hold: a robot's error, a size mismatch, a wrench that is
  //! not finite.
  std::string detail;

  //! The cause in words, e.g. "feature missing: 'p1' in camera 1 (point_to_point(p1, p5))",
  //! "joint 3 at 2.618 rad is on its upper limit 2.618 rad and the command pushes
  //! outward", "the Jacobian is singular: sigma_min / sigma_max = 2e-09 below the floor
  //! 1e-06 (sigma_min 4e-07, sigma_max 188)", "guard 'near'". Empty for Running and
  //! Converged. ServoState::reason, StepSummary::reason and StageResult::reason hold it.
  std::string describe() const;
};

}  // namespace vistask::vs
