#pragma once
//! \file display/joystick_trigger.hpp
//! A joystick as a single trigger (thesis §5.2.1.1: "we threshold joystick movement
//! magnitude (in any direction) to step through the object list", for pilot user 1, who
//! has spasms). The thesis states neither the threshold nor a debounce; a spasm's jerks are
//! short, so a step needs the stick held past a threshold for a while, then released for a
//! while before the next:
//!
//!   released --(magnitude >= threshold)--> pressed since t0
//!   pressed  --(magnitude < release)-----> released (no step: a short pulse)
//!   pressed  --(t - t0 >= hold_time)-----> step, then latched
//!   latched  --(magnitude < release for rearm_time)--> released
//!
//! A reading holds until the next one (a stick held still sends nothing new), so the
//! trigger is also advanced with the time alone. A reading that is not finite (a broken
//! sensor's NaN) or negative counts as released and never steps.

#include <cstddef>

namespace vistask::interfaces::display {

struct TriggerParams {
  //! Deflection that presses the trigger, as a fraction of full throw: half way, well
  //! above the drift of a resting stick (a few percent) and reachable with a gross motion.
  double threshold{0.5};
  //! Deflection under which it is released (hysteresis, so that a hand trembling at the
  //! threshold does not press and release it over and over).
  double release{0.3};
  //! How long the stick must stay pressed to step [s]: 0.3 s, longer than the jerks of a
  //! spasm (clonic jerks last about 0.05-0.2 s) and short enough not to tire.
  double hold_time{0.3};
  //! How long it must stay released before it can step again [s]: a spasm while the
  //! stick is coming back does not step twice.
  double rearm_time{0.2};

  //! Throws vistask::Error naming the bad value (release > threshold, a non-positive or
  //! non-finite time, a threshold outside (0, 1]).
  void validate() const;
};

enum class TriggerState { Released, Pressed, Latched };

class JoystickTrigger {
 public:
  //! Throws vistask::Error on invalid params.
  explicit JoystickTrigger(const TriggerParams& params = {});

  //! A reading `magnitude` at `time` [s]; true when it steps. A reading earlier than the
  //! last is ignored. Never throws.
  bool sample(double time, double magnitude);
  //! The last reading held until `time`; true when it steps. Never throws.
  bool advance(double time);
  //! Back to released, forgetting the readings.
  void reset();

  TriggerState state() const { return state_; }
  //! Steps since construction or reset().
  std::size_t steps() const { return steps_; }
  //! Readings that were not finite or negative.
  std::size_t invalid_samples() const { return invalid_; }
  const TriggerParams& params() const { return params_; }

 private:
  bool update(double time);

  TriggerParams params_;
  TriggerState state_{TriggerState::Released};
  double magnitude_{0.0};
  double last_time_{0.0};
  bool has_time_{false};
  //! When the current press began, or the current release after a step.
  double since_{0.0};
  bool releasing_{false};
  std::size_t steps_{0};
  std::size_t invalid_{0};
};

}  // namespace vistask::interfaces::display
