// The ball's scene of example 14 (examples/common/ball_drawing.hpp) and the surface of
// path_drawing.hpp's scenes: the intended curve lies on the sphere and its arcs invert
// PathScene::curve, the surface's normal is the sphere's (the paper's: up), the pen starts
// above the path's start along the normal in the path frame, and a drawing on the ball
// touches the ball and nothing else.

#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include <vistask/core/error.hpp>
#include <vistask/robots/dynamics/pen_trace.hpp>

#include "../support/error_of.hpp"
#include "common/ball_drawing.hpp"

namespace vistask::examples {
namespace {

vpHomogeneousMatrix pen_start() {
  robots::DynamicWorld world;
  robots::DynamicArm arm(world, robots::barrett_wam_dynamics(), path_drawing_start_q());
  arm.attach_tool(robots::pen_tool());
  return arm.fMt();
}

double dot(const vpTranslationVector& a, const vpTranslationVector& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

TEST(BallDrawing, TheIntendedCurveLiesOnTheSphereAndItsArcsInvertTheCurve) {
  const BallDrawingParams b;
  const PathScene s = make_ball_scene(pen_start(), PathShape::Sinusoid, b);
  ASSERT_EQ(s.surface.kind, DrawingSurface::Kind::Ball);
  EXPECT_NEAR(s.length_m, b.radius_m * b.arc_rad, 1e-12);
  for (double x = 0.0; x <= s.length_m; x += 0.003) {
    const vpTranslationVector p = s.curve(x);
    EXPECT_NEAR((p - s.surface.centre_w).frobeniusNorm(), b.radius_m, 1e-12) << x;
    const auto [along, across] = s.on_paper(p);
    EXPECT_NEAR(along, x, 1e-9) << x;
    EXPECT_NEAR(across, b.amplitude_m * std::sin(2.0 * M_PI * x / b.wavelength_m), 1e-9) << x;
    // The surface's normal is the radial direction, outwards.
    const vpTranslationVector n = s.surface.normal_at(p);
    EXPECT_NEAR(dot(n, (p - s.surface.centre_w) / b.radius_m), 1.0, 1e-12);
  }
  // The great circle's arc (the line's curve) is centred on the top: the normal turns by
  // arc_rad, symmetric about the vertical.
  PathScene line = s;
  line.shape = PathShape::Line;
  const vpTranslationVector n0 = line.surface.normal_at(line.curve(0.0)),
                            n1 = line.surface.normal_at(line.curve(line.length_m));
  EXPECT_NEAR(std::acos(dot(n0, n1)), b.arc_rad, 1e-9);
  EXPECT_NEAR(n0[2], n1[2], 1e-9);
  EXPECT_NEAR(n0[2], std::cos(0.5 * b.arc_rad), 1e-9);
  // The lifted path is on the sphere, and its normals are the sphere's.
  ASSERT_TRUE(s.path.ok()) << s.path.reason;
  const PathFrameCheck f = check_path_frames(s);
  EXPECT_LT(f.radial_max_m, 1e-4);
  EXPECT_LT(f.normal_max_rad, 5.0 * M_PI / 180.0);
  EXPECT_NEAR(f.normal_turn_rad, b.arc_rad, 2.0 * M_PI / 180.0);
}

TEST(BallDrawing, ThePenStartsAboveThePathsStartAlongTheNormalInThePathFrame) {
  const BallDrawingParams b;
  const PathScene s = make_ball_scene(pen_start(), PathShape::Line, b);
  ASSERT_EQ(s.start_q.size(), 7u);
  robots::DynamicWorld world;
  robots::DynamicArm arm(world, robots::barrett_wam_dynamics(), s.start_q);
  arm.attach_tool(robots::pen_tool());
  const vpHomogeneousMatrix fMt = arm.fMt();
  const vpTranslationVector tip = fMt.getTranslationVector();
  EXPECT_LT((tip - (s.start_w + s.normal_w * b.lift_m)).frobeniusNorm(), 1e-4);
  const vpRotationMatrix R = fMt.getRotationMatrix();
  const vpTranslationVector z(R[0][2], R[1][2], R[2][2]), y(R[0][1], R[1][1], R[2][1]);
  EXPECT_GT(dot(z, s.normal_w * -1.0), std::cos(1e-3));  // z_t into the surface
  EXPECT_GT(dot(y, s.axis_w), std::cos(1e-3));           // y_t along the path
}

TEST(BallDrawing, ThePapersSurfaceIsExample13sPlane) {
  const PathDrawingParams p;
  const vpHomogeneousMatrix fMt = pen_start();
  const PathScene s = make_path_scene(fMt, PathShape::Line, p);
  EXPECT_EQ(s.surface.kind, DrawingSurface::Kind::Plane);
  EXPECT_EQ(s.surface.name, "paper");
  EXPECT_NEAR(s.surface.wMs[2][3], fMt[2][3] - p.lift_m, 1e-12);
  const vpTranslationVector n = s.surface.normal_at(s.curve(0.03));
  EXPECT_NEAR(n[2], 1.0, 1e-12);
  const auto [along, across] = s.on_paper(s.curve(0.03));
  EXPECT_NEAR(along, 0.03, 1e-12);
  EXPECT_NEAR(across, 0.0, 1e-12);
  robots::DynamicWorld world;
  s.surface.add_to(world);
  ASSERT_EQ(world.surfaces().size(), 1u);
  EXPECT_EQ(world.surfaces()[0], "paper");
}

TEST(BallDrawing, ADrawingOnTheBallTracesOnTheBall) {
  BallDrawingParams b;
  b.arc_rad = 20.0 * M_PI / 180.0;
  const PathScene s = make_ball_scene(pen_start(), PathShape::Line, b);
  PathDrawingParams p;
  p.friction = b.friction;
  p.null_damping = 0.1;
  const DrawingResult r = draw_path(DrawingConfig::UniVF, s, p);
  ASSERT_TRUE(r.touched);
  ASSERT_FALSE(r.drawn_w.empty());
  // The pen's trace (PenTrace's contact points) lies on the sphere, within the contact's
  // penetration.
  for (const vpTranslationVector& d : r.drawn_w)
    EXPECT_NEAR((d - s.surface.centre_w).frobeniusNorm(), b.radius_m, 2e-4);
  EXPECT_EQ(r.losses, 0u);
  EXPECT_NEAR(r.force_mean_n, 4.0, 0.4);
  EXPECT_LT(r.tilt_max_rad, 10.0 * M_PI / 180.0);
}

TEST(BallDrawing, BadParametersAreNamed) {
  BallDrawingParams b;
  b.radius_m = -0.1;
  EXPECT_NE(test::error_of([&] { b.validate(); }).find("radius_m"), std::string::npos);
  b = BallDrawingParams{};
  b.arc_rad = 3.0;
  EXPECT_NE(test::error_of([&] { b.validate(); }).find("arc_rad"), std::string::npos);
}

}  // namespace

TEST(BallDrawing, APathLeavingTheWamsReachIsRefusedNamingTheFirstPointOutOfIt) {
  // Example 13's sinusoid made 0.6 m long, away from the base: the WAM's inverse
  // kinematics (wam_pen_reach, from the pen's start) takes its first poses and not its far
  // end. The sensor is moved back to see it all (2 m, a 300 px focal length).
  PathDrawingParams p;
  p.length_m = 0.6;
  p.sensor_distance_m = 2.0;
  p.focal_px = 300.0;
  try {
    make_path_scene(pen_start(), PathShape::Sinusoid, p);
    ADD_FAILURE() << "a path out of reach was taken";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("out of the arm's reach: sample "), std::string::npos) << what;
    EXPECT_NE(what.find("m along the path at ("), std::string::npos) << what;
    std::printf("%s\n", what.c_str());
  }
  // Example 13's path checked directly: each pose an IK solution of the WAM's, and a pose
  // a metre further not.
  p.length_m = 0.06;
  const PathScene near = make_path_scene(pen_start(), PathShape::Line, p);
  ASSERT_TRUE(near.path.ok()) << near.path.reason;
  const auto reach = wam_pen_reach();
  for (const auto& sample : near.path.samples)
    EXPECT_TRUE(reach(vpHomogeneousMatrix(sample.p_w, sample.wRt)));
  EXPECT_FALSE(reach(vpHomogeneousMatrix(near.path.samples.back().p_w + near.axis_w * 1.0,
                                         near.path.samples.back().wRt)));
}

}  // namespace vistask::examples
