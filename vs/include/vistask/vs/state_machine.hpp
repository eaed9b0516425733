#pragma once
//! \file state_machine.hpp
//! An event-driven machine of named states, on which the interfaces write their dialogues
//! (the pointing interface's decision machine, the display interface's modes). A state
//! either runs a servo stage (the robot moves) or waits without motion; transitions fire
//! on the outcome of the state's stage or on external events (a gesture, a click) posted
//! between steps. The machine holds no clock and no thread: each step() is one servo step.
//!
//! Triggers: an event's name; and for a stage's end "converged", a guard's name,
//! "iteration_limit", "time_limit", or on failure the status in snake case
//! ("features_lost", "singular", "joint_limit", "robot_error", "sensor_error") and then
//! "failed" when no transition names the status.

#include <cstddef>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include <vistask/vs/servo_loop.hpp>
#include <vistask/vs/stage.hpp>

namespace vistask::vs {

class StateMachine {
 public:
  //! A transition from one state to another on a trigger.
  struct Transition {
    std::string from, trigger, to;
  };
  //! What one step did.
  struct StepResult {
    //! The state after the step.
    std::string state;
    //! The transition taken during the step, if any.
    std::optional<Transition> transition;
    //! The servo status of the step (Running while a stage moves; Stopped in a waiting
    //! state and when a stage was ended; RobotError when the robot refused to hold).
    ServoStatus status{ServoStatus::Stopped};
    //! The result of the stage that ended during the step, if one did.
    std::optional<StageResult> stage_result;
  };

  //! A state that runs a stage (validated). Throws vistask::Error on a repeated name.
  StateMachine& moving(const std::string& name, Stage stage);
  //! A state without motion: it waits for an event.
  StateMachine& waiting(const std::string& name);
  //! A final state: the machine is finished once there.
  StateMachine& final_state(const std::string& name);
  //! A transition; the states need not exist yet (validate() checks them).
  StateMachine& on(const std::string& from, const std::string& trigger, const std::string& to);

  //! Throws vistask::Error naming an unknown state in a transition, a repeated (from,
  //! trigger) pair, a transition out of a final state, or no states.
  void validate() const;
  //! Enters a state (validates the machine first; throws vistask::Error on an unknown name).
  //! A moving state's stage starts on the next step.
  void start(const std::string& state);
  //! An external event, seen before the next step.
  void post(const std::string& event) { events_.push_back(event); }
  //! One step: the pending events first (an event with a transition from the current state
  //! ends its stage and takes the transition; others are dropped), then one servo step of
  //! the current state's stage, or one step holding still (ServoLoop::hold) in a waiting
  //! state. Never throws.
  StepResult step(ServoLoop& loop);
  //! Steps until a final state, or max_steps; returns the state reached.
  std::string run(ServoLoop& loop, std::size_t max_steps);

  const std::string& current() const { return current_; }
  bool finished() const;
  //! The transitions taken since start(), in order.
  const std::vector<Transition>& history() const { return history_; }

 private:
  struct State {
    std::string name;
    std::optional<Stage> stage;
    bool final{false};
  };
  const State* find(const std::string& name) const;
  const Transition* transition(const std::string& from, const std::string& trigger) const;
  void enter(const std::string& name, StepResult& out, const Transition* via);

  std::vector<State> states_;
  std::vector<Transition> transitions_;
  std::deque<std::string> events_;
  std::vector<Transition> history_;
  std::string current_;
  bool stage_started_{false};
};

}  // namespace vistask::vs
