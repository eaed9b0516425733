// The servo loop on hostile input: nothing to servo on is never convergence, an exception
// from any user callable stops the robot in the step it happens, the default command is
// bounded, and the loop knows the robot's joint limits or refuses to start.

#include <vistask/vs/servo_loop.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include <visp3/robot/vpSimulatorCamera.h>

#include <vistask/core/error.hpp>

#include "camera_scene.hpp"
#include "test_robot.hpp"

using namespace vistask;
using vistask::vs::ServoLoop;
using vistask::vs::ServoParams;
using vistask::vs::ServoStatus;
using vistask::vs::test::IntegratingArm;
using vistask::vs::test::vec;
using Fixture = vistask::vs::test::ArmFixture;

namespace {

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// Runs `stage` step by step and checks the step that stops: it sent exactly one command, a
// zero velocity, after a step that moved (the robot was moving when the failure came).
struct StepWatch {
  IntegratingArm& arm;
  ServoStatus status{ServoStatus::Running};
  double speed_before{0.0};
  int commands_in_last_step{0};
  std::size_t steps{0};
  void run(ServoLoop& loop, const vs::Stage& stage, std::size_t max_steps = 200) {
    while (steps < max_steps) {
      speed_before = arm.last_velocity.size() ? arm.last_velocity.infinityNorm() : 0.0;
      const int before = arm.commands;
      status = loop.step(stage);
      commands_in_last_step = arm.commands - before;
      ++steps;
      if (status != ServoStatus::Running) return;
    }
  }
};

// A primitive whose evaluate() throws after `good` evaluations (a user's buggy term).
class Brittle final : public tasks::Primitive {
 public:
  explicit Brittle(int good, tasks::Target target) : good_(good), target_(std::move(target)) {}
  std::string name() const override { return "brittle(tip)"; }
  std::vector<std::string> features() const override { return {"tip"}; }
  std::size_t rows() const override { return 2; }
  std::size_t constrained_dof(std::size_t cameras) const override {
    return cameras > 1 ? 3 : 2 * cameras;  // one 3D point
  }
  tasks::EvalResult evaluate(const tasks::EvalContext& ctx, double* e) const override {
    if (++calls_ > good_) throw std::logic_error("brittle broke");
    const vpImagePoint* p = ctx.view().find("tip");
    if (!p) return tasks::EvalResult::missing("tip");
    tasks::TargetSample t;
    target_.sample(ctx.camera, ctx.time, t);
    e[0] = t.p_px.get_u() - p->get_u();
    e[1] = t.p_px.get_v() - p->get_v();
    return {};
  }

 private:
  int good_;
  tasks::Target target_;
  mutable int calls_{0};
};

}  // namespace

// ---- nothing to servo on ---------------------------------------------------------------

TEST(ServoLoopHostile, AnObservationThatFillsNoCameraIsNeverConverged) {
  Fixture f;
  ServoLoop loop(
      f.arm, [](tasks::Views&) { return true; }, ServoParams{});
  EXPECT_EQ(loop.step(f.reach(), 0.5), ServoStatus::NoFeatures);
  EXPECT_TRUE(contains(loop.state().reason, "holds no camera")) << loop.state().reason;
  ASSERT_EQ(f.arm.last_velocity.size(), 4u);
  EXPECT_EQ(f.arm.last_velocity.frobeniusNorm(), 0.0);
  const vs::StageResult r = loop.run({"reach", f.reach(), 0.5, 10});
  EXPECT_EQ(r.status, ServoStatus::NoFeatures);
  EXPECT_EQ(r.exit, vs::StageExit::Failed);
  EXPECT_FALSE(r.succeeded());
  EXPECT_EQ(f.arm.q(), f.q0);  // never moved
}

TEST(ServoLoopHostile, AnEmptyTaskIsNeverConverged) {
  Fixture f;
  ServoLoop loop(f.arm, f.observe(), ServoParams{});
  EXPECT_EQ(loop.step(tasks::Task(), 0.5), ServoStatus::EmptyTask);
  EXPECT_EQ(loop.state().reason, "the task is empty");
  ASSERT_EQ(f.arm.last_velocity.size(), 4u);
  EXPECT_EQ(f.arm.last_velocity.frobeniusNorm(), 0.0);
  EXPECT_EQ(loop.trace().rows().back().status, ServoStatus::EmptyTask);
  // Also while moving: the command after an empty task is zero.
  ServoStatus s = ServoStatus::Running;
  for (int i = 0; i < 5 && s == ServoStatus::Running; ++i) s = loop.step(f.reach(), 0.01);
  ASSERT_EQ(s, ServoStatus::Running);
  ASSERT_GT(f.arm.last_velocity.frobeniusNorm(), 0.0);
  EXPECT_EQ(loop.step(tasks::Task(), 0.5), ServoStatus::EmptyTask);
  EXPECT_EQ(f.arm.last_velocity.frobeniusNorm(), 0.0);
}

// ---- exceptions from user callables ----------------------------------------------------

TEST(ServoLoopHostile, AnObservationThatThrowsStopsTheRobotInTheSameStep) {
  for (const bool standard : {true, false}) {
    Fixture f;
    int observations = 0;
    ServoLoop loop(
        f.arm,
        [&](tasks::Views& views) {
          if (++observations > 25) {
            if (standard) throw std::runtime_error("camera unplugged");
            throw 42;
          }
          vs::test::fill_views(f.arm.q(), views);
          return true;
        },
        vs::test::counting_params());
    StepWatch w{f.arm};
    w.run(loop, {"reach", f.reach(), 1e-6, 200});
    EXPECT_EQ(w.status, ServoStatus::CallableThrew);
    EXPECT_GT(w.speed_before, 0.0);  // it was moving
    EXPECT_EQ(w.commands_in_last_step, 1);
    EXPECT_EQ(f.arm.last_velocity.frobeniusNorm(), 0.0);
    const std::string& why = loop.state().reason;
    EXPECT_TRUE(contains(why, "observation callable threw")) << why;
    EXPECT_TRUE(contains(why, standard ? "camera unplugged" : "not a std::exception")) << why;
  }
}

TEST(ServoLoopHostile, AnObservationThatThrowsDuringExplorationStopsWhereItIs) {
  Fixture f;
  int observations = 0;
  ServoLoop loop(
      f.arm,
      [&](tasks::Views& views) {
        if (++observations > 4) throw std::runtime_error("frame grabber died");
        vs::test::fill_views(f.arm.q(), views);
        return true;
      },
      vs::test::counting_params());
  const vpColVector q_start = f.arm.q();
  const ServoStatus s = loop.step(f.reach(), 0.1);
  EXPECT_EQ(s, ServoStatus::CallableThrew);
  EXPECT_TRUE(contains(loop.state().reason, "exploration: CallableThrew")) << loop.state().reason;
  EXPECT_TRUE(contains(loop.state().reason, "frame grabber died")) << loop.state().reason;
  EXPECT_EQ(f.arm.last_velocity.frobeniusNorm(), 0.0);
  // Stopped where the exception came (one exploratory step away), not driven back.
  EXPECT_GT((f.arm.q() - q_start).frobeniusNorm(), 1e-3);
  EXPECT_EQ(loop.state().exploration, vs::ExplorationStatus::CallableThrew);
}

TEST(ServoLoopHostile, AModelJacobianThatThrowsStopsTheRobotInTheSameStep) {
  Fixture f;
  ServoParams p;
  p.source = vs::JacobianSource::Model;
  int calls = 0;
  // The tip's image motion by central differences of the test arm's projection.
  p.model.features = [&](std::size_t c, const std::string&, const vpImagePoint&, vpMatrix& J) {
    if (++calls > 40) throw std::runtime_error("kinematics server timed out");
    J.resize(2, 4);
    const double h = 1e-6;
    for (unsigned j = 0; j < 4; ++j) {
      vpColVector a = f.arm.q(), b = f.arm.q();
      a[j] += h;
      b[j] -= h;
      const vpImagePoint pa = vs::test::tip_px(a, static_cast<unsigned>(c)),
                         pb = vs::test::tip_px(b, static_cast<unsigned>(c));
      J[0][j] = (pa.get_u() - pb.get_u()) / (2 * h);
      J[1][j] = (pa.get_v() - pb.get_v()) / (2 * h);
    }
    return true;
  };
  ServoLoop loop(f.arm, f.observe(), p);
  StepWatch w{f.arm};
  w.run(loop, {"reach", f.reach(), 1e-9, 200});
  EXPECT_EQ(w.status, ServoStatus::CallableThrew);
  EXPECT_GT(w.steps, 5u);
  EXPECT_GT(w.speed_before, 0.0);
  EXPECT_EQ(w.commands_in_last_step, 1);
  EXPECT_EQ(f.arm.last_velocity.frobeniusNorm(), 0.0);
  const std::string& why = loop.state().reason;
  EXPECT_TRUE(contains(why, "ModelJacobian::features")) << why;
  EXPECT_TRUE(contains(why, "kinematics server timed out")) << why;
  EXPECT_EQ(loop.state().eval.status, tasks::EvalStatus::CallableThrew);
}

TEST(ServoLoopHostile, APrimitiveThatThrowsStopsTheRobotInTheSameStep) {
  Fixture f;
  ServoLoop loop(f.arm, f.observe(), vs::test::counting_params());
  // Exploration evaluates 17 times on two cameras (34 calls); then a few servo steps.
  const tasks::Task task(std::make_shared<Brittle>(44, vs::test::goal_target(f.q_goal)));
  StepWatch w{f.arm};
  w.run(loop, {"reach", task, 1e-9, 200});
  EXPECT_EQ(w.status, ServoStatus::CallableThrew);
  EXPECT_GT(w.speed_before, 0.0);
  EXPECT_EQ(w.commands_in_last_step, 1);
  EXPECT_EQ(f.arm.last_velocity.frobeniusNorm(), 0.0);
  EXPECT_TRUE(contains(loop.state().reason, "brittle(tip)")) << loop.state().reason;
  EXPECT_TRUE(contains(loop.state().reason, "brittle broke")) << loop.state().reason;
}

TEST(ServoLoopHostile, AGuardThatThrowsEndsTheStageWithTheRobotStopped) {
  Fixture f;
  ServoLoop loop(f.arm, f.observe(), ServoParams{});
  vs::Stage stage("reach", f.reach(), 1e-9, 200);
  stage.guards.push_back({"bad guard", [](const vs::StepSummary& s) -> bool {
                            if (s.stage_iteration > 3) throw std::runtime_error("guard bug");
                            return false;
                          }});
  const vs::StageResult r = loop.run(stage);
  EXPECT_EQ(r.status, ServoStatus::CallableThrew);
  EXPECT_EQ(r.exit, vs::StageExit::Failed);
  EXPECT_TRUE(contains(r.reason, "guard 'bad guard' threw: guard bug")) << r.reason;
  EXPECT_EQ(r.iterations, 4u);
  EXPECT_EQ(f.arm.last_velocity.frobeniusNorm(), 0.0);
}

TEST(ServoLoopHostile, AnObserverThatThrowsStopsTheRobotInTheSameStep) {
  struct Throwing final : vs::Observer {
    void on_step(const vs::StepSummary& s) override {
      if (s.iteration >= 6) throw std::runtime_error("log disk full");
    }
  };
  Fixture f;
  ServoLoop loop(f.arm, f.observe(), ServoParams{});
  loop.add_observer(std::make_shared<Throwing>());
  StepWatch w{f.arm};
  w.run(loop, {"reach", f.reach(), 1e-9, 200});
  EXPECT_EQ(w.status, ServoStatus::CallableThrew);
  EXPECT_EQ(w.steps, 7u);
  EXPECT_GT(w.speed_before, 0.0);
  EXPECT_EQ(f.arm.last_velocity.frobeniusNorm(), 0.0);
  EXPECT_TRUE(contains(loop.state().reason, "on_step threw: log disk full")) << loop.state().reason;
}

TEST(ServoLoopHostile, AWrenchSensorThatThrowsStopsTheRobotInTheSameStep) {
  vpSimulatorCamera robot;
  robot.setSamplingTime(0.04);
  const vpHomogeneousMatrix cdMo(0.0, 0.0, 0.75, 0.0, 0.0, 0.0);
  robot.setPosition((vpHomogeneousMatrix(0.03, -0.02, 0.04, 0, 0, 0) * cdMo).inverse());
  ServoParams p;
  p.mode = vs::CommandMode::Admittance;
  p.exploration.step = 0.005;
  int reads = 0;
  p.wrench = [&reads](vpColVector& w) {
    if (++reads > 5) throw std::runtime_error("F/T sensor bus error");
    w = vpColVector(6, 0.0);
    return true;
  };
  ServoLoop loop(
      robot,
      [&robot](tasks::Views& views) {
        vs::test::observe_square(robot, views);
        return true;
      },
      p);
  const vs::StageResult r = loop.run({"align", vs::test::square_task(cdMo), 0.3, 100});
  EXPECT_EQ(r.status, ServoStatus::CallableThrew);
  EXPECT_TRUE(contains(r.reason, "wrench sensor threw: F/T sensor bus error")) << r.reason;
  EXPECT_EQ(r.iterations, 6u);
  EXPECT_EQ(loop.trace().rows().back().qdot.frobeniusNorm(), 0.0);
  EXPECT_GT(loop.trace().rows()[4].qdot.frobeniusNorm(), 0.0);
}

// ---- a bounded command by default --------------------------------------------------------

TEST(ServoLoopHostile, TheDefaultLoopBoundsALargeErrorsCommand) {
  // A goal 2 rad away on every joint and a high gain: the law alone asks for several rad/s.
  Fixture f;
  ServoParams p;
  p.law.lambda = 20.0;
  ServoLoop loop(f.arm, f.observe(), p);
  EXPECT_EQ(loop.params().qdot_max.size(), 0u);  // the test arm states no speed limits
  const tasks::Task far = vs::test::reach(vec({2.1, -2.2, 2.15, -1.9}));
  double largest = 0.0;
  bool saturated = false;
  for (int i = 0; i < 20; ++i) {
    if (loop.step(far, 0.01) != ServoStatus::Running) break;
    const double v = f.arm.last_velocity.infinityNorm();
    largest = std::max(largest, v);
    saturated = saturated || v > p.law.max_speed - 1e-12;
  }
  EXPECT_LE(largest, p.law.max_speed + 1e-12);
  EXPECT_TRUE(saturated);
  EXPECT_EQ(p.law.max_speed, 1.0);
}

TEST(ServoLoopHostile, AnExplorationFasterThanTheDefaultBoundIsRefused) {
  Fixture f;
  ServoParams p;
  p.exploration.step = 0.1;  // 2.5 rad/s over dt = 0.04 s
  try {
    ServoLoop loop(f.arm, f.observe(), p);
    FAIL() << "no throw";
  } catch (const vistask::Error& e) {
    EXPECT_TRUE(contains(e.what(), "above law.max_speed = 1")) << e.what();
  }
  p.law.max_speed = std::numeric_limits<double>::infinity();  // said explicitly
  EXPECT_NO_THROW(ServoLoop(f.arm, f.observe(), p));
}

// ---- joint limits from the robot -------------------------------------------------------

TEST(ServoLoopHostile, JointLimitsComeFromTheRobotAndIntersectWithTheParameters) {
  Fixture f;
  f.arm.limits.qdot_max = vec({0.5, 0.5, 0.5, 0.5});
  {
    ServoLoop loop(f.arm, f.observe(), ServoParams{});
    EXPECT_EQ(loop.params().q_min, f.arm.limits.q_min);
    EXPECT_EQ(loop.params().q_max, f.arm.limits.q_max);
    EXPECT_EQ(loop.params().qdot_max, f.arm.limits.qdot_max);
  }
  ServoParams p;
  p.q_min = vec({-1.0, -5.0, -1.0, -1.0});
  p.q_max = vec({0.2, 1.0, 5.0, 1.0});
  p.qdot_max = vec({1.0, 0.3, 1.0, 1.0});
  p.exploration.step = 0.01;  // 0.25 rad/s at dt, within the 0.3 rad/s of joint 1
  ServoLoop loop(f.arm, f.observe(), p);
  EXPECT_EQ(loop.params().q_min, vec({-1.0, -M_PI, -1.0, -1.0}));
  EXPECT_EQ(loop.params().q_max, vec({0.2, 1.0, M_PI, 1.0}));
  EXPECT_EQ(loop.params().qdot_max, vec({0.5, 0.3, 0.5, 0.5}));
  // The loop keeps within them: the goal needs q0 = 0.3, above 0.2.
  const vs::StageResult r = loop.run({"reach", f.reach(), 0.1, 400});
  EXPECT_EQ(r.status, ServoStatus::JointLimit) << r.reason;
  for (const auto& row : loop.trace().rows()) {
    EXPECT_LE(row.q[0], 0.2 + 1e-12);
    for (unsigned i = 0; i < row.qdot.size(); ++i)
      EXPECT_LE(std::abs(row.qdot[i]), loop.params().qdot_max[i] + 1e-12);
  }
}

TEST(ServoLoopHostile, ALoopRefusesARobotWithoutJointLimitsUnlessToldSo) {
  Fixture f;
  f.arm.limits = tasks::JointLimits{};  // a robot that knows none
  try {
    ServoLoop loop(f.arm, f.observe(), ServoParams{});
    FAIL() << "no throw";
  } catch (const vistask::Error& e) {
    EXPECT_TRUE(contains(e.what(), "no joint limits")) << e.what();
    EXPECT_TRUE(contains(e.what(), "allow_no_joint_limits")) << e.what();
  }
  ServoParams p;
  p.q_min = vec({-1, -1, -1, -1});
  p.q_max = vec({1, 1, 1, 1});
  EXPECT_NO_THROW(ServoLoop(f.arm, f.observe(), p));  // limits given by the user
  ServoParams opt_in;
  opt_in.allow_no_joint_limits = true;
  ServoLoop loop(f.arm, f.observe(), opt_in);
  EXPECT_EQ(loop.params().q_min.size(), 0u);
  EXPECT_EQ(loop.run({"reach", f.reach(), 0.1, 400}).status, ServoStatus::Converged);
  // Limits that disagree with each other are refused naming them; limits of another size
  // than the joint readout stop the first step.
  f.arm.limits.q_min = vec({-1, -1});
  f.arm.limits.q_max = vec({1, 1, 1});
  try {
    ServoLoop bad(f.arm, f.observe(), ServoParams{});
    FAIL() << "no throw";
  } catch (const vistask::Error& e) {
    EXPECT_TRUE(contains(e.what(), "robot's joint limits have sizes q_min 2, q_max 3")) << e.what();
  }
  f.arm.limits.q_max = vec({1, 1});
  ServoLoop wrong(f.arm, f.observe(), ServoParams{});
  EXPECT_EQ(wrong.step(f.reach(), 0.1), ServoStatus::RobotError);
  EXPECT_TRUE(contains(wrong.state().reason, "the robot has 4 degrees of freedom"))
      << wrong.state().reason;
}

TEST(ServoLoopHostile, ATwistRobotsSpeedLimitsBoundTheLoop) {
  vpSimulatorCamera robot;
  robot.setSamplingTime(0.04);
  robot.setMaxTranslationVelocity(0.1);
  robot.setMaxRotationVelocity(0.3);
  ServoParams p;
  p.mode = vs::CommandMode::CameraTwist;
  p.exploration.step = 0.002;
  ServoLoop loop(
      robot,
      [&robot](tasks::Views& views) {
        vs::test::observe_square(robot, views);
        return true;
      },
      p);
  EXPECT_EQ(loop.params().qdot_max, vec({0.1, 0.1, 0.1, 0.3, 0.3, 0.3}));
}
