#include <vistask/vs/state_machine.hpp>

#include <cctype>

#include <vistask/core/error.hpp>

namespace vistask::vs {

namespace {

// "FeaturesLost" -> "features_lost".
std::string snake(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (std::isupper(static_cast<unsigned char>(c)) && !out.empty()) out += '_';
    out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return out;
}

// The triggers of a stage's end, most specific first.
std::vector<std::string> triggers_of(const StageResult& r) {
  switch (r.exit) {
    case StageExit::Converged:
      return {"converged"};
    case StageExit::Guard:
      return {r.exit_name};
    case StageExit::Event:
      return {r.exit_name};
    case StageExit::IterationLimit:
      return {"iteration_limit", "failed"};
    case StageExit::TimeLimit:
      return {"time_limit", "failed"};
    case StageExit::Failed:
      return {snake(to_string(r.status)), "failed"};
  }
  return {"failed"};
}

}  // namespace

StateMachine& StateMachine::moving(const std::string& name, Stage stage) {
  if (find(name)) throw Error("StateMachine: the state '" + name + "' is defined twice");
  stage.validate();
  states_.push_back({name, std::move(stage), false});
  return *this;
}

StateMachine& StateMachine::waiting(const std::string& name) {
  if (find(name)) throw Error("StateMachine: the state '" + name + "' is defined twice");
  states_.push_back({name, std::nullopt, false});
  return *this;
}

StateMachine& StateMachine::final_state(const std::string& name) {
  if (find(name)) throw Error("StateMachine: the state '" + name + "' is defined twice");
  states_.push_back({name, std::nullopt, true});
  return *this;
}

StateMachine& StateMachine::on(const std::string& from, const std::string& trigger,
                               const std::string& to) {
  if (trigger.empty())
    throw Error("StateMachine: the transition from '" + from + "' to '" + to + "' has no trigger");
  transitions_.push_back({from, trigger, to});
  return *this;
}

const StateMachine::State* StateMachine::find(const std::string& name) const {
  for (const State& s : states_)
    if (s.name == name) return &s;
  return nullptr;
}

const StateMachine::Transition* StateMachine::transition(const std::string& from,
                                                         const std::string& trigger) const {
  for (const Transition& t : transitions_)
    if (t.from == from && t.trigger == trigger) return &t;
  return nullptr;
}

void StateMachine::validate() const {
  if (states_.empty()) throw Error("StateMachine: no states");
  for (std::size_t i = 0; i < transitions_.size(); ++i) {
    const Transition& t = transitions_[i];
    const State* from = find(t.from);
    if (!from)
      throw Error("StateMachine: the transition '" + t.trigger + "' leaves the unknown state '" +
                  t.from + "'");
    if (!find(t.to))
      throw Error("StateMachine: the transition '" + t.trigger + "' from '" + t.from +
                  "' enters the unknown state '" + t.to + "'");
    if (from->final)
      throw Error("StateMachine: the final state '" + t.from + "' has a transition '" + t.trigger +
                  "'");
    for (std::size_t j = 0; j < i; ++j)
      if (transitions_[j].from == t.from && transitions_[j].trigger == t.trigger)
        throw Error("StateMachine: the state '" + t.from + "' has two transitions on '" +
                    t.trigger + "'");
  }
}

void StateMachine::start(const std::string& state) {
  validate();
  if (!find(state)) throw Error("StateMachine::start: unknown state '" + state + "'");
  history_.clear();
  events_.clear();
  StepResult ignored;
  enter(state, ignored, nullptr);
}

bool StateMachine::finished() const {
  const State* s = find(current_);
  return s && s->final;
}

void StateMachine::enter(const std::string& name, StepResult& out, const Transition* via) {
  current_ = name;
  stage_started_ = false;
  if (via) {
    history_.push_back(*via);
    out.transition = *via;
  }
}

StateMachine::StepResult StateMachine::step(ServoLoop& loop) {
  StepResult out;
  const State* state = find(current_);
  if (!state || state->final) {
    out.state = current_;
    return out;
  }
  // Events first: one with a transition ends the current stage and takes it.
  while (!events_.empty()) {
    const std::string ev = events_.front();
    events_.pop_front();
    if (const Transition* t = transition(current_, ev)) {
      if (state->stage && loop.active()) {
        loop.post(ev);  // the stage lists every trigger of its state among its exit events
        out.stage_result = loop.advance();
      }
      enter(t->to, out, t);
      out.state = current_;
      return out;
    }
  }
  if (!state->stage) {
    // Waiting: the arm holds still for one step while the loop's time goes on.
    if (!loop.hold()) out.status = ServoStatus::RobotError;
    out.state = current_;
    return out;
  }
  if (!stage_started_) {
    Stage stage = *state->stage;
    for (const Transition& t : transitions_)
      if (t.from == current_) stage.exit_events.push_back(t.trigger);
    loop.start(stage);
    stage_started_ = true;
  }
  out.stage_result = loop.advance();
  if (!out.stage_result) {
    out.status = ServoStatus::Running;
    out.state = current_;
    return out;
  }
  out.status = out.stage_result->status;
  for (const std::string& trigger : triggers_of(*out.stage_result))
    if (const Transition* t = transition(current_, trigger)) {
      enter(t->to, out, t);
      break;
    }
  // No transition for this end: the state stays, and its stage starts again next step.
  stage_started_ = false;
  out.state = current_;
  return out;
}

std::string StateMachine::run(ServoLoop& loop, std::size_t max_steps) {
  for (std::size_t k = 0; k < max_steps && !finished(); ++k) step(loop);
  return current_;
}

}  // namespace vistask::vs
