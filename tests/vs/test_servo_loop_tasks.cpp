// The servo loop running the task model: DOF selection, moving and failing targets,
// priority levels without rows, admittance, stage guards, events, time limits and
// observers.

#include <vistask/vs/servo_loop.hpp>

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include <gtest/gtest.h>

#include <vistask/core/error.hpp>
#include <vistask/vs/interaction.hpp>

#include "camera_scene.hpp"
#include "test_robot.hpp"

using namespace vistask;
using vistask::vs::ServoStatus;
using vistask::vs::test::ArmFixture;
using vistask::vs::test::CameraFixture;
using vistask::vs::test::IntegratingArm;
using vistask::vs::test::vec;

namespace {

// Counts what an observer is shown.
struct Counter final : vs::Observer {
  int steps{0}, starts{0}, ends{0};
  std::vector<std::string> stage_names;
  void on_step(const vs::StepSummary&) override { ++steps; }
  void on_stage_start(std::size_t, const vs::Stage& s) override {
    ++starts;
    stage_names.push_back(s.name);
  }
  void on_stage_end(std::size_t, const vs::Stage&, const vs::StageResult&) override { ++ends; }
};

}  // namespace

TEST(DofSelection, ATaskRestrictedToTranslationsCommandsExactlyZeroRotation) {
  CameraFixture f;
  vs::ServoLoop loop(f.robot, f.observe(), f.params());
  const vs::StageResult r =
      loop.run({"translate",
                vs::test::square_task(f.cdMo).only(tasks::DofSelection::translations()), 0.3, 400});
  EXPECT_EQ(r.status, ServoStatus::Converged) << r.reason;
  std::size_t moving = 0;
  for (const vs::TraceRow& row : loop.trace().rows()) {
    ASSERT_EQ(row.qdot.size(), 6u);
    for (unsigned i = 3; i < 6; ++i) EXPECT_EQ(row.qdot[i], 0.0) << "step " << row.iteration;
    if (std::abs(row.qdot[0]) + std::abs(row.qdot[1]) + std::abs(row.qdot[2]) > 0) ++moving;
  }
  EXPECT_GT(moving, 10u);
  // The 3D meaning: the camera translated back onto the desired pose.
  const vpHomogeneousMatrix cdMc = f.cdMo * f.robot.getPosition();
  EXPECT_LT(cdMc.getTranslationVector().frobeniusNorm(), 2e-3);
}

TEST(DofSelection, JointSelectionLeavesTheOtherJointsStill) {
  ArmFixture f;
  vs::ServoParams p;
  p.law.lambda = 2.0;
  vs::ServoLoop loop(f.arm, f.observe(), p);
  loop.run({"three joints",
            tasks::point_to_target("tip", f.goal()).only(tasks::DofSelection::only({0, 1, 2})), 0.1,
            400});
  const double q3 = f.arm.q()[3];
  for (const vs::TraceRow& row : loop.trace().rows()) {
    ASSERT_EQ(row.qdot.size(), 4u);
    EXPECT_EQ(row.qdot[3], 0.0);
  }
  EXPECT_EQ(q3, f.q0[3]);  // exploration moves it and brings it back exactly
}

TEST(ServoLoopBadInput, ATargetThatThrowsStopsTheRobotInTheSameCycle) {
  for (const bool nan : {false, true}) {
    ArmFixture f;
    const tasks::Target good = f.goal();
    const tasks::Target flaky = tasks::Target::moving(
        [good, nan](std::size_t c, double t) -> std::optional<tasks::TargetSample> {
          if (t > 1.0) {
            if (!nan) throw std::runtime_error("tracker crashed");
            return tasks::TargetSample{vpImagePoint(NAN, 0), std::nullopt};
          }
          tasks::TargetSample s;
          good.sample(c, t, s);
          return s;
        },
        "flaky", false);
    vs::ServoParams p;
    p.law.lambda = 0.5;
    vs::ServoLoop loop(f.arm, f.observe(), p);
    const vs::StageResult r = loop.run({"reach", tasks::point_to_target("tip", flaky), 1e-6, 400});
    // A throwing callable is named with its message; a NaN is an invalid target.
    EXPECT_EQ(r.status, nan ? ServoStatus::FeaturesLost : ServoStatus::CallableThrew);
    EXPECT_EQ(r.eval.status,
              nan ? tasks::EvalStatus::TargetInvalid : tasks::EvalStatus::CallableThrew);
    EXPECT_NE(r.reason.find("point_to_target(tip, flaky)"), std::string::npos) << r.reason;
    if (!nan) {
      EXPECT_NE(r.reason.find("tracker crashed"), std::string::npos) << r.reason;
    }
    EXPECT_EQ(f.arm.last_velocity.frobeniusNorm(), 0.0);
    EXPECT_EQ(loop.trace().rows().back().qdot.frobeniusNorm(), 0.0);
  }
}

TEST(ServoLoopBadInput, AnObservationWithoutCamerasStopsWithAReason) {
  ArmFixture f;
  vs::ServoLoop loop(
      f.arm,
      [](tasks::Views& views) {
        views = tasks::Views(0);  // a rig without cameras: image levels have no rows
        return true;
      },
      vs::ServoParams{});
  const vs::StageResult r = loop.run({"reach", tasks::point_to_point("tip", "x"), 0.1, 10});
  EXPECT_EQ(r.status, ServoStatus::NoFeatures);
  EXPECT_NE(r.reason.find("holds no camera"), std::string::npos) << r.reason;
  EXPECT_EQ(f.arm.last_velocity.frobeniusNorm(), 0.0);
}

TEST(Admittance, AWrenchDrivesTheDirectionVisionLeavesFree) {
  // Hybrid control: vision may use every twist component but v_x; a constant 2 N push
  // along the camera's x axis drives v_x through the admittance, at F / D = 2 / 40 =
  // 0.05 m/s once the virtual mass has caught up. Vision keeps the square in view by the
  // other components meanwhile (it cannot cancel a translation by rotating, only follow).
  CameraFixture f{vpHomogeneousMatrix(0, 0, 0, vpMath::rad(2), 0, 0)};
  vs::ServoParams p = f.params();
  p.mode = vs::CommandMode::Admittance;
  p.wrench = [](vpColVector& w) {
    w = vpColVector(6, 0.0);
    w[0] = 2.0;
    return true;
  };
  vs::ServoLoop loop(f.robot, f.observe(), p);
  const vs::Stage stage(
      "hold", vs::test::square_task(f.cdMo).only(tasks::DofSelection::only({1, 2, 3, 4, 5})), 1e-9,
      100);
  const vs::StageResult r = loop.run(stage);
  EXPECT_EQ(r.status, ServoStatus::IterationLimit) << r.reason;
  const vs::TraceRow& before = loop.trace().rows()[loop.trace().size() - 2];
  EXPECT_NEAR(before.qdot[0], 0.05, 1e-3);  // the admittance's steady twist, vision adds nothing
  double x = 0.0;
  for (const vs::TraceRow& row : loop.trace().rows())
    if (row.qdot.size() == 6) x += row.qdot[0] * p.dt;
  EXPECT_GT(x, 0.1);
  // Vision turns the camera about its y axis to follow the square the push moves away.
  EXPECT_GT(std::abs(before.qdot[4]), 1e-3);
}

TEST(Admittance, AStagesAppliedWrenchDrivesTheAdmittanceWithTheMeasuredOne) {
  // The stage pushes with 3 N along x while the sensor measures 1 N back (a contact's
  // friction): the admittance is driven by 3 - 1 = 2 N, at 2 / 40 = 0.05 m/s.
  CameraFixture f{vpHomogeneousMatrix(0, 0, 0, vpMath::rad(2), 0, 0)};
  vs::ServoParams p = f.params();
  p.mode = vs::CommandMode::Admittance;
  p.wrench = [](vpColVector& w) {
    w = vpColVector(6, 0.0);
    w[0] = -1.0;
    return true;
  };
  vs::ServoLoop loop(f.robot, f.observe(), p);
  vs::Stage stage("push",
                  vs::test::square_task(f.cdMo).only(tasks::DofSelection::only({1, 2, 3, 4, 5})),
                  1e-9, 100);
  stage.settings.applied_wrench = vpColVector({3.0, 0, 0, 0, 0, 0});
  EXPECT_EQ(loop.run(stage).status, ServoStatus::IterationLimit);
  const vs::TraceRow& before = loop.trace().rows()[loop.trace().size() - 2];
  EXPECT_NEAR(before.qdot[0], 0.05, 1e-3);
  // Without it, the same loop yields to the measured wrench: it backs off at -1 / 40.
  stage.settings.applied_wrench.reset();
  EXPECT_EQ(loop.run(stage).status, ServoStatus::IterationLimit);
  EXPECT_NEAR(loop.trace().rows()[loop.trace().size() - 2].qdot[0], -0.025, 1e-3);
}

TEST(Admittance, AStagesOwnAdmittanceReplacesTheLoopsForItsDuration) {
  // The same 2 N push: the loop's D = 40 gives 0.05 m/s, a stage's own D = 80 gives 0.025,
  // and the next stage without one is back to 0.05.
  CameraFixture f{vpHomogeneousMatrix(0, 0, 0, vpMath::rad(2), 0, 0)};
  vs::ServoParams p = f.params();
  p.mode = vs::CommandMode::Admittance;
  p.wrench = [](vpColVector& w) {
    w = vpColVector(6, 0.0);
    w[0] = 2.0;
    return true;
  };
  vs::ServoLoop loop(f.robot, f.observe(), p);
  vs::Stage own("own",
                vs::test::square_task(f.cdMo).only(tasks::DofSelection::only({1, 2, 3, 4, 5})),
                1e-9, 60);
  own.guards.push_back(
      {"60 steps", [](const vs::StepSummary& s) { return s.stage_iteration >= 60; }});
  vs::AdmittanceParams a;
  a.damping[0] = 80.0;
  a.mass[0] = 4.0;
  own.settings.admittance = a;
  vs::Stage loops = own;
  loops.name = "loop's";
  loops.settings.admittance.reset();
  const vs::SequenceResult r = loop.run(vs::Sequence({own, loops}));
  ASSERT_EQ(r.stages.size(), 2u);
  const auto& rows = loop.trace().rows();
  double end_own = 0.0, end_loops = 0.0;
  for (const vs::TraceRow& row : rows) (row.stage == 0 ? end_own : end_loops) = row.qdot[0];
  EXPECT_NEAR(end_own, 0.025, 1e-3);
  EXPECT_NEAR(end_loops, 0.05, 1e-3);
  // Refused outside the admittance mode, and when its step would be unstable.
  vs::ServoLoop twist(f.robot, f.observe(), f.params());
  EXPECT_EQ(twist.run(own).status, ServoStatus::RobotError);
  a.damping[0] = 1000.0;
  own.settings.admittance = a;
  const vs::StageResult bad = loop.run(own);
  EXPECT_EQ(bad.status, ServoStatus::RobotError);
  EXPECT_NE(bad.reason.find("unstable"), std::string::npos) << bad.reason;
}

TEST(Admittance, AnAppliedWrenchOutsideTheAdmittanceModeStopsAndABadOneIsNamed) {
  CameraFixture f;
  vs::ServoLoop loop(f.robot, f.observe(), f.params());
  vs::Stage stage("push", vs::test::square_task(f.cdMo), 0.3, 100);
  stage.settings.applied_wrench = vpColVector({0, 0, 4.0, 0, 0, 0});
  const vs::StageResult r = loop.run(stage);
  EXPECT_EQ(r.status, ServoStatus::RobotError);
  EXPECT_NE(r.reason.find("CommandMode::Admittance"), std::string::npos) << r.reason;
  stage.settings.applied_wrench = vpColVector(3, 0.0);
  EXPECT_THROW(stage.validate(), vistask::Error);
  stage.settings.applied_wrench = vpColVector({0, 0, NAN, 0, 0, 0});
  try {
    stage.validate();
    FAIL() << "no throw";
  } catch (const vistask::Error& e) {
    EXPECT_NE(std::string(e.what()).find("applied_wrench[2]"), std::string::npos) << e.what();
  }
}

TEST(Admittance, ANanWrenchStopsTheRobotInTheSameCycle) {
  CameraFixture f;
  vs::ServoParams p = f.params();
  p.mode = vs::CommandMode::Admittance;
  int reads = 0;
  p.wrench = [&reads](vpColVector& w) {
    w = vpColVector(6, 0.0);
    if (++reads > 5) w[2] = NAN;
    return true;
  };
  vs::ServoLoop loop(f.robot, f.observe(), p);
  const vs::StageResult r = loop.run({"align", vs::test::square_task(f.cdMo), 0.3, 100});
  EXPECT_EQ(r.status, ServoStatus::SensorError);
  EXPECT_NE(r.reason.find("wrench"), std::string::npos) << r.reason;
  EXPECT_EQ(r.iterations, 6u);
  EXPECT_EQ(loop.trace().rows().back().qdot.frobeniusNorm(), 0.0);
  vs::ServoParams no_sensor = f.params();
  no_sensor.mode = vs::CommandMode::Admittance;
  EXPECT_THROW(vs::ServoLoop(f.robot, f.observe(), no_sensor), vistask::Error);
}

TEST(StageLogic, GuardsEndAStageAndLetTheSequenceGoOn) {
  ArmFixture f;
  vs::ServoParams p;
  p.law.lambda = 2.0;
  vs::ServoLoop loop(f.arm, f.observe(), p);
  auto counter = std::make_shared<Counter>();
  loop.add_observer(counter);
  vs::Stage near("near", tasks::point_to_target("tip", f.goal()), 1e-9, 400);
  near.guards.push_back(
      {"within 5 px", [](const vs::StepSummary& s) { return s.evaluated && s.rms_px < 5.0; }});
  vs::Sequence seq;
  seq.then(near).then({"fine", tasks::point_to_target("tip", f.goal()), 0.1, 400});
  const vs::SequenceResult r = loop.run(seq);
  ASSERT_EQ(r.stages.size(), 2u);
  EXPECT_EQ(r.stages[0].exit, vs::StageExit::Guard);
  EXPECT_EQ(r.stages[0].exit_name, "within 5 px");
  EXPECT_EQ(r.stages[0].status, ServoStatus::Stopped);
  EXPECT_LT(r.stages[0].rms_px, 5.0);
  EXPECT_EQ(r.stages[1].exit, vs::StageExit::Converged);
  EXPECT_EQ(r.status, ServoStatus::Converged);
  EXPECT_EQ(counter->starts, 2);
  EXPECT_EQ(counter->ends, 2);
  EXPECT_EQ(counter->stage_names, (std::vector<std::string>{"near", "fine"}));
  EXPECT_EQ(static_cast<std::size_t>(counter->steps),
            r.stages[0].iterations + r.stages[1].iterations);
  // Trace rows carry the stage index.
  EXPECT_EQ(loop.trace().rows().front().stage, 0u);
  EXPECT_EQ(loop.trace().rows().back().stage, 1u);
}

TEST(StageLogic, EventsPostedBetweenStepsEndTheStagesThatListThem) {
  ArmFixture f;
  vs::ServoLoop loop(f.arm, f.observe(), vs::ServoParams{});
  // An observer plays the user: a "cancel" click after the 5th step.
  struct Clicker final : vs::Observer {
    vs::ServoLoop* loop{nullptr};
    void on_step(const vs::StepSummary& s) override {
      if (s.stage_iteration == 5) loop->post("cancel");
    }
  };
  auto clicker = std::make_shared<Clicker>();
  clicker->loop = &loop;
  loop.add_observer(clicker);
  vs::Stage stage("reach", tasks::point_to_target("tip", f.goal()), 1e-9, 400);
  stage.exit_events = {"cancel"};
  const vs::StageResult r = loop.run(stage);
  EXPECT_EQ(r.exit, vs::StageExit::Event);
  EXPECT_EQ(r.exit_name, "cancel");
  EXPECT_EQ(r.iterations, 5u);
  EXPECT_EQ(f.arm.last_velocity.frobeniusNorm(), 0.0);
  // An event the stage does not list is dropped, not kept for later.
  loop.post("unrelated");
  vs::Stage short_stage("short", tasks::point_to_target("tip", f.goal()), 1e-9, 3);
  EXPECT_EQ(loop.run(short_stage).exit, vs::StageExit::IterationLimit);
}

TEST(StageLogic, ATimeLimitCountsTheStagesLoopTime) {
  ArmFixture f;
  vs::ServoLoop loop(f.arm, f.observe(), vs::ServoParams{});
  vs::Stage stage("reach", tasks::point_to_target("tip", f.goal()), 1e-9, 1000);
  stage.max_time = 1.0;
  const vs::StageResult r = loop.run(stage);
  EXPECT_EQ(r.status, ServoStatus::TimeLimit);
  EXPECT_EQ(r.exit, vs::StageExit::TimeLimit);
  // 16 exploratory moves and the steps, 0.04 s each, until 1 s had passed.
  EXPECT_GE(loop.time(), 1.0);
  EXPECT_LT(loop.time(), 1.0 + 2 * 0.04);
}

TEST(StageLogic, AHoldStageKeepsItsTaskPastConvergenceUntilItsLimit) {
  ArmFixture f;
  vs::ServoLoop loop(f.arm, f.observe(), vs::ServoParams{});
  vs::Stage stage("hold", tasks::point_to_target("tip", f.goal()), 0.1, 1000);
  stage.hold = true;
  stage.max_time = 6.0;
  const vs::StageResult r = loop.run(stage);
  EXPECT_EQ(r.exit, vs::StageExit::TimeLimit) << r.reason;
  // Within tolerance long before the end, and still held there at the end.
  std::size_t within = 0;
  for (const vs::TraceRow& row : loop.trace().rows())
    if (row.rms_px < 0.1) ++within;
  EXPECT_GT(within, 50u);
  EXPECT_LT(r.rms_px, 0.1);
  // One without a way to end but its iteration budget is refused.
  stage.max_time.reset();
  EXPECT_THROW(stage.validate(), vistask::Error);
  stage.exit_events = {"done"};
  EXPECT_NO_THROW(stage.validate());
}

TEST(StageLogic, PerStageSettingsOverrideTheLoopsGainAndSource) {
  auto iterations = [](std::optional<double> gain) {
    ArmFixture f;
    vs::ServoParams p;
    p.law.lambda = 1.0;
    vs::ServoLoop loop(f.arm, f.observe(), p);
    vs::Stage stage("reach", tasks::point_to_target("tip", f.goal()), 0.1, 600);
    stage.settings.gain = gain;
    const vs::StageResult r = loop.run(stage);
    EXPECT_EQ(r.status, ServoStatus::Converged) << r.reason;
    return r.iterations;
  };
  EXPECT_LT(3 * iterations(4.0), iterations(std::nullopt));  // λ = 4 for this stage only
  // A stage asking for the calibrated model of a loop that has none stops with a reason.
  ArmFixture f;
  vs::ServoLoop loop(f.arm, f.observe(), vs::ServoParams{});
  vs::Stage stage("model", tasks::point_to_target("tip", f.goal()), 0.1, 10);
  stage.settings.source = vs::JacobianSource::Model;
  const vs::StageResult r = loop.run(stage);
  EXPECT_EQ(r.status, ServoStatus::RobotError);
  EXPECT_NE(r.reason.find("asks for the model"), std::string::npos) << r.reason;
}

namespace {

// A Cartesian row pair of zero error whose Jacobian against the camera's twist is [I₂ 0]:
// a velocity request (the fixtures' operator command), so exploration sees it never move.
class StillRows final : public tasks::Primitive {
 public:
  std::string name() const override { return "still_rows"; }
  tasks::Space space() const override { return tasks::Space::Cartesian; }
  tasks::Unit unit() const override { return tasks::Unit::Metre; }
  std::size_t rows() const override { return 2; }
  std::string component_name(std::size_t k) const override { return k == 0 ? "x" : "y"; }
  tasks::Decidability decidability() const override { return tasks::Decidability::Projective; }
  std::size_t constrained_dof(std::size_t) const override { return 2; }
  tasks::EvalResult evaluate(const tasks::EvalContext&, double* e) const override {
    e[0] = e[1] = 0.0;
    return {};
  }
  tasks::EvalResult twist_jacobian(const tasks::EvalContext&, double* J) const override {
    for (unsigned k = 0; k < 12; ++k) J[k] = 0.0;
    J[0] = J[6 + 1] = 1.0;
    return {};
  }
  std::string twist_frame() const override { return "c"; }
  bool same_as(const Primitive& other) const override {
    return dynamic_cast<const StillRows*>(&other) != nullptr;
  }
};

}  // namespace

TEST(ServoLoopEstimator, BroydenKeepsLearningBesideRowsTheModelFills) {
  // Two corners of the square (4 image rows, rank 4 of the camera's 6) over a lower level
  // of Cartesian rows the model fills ([I₂ 0]). Broyden estimates the image rows only: the
  // model's rows are zero in its estimate and its condition is that of the image rows.
  // Counting the model's rank there measured σ₁ / σ₆ = σ₁ / 0 and refused every update that
  // did not happen to improve it, so Ĵ stayed as the exploration left it.
  CameraFixture f{vpHomogeneousMatrix(0.03, -0.02, 0.04, 0, 0, vpMath::rad(4))};
  vs::ServoParams p = f.params();
  p.model.frames = vs::commanded_frame_jacobian("c");
  p.broyden.min_step = 1e-4;
  vs::ServoLoop loop(f.robot, f.observe(), p);
  const std::vector<vpPoint> corners = vs::test::square();
  tasks::Task image;
  for (int i : {0, 2})
    image = image && tasks::point_to_target(
                         "p" + std::to_string(i),
                         tasks::Target::fixed(vs::test::project(corners[std::size_t(i)], f.cdMo)));
  const tasks::Task task = image >> tasks::Task(std::make_shared<const StillRows>());
  const vs::Stage stage("reach", task, 0.2, 200);
  int updated = 0, refused = 0;
  struct Updates final : vs::Observer {
    const vs::ServoLoop* loop{nullptr};
    int *updated{nullptr}, *refused{nullptr};
    void on_step(const vs::StepSummary&) override {
      const vs::UpdateStatus u = loop->last_update();
      if (u == vs::UpdateStatus::Updated) ++*updated;
      if (u == vs::UpdateStatus::RejectedIllConditioned) ++*refused;
    }
  };
  auto counter = std::make_shared<Updates>();
  counter->loop = &loop;
  counter->updated = &updated;
  counter->refused = &refused;
  loop.add_observer(counter);
  const vs::StageResult r = loop.run(stage);
  EXPECT_EQ(r.status, ServoStatus::Converged) << r.reason;
  EXPECT_GT(updated, 5);
  EXPECT_EQ(refused, 0);
  // The model's rows of the estimate are zero; the image rows are not.
  const vpMatrix& J = loop.jacobian();
  ASSERT_EQ(J.getRows(), 6u);
  for (unsigned j = 0; j < J.getCols(); ++j) {
    EXPECT_EQ(J[4][j], 0.0);
    EXPECT_EQ(J[5][j], 0.0);
  }
  EXPECT_GT(J.getRow(0).frobeniusNorm(), 100.0);  // px per m or rad
}
