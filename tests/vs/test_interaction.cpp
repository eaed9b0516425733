// The calibrated task Jacobian against finite differences of the task error under small
// camera motions: a point-to-point and a point-to-line over points seen by a moving camera.

#include <vistask/vs/interaction.hpp>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpPoint.h>

using namespace vistask;

namespace {

const vpCameraParameters cam(700.0, 650.0, 320.0, 240.0);

struct Scene {
  std::vector<vpPoint> points{vpPoint(-0.1, -0.05, 0.0), vpPoint(0.12, -0.08, 0.05),
                              vpPoint(0.05, 0.1, -0.03)};
  tasks::Views views(const vpHomogeneousMatrix& cMo) {
    tasks::Views v(1);
    for (std::size_t i = 0; i < points.size(); ++i) {
      points[i].track(cMo);
      vpImagePoint ip;
      vpMeterPixelConversion::convertPoint(cam, points[i].get_x(), points[i].get_y(), ip);
      v[0].set("m" + std::to_string(i), ip);
    }
    v[0].set("goal", vpImagePoint(200.0, 300.0));
    return v;
  }
};

}  // namespace

TEST(TaskJacobian, MatchesFiniteDifferencesOfCameraMotion) {
  const tasks::Task task =
      tasks::point_to_point("m0", "goal") && tasks::point_to_line("m1", "m0", "m2").weighted(2.0);
  const vpHomogeneousMatrix cMo(0.02, -0.03, 0.8, vpMath::rad(8), vpMath::rad(-5), vpMath::rad(20));
  Scene scene;
  const tasks::Views views = scene.views(cMo);
  auto depth = [&](std::size_t, const std::string& f) -> std::optional<double> {
    if (f == "goal") return std::nullopt;
    vpPoint p = scene.points[static_cast<std::size_t>(f[1] - '0')];
    p.track(cMo);
    return p.get_Z();
  };
  vpMatrix L;
  ASSERT_TRUE(vs::task_jacobian(task, views, vs::eye_in_hand_points({cam}, depth), 6, L).ok());
  ASSERT_EQ(L.getRows(), 3u);
  ASSERT_EQ(L.getCols(), 6u);
  // The camera moves by the twist v for a time h: c'Mc = exp(v h)^-1.
  const double h = 1e-6;
  for (unsigned j = 0; j < 6; ++j) {
    vpColVector v(6, 0.0);
    v[j] = 1.0;
    vpColVector ep, em;
    const vpHomogeneousMatrix plus = vpExponentialMap::direct(v, h).inverse() * cMo;
    const vpHomogeneousMatrix minus = vpExponentialMap::direct(v, -h).inverse() * cMo;
    ASSERT_TRUE(task.evaluate(scene.views(plus), ep).ok());
    ASSERT_TRUE(task.evaluate(scene.views(minus), em).ok());
    for (unsigned i = 0; i < 3; ++i) {
      const double fd = (ep[i] - em[i]) / (2 * h);
      EXPECT_NEAR(L[i][j], fd, 1e-4 * (1.0 + std::abs(fd))) << "row " << i << " twist " << j;
    }
  }
}

TEST(TaskJacobian, MissingFeatureIsReported) {
  Scene scene;
  tasks::Views views = scene.views(vpHomogeneousMatrix(0, 0, 1, 0, 0, 0));
  views[0].erase("m1");
  vpMatrix L;
  const auto motion = vs::eye_in_hand_points(
      {cam}, [](std::size_t, const std::string&) { return std::optional<double>(1.0); });
  const auto r = vs::task_jacobian(tasks::point_to_point("m1", "goal"), views, motion, 6, L);
  EXPECT_EQ(r.status, tasks::EvalStatus::FeatureMissing);
  EXPECT_EQ(r.feature, "m1");
}

TEST(TaskJacobian, EyeToHandMatchesFiniteDifferencesOfEndEffectorMotion) {
  // A marker on the end-effector seen by a fixed camera; the end-effector moves by the
  // twist v_e (expressed in e): wMe' = wMe exp(v_e h).
  const vpHomogeneousMatrix wMc(0.1, -0.2, -0.9, vpMath::rad(5), vpMath::rad(-3), vpMath::rad(10));
  vpHomogeneousMatrix wMe(0.05, 0.02, 0.1, vpMath::rad(20), vpMath::rad(10), vpMath::rad(-30));
  const vpColVector p_e({0.03, -0.02, 0.12});
  auto view_at = [&](const vpHomogeneousMatrix& M) {
    vpPoint p(p_e[0], p_e[1], p_e[2]);
    p.track(wMc.inverse() * M);
    vpImagePoint ip;
    vpMeterPixelConversion::convertPoint(cam, p.get_x(), p.get_y(), ip);
    tasks::Views v(1);
    v[0].set("m", ip);
    v[0].set("goal", vpImagePoint(240, 320));
    return v;
  };
  auto depth = [&](std::size_t, const std::string& f) -> std::optional<double> {
    if (f != "m") return std::nullopt;
    vpPoint p(p_e[0], p_e[1], p_e[2]);
    p.track(wMc.inverse() * wMe);
    return p.get_Z();
  };
  const tasks::Task task = tasks::point_to_point("m", "goal");
  vpMatrix L;
  const auto motion = vs::eye_to_hand_points(
      {cam}, {wMc}, [&] { return wMe; }, depth);
  ASSERT_TRUE(vs::task_jacobian(task, view_at(wMe), motion, 6, L).ok());
  const double h = 1e-6;
  for (unsigned j = 0; j < 6; ++j) {
    vpColVector v(6, 0.0);
    v[j] = 1.0;
    vpColVector ep, em;
    ASSERT_TRUE(task.evaluate(view_at(wMe * vpExponentialMap::direct(v, h)), ep).ok());
    ASSERT_TRUE(task.evaluate(view_at(wMe * vpExponentialMap::direct(v, -h)), em).ok());
    for (unsigned i = 0; i < 2; ++i) {
      const double fd = (ep[i] - em[i]) / (2 * h);
      EXPECT_NEAR(L[i][j], fd, 1e-4 * (1.0 + std::abs(fd))) << "row " << i << " twist " << j;
    }
  }
}
