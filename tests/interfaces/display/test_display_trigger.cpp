// The joystick as a single trigger (thesis §5.2.1.1): a step needs the stick past the
// threshold for hold_time, then released for rearm_time before the next; a spasm's short
// pulses, a tremor at the threshold and a stream of NaN never step.

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include <vistask/core/error.hpp>
#include <vistask/interfaces/display/joystick_trigger.hpp>

using namespace vistask;
using namespace vistask::interfaces::display;

namespace {

// Readings every dt from t0 to t1 (excluded) at magnitude m; returns the steps.
int feed(JoystickTrigger& t, double t0, double t1, double m, double dt = 0.01) {
  int steps = 0;
  for (int k = 0; t0 + k * dt < t1 - 1e-9; ++k) steps += t.sample(t0 + k * dt, m) ? 1 : 0;
  return steps;
}

}  // namespace

TEST(DisplayTrigger, AHeldStickStepsOnceWhenItHasBeenPressedForTheHoldTime) {
  JoystickTrigger t;
  const TriggerParams& p = t.params();
  int first = -1;
  for (int k = 0; k < 100; ++k)
    if (t.sample(0.01 * k, 0.9) && first < 0) first = k;
  // Pressed at t = 0: the step is at the first reading at or past hold_time, not before.
  EXPECT_EQ(first, int(std::lround(p.hold_time / 0.01)));
  EXPECT_EQ(t.steps(), 1u);  // held 1 s: still one step
  EXPECT_EQ(t.state(), TriggerState::Latched);
}

TEST(DisplayTrigger, ASpasmOfShortPulsesDoesNotStep) {
  JoystickTrigger t;
  // 3 s of jerks: 0.15 s at full throw, 0.1 s at rest, over and over.
  double time = 0.0;
  int steps = 0;
  while (time < 3.0) {
    steps += feed(t, time, time + 0.15, 1.0);
    steps += feed(t, time + 0.15, time + 0.25, 0.0);
    time += 0.25;
  }
  EXPECT_EQ(steps, 0);
  EXPECT_EQ(t.steps(), 0u);
  // A deliberate press afterwards still steps.
  EXPECT_EQ(feed(t, time, time + 0.5, 0.8), 1);
}

TEST(DisplayTrigger, ATremorAtTheThresholdDoesNotReleaseAndPressAgain) {
  JoystickTrigger t;
  // Around 0.5 +- 0.1 (between release 0.3 and full): pressed throughout, so one step.
  int steps = 0;
  for (int k = 0; k < 200; ++k) steps += t.sample(0.01 * k, 0.5 + 0.1 * std::sin(0.7 * k)) ? 1 : 0;
  EXPECT_EQ(steps, 1);
}

TEST(DisplayTrigger, TheNextStepNeedsTheStickReleasedForTheRearmTime) {
  JoystickTrigger t;
  EXPECT_EQ(feed(t, 0.0, 0.5, 1.0), 1);
  // Released for 0.1 s (< rearm_time 0.2 s), pressed again for 0.5 s: no step.
  EXPECT_EQ(feed(t, 0.5, 0.6, 0.0), 0);
  EXPECT_EQ(feed(t, 0.6, 1.1, 1.0), 0);
  // Released for 0.3 s, pressed for 0.5 s: a step.
  EXPECT_EQ(feed(t, 1.1, 1.4, 0.0), 0);
  EXPECT_EQ(feed(t, 1.4, 1.9, 1.0), 1);
  EXPECT_EQ(t.steps(), 2u);
}

TEST(DisplayTrigger, AReadingHoldsUntilTheNext) {
  JoystickTrigger t;
  EXPECT_FALSE(t.sample(1.0, 0.9));
  EXPECT_FALSE(t.advance(1.2));
  EXPECT_TRUE(t.advance(1.3));
  // Readings and advances back in time are ignored.
  EXPECT_FALSE(t.sample(0.5, 0.0));
  EXPECT_EQ(t.state(), TriggerState::Latched);
}

TEST(DisplayTrigger, AStreamOfNanNeverStepsAndCountsAsReleased) {
  JoystickTrigger t;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(feed(t, 0.0, 2.0, nan), 0);
  EXPECT_EQ(t.invalid_samples(), 200u);
  EXPECT_EQ(t.state(), TriggerState::Released);
  // NaN in the middle of a press releases it: the press starts again after it.
  EXPECT_EQ(feed(t, 2.0, 2.2, 1.0), 0);
  EXPECT_FALSE(t.sample(2.2, nan));
  EXPECT_EQ(feed(t, 2.21, 2.4, 1.0), 0);
  EXPECT_EQ(feed(t, 2.4, 2.6, 1.0), 1);
  EXPECT_EQ(feed(t, 3.0, 4.0, -1.0), 0);
  EXPECT_EQ(feed(t, 4.0, 5.0, std::numeric_limits<double>::infinity()), 0);
}

TEST(DisplayTrigger, BadParamsAreNamed) {
  const auto message = [](TriggerParams p) {
    try {
      p.validate();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  TriggerParams p;
  p.threshold = 0.0;
  EXPECT_NE(message(p).find("threshold"), std::string::npos);
  p = {};
  p.release = 0.6;
  EXPECT_NE(message(p).find("release"), std::string::npos);
  p = {};
  p.hold_time = std::nan("");
  EXPECT_NE(message(p).find("hold_time"), std::string::npos);
  p = {};
  p.rearm_time = -1;
  EXPECT_NE(message(p).find("rearm_time"), std::string::npos);
  EXPECT_THROW(JoystickTrigger{p}, Error);
}
