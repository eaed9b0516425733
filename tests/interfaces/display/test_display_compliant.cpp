// The display interface's Compliant mode on the dynamic WAM, in example 11's world
// (examples/common/display_compliant_world.hpp): the surface normal of a click against the
// drawer's axis, the align stage's grasp, a click without depth or without a normal refused
// with its status and the arm still, and a cancel in compliant/active stopping the arm in
// the same cycle.

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include <vistask/core/random.hpp>

#include "../../../examples/common/display_compliant_world.hpp"

using namespace vistask;
using namespace vistask::interfaces::display;
using examples::CompliantWorld;

namespace {

// Posts an event at the loop's time and steps once.
vs::StateMachine::StepResult post(CompliantWorld& w, InputEvent e) {
  e.time = w.loop->time();
  w.ui->post(e);
  return w.ui->step(*w.loop);
}

bool run_until(CompliantWorld& w, const std::string& state, double seconds) {
  const double end = w.loop->time() + seconds;
  while (w.loop->time() < end) {
    if (w.ui->state() == state) return true;
    w.ui->step(*w.loop);
  }
  return w.ui->state() == state;
}

std::string history(const CompliantWorld& w) {
  std::string s;
  for (const auto& t : w.ui->history())
    s += t.from + " -" + t.trigger + "-> " + t.to +
         (t.reason.empty() ? "" : " (" + t.reason + ")") + "\n";
  return s + "status: " + w.ui->status_text() + "\n";
}

double norm(const vpColVector& v) {
  return v.frobeniusNorm();
}

// A click refused in compliant/idle: the status, the state kept, zero velocity commanded in
// that cycle and the next second, the tool within 1 mm of where it was.
void expect_refused_and_still(CompliantWorld& w, const vpImagePoint& pixel, DisplayStatus status) {
  const vpTranslationVector t0 = w.arm.fMt().getTranslationVector();
  const auto r = post(w, InputEvent::click(0, pixel.get_u(), pixel.get_v()));
  EXPECT_EQ(w.ui->status(), status) << history(w);
  EXPECT_EQ(w.ui->state(), "compliant/idle");
  EXPECT_FALSE(w.ui->compliant_target());
  EXPECT_NE(r.status, vs::ServoStatus::Running);
  EXPECT_EQ(norm(w.commanded()), 0.0);
  for (int k = 0; k < 25; ++k) {
    w.ui->step(*w.loop);
    EXPECT_EQ(norm(w.commanded()), 0.0);
  }
  EXPECT_LT((w.arm.fMt().getTranslationVector() - t0).frobeniusNorm(), 1e-3);
}

}  // namespace

TEST(DisplayCompliantWorld, TheHandlesNormalFromTheDepthIsTheDrawersAxisWithinFiveDegrees) {
  // Five sensor seeds, five clicks each aimed at the handle's front face with 2 px of
  // noise: the normal's horizontal part against the drawer's opening axis x_d (which
  // points at the base, out of the drawer: the pull direction).
  Rng rng(7);
  double worst = 0.0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    examples::CompliantWorldParams wp;
    wp.seed = seed;
    CompliantWorld w(wp);
    const vpColVector x_d = w.drawer_axis_f();
    for (int k = 0; k < 5; ++k) {
      vpImagePoint p = w.pixel_f(w.handle_front_f());
      p.set_u(p.get_u() + rng.normal(0.0, 2.0));
      p.set_v(p.get_v() + rng.normal(0.0, 2.0));
      SceneFrame f;
      f.cloud = w.cloud();
      f.wMk = w.wMk();
      const ClickPoint c = lift_click(w.cloud(), p);
      ASSERT_TRUE(c.ok()) << "seed " << seed;
      const std::optional<vpTranslationVector> n_k = w.surface_normal(c, f);
      ASSERT_TRUE(n_k) << "seed " << seed;
      EXPECT_NEAR(n_k->frobeniusNorm(), 1.0, 1e-9);
      const vpTranslationVector n = w.wMk().getRotationMatrix() * *n_k;
      const double h = std::hypot(n[0], n[1]);
      const double cos_angle = (n[0] * x_d[0] + n[1] * x_d[1]) / h;
      worst = std::max(worst, std::acos(std::min(1.0, cos_angle)));
      // The clicked point is on the handle: within its bar (2 x 12 x 2 cm) of its centre.
      const vpTranslationVector p_w = w.wMk() * c.p_k;
      const vpTranslationVector centre =
          w.handle_front_f() - vpTranslationVector(x_d[0], x_d[1], x_d[2]) * 0.01;
      EXPECT_LT((p_w - centre).frobeniusNorm(), 0.07) << "seed " << seed;
    }
  }
  std::printf("handle normal: worst %.2f deg from the drawer's axis over 25 clicks\n",
              worst * 180.0 / M_PI);
  EXPECT_LT(worst, 5.0 * M_PI / 180.0);
}

TEST(DisplayCompliantWorld, AlignFacesTheHandleAndGraspsItWithTheFingersAcrossTheBar) {
  CompliantWorld w;
  post(w, InputEvent::click(0, w.pixel_f(w.handle_front_f()).get_u(),
                            w.pixel_f(w.handle_front_f()).get_v()));
  ASSERT_EQ(w.ui->state(), "compliant/choose") << history(w);
  EXPECT_EQ(w.ui->compliant_action(), CompliantAction::PullPush);
  post(w, InputEvent::confirm(0));
  ASSERT_EQ(w.ui->state(), "compliant/align");
  ASSERT_TRUE(run_until(w, "compliant/adjust", 20.0)) << history(w);
  EXPECT_EQ(w.arm.grasped(), "drawer");
  // Facing it: the gripper's axis down, the fingers closing along the drawer's axis.
  const vpHomogeneousMatrix fMc = w.arm.fMt();
  EXPECT_LT(fMc[2][2], -0.99);
  const vpColVector x_d = w.drawer_axis_f();
  EXPECT_GT(std::abs(fMc[0][0] * x_d[0] + fMc[1][0] * x_d[1]), std::cos(5.0 * M_PI / 180.0));
  // The drawer barely moved while it was taken.
  EXPECT_LT(std::abs(w.drawer_opening()), 0.01);
}

TEST(DisplayCompliantBadInput, AClickWithoutDepthIsRefusedWithNoDepthAndTheArmStill) {
  CompliantWorld w;
  // The bottom-left corner sees nothing (the sensor's background): no depth within 6 px.
  ASSERT_FALSE(w.cloud().at(20, 460).valid());
  expect_refused_and_still(w, vpImagePoint(460, 20), DisplayStatus::NoDepth);
}

TEST(DisplayCompliantBadInput, AClickWithDepthButNoSurfaceNormalIsRefusedWithNoNormal) {
  CompliantWorld w;
  // A frame of a wall 1 m away filling the image: every pixel has depth, and PCL's
  // integral-image normals are NaN within their smoothing size (10 px) of the border.
  SceneFrame f;
  f.cloud = w.cloud();
  f.wMk = w.wMk();
  const vpCameraParameters& cam = *f.cloud.intrinsics;
  for (unsigned v = 0; v < f.cloud.height; ++v)
    for (unsigned u = 0; u < f.cloud.width; ++u) {
      perception::CloudPoint& q = f.cloud.at(u, v);
      q.z = 1.0f;
      q.x = float((u - cam.get_u0()) / cam.get_px());
      q.y = float((v - cam.get_v0()) / cam.get_py());
    }
  ASSERT_TRUE(w.ui->update_scene(f));
  expect_refused_and_still(w, vpImagePoint(2, 2), DisplayStatus::NoNormal);
  // The same frame's centre has a normal, facing the sensor: the click is taken.
  post(w, InputEvent::click(0, 320, 240));
  EXPECT_EQ(w.ui->state(), "compliant/choose") << history(w);
}

TEST(DisplayCompliantCancel, CancelInActiveCommandsZeroVelocityInTheSameCycleOnTheDynamicArm) {
  for (const CompliantAction action : {CompliantAction::PullPush, CompliantAction::Rotate}) {
    CompliantWorld w;
    const vpImagePoint p =
        w.pixel_f(action == CompliantAction::PullPush ? w.handle_front_f() : w.lid_top_f());
    post(w, InputEvent::click(0, p.get_u(), p.get_v()));
    ASSERT_EQ(w.ui->state(), "compliant/choose") << history(w);
    if (action == CompliantAction::Rotate) {
      // A joystick push held past the trigger's hold time toggles the action.
      const double end = w.loop->time() + 0.6;
      while (w.loop->time() < end) post(w, InputEvent::joystick(0, 0.9));
      post(w, InputEvent::joystick(0, 0.0));
    }
    ASSERT_EQ(w.ui->compliant_action(), action);
    post(w, InputEvent::confirm(0));
    ASSERT_TRUE(run_until(w, "compliant/adjust", 25.0)) << history(w);
    post(w, InputEvent::confirm(0));
    ASSERT_EQ(w.ui->state(), "compliant/active");
    // Running: the admittance moves the arm (the drawer slides, the lid turns past its
    // breakaway within a second and a half).
    for (int k = 0; k < 38; ++k) w.ui->step(*w.loop);
    ASSERT_EQ(w.ui->state(), "compliant/active") << history(w);
    EXPECT_GT(norm(w.commanded()), 1e-3) << to_string(action);
    const double moved = action == CompliantAction::PullPush ? w.drawer_opening() : w.lid_angle();
    EXPECT_GT(moved, 0.01) << to_string(action);

    const auto r = post(w, InputEvent::cancel(0));
    EXPECT_EQ(w.ui->state(), "compliant/adjust") << to_string(action);
    EXPECT_EQ(w.ui->status(), DisplayStatus::Stopped) << to_string(action);
    EXPECT_NE(r.status, vs::ServoStatus::Running) << to_string(action);
    EXPECT_EQ(norm(w.commanded()), 0.0) << to_string(action);
    // Zero velocity from then on; the grasp is kept, the object stops with the arm.
    const double at_cancel =
        action == CompliantAction::PullPush ? w.drawer_opening() : w.lid_angle();
    for (int k = 0; k < 25; ++k) {
      w.ui->step(*w.loop);
      EXPECT_EQ(norm(w.commanded()), 0.0) << to_string(action);
    }
    const double after = action == CompliantAction::PullPush ? w.drawer_opening() : w.lid_angle();
    EXPECT_LT(std::abs(after - at_cancel), action == CompliantAction::PullPush ? 0.01 : 0.05)
        << to_string(action);
    EXPECT_FALSE(w.arm.grasped().empty()) << to_string(action);
  }
}
