#include <vistask/tasks/conic.hpp>

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMeterPixelConversion.h>

#include <vistask/core/error.hpp>
#include <vistask/tasks/testing.hpp>

#include "task_test_helpers.hpp"

using namespace vistask::tasks;
using namespace vistask::tasks::test;
// gtest has its own ::testing, which `using namespace` would make ambiguous.
namespace vt = vistask::tasks::testing;

namespace {

Views one_camera(const vpImagePoint& p) {
  return vistask::tasks::test::one_camera("rim", p);
}

// The point of the ellipse at parameter phi.
vpImagePoint on_ellipse(const vpImagePoint& c, double a, double b, double angle, double phi) {
  const double x = a * std::cos(phi), y = b * std::sin(phi);
  return uv(c.get_u() + std::cos(angle) * x - std::sin(angle) * y,
            c.get_v() + std::sin(angle) * x + std::cos(angle) * y);
}

vpMatrix matrix(std::initializer_list<std::initializer_list<double>> rows) {
  vpMatrix M(static_cast<unsigned>(rows.size()), static_cast<unsigned>(rows.begin()->size()));
  unsigned r = 0;
  for (const auto& row : rows) {
    unsigned c = 0;
    for (double x : row) M[r][c++] = x;
    ++r;
  }
  return M;
}

}  // namespace

TEST(ImageConic, EllipseParametersGiveTheConic) {
  const vpImagePoint c = uv(320, 240);
  const double a = 80, b = 35, angle = 0.6;
  const ImageConic e = ImageConic::ellipse(c, a, b, angle);
  EXPECT_DOUBLE_EQ(e.major_px(), 80.0);
  EXPECT_NEAR(e.minor_px(), 35.0, 1e-12);
  EXPECT_NEAR(e.algebraic(c), -1.0, 1e-15);
  const vpMatrix C = e.matrix();
  for (unsigned r = 0; r < 3; ++r)
    for (unsigned k = 0; k < 3; ++k) EXPECT_EQ(C[r][k], C[k][r]);
  for (double phi = 0; phi < 2 * M_PI; phi += 0.1) {
    const vpImagePoint p = on_ellipse(c, a, b, angle, phi);
    EXPECT_NEAR(e.algebraic(p), 0.0, 1e-12);
    // p̃ᵀ C p̃ with the 3x3 matrix agrees with the centred form.
    const double h[3] = {p.get_u(), p.get_v(), 1.0};
    double f = 0.0;
    for (unsigned r = 0; r < 3; ++r)
      for (unsigned k = 0; k < 3; ++k) f += h[r] * C[r][k] * h[k];
    EXPECT_NEAR(f, 0.0, 1e-9);
    EXPECT_NEAR(e.distance(p)->distance_px, 0.0, 1e-10);
  }
  EXPECT_EQ(e.describe(), "ellipse((320, 240), 80 x 35 px)");
}

TEST(ImageConic, MatrixAtAnyScaleAndSignIsTheSameEllipse) {
  const ImageConic e = ImageConic::ellipse(uv(100, 400), 20, 50, -1.2);
  const vpMatrix C = e.matrix();
  for (double k : {1.0, 3.7e-6, -2.5, -1e4}) {
    const ImageConic f = ImageConic::from_matrix(k * C);
    EXPECT_NEAR(f.centre().get_u(), 100.0, 1e-9);
    EXPECT_NEAR(f.centre().get_v(), 400.0, 1e-9);
    EXPECT_NEAR(f.major_px(), 50.0, 1e-9);
    EXPECT_NEAR(f.minor_px(), 20.0, 1e-9);
    for (const vpImagePoint& p : {uv(130, 380), uv(101, 399), uv(90, 460)})
      EXPECT_NEAR(f.distance(p)->distance_px, e.distance(p)->distance_px, 1e-9);
  }
}

TEST(ImageConic, SampsonDistanceOfACircle) {
  // For a circle of radius r, e = (d² - r²) / (2d) exactly, so e - (d - r) = -(d - r)² / (2d):
  // the pixel distance to first order, positive outside.
  const double r = 60.0;
  const ImageConic circle = ImageConic::ellipse(uv(200, 150), r, r, 0.0);
  for (double d : {1.0, 30.0, 57.5, 59.9, 60.0, 60.2, 64.0, 120.0, 500.0})
    for (double phi : {0.0, 1.0, 2.5, 4.0}) {
      const vpImagePoint p = uv(200 + d * std::cos(phi), 150 + d * std::sin(phi));
      const double e = circle.distance(p)->distance_px;
      EXPECT_NEAR(e, (d * d - r * r) / (2 * d), 1e-10 * d);
      EXPECT_NEAR(e - (d - r), -(d - r) * (d - r) / (2 * d), 1e-10 * d);
    }
  EXPECT_FALSE(circle.distance(uv(200, 150)).has_value());  // the centre
  EXPECT_FALSE(circle.distance(uv(NAN, 150)).has_value());
}

TEST(ImageConic, SampsonDistanceApproximatesTheDistanceNearAnEllipse) {
  // Against the true distance, from a dense sampling of the ellipse. Within 2 px of an
  // ellipse of semi-axes 90 and 45 px (its smallest radius of curvature b²/a = 22.5 px) the
  // Sampson distance is within 10% of it; for a circle of that radius the relative error
  // would be δ / (2 (r + δ)) <= 4.9%.
  const vpImagePoint c = uv(300, 200);
  const double a = 90, b = 45, angle = 0.4;
  const ImageConic e = ImageConic::ellipse(c, a, b, angle);
  std::vector<vpImagePoint> samples;
  for (int i = 0; i < 200000; ++i)
    samples.push_back(on_ellipse(c, a, b, angle, 2 * M_PI * i / 200000.0));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> phi(0, 2 * M_PI), offset(-2, 2);
  for (int k = 0; k < 100; ++k) {
    const vpImagePoint q = on_ellipse(c, a, b, angle, phi(rng));
    // Along the outward normal (the gradient of f) by `offset` pixels.
    const auto g = e.distance(q);
    const double s = offset(rng);
    const vpImagePoint p = uv(q.get_u() + s * g->gradient_u, q.get_v() + s * g->gradient_v);
    double best = 1e300;
    for (const auto& x : samples) best = std::min(best, vpImagePoint::distance(p, x));
    const double sampson = e.distance(p)->distance_px;
    EXPECT_GT(sampson * s, 0.0);  // outside is positive
    EXPECT_NEAR(std::abs(sampson), best, 0.1 * best + 1e-3);
  }
}

TEST(ImageConic, RefusesConicsThatAreNotRealNonDegenerateEllipses) {
  expect_error(
      [] {
        ImageConic::from_matrix(matrix({{1, 0, 0}, {0, -1, 0}, {0, 0, -1}}));
      },
      "hyperbola, a parabola");
  // v = u²: a parabola; u² = 1: a pair of parallel lines.
  expect_error(
      [] {
        ImageConic::from_matrix(matrix({{1, 0, 0}, {0, 0, -0.5}, {0, -0.5, 0}}));
      },
      "not an ellipse");
  expect_error(
      [] {
        ImageConic::from_matrix(matrix({{1, 0, 0}, {0, 0, 0}, {0, 0, -1}}));
      },
      "not an ellipse");
  // u² + v² + 1 = 0 has no real point; u² + v² = 0 is a single point.
  expect_error(
      [] {
        ImageConic::from_matrix(matrix({{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}));
      },
      "no real point");
  expect_error(
      [] {
        ImageConic::from_matrix(matrix({{1, 0, 0}, {0, 1, 0}, {0, 0, 0}}));
      },
      "no real point");
  expect_error(
      [] {
        ImageConic::from_matrix(matrix({{1, 0, 0}, {0, 1, 0}, {0, 0, -1e-12}}));
      },
      "degenerate (a point)");
  expect_error(
      [] {
        ImageConic::from_matrix(matrix({{1, 0, 0}, {0, 1e-14, 0}, {0, 0, -1}}));
      },
      "degenerate (a line pair)");
  expect_error(
      [] {
        ImageConic::from_matrix(matrix({{1, 0.5, 0}, {0, 1, 0}, {0, 0, -1}}));
      },
      "not symmetric: entry (0, 1) = 0.5 but (1, 0) = 0");
  expect_error(
      [] {
        ImageConic::from_matrix(matrix({{1, 0, 0}, {0, 1, 0}}));
      },
      "must be 3x3, got 2x3");
  expect_error(
      [] {
        ImageConic::from_matrix(matrix({{1, 0, 0}, {0, NAN, 0}, {0, 0, -1}}));
      },
      "entry (1, 1) = nan");
  expect_error([] { ImageConic::from_matrix(vpMatrix(3, 3, 0.0)); }, "C is zero");
  expect_error([] { ImageConic::ellipse(uv(0, 0), -3, 5, 0); }, "semi-axis a = -3 px");
  expect_error([] { ImageConic::ellipse(uv(0, 0), 3, 1e-4, 0); }, "semi-axis b = 0.0001 px");
  expect_error([] { ImageConic::ellipse(uv(0, 0), 1e4, 1e-3 * 1.01, 0); }, "a line pair");
  expect_error([] { ImageConic::ellipse(uv(NAN, 0), 3, 5, 0); }, "centre (u=nan");
  expect_error([] { ImageConic::ellipse(uv(0, 0), 3, 5, INFINITY); }, "angle inf rad");
}

TEST(PointOnConic, GradientMatchesFiniteDifferences) {
  const std::vector<std::optional<ImageConic>> conics = {
      ImageConic::ellipse(uv(320, 240), 80, 35, 0.6),
      ImageConic::ellipse(uv(280, 250), 60, 60, 0.0)};
  const PointOnConic term("rim", conics);
  const PointOnConic equal("rim", conics);
  const PointOnConic different("rim", ImageConic::ellipse(uv(320, 240), 80, 35, 0.6));
  vt::CheckOptions options;
  options.equal = &equal;
  options.different = &different;
  const std::pair<vpImagePoint, vpImagePoint> cases[] = {
      {uv(400.5, 290.25), uv(341.0, 250.5)},  // near the ellipses
      {uv(330.0, 250.0), uv(250.0, 240.0)},   // well inside
      {uv(600.0, 10.0), uv(20.0, 470.0)},     // far outside
  };
  for (const auto& [a, b] : cases) {
    Views views(2);
    views[0].set("rim", a);
    views[1].set("rim", b);
    const vt::CheckReport r = vt::check_primitive(term, views, kNoJoints, options);
    EXPECT_TRUE(r.ok) << r.message();
    EXPECT_LT(r.worst_relative_error, 1e-7) << r.worst;
  }
}

TEST(PointOnConic, EvaluatesAndReportsStatuses) {
  const ImageConic circle = ImageConic::ellipse(uv(100, 100), 50, 50, 0.0);
  const PointOnConic term("rim", circle);
  EXPECT_EQ(term.rows(), 1u);
  EXPECT_EQ(term.constrained_dof(2), 2u);
  EXPECT_EQ(term.decidability(), Decidability::Projective);
  EXPECT_EQ(term.name(), "point_on_conic(rim, ellipse((100, 100), 50 x 50 px))");
  double e = 0.0, d[2];
  ASSERT_TRUE(term.evaluate(ctx(one_camera(uv(160, 100))), &e).ok());
  EXPECT_NEAR(e, (60.0 * 60.0 - 2500.0) / 120.0, 1e-12);
  EXPECT_EQ(term.evaluate(ctx(one_camera(uv(100, 100))), &e).status, EvalStatus::Degenerate);
  EXPECT_EQ(term.error_gradient(ctx(one_camera(uv(100, 100))), "rim", d).status,
            EvalStatus::Degenerate);
  Views empty(1);
  const EvalResult m = term.evaluate(ctx(empty), &e);
  EXPECT_EQ(m.status, EvalStatus::FeatureMissing);
  EXPECT_EQ(m.feature, "rim");

  const PointOnConic partial("rim", std::vector<std::optional<ImageConic>>{std::nullopt, circle});
  EXPECT_EQ(partial.name(), "point_on_conic(rim, [-, ellipse((100, 100), 50 x 50 px)])");
  Views three(3);
  for (std::size_t c = 0; c < 3; ++c) three[c].set("rim", uv(140, 90));
  const EvalResult none = partial.evaluate(ctx(three, 0), &e);
  EXPECT_EQ(none.status, EvalStatus::TargetMissing);
  EXPECT_EQ(none.feature, "ellipse of rim");
  EXPECT_TRUE(partial.evaluate(ctx(three, 1), &e).ok());
  EXPECT_EQ(partial.evaluate(ctx(three, 2), &e).status, EvalStatus::TargetMissing);

  expect_error([&] { PointOnConic("", circle); }, "feature name is empty");
  expect_error([] { PointOnConic("rim", std::vector<std::optional<ImageConic>>{}); },
               "list of per-camera ellipses is empty");
  expect_error([] { PointOnConic("rim", std::vector<std::optional<ImageConic>>{std::nullopt}); },
               "none of the 1 cameras");
}

TEST(PointOnConic, TaskOnTheImageOfA3DCircle) {
  // A circle of radius 0.1 m on the plane z = 0 of the world, seen by a tilted camera: its
  // image is the conic C = H⁻ᵀ Q H⁻¹, with H = K [r1 r2 t] the plane's homography and Q the
  // circle in plane coordinates. Points of the 3D circle have a zero error in the image,
  // and a point off it has the sign of its side.
  const vpCameraParameters cam(800, 780, 330, 250);
  const vpHomogeneousMatrix cMw(0.05, -0.03, 0.9, 0.35, -0.25, 0.2);
  vpMatrix K(3, 3, 0.0);
  K[0][0] = cam.get_px();
  K[1][1] = cam.get_py();
  K[0][2] = cam.get_u0();
  K[1][2] = cam.get_v0();
  K[2][2] = 1.0;
  vpMatrix Rt(3, 3);
  for (unsigned r = 0; r < 3; ++r) {
    Rt[r][0] = cMw[r][0];
    Rt[r][1] = cMw[r][1];
    Rt[r][2] = cMw[r][3];
  }
  const vpMatrix H = K * Rt;
  const double R = 0.1, x0 = 0.02, y0 = -0.01;
  const vpMatrix Q = matrix({{1, 0, -x0}, {0, 1, -y0}, {-x0, -y0, x0 * x0 + y0 * y0 - R * R}});
  const vpMatrix Hi = H.inverseByLU();
  const ImageConic image = ImageConic::from_matrix(Hi.t() * Q * Hi);
  const Task task = point_on_conic("rim", image);
  auto project = [&](double x, double y) {
    const vpColVector X_c = cMw * vpColVector({x, y, 0.0, 1.0});
    vpImagePoint p;
    vpMeterPixelConversion::convertPoint(cam, X_c[0] / X_c[2], X_c[1] / X_c[2], p);
    return p;
  };
  for (double phi = 0.0; phi < 2 * M_PI; phi += 0.3) {
    Views views(1);
    views[0].set("rim", project(x0 + R * std::cos(phi), y0 + R * std::sin(phi)));
    vpColVector e;
    ASSERT_TRUE(task.evaluate(views, e).ok());
    EXPECT_NEAR(e[0], 0.0, 1e-8);
    views[0].set("rim", project(x0 + 1.1 * R * std::cos(phi), y0 + 1.1 * R * std::sin(phi)));
    ASSERT_TRUE(task.evaluate(views, e).ok());
    EXPECT_GT(e[0], 0.5);
    views[0].set("rim", project(x0 + 0.9 * R * std::cos(phi), y0 + 0.9 * R * std::sin(phi)));
    ASSERT_TRUE(task.evaluate(views, e).ok());
    EXPECT_LT(e[0], -0.5);
  }
  EXPECT_TRUE(task == point_on_conic("rim", image));
  EXPECT_FALSE(task == point_on_conic("rim", ImageConic::ellipse(uv(1, 2), 3, 4, 0)));
}
