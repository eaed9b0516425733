// The grasp ring X(Θ) = c + r cosΘ â + r sinΘ b̂ and its approaches: the ring lies in the
// plane through c perpendicular to n at distance r from c for any n (the thesis's formula
// fails for n_z = 0); the approach poses are rigid and aim z_e at c; reachability on the
// simulated Barrett WAM through its inverse kinematics is green inside the workspace and
// red outside it or past a joint limit, and a red approach cannot be committed.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <vistask/core/error.hpp>
#include <vistask/core/look_at.hpp>
#include <vistask/core/random.hpp>
#include <vistask/interfaces/display/grasp_cursor.hpp>
#include <vistask/robots/arms/arm_models.hpp>

namespace {

using namespace vistask::interfaces::display;
using vistask::robots::DhKinematics;

constexpr double kPi = 3.14159265358979323846;

double dot(const vpTranslationVector& a, const vpTranslationVector& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

std::string rgb(const vpRGBa& c) {
  return std::to_string(c.R) + " " + std::to_string(c.G) + " " + std::to_string(c.B);
}

vpTranslationVector column(const vpHomogeneousMatrix& M, unsigned c) {
  return vpTranslationVector(M[0][c], M[1][c], M[2][c]);
}

// A sensor 1.2 m behind and 0.8 m above the object, looking at it (x_w forward, z_w up).
vpHomogeneousMatrix viewer_of(const vpTranslationVector& c) {
  return vistask::look_at(c + vpTranslationVector(-1.2, 0.0, 0.8), c);
}

GraspTarget target_at(const vpTranslationVector& c, const vpTranslationVector& n) {
  GraspTarget t;
  t.centre_w = c;
  t.normal_w = n;
  t.width_m = 0.08;
  t.height_m = 0.12;
  return t;
}

// Normals to try: the axes both ways, the thesis's failing n_z = 0 with n_x + n_y = 0
// (where its a is 0 / 0), a near-vertical plane, and seeded random directions.
std::vector<vpTranslationVector> normals() {
  std::vector<vpTranslationVector> ns{{0, 0, 1},  {0, 0, -1},          {1, 0, 0},
                                      {0, -1, 0}, {1, -1, 0},          {0.3, 0.4, 1e-12},
                                      {2, 1, 3},  {0.7, -0.7, 0.49999}};
  vistask::Rng rng(14);
  for (int i = 0; i < 200; ++i)
    ns.emplace_back(rng.normal(0.0, 1.0), rng.normal(0.0, 1.0), rng.normal(0.0, 1.0));
  return ns;
}

TEST(GraspRing, LiesInThePlanePerpendicularToTheNormalAtTheRadiusForAnyNormal) {
  const vpTranslationVector c(0.5, -0.1, 0.2);
  for (const auto& n_raw : normals()) {
    SCOPED_TRACE("n = (" + std::to_string(n_raw[0]) + ", " + std::to_string(n_raw[1]) + ", " +
                 std::to_string(n_raw[2]) + ")");
    const auto result = make_grasp_cursor(target_at(c, n_raw * 3.0), viewer_of(c));
    ASSERT_TRUE(result.ok());
    const GraspCursor& g = result.cursor;
    const vpTranslationVector n = n_raw / n_raw.frobeniusNorm();
    EXPECT_NEAR(dot(g.normal_w, n), 1.0, 1e-12);
    // â and b̂ are an orthonormal basis of the plane.
    EXPECT_NEAR(g.a_w.frobeniusNorm(), 1.0, 1e-12);
    EXPECT_NEAR(g.b_w.frobeniusNorm(), 1.0, 1e-12);
    EXPECT_NEAR(dot(g.a_w, n), 0.0, 1e-12);
    EXPECT_NEAR(dot(g.b_w, n), 0.0, 1e-12);
    EXPECT_NEAR(dot(g.a_w, g.b_w), 0.0, 1e-12);
    EXPECT_DOUBLE_EQ(g.radius_m, 0.04 + GraspCursorParams{}.standoff_m);
    for (const auto& X : g.ring(24)) {
      EXPECT_NEAR(dot(X - c, n), 0.0, 1e-12);
      EXPECT_NEAR((X - c).frobeniusNorm(), g.radius_m, 1e-12);
    }
  }
}

TEST(GraspRing, KeepsTheThesisAxisWhereItIsDefined) {
  const vpTranslationVector n = vpTranslationVector(0.2, -0.1, 0.9) / std::sqrt(0.86);
  const vpTranslationVector a(1.0, 1.0, (-n[0] - n[1]) / n[2]);
  const vpTranslationVector a_hat = ring_axis(n);
  EXPECT_NEAR(dot(a_hat, a / a.frobeniusNorm()), 1.0, 1e-12);
  // For a vertical plane the axis is horizontal.
  EXPECT_NEAR(ring_axis(vpTranslationVector(1, 0, 0))[2], 0.0, 1e-15);
}

TEST(GraspApproaches, AreRigidFramesOnTheRingAimedAtTheCentre) {
  const vpTranslationVector c(0.5, -0.1, 0.2);
  const GraspCursorParams params;
  for (const auto& n_raw : normals()) {
    const auto result = make_grasp_cursor(target_at(c, n_raw), viewer_of(c), params);
    ASSERT_TRUE(result.ok());
    const GraspCursor& g = result.cursor;
    for (Approach a : kApproaches) {
      SCOPED_TRACE(to_string(a));
      const ApproachPose& p = g.at(a);
      EXPECT_EQ(p.approach, a);
      EXPECT_EQ(p.reach, Reach::Unchecked);
      const vpRotationMatrix R = p.wMe.getRotationMatrix();
      const vpMatrix RtR = R.t() * R;
      for (unsigned i = 0; i < 3; ++i)
        for (unsigned j = 0; j < 3; ++j) EXPECT_NEAR(RtR[i][j], i == j ? 1.0 : 0.0, 1e-12);
      EXPECT_NEAR(vpMatrix(R).det(), 1.0, 1e-12);
      const vpTranslationVector o = p.wMe.getTranslationVector();
      // z_e points from the gripper at the centre.
      EXPECT_NEAR(dot(column(p.wMe, 2), (c - o) / (c - o).frobeniusNorm()), 1.0, 1e-12);
      if (a == Approach::Top) {
        const double h = params.top_height_factor * 0.12 + params.standoff_m;
        EXPECT_NEAR((o - (c + g.normal_w * h)).frobeniusNorm(), 0.0, 1e-12);
      } else {
        EXPECT_NEAR((o - g.ring_point(p.theta)).frobeniusNorm(), 0.0, 1e-12);
        EXPECT_NEAR(dot(column(p.wMe, 0), g.normal_w), 1.0, 1e-12);
      }
    }
  }
}

TEST(GraspApproaches, RightLeftAndFrontAreAsTheUserSeesThem) {
  // The sensor behind the object looks along +x_w: the image's right is -y_w and the viewer
  // is towards -x_w.
  const vpTranslationVector c(0.5, 0.0, 0.0);
  const auto g = make_grasp_cursor(target_at(c, {0, 0, 1}), viewer_of(c)).cursor;
  const auto dir = [&](Approach a) {
    const vpTranslationVector d = g.at(a).wMe.getTranslationVector() - c;
    return d / d.frobeniusNorm();
  };
  EXPECT_NEAR(dot(dir(Approach::Right), {0, -1, 0}), 1.0, 1e-12);
  EXPECT_NEAR(dot(dir(Approach::Left), {0, 1, 0}), 1.0, 1e-12);
  EXPECT_NEAR(dot(dir(Approach::Front), {-1, 0, 0}), 1.0, 1e-12);
  EXPECT_NEAR(dot(dir(Approach::Top), {0, 0, 1}), 1.0, 1e-12);
  // Looking straight down the normal the image's x axis still gives right.
  const auto down = vistask::look_at(c + vpTranslationVector(0, 0, 1.0), c, {1, 0, 0});
  const auto g2 = make_grasp_cursor(target_at(c, {0, 0, 1}), down).cursor;
  const vpTranslationVector x_k(down[0][0], down[1][0], down[2][0]);
  const vpTranslationVector d = g2.at(Approach::Right).wMe.getTranslationVector() - c;
  EXPECT_NEAR(dot(d / d.frobeniusNorm(), x_k), 1.0, 1e-12);
}

// Reachability through the WAM's inverse kinematics within its joint limits. The solver is
// local, so it starts from a bent-elbow posture and then from 20 seeded random postures
// within the limits; the first that converges is the answer.
ReachabilityCheck wam_reach(const DhKinematics& arm) {
  return [&arm](const vpHomogeneousMatrix& wMe) {
    const vpColVector lo = arm.q_min(), hi = arm.q_max();
    vistask::Rng rng(7);
    vpColVector q0(arm.dof());
    for (int attempt = 0; attempt <= 20; ++attempt) {
      for (unsigned i = 0; i < q0.size(); ++i)
        q0[i] =
            attempt == 0 ? std::clamp(i == 3 ? 1.6 : 0.3, lo[i], hi[i]) : rng.uniform(lo[i], hi[i]);
      if (const auto q = vistask::robots::solve_ik(arm, wMe, q0)) {
        for (unsigned i = 0; i < q->size(); ++i)
          if ((*q)[i] < lo[i] || (*q)[i] > hi[i]) return false;
        return true;
      }
    }
    return false;
  };
}

TEST(GraspReachability, OnTheWamIsGreenInsideTheWorkspaceAndRedOutside) {
  const DhKinematics wam = vistask::robots::barrett_wam();
  const vpTranslationVector inside(0.75, 0.0, -0.15);
  auto g = make_grasp_cursor(target_at(inside, {0, 0, 1}), viewer_of(inside)).cursor;
  EXPECT_EQ(commit(g, Approach::Right).status, CommitStatus::Unchecked);
  check_reachability(g, wam_reach(wam));
  for (Approach a : kApproaches) {
    SCOPED_TRACE(to_string(a));
    EXPECT_EQ(g.at(a).reach, Reach::Reachable);
    const auto c = commit(g, a);
    ASSERT_TRUE(c.ok());
    // The committed pose is the approach's, and the WAM's forward kinematics of a solution
    // gives it back.
    EXPECT_NEAR((c.wMe.getTranslationVector() - g.at(a).wMe.getTranslationVector()).frobeniusNorm(),
                0.0, 1e-15);
  }
  EXPECT_EQ(rgb(reach_colour(g.at(Approach::Top).reach)), "0 200 0");

  // 1.5 m from the shoulder: past the WAM's reach of about 0.91 m (0.55 + 0.3 + 0.06).
  const vpTranslationVector outside(1.5, 0.0, -0.1);
  auto far = make_grasp_cursor(target_at(outside, {0, 0, 1}), viewer_of(outside)).cursor;
  check_reachability(far, wam_reach(wam));
  for (Approach a : kApproaches) {
    SCOPED_TRACE(to_string(a));
    EXPECT_EQ(far.at(a).reach, Reach::Unreachable);
    EXPECT_EQ(commit(far, a).status, CommitStatus::Unreachable);
    EXPECT_EQ(commit(far, a).wMe, vpHomogeneousMatrix());
  }
  EXPECT_EQ(rgb(reach_colour(far.at(Approach::Top).reach)), "220 0 0");
}

TEST(GraspReachability, IsRedPastAJointLimit) {
  // An object 0.56 m from the shoulder. The front pre-grasp, 0.4 m out, has the hand
  // pointing away from the shoulder: with the elbow bent that far the hand must pitch
  // about 91 deg off the forearm, past the WAM's wrist limit (joint 6 within +-1.6 rad).
  // The same arm with that joint free to +-2.6 rad reaches it.
  const DhKinematics wam = vistask::robots::barrett_wam();
  auto joints = wam.joints();
  joints[5].q_min = -2.6;
  joints[5].q_max = 2.6;
  const DhKinematics loose("barrett_wam_loose_wrist", joints);
  const vpTranslationVector c(0.55, 0.0, -0.1);
  auto g = make_grasp_cursor(target_at(c, {0, 0, 1}), viewer_of(c)).cursor;
  check_reachability(g, wam_reach(wam));
  EXPECT_EQ(g.at(Approach::Front).reach, Reach::Unreachable);
  EXPECT_EQ(commit(g, Approach::Front).status, CommitStatus::Unreachable);
  for (Approach a : {Approach::Right, Approach::Left, Approach::Top})
    EXPECT_EQ(g.at(a).reach, Reach::Reachable) << to_string(a);
  check_reachability(g, wam_reach(loose));
  EXPECT_EQ(g.at(Approach::Front).reach, Reach::Reachable);
  EXPECT_TRUE(commit(g, Approach::Front).ok());
  // No check at all is no green either.
  check_reachability(g, ReachabilityCheck{});
  for (Approach a : kApproaches) EXPECT_EQ(g.at(a).reach, Reach::Unreachable) << to_string(a);
}

TEST(GraspCursorPixels, AreTheProjectionsAndHoverFindsTheDotUnderThePointer) {
  const vpTranslationVector c(0.6, 0.0, 0.0);
  const vpHomogeneousMatrix wMk = viewer_of(c);
  const vpCameraParameters cam(525.0, 525.0, 319.5, 239.5);
  const auto g = make_grasp_cursor(target_at(c, {0, 0, 1}), wMk).cursor;
  const CursorPixels px = project_cursor(g, cam, wMk);
  ASSERT_EQ(px.ring.size(), 12u);
  for (std::size_t i = 0; i < 4; ++i) {
    const Approach a = kApproaches[i];
    ASSERT_TRUE(px.approaches[i].has_value());
    // The pixel is where the point is: back along its ray at its depth, it is the point.
    const vpTranslationVector p_k = wMk.inverse() * g.at(a).wMe.getTranslationVector();
    const double x = (px.approaches[i]->get_u() - 319.5) / 525.0;
    const double y = (px.approaches[i]->get_v() - 239.5) / 525.0;
    EXPECT_NEAR((vpTranslationVector(x, y, 1.0) * p_k[2] - p_k).frobeniusNorm(), 0.0, 1e-12);
    // A pointer 5 px off the dot is over it.
    const vpImagePoint near(px.approaches[i]->get_i() + 3.0, px.approaches[i]->get_j() - 4.0);
    EXPECT_EQ(approach_under(px, near), a) << to_string(a);
  }
  // The right dot is right of the object's centre in the image, the left one left of it.
  EXPECT_GT(px.approaches[0]->get_u(), px.approaches[1]->get_u());
  EXPECT_FALSE(approach_under(px, vpImagePoint(5, 5)).has_value());
  // Points behind the sensor have no pixel.
  const auto behind = project_cursor(
      g, cam,
      vistask::look_at(c + vpTranslationVector(-1, 0, 0), c + vpTranslationVector(-2, 0, 0)));
  for (const auto& p : behind.approaches) EXPECT_FALSE(p.has_value());
  EXPECT_FALSE(approach_under(behind, vpImagePoint(240, 320)).has_value());
}

TEST(GraspCursorInput, BadValuesGiveAStatusAndBadParamsAreNamed) {
  const vpTranslationVector c(0.5, 0.0, 0.0);
  const auto view = viewer_of(c);
  EXPECT_EQ(make_grasp_cursor(target_at(c, {0, 0, 0}), view).status, GraspCursorStatus::BadNormal);
  EXPECT_EQ(make_grasp_cursor(target_at(c, {std::nan(""), 0, 1}), view).status,
            GraspCursorStatus::BadNormal);
  GraspTarget t = target_at(c, {0, 0, 1});
  t.width_m = -0.1;
  EXPECT_EQ(make_grasp_cursor(t, view).status, GraspCursorStatus::BadTarget);
  t = target_at({std::nan(""), 0, 0}, {0, 0, 1});
  EXPECT_EQ(make_grasp_cursor(t, view).status, GraspCursorStatus::BadTarget);
  vpHomogeneousMatrix bad_view = view;
  bad_view[0][3] = std::nan("");
  EXPECT_EQ(make_grasp_cursor(target_at(c, {0, 0, 1}), bad_view).status,
            GraspCursorStatus::BadView);
  EXPECT_STREQ(to_string(GraspCursorStatus::BadNormal), "bad normal");

  GraspCursorParams p;
  p.standoff_m = 0.0;
  try {
    make_grasp_cursor(target_at(c, {0, 0, 1}), view, p);
    FAIL();
  } catch (const vistask::Error& e) {
    EXPECT_NE(std::string(e.what()).find("standoff_m"), std::string::npos);
  }
  p = GraspCursorParams{};
  p.ring_spheres = 2;
  EXPECT_THROW(p.validate(), vistask::Error);
}

TEST(GraspTargetOfAnObject, CarriesTheBoxIntoTheArmFrame) {
  vistask::perception::TabletopObject obj;
  // A box 6 x 8 x 10 cm whose base frame has z_b up in w once carried by wMk.
  const vpHomogeneousMatrix wMk = vistask::look_at({-1.0, 0.0, 1.0}, {0.5, 0.0, 0.0});
  const vpHomogeneousMatrix wMb(vpTranslationVector(0.5, 0.1, 0.05), vpRotationMatrix());
  obj.kMb = wMk.inverse() * wMb;
  obj.extents = vpTranslationVector(0.06, 0.08, 0.10);
  const GraspTarget t = grasp_target(obj, wMk);
  EXPECT_NEAR((t.centre_w - vpTranslationVector(0.5, 0.1, 0.05)).frobeniusNorm(), 0.0, 1e-12);
  EXPECT_NEAR(dot(t.normal_w, {0, 0, 1}), 1.0, 1e-12);
  EXPECT_NEAR(t.width_m, 0.10, 1e-12);
  EXPECT_NEAR(t.height_m, 0.10, 1e-12);
}

}  // namespace
