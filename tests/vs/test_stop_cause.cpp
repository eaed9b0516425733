// Each terminal status carries its cause in fields: every failure below happens for real in
// a simulated run of the 4-joint test arm, and the test reads the field that names it (the
// feature and camera, the joint with its value and limit, the singular values, the guard,
// the event, the callable and its message, the limit used up), then the words of
// StopCause::describe() that StageResult::reason holds.

#include <vistask/vs/stop_cause.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include <vistask/vs/servo_loop.hpp>

#include "test_robot.hpp"

using namespace vistask;
using vistask::vs::ServoStatus;
using vistask::vs::StageExit;
using vistask::vs::StopCause;
using vistask::vs::test::ArmFixture;

namespace {

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

}  // namespace

TEST(StopCause, FeaturesLostNamesTheFeatureAndTheCamera) {
  ArmFixture f;
  // The tip leaves camera 1 after 100 observations (an occlusion): the exploration takes
  // 17 poses of 4 frames, then the servo steps run.
  vs::ServoLoop loop(
      f.arm,
      [&f, calls = 0](tasks::Views& views) mutable {
        vs::test::fill_views(f.arm.q(), views);
        if (++calls > 100) views[1].erase("tip");
        return true;
      },
      vs::ServoParams{});
  const vs::StageResult r = loop.run({"reach", f.reach(), 1e-9, 400});
  ASSERT_EQ(r.status, ServoStatus::FeaturesLost) << r.reason;
  EXPECT_EQ(r.cause.status, ServoStatus::FeaturesLost);
  EXPECT_EQ(r.cause.eval.status, tasks::EvalStatus::FeatureMissing);
  EXPECT_EQ(r.cause.eval.feature, "tip");
  EXPECT_EQ(r.cause.eval.camera, 1u);
  EXPECT_TRUE(contains(r.cause.eval.term, "point_to_target(tip")) << r.cause.eval.term;
  EXPECT_EQ(r.cause.cameras, 2u);
  // The stage keeps the evaluation, and says it in words.
  EXPECT_EQ(r.eval.feature, "tip");
  EXPECT_EQ(r.eval.camera, 1u);
  EXPECT_EQ(r.reason, r.cause.describe());
  EXPECT_TRUE(contains(r.reason, "'tip' in camera 1")) << r.reason;
  // The step that stopped shows the same cause to observers.
  EXPECT_EQ(loop.state().cause.eval.feature, "tip");
}

TEST(StopCause, FeaturesLostDuringTheExplorationSaysSo) {
  ArmFixture f;
  // Camera 0 loses the tip after the first step's observation, in the exploration.
  vs::ServoLoop loop(
      f.arm,
      [&f, calls = 0](tasks::Views& views) mutable {
        vs::test::fill_views(f.arm.q(), views);
        if (++calls > 3) views[0].erase("tip");
        return true;
      },
      vs::ServoParams{});
  const vs::StageResult r = loop.run({"reach", f.reach(), 0.5, 100});
  ASSERT_EQ(r.status, ServoStatus::FeaturesLost) << r.reason;
  ASSERT_TRUE(r.cause.exploration.has_value());
  EXPECT_EQ(*r.cause.exploration, vs::ExplorationStatus::FeaturesLost);
  EXPECT_EQ(r.cause.eval.feature, "tip");
  EXPECT_EQ(r.cause.eval.camera, 0u);
  EXPECT_TRUE(contains(r.reason, "exploration: FeaturesLost")) << r.reason;
  EXPECT_TRUE(contains(r.reason, "'tip' in camera 0")) << r.reason;
  // The stage keeps the exploration's failed evaluation.
  EXPECT_EQ(r.eval.feature, "tip");
  EXPECT_EQ(r.eval.camera, 0u);
}

TEST(StopCause, JointLimitNamesTheJointItsValueAndTheLimit) {
  ArmFixture f;
  // Joint 0 must go from 0.1 to 0.3 rad; its upper limit is 0.16 rad.
  f.arm.limits.q_max[0] = 0.16;
  vs::ServoLoop loop(f.arm, f.observe(), vs::ServoParams{});
  const vs::StageResult r = loop.run({"reach", f.reach(), 1e-9, 400});
  ASSERT_EQ(r.status, ServoStatus::JointLimit) << r.reason;
  ASSERT_TRUE(r.cause.joint.has_value());
  EXPECT_EQ(*r.cause.joint, 0u);
  EXPECT_TRUE(r.cause.upper_limit);
  EXPECT_DOUBLE_EQ(r.cause.joint_limit, 0.16);
  // The value is the arm's joint readout, on the limit.
  EXPECT_DOUBLE_EQ(r.cause.joint_value, f.arm.q()[0]);
  EXPECT_NEAR(r.cause.joint_value, 0.16, 1e-9);
  EXPECT_FALSE(r.cause.exploration.has_value());
  EXPECT_TRUE(contains(r.reason, "joint 0 at 0.16 rad is on its upper limit 0.16 rad")) << r.reason;
}

TEST(StopCause, AJointTheExplorationCannotMoveIsNamedWithItsRange) {
  ArmFixture f;
  // Joint 2 (at 0.15 rad) has 2 mrad of room on each side, less than the exploratory step.
  f.arm.limits.q_min[2] = 0.148;
  f.arm.limits.q_max[2] = 0.152;
  vs::ServoLoop loop(f.arm, f.observe(), vs::ServoParams{});
  const vs::StageResult r = loop.run({"reach", f.reach(), 0.5, 100});
  ASSERT_EQ(r.status, ServoStatus::JointLimit) << r.reason;
  ASSERT_TRUE(r.cause.exploration.has_value());
  EXPECT_EQ(*r.cause.exploration, vs::ExplorationStatus::JointLimit);
  ASSERT_TRUE(r.cause.joint.has_value());
  EXPECT_EQ(*r.cause.joint, 2u);
  EXPECT_DOUBLE_EQ(r.cause.joint_value, 0.15);
  EXPECT_TRUE(contains(r.reason, "joint 2 at 0.15 rad cannot move")) << r.reason;
  EXPECT_TRUE(contains(r.reason, "[0.148, 0.152]")) << r.reason;
}

TEST(StopCause, SingularGivesTheSingularValuesAndTheFloor) {
  ArmFixture f;
  // A floor that the explored Ĵ of this arm (condition well above 1.25) falls below.
  vs::ServoParams p;
  p.law.singular_threshold = 0.8;
  p.law.singular_floor = 0.8;
  vs::ServoLoop loop(f.arm, f.observe(), p);
  const vs::StageResult r = loop.run({"reach", f.reach(), 0.5, 100});
  ASSERT_EQ(r.status, ServoStatus::Singular) << r.reason;
  const StopCause& c = r.cause;
  EXPECT_GT(c.sigma_max, 0.0);
  EXPECT_LT(c.sigma_min / c.sigma_max, 0.8);
  EXPECT_DOUBLE_EQ(c.singular_floor, 0.8);
  // The figures are the law's.
  EXPECT_DOUBLE_EQ(c.sigma_min, loop.last_law().sigma_min);
  EXPECT_DOUBLE_EQ(c.sigma_max, loop.last_law().sigma_max);
  EXPECT_TRUE(contains(r.reason, "the Jacobian is singular: sigma_min / sigma_max = ")) << r.reason;
  EXPECT_TRUE(contains(r.reason, "below the floor 0.8")) << r.reason;
}

TEST(StopCause, GuardAndEventAreNamed) {
  {
    ArmFixture f;
    vs::ServoLoop loop(f.arm, f.observe(), vs::ServoParams{});
    vs::Stage stage{"reach", f.reach(), 1e-9, 400};
    stage.guards.push_back(
        {"close enough", [](const vs::StepSummary& s) { return s.rms_px < 5.0; }});
    const vs::StageResult r = loop.run(stage);
    ASSERT_EQ(r.exit, StageExit::Guard) << r.reason;
    EXPECT_EQ(r.status, ServoStatus::Stopped);
    EXPECT_EQ(r.cause.guard, "close enough");
    EXPECT_TRUE(r.cause.event.empty());
    EXPECT_EQ(r.reason, "guard 'close enough'");
  }
  {
    ArmFixture f;
    vs::ServoLoop loop(f.arm, f.observe(), vs::ServoParams{});
    vs::Stage stage{"reach", f.reach(), 1e-9, 400};
    stage.exit_events = {"cancel"};
    loop.start(stage);
    for (int i = 0; i < 30; ++i) ASSERT_FALSE(loop.advance().has_value());
    loop.post("cancel");
    const std::optional<vs::StageResult> r = loop.advance();
    ASSERT_TRUE(r.has_value());
    EXPECT_EQ(r->exit, StageExit::Event);
    EXPECT_EQ(r->cause.event, "cancel");
    EXPECT_TRUE(r->cause.guard.empty());
    EXPECT_EQ(r->reason, "event 'cancel'");
  }
}

TEST(StopCause, CallableThrewNamesTheCallableAndCarriesTheMessage) {
  // The observation callable.
  {
    ArmFixture f;
    vs::ServoLoop loop(
        f.arm,
        [&f, calls = 0](tasks::Views& views) mutable {
          if (++calls > 100) throw std::runtime_error("camera unplugged");
          vs::test::fill_views(f.arm.q(), views);
          return true;
        },
        vs::ServoParams{});
    const vs::StageResult r = loop.run({"reach", f.reach(), 1e-9, 400});
    ASSERT_EQ(r.status, ServoStatus::CallableThrew) << r.reason;
    EXPECT_EQ(r.cause.callable, "the observation callable");
    EXPECT_EQ(r.cause.message, "camera unplugged");
    EXPECT_EQ(r.reason, "the observation callable threw: camera unplugged");
  }
  // A guard.
  {
    ArmFixture f;
    vs::ServoLoop loop(f.arm, f.observe(), vs::ServoParams{});
    vs::Stage stage{"reach", f.reach(), 1e-9, 400};
    stage.guards.push_back({"watchdog", [](const vs::StepSummary& s) -> bool {
                              if (s.stage_iteration > 3) throw std::runtime_error("watchdog bug");
                              return false;
                            }});
    const vs::StageResult r = loop.run(stage);
    ASSERT_EQ(r.status, ServoStatus::CallableThrew) << r.reason;
    EXPECT_EQ(r.cause.callable, "guard 'watchdog'");
    EXPECT_EQ(r.cause.message, "watchdog bug");
  }
  // A target's callable, inside the evaluation: the evaluation names the term and the
  // message.
  {
    ArmFixture f;
    const tasks::Target good = f.goal();
    const tasks::Target flaky = tasks::Target::moving(
        [good](std::size_t c, double t) -> std::optional<tasks::TargetSample> {
          if (t > 1.0) throw std::runtime_error("tracker crashed");
          tasks::TargetSample s;
          good.sample(c, t, s);
          return s;
        },
        "flaky", false);
    vs::ServoLoop loop(f.arm, f.observe(), vs::ServoParams{});
    const vs::StageResult r = loop.run({"reach", tasks::point_to_target("tip", flaky), 1e-9, 400});
    ASSERT_EQ(r.status, ServoStatus::CallableThrew) << r.reason;
    EXPECT_EQ(r.cause.eval.status, tasks::EvalStatus::CallableThrew);
    EXPECT_EQ(r.cause.eval.detail, "tracker crashed");
    EXPECT_TRUE(contains(r.cause.eval.term, "point_to_target(tip, flaky)")) << r.cause.eval.term;
    EXPECT_TRUE(contains(r.reason, "tracker crashed")) << r.reason;
  }
}

TEST(StopCause, LimitsUsedUpAreStated) {
  {
    ArmFixture f;
    vs::ServoLoop loop(f.arm, f.observe(), vs::ServoParams{});
    const vs::StageResult r = loop.run({"reach", f.reach(), 1e-9, 7});
    ASSERT_EQ(r.status, ServoStatus::IterationLimit) << r.reason;
    EXPECT_EQ(r.cause.max_iterations, 7u);
    EXPECT_EQ(r.reason, "no convergence in 7 iterations");
  }
  {
    ArmFixture f;
    vs::ServoLoop loop(f.arm, f.observe(), vs::ServoParams{});
    vs::Stage stage{"reach", f.reach(), 1e-9, 400};
    stage.max_time = 0.4;
    const vs::StageResult r = loop.run(stage);
    ASSERT_EQ(r.status, ServoStatus::TimeLimit) << r.reason;
    EXPECT_DOUBLE_EQ(r.cause.max_time, 0.4);
    EXPECT_EQ(r.reason, "no convergence in 0.4 s");
  }
}

TEST(StopCause, RunningAndConvergedHaveNoCause) {
  ArmFixture f;
  vs::ServoLoop loop(f.arm, f.observe(), vs::ServoParams{});
  const vs::StageResult r = loop.run({"reach", f.reach(), 0.5, 400});
  ASSERT_EQ(r.status, ServoStatus::Converged) << r.reason;
  EXPECT_EQ(r.cause.status, ServoStatus::Converged);
  EXPECT_TRUE(r.cause.describe().empty());
  EXPECT_TRUE(r.reason.empty());
  EXPECT_FALSE(r.cause.joint.has_value());
  EXPECT_TRUE(StopCause{}.describe().empty());
}
