#include <vistask/tasks/polyline.hpp>

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMeterPixelConversion.h>

#include <vistask/core/error.hpp>
#include <vistask/tasks/image_line.hpp>
#include <vistask/tasks/testing.hpp>

#include "task_test_helpers.hpp"

using namespace vistask::tasks;
using namespace vistask::tasks::test;
// gtest has its own ::testing, which `using namespace` would make ambiguous.
namespace vt = vistask::tasks::testing;

namespace {

Views one_camera(const vpImagePoint& p) {
  return vistask::tasks::test::one_camera("tip", p);
}

// Heading +u, then +v: a right turn on the screen (v points down), whose outer side is the
// left of the path.
ImagePolyline ell() {
  return ImagePolyline({uv(0, 0), uv(100, 0), uv(100, 50)});
}

// A sharp turn (about 150 degrees) and a gentle one.
ImagePolyline zigzag() {
  return ImagePolyline({uv(0, 0), uv(200, 0), uv(40, 90), uv(160, 150)});
}

}  // namespace

TEST(ImagePolyline, ConstructionRejectsShortOrRepeatedOrNonFinitePaths) {
  expect_error([] { ImagePolyline({uv(1, 2)}); }, "at least 2 points, got 1");
  expect_error([] { ImagePolyline({}); }, "got 0");
  expect_error(
      [] {
        ImagePolyline({uv(0, 0), uv(5, 5), uv(5, 5), uv(9, 0)});
      },
      "points 1 and 2 coincide at (u=5, v=5)");
  expect_error([] { ImagePolyline({uv(0, 0), uv(NAN, 5)}); }, "point 1 (u=nan");
  // A closed path repeats its first point at the end, which is allowed.
  EXPECT_NO_THROW(ImagePolyline({uv(0, 0), uv(10, 0), uv(10, 10), uv(0, 0)}));
}

TEST(ImagePolyline, LengthAndPointAtArcLength) {
  const ImagePolyline path = ell();
  EXPECT_EQ(path.segment_count(), 2u);
  EXPECT_DOUBLE_EQ(path.length_px(), 150.0);
  const vpImagePoint a = path.point_at(40.0), b = path.point_at(130.0);
  EXPECT_DOUBLE_EQ(a.get_u(), 40.0);
  EXPECT_DOUBLE_EQ(a.get_v(), 0.0);
  EXPECT_DOUBLE_EQ(b.get_u(), 100.0);
  EXPECT_DOUBLE_EQ(b.get_v(), 30.0);
  EXPECT_EQ(path.point_at(-5.0), uv(0, 0));
  EXPECT_EQ(path.point_at(1e9), uv(100, 50));
  // point_at and project are inverse along the path.
  const ImagePolyline z = zigzag();
  for (double s = 0.0; s <= z.length_px(); s += z.length_px() / 37.0) {
    const PolylineProjection proj = z.project(z.point_at(s));
    EXPECT_NEAR(proj.arc_length_px, s, 1e-9);
    EXPECT_NEAR(proj.distance_px, 0.0, 1e-9);
    EXPECT_NEAR(proj.progress, s / z.length_px(), 1e-12);
  }
}

TEST(ImagePolyline, PointsOnThePathHaveZeroDistanceAndTheirProgress) {
  const ImagePolyline path = ell();
  PolylineProjection p = path.project(uv(40, 0));
  EXPECT_DOUBLE_EQ(p.distance_px, 0.0);
  EXPECT_EQ(p.segment, 0u);
  EXPECT_DOUBLE_EQ(p.segment_fraction, 0.4);
  EXPECT_DOUBLE_EQ(p.arc_length_px, 40.0);
  EXPECT_DOUBLE_EQ(p.progress, 40.0 / 150.0);
  EXPECT_FALSE(p.at_vertex);
  p = path.project(uv(100, 30));
  EXPECT_DOUBLE_EQ(p.distance_px, 0.0);
  EXPECT_EQ(p.segment, 1u);
  EXPECT_DOUBLE_EQ(p.arc_length_px, 130.0);
  EXPECT_DOUBLE_EQ(p.tangent_u, 0.0);
  EXPECT_DOUBLE_EQ(p.tangent_v, 1.0);
  // The corner is the end of segment 0, whichever segment finds it.
  p = path.project(uv(100, 0));
  EXPECT_EQ(p.segment, 0u);
  EXPECT_DOUBLE_EQ(p.segment_fraction, 1.0);
  EXPECT_DOUBLE_EQ(p.arc_length_px, 100.0);
  EXPECT_TRUE(p.at_vertex);
  // The ends.
  EXPECT_DOUBLE_EQ(path.project(uv(0, 0)).progress, 0.0);
  EXPECT_DOUBLE_EQ(path.project(uv(100, 50)).progress, 1.0);
}

TEST(ImagePolyline, ProjectsOntoTheNearestSegmentNotTheNearestVertex) {
  // Two clicks far apart: the vertices are 500 px away, the path 3 px.
  const ImagePolyline path({uv(0, 0), uv(1000, 0)});
  const PolylineProjection p = path.project(uv(500, 3));
  EXPECT_NEAR(std::abs(p.distance_px), 3.0, 1e-12);
  EXPECT_NEAR(p.foot_px.get_u(), 500.0, 1e-12);
  EXPECT_NEAR(p.foot_px.get_v(), 0.0, 1e-12);
  EXPECT_NEAR(p.progress, 0.5, 1e-12);
}

TEST(ImagePolyline, SignIsImageLinesInsideSegments) {
  // Inside a segment the distance is the segment line's signed distance (left positive).
  const ImagePolyline path = zigzag();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-50, 250), v(-50, 200);
  int inside = 0;
  for (int k = 0; k < 2000; ++k) {
    const vpImagePoint p = uv(u(rng), v(rng));
    const PolylineProjection proj = path.project(p);
    if (proj.at_vertex) continue;
    ++inside;
    const auto& pts = path.points();
    const ImageLine line = ImageLine::through_or_throw(pts[proj.segment], pts[proj.segment + 1]);
    EXPECT_NEAR(proj.distance_px, line.signed_distance(p), 1e-9);
    EXPECT_DOUBLE_EQ(proj.gradient_u, line.a());
    EXPECT_DOUBLE_EQ(proj.gradient_v, line.b());
  }
  EXPECT_GT(inside, 1000);
  // Heading +u, a pixel above the path (smaller v) is on its left.
  EXPECT_GT(ell().project(uv(50, -10)).distance_px, 0.0);
  EXPECT_LT(ell().project(uv(50, 10)).distance_px, 0.0);
}

TEST(ImagePolyline, OuterSideOfATurnAndTheVertexGradient) {
  // Beyond the corner of the right turn, on its outer side: the left of the path.
  const PolylineProjection p = ell().project(uv(120, -20));
  EXPECT_TRUE(p.at_vertex);
  EXPECT_NEAR(p.distance_px, std::hypot(20.0, 20.0), 1e-12);
  EXPECT_NEAR(p.gradient_u, 20.0 / std::hypot(20.0, 20.0), 1e-12);
  EXPECT_NEAR(p.gradient_v, -20.0 / std::hypot(20.0, 20.0), 1e-12);
  // The sharp vertex (200, 0) of the zigzag, a turn of about 150 degrees to the right on
  // the screen. A pixel beyond it is on the outer side of the turn, the left, although it
  // is on the right of the incoming segment's line (a rule taking that line would be wrong;
  // the Lipschitz test below shows the sign is continuous there).
  const PolylineProjection s = zigzag().project(uv(215, 10));
  EXPECT_TRUE(s.at_vertex);
  EXPECT_LT(ImageLine::through_or_throw(uv(0, 0), uv(200, 0)).signed_distance(uv(215, 10)), 0.0);
  EXPECT_NEAR(s.distance_px, std::hypot(15.0, 10.0), 1e-12);
  EXPECT_NEAR(s.gradient_u, 15.0 / std::hypot(15.0, 10.0), 1e-12);
  EXPECT_NEAR(s.gradient_v, 10.0 / std::hypot(15.0, 10.0), 1e-12);
}

TEST(ImagePolyline, SignedDistanceIsContinuousAroundInteriorVertices) {
  // The signed distance is 1-Lipschitz wherever the foot is not an end point (across an end
  // segment's extension the sign changes by definition). A wrong side at a vertex would
  // jump by twice the distance.
  const ImagePolyline path = zigzag();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-30, 240), v(-40, 190), angle(0, 2 * M_PI);
  const double step = 0.05;
  int near_vertices = 0;
  for (int k = 0; k < 20000; ++k) {
    const vpImagePoint p = uv(u(rng), v(rng));
    const double a = angle(rng);
    const vpImagePoint q = uv(p.get_u() + step * std::cos(a), p.get_v() + step * std::sin(a));
    const PolylineProjection pp = path.project(p), pq = path.project(q);
    const std::size_t last = path.points().size() - 1;
    auto at_end = [&](const PolylineProjection& x) {
      return x.at_vertex &&
             (x.arc_length_px == 0.0 || (x.segment + 1 == last && x.segment_fraction == 1.0));
    };
    if (at_end(pp) || at_end(pq)) continue;
    // Points equidistant from two non-adjacent pieces of the path (its medial axis) may
    // change side; keep those whose feet are on the same or adjacent segments.
    if (std::max(pp.segment, pq.segment) - std::min(pp.segment, pq.segment) > 1) continue;
    if (pp.at_vertex || pq.at_vertex) ++near_vertices;
    EXPECT_LE(std::abs(pp.distance_px - pq.distance_px), step * (1 + 1e-9))
        << "at (" << p.get_u() << ", " << p.get_v() << ")";
  }
  EXPECT_GT(near_vertices, 100);
}

TEST(ImagePolyline, TiesGoToPathOrder) {
  // A U: the pixel in the middle is 10 px from both legs.
  const ImagePolyline u_path({uv(0, 0), uv(100, 0), uv(100, 20), uv(0, 20)});
  const PolylineProjection p = u_path.project(uv(50, 10));
  EXPECT_EQ(p.segment, 0u);
  EXPECT_NEAR(p.distance_px, -10.0, 1e-12);  // right of the first leg (heading +u, v larger)
  // ... and on the inside of the U, which is the right of the last leg too.
  const ImagePolyline last_leg({uv(100, 20), uv(0, 20)});
  EXPECT_NEAR(last_leg.project(uv(50, 10)).distance_px, -10.0, 1e-12);
}

TEST(PointToPolyline, GradientMatchesFiniteDifferencesEverywhere) {
  // Per-camera paths; pixels inside segments, beyond corners (vertex gradients), near ends.
  const std::vector<std::optional<ImagePolyline>> paths = {zigzag(), ell()};
  const PointToPolyline term("tip", paths);
  const PointToPolyline equal("tip", paths);
  const PointToPolyline different("tip",
                                  std::vector<std::optional<ImagePolyline>>{zigzag(), zigzag()});
  vt::CheckOptions options;
  options.equal = &equal;
  options.different = &different;
  const std::pair<vpImagePoint, vpImagePoint> cases[] = {
      {uv(80, 12.5), uv(40, -7.5)},    // inside segments
      {uv(218, -9), uv(121, -17)},     // beyond the corners
      {uv(170, 161), uv(-12.5, 3)},    // beyond the ends
      {uv(120, 70.25), uv(93, 31.5)},  // inside the turns
  };
  for (const auto& [a, b] : cases) {
    Views views(2);
    views[0].set("tip", a);
    views[1].set("tip", b);
    const vt::CheckReport r = vt::check_primitive(term, views, kNoJoints, options);
    EXPECT_TRUE(r.ok) << r.message();
    EXPECT_LT(r.worst_relative_error, 1e-8) << r.worst;
  }
}

TEST(PointToPolyline, EvaluatesTheSignedDistancePerCamera) {
  const PointToPolyline term("tip", ell());
  EXPECT_EQ(term.rows(), 1u);
  EXPECT_EQ(term.features(), std::vector<std::string>{"tip"});
  EXPECT_EQ(term.constrained_dof(1), 1u);
  EXPECT_EQ(term.constrained_dof(2), 2u);
  EXPECT_EQ(term.name(), "point_to_polyline(tip, 3-point path)");
  double e = 0.0;
  ASSERT_TRUE(term.evaluate(ctx(one_camera(uv(50, -10))), &e).ok());
  EXPECT_DOUBLE_EQ(e, 10.0);
  PolylineProjection proj;
  ASSERT_TRUE(term.project(ctx(one_camera(uv(50, -10))), proj).ok());
  EXPECT_DOUBLE_EQ(proj.arc_length_px, 50.0);

  // As a task on two cameras.
  const Task task = point_to_polyline("tip", ell());
  Views views(2);
  views[0].set("tip", uv(50, -10));
  views[1].set("tip", uv(110, 25));
  vpColVector rows;
  ASSERT_TRUE(task.evaluate(views, rows).ok());
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_DOUBLE_EQ(rows[0], 10.0);
  EXPECT_DOUBLE_EQ(rows[1], 10.0);  // left of the downward leg is +u
  EXPECT_TRUE(task == point_to_polyline("tip", ell()));
  EXPECT_FALSE(task == point_to_polyline("tip", zigzag()));
  EXPECT_FALSE(task == point_to_polyline("other", ell()));
}

TEST(PointToPolyline, StatusesForMissingInputs) {
  const PointToPolyline term("tip", std::vector<std::optional<ImagePolyline>>{ell(), std::nullopt});
  EXPECT_EQ(term.name(), "point_to_polyline(tip, [3-point path, -])");
  Views views(3);
  for (std::size_t c = 0; c < 3; ++c) views[c].set("tip", uv(10, 10));
  double e = 0.0, d[2];
  EXPECT_TRUE(term.evaluate(ctx(views, 0), &e).ok());
  const EvalResult no_path = term.evaluate(ctx(views, 1), &e);
  EXPECT_EQ(no_path.status, EvalStatus::TargetMissing);
  EXPECT_EQ(no_path.feature, "polyline of tip");
  EXPECT_EQ(term.evaluate(ctx(views, 2), &e).status, EvalStatus::TargetMissing);  // beyond the list
  EXPECT_EQ(term.error_gradient(ctx(views, 1), "tip", d).status, EvalStatus::TargetMissing);
  views[0].erase("tip");
  const EvalResult missing = term.evaluate(ctx(views, 0), &e);
  EXPECT_EQ(missing.status, EvalStatus::FeatureMissing);
  EXPECT_EQ(missing.feature, "tip");
  EXPECT_EQ(term.error_gradient(ctx(views, 0), "tip", d).status, EvalStatus::FeatureMissing);
  // A gradient for a feature the term does not read is zero.
  ASSERT_TRUE(term.error_gradient(ctx(one_camera(uv(1, 1))), "other", d).ok());
  EXPECT_EQ(d[0], 0.0);
  EXPECT_EQ(d[1], 0.0);
  // A non-finite pixel is degenerate, not a NaN row.
  EXPECT_EQ(term.evaluate(ctx(one_camera(uv(NAN, 3))), &e).status, EvalStatus::Degenerate);
  // In a Task, the status names the term and the camera.
  Views two(2);
  two[0].set("tip", uv(1, 1));
  two[1].set("tip", uv(1, 1));
  vpColVector rows;
  const EvalResult r = Task(std::make_shared<PointToPolyline>(term)).evaluate(two, rows);
  EXPECT_EQ(r.status, EvalStatus::TargetMissing);
  EXPECT_EQ(r.camera, 1u);
}

TEST(PointToPolyline, ConstructionErrorsNameTheValue) {
  expect_error([] { PointToPolyline("", ell()); }, "feature name is empty");
  expect_error([] { PointToPolyline("tip", std::vector<std::optional<ImagePolyline>>{}); },
               "list of per-camera polylines is empty");
  expect_error(
      [] {
        PointToPolyline("tip",
                        std::vector<std::optional<ImagePolyline>>{std::nullopt, std::nullopt});
      },
      "none of the 2 cameras");
}

TEST(PointToPolyline, APathClickedOnAProjectedCurveHoldsItsPoints) {
  // A 3D path on a table, seen by a camera looking down at it; the clicked path is the
  // projection of its corners. A 3D point on a leg projects onto the image of that leg (a
  // straight segment stays straight under perspective): zero error, the right segment, and
  // the foot's progress is the image arc length to it.
  vpCameraParameters cam(600, 600, 320, 240);
  const vpHomogeneousMatrix cMw(0.02, -0.01, 0.8, 0.3, -0.2, 0.1);
  const std::vector<vpColVector> corners_w = {
      vpColVector({-0.2, -0.1, 0.0}), vpColVector({0.15, -0.12, 0.0}),
      vpColVector({0.18, 0.1, 0.0}), vpColVector({-0.05, 0.2, 0.0})};
  auto project = [&](const vpColVector& X_w) {
    vpColVector Xh({X_w[0], X_w[1], X_w[2], 1.0});
    const vpColVector X_c = cMw * Xh;
    vpImagePoint p;
    vpMeterPixelConversion::convertPoint(cam, X_c[0] / X_c[2], X_c[1] / X_c[2], p);
    return p;
  };
  std::vector<vpImagePoint> clicks;
  for (const auto& X : corners_w) clicks.push_back(project(X));
  const ImagePolyline path(clicks);
  const PointToPolyline term("tool", path);
  for (std::size_t leg = 0; leg + 1 < corners_w.size(); ++leg)
    for (double s : {0.1, 0.5, 0.85}) {
      const vpColVector X = (1 - s) * corners_w[leg] + s * corners_w[leg + 1];
      const vpImagePoint p = project(X);
      Views views(1);
      views[0].set("tool", p);
      double e = 1.0;
      ASSERT_TRUE(term.evaluate(ctx(views), &e).ok());
      EXPECT_NEAR(e, 0.0, 1e-9);
      const PolylineProjection proj = path.project(p);
      EXPECT_EQ(proj.segment, leg);
      double before = 0.0;
      for (std::size_t i = 0; i < leg; ++i)
        before += vpImagePoint::distance(clicks[i], clicks[i + 1]);
      EXPECT_NEAR(proj.arc_length_px, before + vpImagePoint::distance(clicks[leg], p), 1e-9);
      EXPECT_NEAR(proj.progress, proj.arc_length_px / path.length_px(), 1e-15);
    }
}
