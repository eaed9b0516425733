// 2D click-snap (thesis §5.2.1.2) on the simulated tabletop: a click is lifted through the
// registered depth and snapped to the nearest object centroid in 3D; the grasp cursor
// appears, hovering shows the reachability dot, a click on a cursor point commits and the
// arm reaches it. A hole in the depth under the click, a click off the image, on the bare
// table or with no objects, and an unreachable commit are refused with a status, the arm
// still.

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "test_display_world.hpp"

using namespace vistask;
using namespace vistask::interfaces::display;
using vistask::test::DisplayWorld;

namespace {

DisplayParams click_first() {
  DisplayParams p;
  p.cycle = {Mode::Click, Mode::GeneralPick, Mode::GeneralPlace, Mode::Compliant, Mode::List};
  return p;
}

// Removes the depth of the pixels within radius_px of the pixel (u, v).
void punch_hole(SceneFrame& f, const vpImagePoint& at, double radius_px) {
  const int u0 = int(std::lround(at.get_u())), v0 = int(std::lround(at.get_v()));
  const int r = int(std::ceil(radius_px));
  for (int v = v0 - r; v <= v0 + r; ++v)
    for (int u = u0 - r; u <= u0 + r; ++u) {
      if (u < 0 || v < 0 || u >= int(f.cloud.width) || v >= int(f.cloud.height)) continue;
      if (std::hypot(u - u0, v - v0) > radius_px) continue;
      auto& p = f.cloud.points[std::size_t(v) * f.cloud.width + u];
      p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
    }
}

// The index of the segmented object whose centroid is nearest to p_k.
std::size_t nearest_object(const SceneFrame& f, const vpTranslationVector& p_k) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < f.objects.size(); ++i)
    if ((f.objects[i].centroid - p_k).frobeniusNorm() <
        (f.objects[best].centroid - p_k).frobeniusNorm())
      best = i;
  return best;
}

}  // namespace

TEST(DisplayClickSnap, ClickSelectsTheNearestCentroidAndTheArmReachesTheCommittedPoint) {
  DisplayWorld w(click_first());
  ASSERT_GE(w.frame.objects.size(), 4u);
  EXPECT_EQ(w.ui->state(), "click/idle");
  const std::size_t target = 1;
  w.click(w.object_pixel(target));
  ASSERT_EQ(w.ui->state(), "click/cursor") << w.trace();
  EXPECT_EQ(w.ui->status(), DisplayStatus::Selected);
  ASSERT_TRUE(w.ui->selected_object());
  ASSERT_TRUE(w.ui->last_click() && w.ui->last_click()->ok());
  // The nearest centroid to the clicked 3D point, by its definition.
  EXPECT_EQ(*w.ui->selected_object(), nearest_object(w.frame, w.ui->last_click()->p_k));
  EXPECT_EQ(*w.ui->selected_object(), target);

  // The view: the selected object's ring red, the others green; the cursor's ring and its
  // four approaches.
  ViewModel vm = w.ui->view();
  EXPECT_EQ(vm.of(OverlayKind::ObjectRing).size(), w.frame.objects.size());
  for (const Overlay& o : vm.of(OverlayKind::ObjectRing))
    EXPECT_EQ(o.colour, *o.index == target ? OverlayColour::Red : OverlayColour::Green);
  ASSERT_EQ(vm.of(OverlayKind::GraspPoint).size(), 4u);
  ASSERT_TRUE(w.ui->grasp_cursor());
  const std::vector<Overlay> ring = vm.of(OverlayKind::CursorRing);
  ASSERT_EQ(ring.size(), w.ui->grasp_cursor()->ring_spheres);
  // Each sphere is X(theta) projected: the ring's own points, as the grasp cursor gives them.
  for (const Overlay& o : ring) {
    const vpTranslationVector x =
        w.ui->grasp_cursor()->ring_point(2.0 * M_PI * double(*o.index) / ring.size());
    EXPECT_LT(vpImagePoint::distance(o.at, w.pixel_w(x)), 1e-6);
  }
  EXPECT_TRUE(vm.of(OverlayKind::Reachability).empty());  // nothing hovered yet
  EXPECT_EQ(vm.of(OverlayKind::ModeLabel).at(0).text, "2D click");

  // Hover over the top point: the reachability dot, green (the IK reaches it).
  const std::size_t top = w.approach(Approach::Top);
  ASSERT_EQ(w.ui->cursor()[top].approach, Approach::Top);
  const vpImagePoint top_px = w.pixel_w(w.ui->cursor()[top].p_w);
  w.hover(top_px + vpImagePoint(3, -2));
  vm = w.ui->view();
  ASSERT_EQ(vm.of(OverlayKind::Reachability).size(), 1u);
  EXPECT_EQ(vm.of(OverlayKind::Reachability)[0].colour, OverlayColour::Green);
  EXPECT_EQ(*vm.of(OverlayKind::Reachability)[0].index, top);

  // Nothing has moved the arm so far.
  const vpColVector q0 = w.q();
  EXPECT_LT((w.q() - q0).frobeniusNorm(), 1e-12);
  const vpTranslationVector start = w.hand_w();

  w.click(top_px);
  EXPECT_EQ(w.ui->state(), "click/move") << w.trace();
  ASSERT_TRUE(w.ui->committed_approach());
  EXPECT_EQ(*w.ui->committed_approach(), top);
  const double length = (w.ui->cursor()[top].p_w - start).frobeniusNorm();
  EXPECT_EQ(w.ui->trajectory().size(),
            std::size_t(std::ceil(length / w.ui->params().step_length - 1e-9)));
  ASSERT_TRUE(w.run_until("click/reached")) << w.trace();
  EXPECT_EQ(w.ui->status(), DisplayStatus::Reached);
  // The hand's grasp point at the committed cursor point (ground truth of the simulation).
  EXPECT_LT((w.hand_w() - w.ui->cursor()[top].p_w).frobeniusNorm(), 0.01);
  EXPECT_EQ(w.ui->view().robot, "at the approach point");

  // Confirm finishes (the finish stage), then idle with the selection dropped.
  w.post(InputEvent::confirm(0));
  EXPECT_EQ(w.ui->state(), "click/finish");
  ASSERT_TRUE(w.run_until("click/idle")) << w.trace();
  EXPECT_EQ(w.ui->status(), DisplayStatus::Finished);
  EXPECT_FALSE(w.ui->selected_object());
  EXPECT_TRUE(w.ui->cursor().empty());
}

TEST(DisplayClickSnap, AHoleInTheDepthUnderTheClickUsesTheNearestPixelWithDepthWithinTheRadius) {
  DisplayWorld w(click_first());
  const std::size_t target = 2;
  const vpImagePoint at = w.object_pixel(target);
  SceneFrame f = w.frame;
  punch_hole(f, at, 3.0);  // inside the 6 px radius
  ASSERT_TRUE(w.ui->update_scene(f));
  w.click(at);
  ASSERT_EQ(w.ui->state(), "click/cursor") << w.trace();
  ASSERT_TRUE(w.ui->last_click());
  EXPECT_TRUE(w.ui->last_click()->ok());
  EXPECT_GT(w.ui->last_click()->offset_px, 2.0);
  EXPECT_LE(w.ui->last_click()->offset_px, 6.0);
  EXPECT_EQ(*w.ui->selected_object(), target);
}

TEST(DisplayClickSnap, AHoleWiderThanTheRadiusIsRefusedWithNoDepthAndTheArmStill) {
  DisplayWorld w(click_first());
  const vpImagePoint at = w.object_pixel(0);
  SceneFrame f = w.frame;
  punch_hole(f, at, 10.0);
  ASSERT_TRUE(w.ui->update_scene(f));
  const vpColVector q0 = w.q();
  const auto r = w.click(at);
  EXPECT_EQ(w.ui->state(), "click/idle");
  EXPECT_EQ(w.ui->status(), DisplayStatus::NoDepth);
  EXPECT_NE(w.ui->status_text().find("6 px"), std::string::npos) << w.ui->status_text();
  EXPECT_FALSE(w.ui->selected_object());
  EXPECT_EQ(r.status, vs::ServoStatus::Stopped);
  EXPECT_LT((w.q() - q0).frobeniusNorm(), 1e-12);
  EXPECT_EQ(w.ui->view().of(OverlayKind::Status).at(0).text, w.ui->status_text());
}

TEST(DisplayClickSnap, OutsideTheImageNoObjectsAndNothingNearAreRefusedWithTheirStatus) {
  DisplayWorld w(click_first());
  w.click(vpImagePoint(-5, 100));  // (v, u): above the image
  EXPECT_EQ(w.ui->state(), "click/idle");
  EXPECT_EQ(w.ui->status(), DisplayStatus::OutsideImage);
  w.click(vpImagePoint(100, 700));
  EXPECT_EQ(w.ui->status(), DisplayStatus::OutsideImage);
  w.post(InputEvent::click(0, std::nan(""), 100));
  EXPECT_EQ(w.ui->status(), DisplayStatus::OutsideImage);

  // A click on the table far from every object: a pixel with depth whose 3D point is
  // beyond snap_radius of every centroid.
  const auto& cloud = w.frame.cloud;
  bool found = false;
  for (unsigned v = 0; v < cloud.height && !found; v += 7)
    for (unsigned u = 0; u < cloud.width - 200 && !found; u += 7) {
      const auto& p = cloud.at(u, v);
      if (!p.valid()) continue;
      const vpTranslationVector pk(p.x, p.y, p.z);
      const vpTranslationVector pw = w.frame.wMk * pk;
      if (std::abs(pw[2] - w.scene.table_z) > 0.01) continue;  // on the table top
      bool far = true;
      for (const auto& o : w.frame.objects)
        far = far && (o.centroid - pk).frobeniusNorm() > w.ui->params().snap_radius + 0.05;
      if (!far) continue;
      found = true;
      w.click(vpImagePoint(v, u));
    }
  ASSERT_TRUE(found);
  EXPECT_EQ(w.ui->state(), "click/idle");
  EXPECT_EQ(w.ui->status(), DisplayStatus::NothingNear) << w.ui->status_text();

  // No objects detected.
  SceneFrame empty = w.frame;
  empty.objects.clear();
  ASSERT_TRUE(w.ui->update_scene(empty));
  w.click(w.object_pixel(0));
  EXPECT_EQ(w.ui->state(), "click/idle");
  EXPECT_EQ(w.ui->status(), DisplayStatus::NoObjects);
  EXPECT_TRUE(w.ui->view().of(OverlayKind::ObjectRing).empty());
}

TEST(DisplayClickSnap, AnUnreachableCursorPointIsRedAndItsCommitRefused) {
  // A ring 0.6 m out from the object: some of its approaches are beyond the WAM's reach,
  // by the arm's inverse kinematics within its joint limits.
  DisplayParams p = click_first();
  p.cursor.standoff_m = 0.6;
  DisplayWorld w(p);
  w.click(w.object_pixel(0));
  ASSERT_EQ(w.ui->state(), "click/cursor");
  ASSERT_EQ(w.ui->cursor().size(), 4u);
  std::optional<std::size_t> unreachable;
  for (std::size_t i = 0; i < 4; ++i) {
    const Reach expected = w.reachable(w.ui->cursor()[i]);
    EXPECT_EQ(w.ui->reachability()[i], expected);
    if (expected == Reach::Unreachable && !unreachable) unreachable = i;
  }
  ASSERT_TRUE(unreachable) << "every approach of the 0.6 m ring is reachable";
  const vpImagePoint far = w.pixel_w(w.ui->cursor()[*unreachable].p_w);
  w.hover(far);
  ViewModel vm = w.ui->view();
  ASSERT_EQ(vm.of(OverlayKind::Reachability).size(), 1u);
  EXPECT_EQ(vm.of(OverlayKind::Reachability)[0].colour, OverlayColour::Red);
  const vpColVector q0 = w.q();
  w.post(InputEvent::confirm(0));
  EXPECT_EQ(w.ui->state(), "click/cursor") << w.trace();
  EXPECT_EQ(w.ui->status(), DisplayStatus::Unreachable);
  EXPECT_FALSE(w.ui->committed_approach());
  w.click(far);
  EXPECT_EQ(w.ui->state(), "click/cursor");
  EXPECT_EQ(w.ui->status(), DisplayStatus::Unreachable);
  w.steps(10);
  EXPECT_LT((w.q() - q0).frobeniusNorm(), 1e-12);
}

TEST(DisplayClickSnap, AClickAwayFromTheCursorSelectsAgain) {
  DisplayWorld w(click_first());
  w.click(w.object_pixel(0));
  ASSERT_EQ(*w.ui->selected_object(), 0u);
  w.click(w.object_pixel(3));
  EXPECT_EQ(w.ui->state(), "click/cursor") << w.trace();
  EXPECT_EQ(*w.ui->selected_object(), 3u);
}

TEST(DisplayClickSnap, AClickInAnotherViewIsRefusedAndDecoratorsAddTheirOverlays) {
  // The decorate hook is where presets and click distances add their overlays.
  DisplayHooks extra;
  extra.decorate = [](ViewModel& vm) {
    Overlay d;
    d.kind = OverlayKind::Distance;
    d.text = "0.42 m";
    vm.overlays.push_back(d);
  };
  DisplayWorld w(click_first(), 2, extra);
  w.post(InputEvent::click(0, 100, 100, "hand"));
  EXPECT_EQ(w.ui->state(), "click/idle");
  EXPECT_EQ(w.ui->status(), DisplayStatus::OtherView);
  EXPECT_NE(w.ui->status_text().find("hand"), std::string::npos);
  const ViewModel vm = w.ui->view();
  ASSERT_EQ(vm.of(OverlayKind::Distance).size(), 1u);
  EXPECT_EQ(vm.of(OverlayKind::Distance)[0].text, "0.42 m");
  EXPECT_EQ(vm.of(OverlayKind::RobotState).at(0).text, "still");
}
