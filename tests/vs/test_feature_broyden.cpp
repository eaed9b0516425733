// FeatureBroyden: the features' image motion, measured by exploration against ViSP's
// interaction matrices, chained by the loop with the rows' analytic gradients, updated by
// Broyden's rule towards the true motion; and its bad input.

#include <vistask/vs/feature_broyden.hpp>

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <vistask/core/error.hpp>
#include <vistask/tasks/polyline.hpp>

#include "camera_scene.hpp"

using namespace vistask;

namespace {

const std::vector<std::string> kCorners{"p0", "p1", "p2", "p3"};

// ViSP's free camera off the view of the square from 0.75 m, also turned 4° about its axis.
struct Scene : vs::test::CameraFixture {
  Scene()
      : vs::test::CameraFixture(
            vpHomogeneousMatrix(0.03, -0.02, 0.04, 0.0, 0.0, vpMath::rad(4.0))) {}
  // The features' motion from ViSP's interaction matrix of a point at the current pose.
  vs::FeatureMotion analytic() {
    return vs::eye_in_hand_points({vs::test::kCam}, [this](std::size_t, const std::string& f) {
      const vpHomogeneousMatrix cMo = robot.getPosition().inverse();
      vpPoint P = vs::test::square()[std::size_t(f[1] - '0')];
      P.track(cMo);
      return std::optional<double>(P.get_Z());
    });
  }
  // Each corner's analytic rows, stacked in FeatureBroyden's order (1 camera).
  vpMatrix analytic_rows() {
    tasks::Views views;
    vs::test::observe_square(robot, views);
    const vs::FeatureMotion m = analytic();
    vpMatrix out(8, 6), J;
    for (unsigned i = 0; i < 4; ++i) {
      EXPECT_TRUE(m(0, kCorners[i], *views[0].find(kCorners[i]), J));
      for (unsigned k = 0; k < 2; ++k)
        for (unsigned j = 0; j < 6; ++j) out[2 * i + k][j] = J[k][j];
    }
    return out;
  }
};

double relative(const vpMatrix& A, const vpMatrix& B) {
  return (A - B).frobeniusNorm() / B.frobeniusNorm();
}

}  // namespace

TEST(FeatureBroyden, ExplorationMeasuresEachFeaturesImageMotionAsViSPsInteractionMatrix) {
  Scene s;
  vs::ServoLoop loop(s.robot, s.observe(), s.params());
  const auto fb = vs::FeatureBroyden::make(kCorners, 1);
  EXPECT_FALSE(fb->initialised());
  ASSERT_EQ(fb->initialise(loop), vs::ExplorationStatus::Ok);
  ASSERT_TRUE(fb->initialised());
  const vpMatrix truth = s.analytic_rows();
  const double err = relative(fb->jacobian(), truth);
  std::printf("explored feature motion vs ViSP's L_x: %.4f %% (Frobenius)\n", 100.0 * err);
  EXPECT_LT(err, 0.01);  // central differences of 5 mm and 5 mrad on a 0.75 m scene
  // Per feature, in the loop's FeatureMotion form.
  vpMatrix J;
  ASSERT_TRUE(fb->motion()(0, "p2", vpImagePoint(), J));
  EXPECT_EQ(J.getRows(), 2u);
  EXPECT_EQ(J.getCols(), 6u);
  for (unsigned k = 0; k < 2; ++k)
    for (unsigned j = 0; j < 6; ++j) EXPECT_EQ(J[k][j], fb->jacobian()[4 + k][j]);
  // Four points fix the camera's 6 degrees of freedom, two leave the spin about their line.
  EXPECT_EQ(fb->rank(6), 6u);
  EXPECT_EQ(vs::FeatureBroyden::make({"p0", "p2"}, 2)->rank(6), 5u);
  EXPECT_EQ(vs::FeatureBroyden::make({"p0"}, 1)->rank(6), 2u);
}

TEST(FeatureBroyden, UpdatesBringAWrongStartTowardsTheTrueMotion) {
  // Start from half the true motion and servo on the square with it (source Model, the
  // estimate as the model's FeatureMotion): each secant corrects the estimate along the
  // motion it saw (a rank-one update learns no other direction), so along the servo's
  // path from start to goal the estimate predicts the pixels' motion better than it did.
  Scene s;
  vs::ServoParams p = s.params();
  p.broyden.min_step = 0.002;
  const auto fb = vs::FeatureBroyden::make(kCorners, 1, p.broyden);
  const vpMatrix truth_start = s.analytic_rows();
  fb->reset(0.5 * truth_start);
  p.model.features = fb->motion();
  vs::ServoLoop loop(s.robot, s.observe(), p);
  struct Record final : vs::Observer {
    std::shared_ptr<vs::FeatureBroyden> fb;
    int updated{0};
    vpColVector q0, q1;
    void on_step(const vs::StepSummary& st) override {
      if (fb->last_update() == vs::UpdateStatus::Updated) ++updated;
      if (st.q == nullptr) return;
      if (q0.size() == 0) q0 = *st.q;
      q1 = *st.q;
    }
  };
  auto rec = std::make_shared<Record>();
  rec->fb = fb;
  loop.add_observer(fb);  // updates the estimate, then the recorder reads it
  loop.add_observer(rec);
  vs::Stage stage("square", vs::test::square_task(s.cdMo), 0.5, 300);
  stage.settings.source = vs::JacobianSource::Model;
  const vs::StageResult r = loop.run(stage);
  EXPECT_EQ(r.status, vs::ServoStatus::Converged) << r.reason;
  ASSERT_EQ(rec->q1.size(), 6u);
  vpColVector d = rec->q1 - rec->q0;
  d /= d.frobeniusNorm();
  const vpColVector truth = s.analytic_rows() * d;
  const double before = (0.5 * truth_start * d - truth).frobeniusNorm() / truth.frobeniusNorm();
  const double after = (fb->jacobian() * d - truth).frobeniusNorm() / truth.frobeniusNorm();
  std::printf(
      "feature motion along the servo's path: %.0f %% off at the start, %.0f %% after "
      "%d updates\n",
      100.0 * before, 100.0 * after, rec->updated);
  EXPECT_GT(rec->updated, 3);
  EXPECT_LT(after, 0.5 * before);
}

TEST(FeatureBroyden, TheLoopChainsItWithARowsAnalyticGradient) {
  // A point sliding on a polyline: the row's Jacobian is the polyline's gradient at the
  // point times the point's motion, exactly what task_jacobian makes of the estimate.
  Scene s;
  vs::ServoLoop loop(s.robot, s.observe(), s.params());
  const auto fb = vs::FeatureBroyden::make(kCorners, 1);
  ASSERT_EQ(fb->initialise(loop), vs::ExplorationStatus::Ok);
  tasks::Views views;
  vs::test::observe_square(s.robot, views);
  const vpImagePoint p0 = *views[0].find("p0");
  const tasks::ImagePolyline bend({vpImagePoint(p0.get_i() - 40, p0.get_j() - 30),
                                   vpImagePoint(p0.get_i() + 5, p0.get_j() + 10),
                                   vpImagePoint(p0.get_i() + 60, p0.get_j() - 20)});
  const tasks::Task task(std::make_shared<const tasks::PointToPolyline>(
      "p0", std::vector<std::optional<tasks::ImagePolyline>>{bend}));
  vs::ModelJacobian model;
  model.features = fb->motion();
  vpMatrix L;
  ASSERT_TRUE(vs::task_jacobian(task, views, 0.0, vpColVector(6, 0.0), model, 6, L).ok());
  double g[2];
  ASSERT_TRUE(
      task.level(0)[0].primitive->error_gradient({views, 0, 0.0, vpColVector()}, "p0", g).ok());
  vpMatrix J;
  ASSERT_TRUE(fb->feature_motion(0, "p0", J));
  ASSERT_EQ(L.getRows(), 1u);
  for (unsigned j = 0; j < 6; ++j) EXPECT_NEAR(L[0][j], g[0] * J[0][j] + g[1] * J[1][j], 1e-9);
}

TEST(FeatureBroyden, BadInputIsNamedAndALostFeatureRestartsTheSecant) {
  EXPECT_THROW(vs::FeatureBroyden::make({}, 1), Error);
  EXPECT_THROW(vs::FeatureBroyden::make({"a"}, 0), Error);
  try {
    vs::FeatureBroyden::make({"a", ""}, 1);
    ADD_FAILURE() << "an empty name was taken";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("feature 1"), std::string::npos) << e.what();
  }
  try {
    vs::FeatureBroyden::make({"tip", "axis", "tip"}, 2);
    ADD_FAILURE() << "a repeated name was taken";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'tip'"), std::string::npos) << e.what();
  }
  vs::BroydenParams bad;
  bad.alpha = 0.0;
  EXPECT_THROW(vs::FeatureBroyden::make({"a"}, 1, bad), Error);

  vs::BroydenParams quiet;
  quiet.residual_deadzone = 0.5;  // px
  const auto fb = vs::FeatureBroyden::make({"p0"}, 1, quiet);
  vpMatrix J;
  EXPECT_FALSE(fb->feature_motion(0, "p0", J));  // not initialised
  EXPECT_THROW(fb->reset(vpMatrix(3, 6)), Error);
  vpMatrix nan(2, 6);
  nan[0][0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(fb->reset(nan), Error);
  vpMatrix start(2, 6);
  start[0][0] = start[1][1] = 1000.0;
  fb->reset(start);
  EXPECT_TRUE(fb->feature_motion(0, "p0", J));
  EXPECT_FALSE(fb->feature_motion(1, "p0", J));  // no camera 1
  EXPECT_FALSE(fb->feature_motion(0, "p9", J));  // not estimated

  // Steps: p0 seen, then lost, then seen again. The step after the loss has no secant.
  vpColVector q(6, 0.0);
  tasks::Views views(1);
  vs::StepSummary s;
  s.q = &q;
  s.views = &views;
  views[0].set("p0", vpImagePoint(100.0, 100.0));
  fb->on_step(s);
  EXPECT_EQ(fb->last_update(), vs::UpdateStatus::SkippedInvalidInput);  // the first point
  q[0] = 0.05;
  views[0].set("p0", vpImagePoint(100.0, 150.0));
  fb->on_step(s);
  EXPECT_EQ(fb->last_update(), vs::UpdateStatus::SkippedWithinNoise);  // 1000 px/m x 0.05 m
  views[0].erase("p0");
  q[0] = 0.1;
  fb->on_step(s);
  EXPECT_EQ(fb->last_update(), vs::UpdateStatus::SkippedInvalidInput);
  views[0].set("p0", vpImagePoint(100.0, 300.0));
  q[0] = 0.15;
  fb->on_step(s);
  EXPECT_EQ(fb->last_update(), vs::UpdateStatus::SkippedInvalidInput);  // a new secant
  q[0] = 0.2;
  views[0].set("p0", vpImagePoint(100.0, 500.0));  // 4000 px/m: the estimate moves
  fb->on_step(s);
  EXPECT_EQ(fb->last_update(), vs::UpdateStatus::Updated);
  EXPECT_GT(fb->jacobian()[0][0], 1000.0);
}
