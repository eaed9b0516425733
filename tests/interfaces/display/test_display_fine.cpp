// Coarse-then-fine reaching (thesis §5.4.2): the fine stage's task and goal
// (fine_reach.hpp), the display core's m/reached -hand click-> m/fine -> m/reached, and
// the take-over: a cancel, or the joystick past the trigger's threshold, during the coarse
// or the fine motion commands zero joint velocity in the same step. In example 12's world
// (examples/common/coarse_to_fine.hpp): the straw in a cup that the scene's depth does not
// see, reached within 5 mm of its axis.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <vistask/core/error.hpp>
#include <vistask/interfaces/display/fine_reach.hpp>
#include <vistask/tasks/testing.hpp>

#include "../../../examples/common/coarse_to_fine.hpp"

namespace {

using namespace vistask::interfaces::display;
using vistask::examples::CoarseToFine;
using vistask::examples::CoarseToFineParams;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const vistask::Error& e) {
    return e.what();
  }
  return "";
}

const vpCameraParameters kHandCam(525.0, 525.0, 319.5, 239.5);

TEST(FineGoal, StopsShortOfTheFaceOnTheApproachLine) {
  FineReachParams p;
  p.stop_short_m = 0.03;
  // From 0.25 m above a rim at z = 0.80, straight down (the direction's length ignored).
  const FineGoal g = fine_goal({0.5, 0.1, 1.05}, {0, 0, -2.0}, {0.52, 0.13, 0.80}, kHandCam, p);
  EXPECT_NEAR(g.goal_w[0], 0.5, 1e-12);
  EXPECT_NEAR(g.goal_w[1], 0.1, 1e-12);
  EXPECT_NEAR(g.goal_w[2], 0.83, 1e-12);
  EXPECT_NEAR(g.direction_w[2], -1.0, 1e-12);
  // The pixel under the grasp point: the principal point, unless stated.
  EXPECT_DOUBLE_EQ(g.grasp_pixel.get_u(), 319.5);
  EXPECT_DOUBLE_EQ(g.grasp_pixel.get_v(), 239.5);
  p.grasp_pixel = vpImagePoint(200.0, 300.0);
  EXPECT_DOUBLE_EQ(fine_goal({0, 0, 1}, {1, 0, 0}, {0.4, 0, 0}, kHandCam, p).grasp_pixel.get_u(),
                   300.0);
  // A side approach along x_w: the goal 3 cm before the face's plane x = 0.4.
  EXPECT_NEAR(fine_goal({0, 0, 1}, {1, 0, 0}, {0.4, 0.2, 0.7}, kHandCam, p).goal_w[0], 0.37, 1e-12);
}

TEST(ApproachDistance, ItsJacobianMatchesFiniteDifferencesOfItsRow) {
  // A tilted goal direction and a rotated, offset grasp frame: e = d · (t_wg − g), and its
  // twist Jacobian against central differences (tasks/testing.hpp's checker).
  const vpTranslationVector goal(0.5, 0.1, 0.8), d(0.2, -0.3, -1.0);
  const ApproachDistance term("wMg", "g", goal, d);
  const ApproachDistance equal("wMg", "g", goal, d);
  const ApproachDistance other("wMg", "g", goal + vpTranslationVector(0, 0, 0.01), d);
  vistask::tasks::Views views(1);
  views.set_pose("wMg", vpHomogeneousMatrix(0.45, 0.12, 1.0, 0.3, -0.2, 1.1));
  vistask::tasks::testing::CheckOptions options;
  options.moving_poses = {{"wMg", vistask::tasks::testing::PoseSide::Child}};
  options.equal = &equal;
  options.different = &other;
  const auto r = vistask::tasks::testing::check_primitive(term, views, vpColVector(), options);
  EXPECT_TRUE(r.ok) << r.message();
  // The row: the distance to go along the unit direction.
  double e = 0.0;
  const vpColVector q;
  ASSERT_TRUE(term.evaluate({views, 0, 0.0, q}, &e).ok());
  const vpTranslationVector u = d / d.frobeniusNorm(),
                            g = views.pose("wMg")->getTranslationVector();
  EXPECT_NEAR(e, (g[0] - goal[0]) * u[0] + (g[1] - goal[1]) * u[1] + (g[2] - goal[2]) * u[2],
              1e-12);
  EXPECT_NE(error_of([] {
              ApproachDistance("wMe", "g", {0, 0, 0}, {0, 0, 1});
            }).find("does not end with 'Mg'"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              ApproachDistance("wMg", "g", {0, 0, 0}, {0, 0, 0});
            }).find("direction is zero"),
            std::string::npos);
}

TEST(FineReachStage, CentringAboveAnApproachInTheNullSpace) {
  const FineGoal g = fine_goal({0.5, 0.1, 1.05}, {0, 0, -1}, {0.5, 0.1, 0.8}, kHandCam);
  const vistask::vs::Stage s = fine_reach_stage(g);
  EXPECT_EQ(s.task.level_count(), 2u);
  // Level 0: 2 pixel rows in the one hand camera and the axis's 3; level 1 the distance along the
  // approach.
  EXPECT_EQ(s.task.rows(0, 1), 5u);
  EXPECT_EQ(s.task.rows(1, 1), 1u);
  EXPECT_TRUE(s.hold);
  ASSERT_EQ(s.guards.size(), 1u);
  EXPECT_EQ(s.guards[0].name, "done");
  ASSERT_TRUE(s.max_time);
  EXPECT_EQ(s.task.features(), std::vector<std::string>{"fine_target"});
}

TEST(FineReachStage, BadValuesAreNamed) {
  FineReachParams p;
  p.tolerance_px = 0.0;
  EXPECT_NE(error_of([&] { p.validate(); }).find("tolerance_px"), std::string::npos);
  p = {};
  p.grasp_pose = "grasp";
  EXPECT_NE(error_of([&] { p.validate(); }).find("grasp_pose 'grasp'"), std::string::npos);
  p = {};
  EXPECT_NE(error_of([&] {
              fine_goal({0, 0, 1}, {0, 0, 0}, {0, 0, 0}, kHandCam, p);
            }).find("direction is zero"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              fine_goal({NAN, 0, 1}, {0, 0, -1}, {0, 0, 0}, kHandCam, p);
            }).find("pre-grasp is not finite"),
            std::string::npos);
}

// The world of example 12, the true wMk and no depth noise where a test does not need them.
CoarseToFineParams quick(std::uint64_t seed = 3) {
  CoarseToFineParams p;
  p.seed = seed;
  p.calibrate = false;
  return p;
}

TEST(DisplayFine, TheSceneDepthDoesNotSeeTheStraw) {
  CoarseToFine c(quick());
  // Of the straw's pixels, only a few just above the rim have a depth (where it stands
  // against the cup's far wall), none of its 10 cm above that.
  EXPECT_GT(c.straw_pixels(), 20u);
  EXPECT_LT(c.straw_depth_pixels() * 5, c.straw_pixels());
  EXPECT_LT(c.straw_depth_max_above_rim_m(), 0.03);
  // The cup is one of the objects, the straw in no object's footprint above its rim.
  bool cup = false;
  for (const auto& o : c.world().frame.objects) {
    const vpTranslationVector top_w = c.world().frame.wMk * o.top_centroid;
    if (std::hypot(top_w[0] - c.straw_foot_w()[0], top_w[1] - c.straw_foot_w()[1]) < 0.05) {
      cup = true;
      EXPECT_LT(top_w[2], c.rim_z() + 0.01);  // the rim, not the straw's top 10 cm above
    }
  }
  EXPECT_TRUE(cup);
}

TEST(DisplayFine, CoarseThenFineReachesTheStrawWithin5mm) {
  CoarseToFine c(quick());
  std::string why;
  ASSERT_TRUE(c.coarse(&why)) << why;
  const double coarse = c.coarse_error();
  ASSERT_TRUE(c.fine(&why)) << why;
  double lateral = 0.0;
  const double fine = c.fine_error(&lateral);
  // Across the approach (the thesis's measure, on the table's plane) within 5 mm; along it
  // the goal is the scene depth's estimate of the cup's rim, within 15 mm.
  EXPECT_LT(lateral, 0.005) << "coarse " << coarse;
  EXPECT_LT(fine, 0.015) << "coarse " << coarse;
  EXPECT_EQ(c.world().ui->state(), "click/reached");
  EXPECT_EQ(c.world().ui->status(), DisplayStatus::Reached);
  // Bearing-only: the tracked point is on the optical axis, i.e. at the principal point.
  const vpTranslationVector p_c = c.wMc().inverse() * *c.target_w();
  EXPECT_LT(std::hypot(p_c[0], p_c[1]) / p_c[2] * 525.0, 1.5);
  // The optical axis down, as the approach.
  EXPECT_LT(std::acos(-c.wMc()[2][2]), 0.03);
}

TEST(DisplayFine, AHandClickIsRefusedOutsideReachedAndWithoutTheHook) {
  CoarseToFine c(quick());
  auto& w = c.world();
  // In idle the hand view takes no click.
  c.post(InputEvent::click(0, 320, 240, kHandView));
  EXPECT_EQ(w.ui->state(), "click/idle");
  EXPECT_EQ(w.ui->status(), DisplayStatus::OtherView);
  // Without the fine hook, not even at the pre-grasp (example 10's world).
  vistask::examples::DisplayWorld plain(CoarseToFine::display_params());
  plain.click(plain.object_pixel(0));
  ASSERT_EQ(plain.ui->state(), "click/cursor");
  plain.click(plain.pixel_w(plain.ui->cursor()[1].p_w));
  ASSERT_TRUE(plain.run_until("click/reached"));
  plain.post(InputEvent::click(0, 320, 240, kHandView));
  EXPECT_EQ(plain.ui->state(), "click/reached");
  EXPECT_EQ(plain.ui->status(), DisplayStatus::OtherView);
}

// Steps until the stage has been commanding motion for a while; the arm is moving.
void into_motion(CoarseToFine& c, const std::string& state) {
  auto& w = c.world();
  ASSERT_EQ(w.ui->state(), state);
  c.steps(state == "click/fine" ? 12 : 40);
  ASSERT_EQ(w.ui->state(), state) << w.trace();
  ASSERT_GT(w.arm.qdot().frobeniusNorm(), 1e-3) << state;
}

// The take-over's step: zero joint velocity commanded in it and after, the state idle.
void expect_stopped_in_the_same_step(CoarseToFine& c, const InputEvent& takeover) {
  auto& w = c.world();
  const vpColVector q = w.q();
  c.post(takeover);
  EXPECT_EQ(w.arm.qdot().frobeniusNorm(), 0.0);
  EXPECT_LT((w.q() - q).frobeniusNorm(), 1e-12);
  EXPECT_EQ(w.ui->state(), "click/idle");
  EXPECT_EQ(w.ui->status(), DisplayStatus::Stopped);
  const vpColVector q1 = w.q();
  c.steps(20);
  EXPECT_LT((w.q() - q1).frobeniusNorm(), 1e-12);
}

TEST(DisplayTakeOver, CancelMidCoarseAndMidFineStopsInTheSameStep) {
  for (const std::string at : {"move", "fine"}) {
    SCOPED_TRACE(at);
    CoarseToFine c(quick());
    auto& w = c.world();
    if (at == "move") {
      c.click(w.pixel_w(w.frame.wMk * w.frame.objects.at(0).centroid));
      ASSERT_EQ(w.ui->state(), "click/cursor");
      c.click(w.pixel_w(w.ui->cursor()[1].p_w));
    } else {
      std::string why;
      ASSERT_TRUE(c.coarse(&why)) << why;
      const auto px =
          vistask::robots::pixel_of(c.hand_frame(), c.wMc().inverse() * c.straw_top_w());
      ASSERT_TRUE(px);
      c.post(InputEvent::click(0, (*px)[0], (*px)[1], kHandView));
    }
    into_motion(c, "click/" + at);
    expect_stopped_in_the_same_step(c, InputEvent::cancel(0));
  }
}

TEST(DisplayTakeOver, TheJoystickPastItsThresholdStopsTheFineStageInTheSameStep) {
  CoarseToFine c(quick());
  auto& w = c.world();
  std::string why;
  ASSERT_TRUE(c.coarse(&why)) << why;
  const auto px = vistask::robots::pixel_of(c.hand_frame(), c.wMc().inverse() * c.straw_top_w());
  ASSERT_TRUE(px);
  c.post(InputEvent::click(0, (*px)[0], (*px)[1], kHandView));
  into_motion(c, "click/fine");
  // A stick at rest, or below the threshold, is no take-over.
  c.post(InputEvent::joystick(0, 0.4));
  EXPECT_EQ(w.ui->state(), "click/fine");
  EXPECT_GT(w.arm.qdot().frobeniusNorm(), 1e-3);
  c.post(InputEvent::joystick(0, NAN));
  EXPECT_EQ(w.ui->state(), "click/fine");
  expect_stopped_in_the_same_step(c, InputEvent::joystick(0, 0.6));
  // The stick held on after the take-over steps nothing until released.
  for (int k = 0; k < 30; ++k) c.post(InputEvent::joystick(0, 0.9));
  EXPECT_EQ(w.ui->state(), "click/idle");
  EXPECT_EQ(w.ui->trigger().steps(), 0u);
}

TEST(DisplayTakeOver, TheJoystickStopsTheCoarseMotionToo) {
  CoarseToFine c(quick());
  auto& w = c.world();
  c.click(w.pixel_w(w.frame.wMk * w.frame.objects.at(0).centroid));
  ASSERT_EQ(w.ui->state(), "click/cursor");
  c.click(w.pixel_w(w.ui->cursor()[1].p_w));
  into_motion(c, "click/move");
  expect_stopped_in_the_same_step(c, InputEvent::joystick(0, 1.0));
}

}  // namespace
