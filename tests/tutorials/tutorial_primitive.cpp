// The code of docs/tutorial_primitive.md: a user-written task primitive, checked by
// tasks::testing::check_primitive, stacked with library primitives and run by a calibrated
// image-based law on ViSP's free-flying camera. The tutorial quotes the parts between the
// "// [name]" markers; tests/tutorials/check_snippets.cmake keeps the two the same.
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <visp3/core/vpMath.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpPoint.h>
#include <visp3/robot/vpSimulatorCamera.h>

#include <vistask/tasks/primitives.hpp>
#include <vistask/tasks/task.hpp>
#include <vistask/tasks/testing.hpp>
#include <vistask/vs/interaction.hpp>
#include <vistask/vs/servo_loop.hpp>

using namespace vistask;

namespace {

// [primitive]
// Feature p on the circle of radius r [px] about feature c, in every camera:
// e = |p - c| - r, one row per camera.
class PointToCircle final : public tasks::Primitive {
 public:
  PointToCircle(std::string p, std::string c, double r_px)
      : p_(std::move(p)), c_(std::move(c)), r_px_(r_px) {}

  std::string name() const override {
    return "point_to_circle(" + p_ + ", " + c_ + ", " + std::to_string(r_px_) + ")";
  }
  std::size_t rows() const override { return 1; }
  std::vector<std::string> features() const override { return {p_, c_}; }
  // A distance in pixels is not preserved by an unknown projective map: satisfied in two
  // uncalibrated views, it need not hold in 3D.
  tasks::Decidability decidability() const override { return tasks::Decidability::Euclidean; }
  std::size_t constrained_dof(std::size_t camera_count) const override { return camera_count; }

  tasks::EvalResult evaluate(const tasks::EvalContext& ctx, double* e) const override {
    const vpImagePoint *p = ctx.view().find(p_), *c = ctx.view().find(c_);
    if (!p) return tasks::EvalResult::missing(p_);  // a status, never a garbage row
    if (!c) return tasks::EvalResult::missing(c_);
    e[0] = std::hypot(p->get_u() - c->get_u(), p->get_v() - c->get_v()) - r_px_;
    return {};
  }

  // d e / d(u, v) of each feature: the unit vector from c to p, for p; its opposite for c.
  tasks::EvalResult error_gradient(const tasks::EvalContext& ctx, const std::string& feature,
                                   double* d) const override {
    d[0] = d[1] = 0.0;
    if (feature != p_ && feature != c_) return {};
    const vpImagePoint *p = ctx.view().find(p_), *c = ctx.view().find(c_);
    if (!p) return tasks::EvalResult::missing(p_);
    if (!c) return tasks::EvalResult::missing(c_);
    const double du = p->get_u() - c->get_u(), dv = p->get_v() - c->get_v();
    const double n = std::hypot(du, dv);
    if (n < 1e-9) return tasks::EvalResult::degenerate(p_);  // no direction at the centre
    const double s = feature == p_ ? 1.0 : -1.0;
    d[0] = s * du / n;
    d[1] = s * dv / n;
    return {};
  }

  // Structural equality, so that a task rebuilt every cycle keeps its Jacobian estimate.
  bool same_as(const tasks::Primitive& other) const override {
    const auto* o = dynamic_cast<const PointToCircle*>(&other);
    return o && o->p_ == p_ && o->c_ == c_ && o->r_px_ == r_px_;
  }

 private:
  std::string p_, c_;
  double r_px_;
};

tasks::Task point_to_circle(const std::string& p, const std::string& c, double r_px) {
  return tasks::Task(std::make_shared<PointToCircle>(p, c, r_px));
}
// [primitive]

}  // namespace

// [check]
TEST(TutorialPrimitive, PassesTheChecker) {
  // Two cameras, p and c visible in both, not on top of each other.
  tasks::Views views(2);
  views[0].set("p", vpImagePoint(120.0, 200.0));  // (v, u) [px]
  views[0].set("c", vpImagePoint(100.0, 150.0));
  views[1].set("p", vpImagePoint(300.0, 410.0));
  views[1].set("c", vpImagePoint(260.0, 380.0));
  const PointToCircle circle("p", "c", 40.0), equal("p", "c", 40.0), other("p", "c", 41.0);
  tasks::testing::CheckOptions options;
  options.equal = &equal;
  options.different = &other;
  const tasks::testing::CheckReport report =
      tasks::testing::check_primitive(circle, views, vpColVector(), options);
  EXPECT_TRUE(report.ok) << report.message();
  std::printf("%s\n", report.message().c_str());
}
// [check]

// The checker catches the usual mistakes: here a gradient with the wrong sign for c.
TEST(TutorialPrimitive, TheCheckerCatchesAWrongGradient) {
  class WrongSign final : public tasks::Primitive {
   public:
    std::string name() const override { return "wrong_sign"; }
    std::size_t rows() const override { return 1; }
    std::vector<std::string> features() const override { return {"p", "c"}; }
    tasks::EvalResult evaluate(const tasks::EvalContext& ctx, double* e) const override {
      return circle_.evaluate(ctx, e);
    }
    tasks::EvalResult error_gradient(const tasks::EvalContext& ctx, const std::string& f,
                                     double* d) const override {
      const tasks::EvalResult r = circle_.error_gradient(ctx, "p", d);
      if (f != "p" && f != "c") d[0] = d[1] = 0.0;
      return r;  // for c as for p: the sign is wrong
    }

   private:
    PointToCircle circle_{"p", "c", 40.0};
  } wrong;
  tasks::Views views(1);
  views[0].set("p", vpImagePoint(120.0, 200.0));
  views[0].set("c", vpImagePoint(100.0, 150.0));
  const tasks::testing::CheckReport report =
      tasks::testing::check_primitive(wrong, views, vpColVector());
  EXPECT_FALSE(report.ok);
  EXPECT_NE(report.message().find("'c'"), std::string::npos) << report.message();
}

// [servo]
// ViSP's free-flying camera sees the four corners of a 20 cm square at about 1 m. The task:
// corner p0 at the image centre, and p1 on the circle of 150 px about p0 (which fixes the
// distance to the square); the stacked rows are the user's and the library's alike.
TEST(TutorialPrimitive, ServoesOnAFreeFlyingCamera) {
  const vpCameraParameters cam(800.0, 800.0, 320.0, 240.0);
  std::vector<vpPoint> corners = {vpPoint(-0.1, -0.1, 0), vpPoint(0.1, -0.1, 0),
                                  vpPoint(0.1, 0.1, 0), vpPoint(-0.1, 0.1, 0)};
  vpSimulatorCamera robot;
  robot.setSamplingTime(0.04);
  const vpHomogeneousMatrix wMo =
      robot.getPosition() *
      vpHomogeneousMatrix(0.05, -0.05, 1.0, vpMath::rad(5), vpMath::rad(-5), vpMath::rad(20));

  const tasks::Task task =
      tasks::point_to_target("p0", tasks::Target::fixed(vpImagePoint(240.0, 320.0))) &&
      point_to_circle("p1", "p0", 150.0);

  auto observe = [&](tasks::Views& views) {
    const vpHomogeneousMatrix cMo = robot.getPosition().inverse() * wMo;
    views = tasks::Views(1);
    for (std::size_t i = 0; i < corners.size(); ++i) {
      corners[i].track(cMo);
      vpImagePoint ip;
      vpMeterPixelConversion::convertPoint(cam, corners[i].get_x(), corners[i].get_y(), ip);
      views[0].set("p" + std::to_string(i), ip);
    }
    return true;
  };
  // Calibrated: the law chains error_gradient() with each feature's interaction matrix.
  auto depth = [&](std::size_t, const std::string& f) -> std::optional<double> {
    return corners[static_cast<std::size_t>(f[1] - '0')].get_Z();
  };
  vs::ServoParams params;
  params.dt = 0.04;
  params.mode = vs::CommandMode::CameraTwist;
  params.source = vs::JacobianSource::Model;
  params.model.features = vs::eye_in_hand_points({cam}, depth);
  vs::ServoLoop loop(robot, observe, params);
  const vs::StageResult r = loop.run({"circle", task, /*tolerance_px=*/0.1, 500});
  std::printf("%s after %zu iterations, rms(e) = %.3f px\n", vs::to_string(r.status).c_str(),
              r.iterations, r.rms_px);
  // [servo]
  ASSERT_EQ(r.status, vs::ServoStatus::Converged) << r.reason;
  // What the rows mean, from the last view: p0 at the centre, p1 150 px from it.
  tasks::Views views;
  observe(views);
  const vpImagePoint p0 = *views[0].find("p0"), p1 = *views[0].find("p1");
  EXPECT_NEAR(p0.get_u(), 320.0, 0.2);
  EXPECT_NEAR(p0.get_v(), 240.0, 0.2);
  EXPECT_NEAR(vpImagePoint::distance(p0, p1), 150.0, 0.2);
  EXPECT_EQ(task.decidability(), tasks::Decidability::Euclidean);
}
