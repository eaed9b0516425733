#include <vistask/interfaces/display/joystick_trigger.hpp>

#include <cmath>

#include <vistask/core/error.hpp>

namespace vistask::interfaces::display {

void TriggerParams::validate() const {
  if (!std::isfinite(threshold) || threshold <= 0.0 || threshold > 1.0)
    throw Error("TriggerParams: threshold must be in (0, 1], got " + format_value(threshold));
  if (!std::isfinite(release) || release < 0.0 || release > threshold)
    throw Error("TriggerParams: release must be in [0, threshold], got " + format_value(release));
  if (!std::isfinite(hold_time) || hold_time <= 0.0)
    throw Error("TriggerParams: hold_time must be finite and > 0, got " + format_value(hold_time));
  if (!std::isfinite(rearm_time) || rearm_time < 0.0)
    throw Error("TriggerParams: rearm_time must be finite and >= 0, got " +
                format_value(rearm_time));
}

JoystickTrigger::JoystickTrigger(const TriggerParams& params) : params_(params) {
  params_.validate();
}

void JoystickTrigger::reset() {
  const TriggerParams p = params_;
  *this = JoystickTrigger(p);
}

bool JoystickTrigger::sample(double time, double magnitude) {
  if (!std::isfinite(time)) return false;
  if (has_time_ && time < last_time_) return false;
  if (!std::isfinite(magnitude) || magnitude < 0.0) {
    ++invalid_;
    magnitude = 0.0;  // an unreadable stick is a released one
  }
  // The previous reading held until now, then the new one.
  const bool stepped = advance(time);
  magnitude_ = magnitude;
  return update(time) || stepped;
}

bool JoystickTrigger::advance(double time) {
  if (!std::isfinite(time)) return false;
  if (!has_time_) {
    has_time_ = true;
    last_time_ = time;
  }
  if (time < last_time_) return false;
  return update(time);
}

bool JoystickTrigger::update(double time) {
  last_time_ = time;
  const bool pressed = magnitude_ >= params_.threshold;
  const bool released = magnitude_ < params_.release;
  switch (state_) {
    case TriggerState::Released:
      if (pressed) {
        state_ = TriggerState::Pressed;
        since_ = time;
      }
      return false;
    case TriggerState::Pressed:
      if (released) {
        state_ = TriggerState::Released;  // a short pulse: no step
        return false;
      }
      if (time - since_ >= params_.hold_time - 1e-9) {
        state_ = TriggerState::Latched;
        releasing_ = false;
        ++steps_;
        return true;
      }
      return false;
    case TriggerState::Latched:
      if (!released) {
        releasing_ = false;
        return false;
      }
      if (!releasing_) {
        releasing_ = true;
        since_ = time;
      }
      if (time - since_ >= params_.rearm_time - 1e-9) {
        state_ = TriggerState::Released;
        releasing_ = false;
      }
      return false;
  }
  return false;
}

}  // namespace vistask::interfaces::display
