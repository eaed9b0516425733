#pragma once
//! \file exploration.hpp
//! Initial visual-motor Jacobian from orthogonal exploratory motions (thesis §3.1.1.1):
//! one joint at a time, a small step δ_i, and the column
//! Ĵ(:, i) = (e(q + δ_i) − e(q − δ_i)) / 2δ_i (central) or (e(q + δ_i) − e(q)) / δ_i.

#include <cstddef>
#include <string>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpMatrix.h>

#include <vistask/tasks/task.hpp>
#include <vistask/vs/plant.hpp>
#include <vistask/vs/stop_cause.hpp>

namespace vistask::vs {

//! Parameters of the exploratory motions.
struct ExplorationParams {
  //! Step δ applied to each joint [rad, or m/rad in CAMERA_FRAME], finite and > 0. The
  //! default, 0.02, makes each column's noise (σ√2 / 2δ per row with central differences)
  //! small against the column at 0.3 px of noise, and needs δ/dt = 0.5 rad/s at the default
  //! dt: within the speed limits of the simulated arms (0.63 rad/s and up) and
  //! UvsParams::max_speed. A robot with slower limits needs a smaller step (ServoLoop
  //! refuses a step it cannot make in one dt, naming the joint).
  double step{0.02};
  //! Per-joint steps overriding `step` when not empty (size = dof, each finite and > 0).
  vpColVector steps;
  //! Observations averaged at every pose, >= 1: image noise on each column falls as
  //! 1/sqrt(samples) (successive camera frames have independent noise). The default 4
  //! halves it; a noiseless simulation can use 1.
  std::size_t samples{4};
  //! Central differences (4 moves per joint) instead of forward ones (2 moves).
  bool central{true};

  //! The step of joint i.
  double step_of(std::size_t i) const {
    return steps.size() ? steps[static_cast<unsigned>(i)] : step;
  }
  //! Throws vistask::Error naming the bad value.
  void validate() const;
};

//! Outcome of an exploration.
enum class ExplorationStatus {
  Ok,             //!< J holds the estimate
  FeaturesLost,   //!< no observation, or the task could not be evaluated, at some point
  JointLimit,     //!< a joint cannot move by ±δ_i within the joint limits
  RobotError,     //!< readout or command failed, a size mismatch, or a joint did not move
  CallableThrew,  //!< the observation callable, or a callable of the task, threw: the robot
                  //!< is stopped where it is (not driven back), `reason` says which and why
};

//! "Ok", "FeaturesLost", ...
std::string to_string(ExplorationStatus s);

//! The exploratory Jacobian and how it went.
struct ExplorationResult {
  ExplorationStatus status{ExplorationStatus::Ok};
  //! Ĵ (task rows x dof) when status is Ok.
  vpMatrix J;
  //! The joint being explored when the exploration stopped (dof when it completed).
  std::size_t joint{0};
  //! Velocity commands sent (each one step of dt).
  std::size_t moves{0};
  //! Cameras of the observations the task was evaluated on.
  std::size_t cameras{0};
  //! Why it stopped, as fields: the evaluation that failed (feature, camera, term), the
  //! joint that could not move within its limits (its value and the limit), the callable
  //! that threw and its message; cause.status is the loop status the failure gives
  //! (FeaturesLost, JointLimit, RobotError, CallableThrew). Running when Ok.
  StopCause cause;
  //! Why it stopped, in words (cause.describe(); empty when Ok).
  std::string reason;
};

//! Explores around the current q: for each joint i, command δ_i/dt along i for one step,
//! observe, come back (and the same towards −δ_i when central), observing after every move.
//! Columns divide by the measured displacement of joint i. With joint limits (q_min, q_max
//! of size dof, or empty), a side that would leave them is replaced by the other side
//! (one-sided difference). On failure the plant is driven back to the start and stopped;
//! after an exception from a callable it is only stopped. Never throws.
ExplorationResult explore_jacobian(Plant& plant, const tasks::Task& task,
                                   const ExplorationParams& params,
                                   const vpColVector& q_min = vpColVector(),
                                   const vpColVector& q_max = vpColVector());

}  // namespace vistask::vs
