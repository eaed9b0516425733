// The display interface's modes driven by events on the simulated tabletop: the 1D list
// with a single trigger (steps, a spasm, dwell, the mode label as the last item, NaN),
// the mode cycle and its order, General Pick's point above the plane and its step-through
// trajectory, cancel from every state (the arm stopped in the same step), and Compliant's
// states.

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include <vistask/core/error.hpp>

#include "test_display_world.hpp"

using namespace vistask;
using namespace vistask::interfaces::display;
using vistask::test::DisplayWorld;

namespace {

DisplayParams starting_with(Mode first) {
  DisplayParams p;
  std::vector<Mode> c = default_mode_cycle();
  while (c.front() != first) std::rotate(c.begin(), c.begin() + 1, c.end());
  p.cycle = c;
  return p;
}

// One deliberate trigger: the stick pushed for 0.5 s, then released for 0.5 s.
void press(DisplayWorld& w) {
  w.hold_stick(0.9, 0.5);
  w.hold_stick(0.0, 0.5);
}

}  // namespace

TEST(DisplayList, TheTriggerStepsThroughTheObjectsLeftToRightThenTheLabel) {
  DisplayWorld w;
  ASSERT_EQ(w.ui->state(), "list/idle");
  const std::vector<std::size_t> order = w.ui->list_order();
  ASSERT_EQ(order.size(), w.frame.objects.size());
  for (std::size_t k = 1; k < order.size(); ++k)
    EXPECT_LE(w.object_pixel(order[k - 1]).get_u(), w.object_pixel(order[k]).get_u());
  // A dwell longer than the walk through the list, so that nothing is selected on the way.
  for (std::size_t k = 0; k < order.size(); ++k) {
    press(w);
    ASSERT_EQ(w.ui->state(), "list/browse") << w.trace();
    ASSERT_TRUE(w.ui->highlighted_object());
    EXPECT_EQ(*w.ui->highlighted_object(), order[k]);
    const ViewModel vm = w.ui->view();
    for (const Overlay& o : vm.of(OverlayKind::ObjectRing))
      EXPECT_EQ(o.colour, *o.index == order[k] ? OverlayColour::Red : OverlayColour::Green);
  }
  // After the objects, the mode label is the list's last item.
  press(w);
  EXPECT_FALSE(w.ui->highlighted_object());
  EXPECT_EQ(w.ui->view().of(OverlayKind::ModeLabel).at(0).colour, OverlayColour::Red);
  // Then the first object again.
  press(w);
  EXPECT_EQ(*w.ui->highlighted_object(), order[0]);
}

TEST(DisplayList, ASpasmDoesNotStepAndADwellSelectsThenCommitsAnApproach) {
  DisplayParams p;
  p.list_dwell = 2.0;
  DisplayWorld w(p);
  const vpColVector q0 = w.q();
  // A spasm: 2 s of 0.1 s jerks.
  for (int k = 0; k < 10; ++k) {
    w.hold_stick(1.0, 0.1);
    w.hold_stick(0.0, 0.1);
  }
  EXPECT_EQ(w.ui->state(), "list/idle") << w.trace();
  EXPECT_EQ(w.ui->trigger().steps(), 0u);
  // Two deliberate presses: the second object in the list, then a dwell selects it.
  press(w);
  press(w);
  const std::size_t chosen = w.ui->list_order()[1];
  ASSERT_EQ(*w.ui->highlighted_object(), chosen);
  ASSERT_TRUE(w.run_until("list/cursor", 100)) << w.trace();
  EXPECT_EQ(*w.ui->selected_object(), chosen);
  EXPECT_EQ(w.ui->status(), DisplayStatus::Selected);
  EXPECT_LT((w.q() - q0).frobeniusNorm(), 1e-12);  // selecting moved nothing
  // The approaches in turn: right, left, then top; the dwell commits top.
  press(w);
  EXPECT_EQ(w.ui->state(), "list/cursor_browse");
  EXPECT_EQ(*w.ui->highlighted_approach(), w.approach(Approach::Right));
  press(w);
  EXPECT_EQ(*w.ui->highlighted_approach(), w.approach(Approach::Left));
  press(w);
  EXPECT_EQ(*w.ui->highlighted_approach(), w.approach(Approach::Top));
  EXPECT_EQ(w.ui->view().of(OverlayKind::Reachability).at(0).colour, OverlayColour::Green);
  ASSERT_TRUE(w.run_until("list/move", 100)) << w.trace();
  EXPECT_EQ(*w.ui->committed_approach(), w.approach(Approach::Top));
  // The object modes run the trajectory through without pausing.
  ASSERT_TRUE(w.run_until("list/reached")) << w.trace();
  for (const auto& t : w.ui->history()) EXPECT_NE(t.to, "list/paused");
  EXPECT_LT((w.hand_w() - w.ui->cursor()[w.approach(Approach::Top)].p_w).frobeniusNorm(), 0.01);
}

TEST(DisplayList, SelectingTheLabelCyclesTheModeAndConfirmSelectsWithoutDwell) {
  DisplayParams p;
  p.list_dwell = 0.0;  // confirm only
  DisplayWorld w(p);
  for (std::size_t k = 0; k <= w.frame.objects.size(); ++k) press(w);
  EXPECT_FALSE(w.ui->highlighted_object());
  w.steps(100);  // no dwell: it waits
  EXPECT_EQ(w.ui->state(), "list/browse");
  w.post(InputEvent::confirm(0));
  EXPECT_EQ(w.ui->state(), "click/idle") << w.trace();
  EXPECT_EQ(w.ui->mode(), Mode::Click);
  EXPECT_EQ(w.ui->view().of(OverlayKind::ModeLabel).at(0).text, "2D click");
}

TEST(DisplayList, AJoystickStreamOfNanNeverStepsNorMovesTheArm) {
  DisplayWorld w;
  const vpColVector q0 = w.q();
  w.hold_stick(std::numeric_limits<double>::quiet_NaN(), 5.0);
  EXPECT_EQ(w.ui->state(), "list/idle");
  EXPECT_EQ(w.ui->trigger().steps(), 0u);
  EXPECT_GT(w.ui->trigger().invalid_samples(), 100u);
  EXPECT_LT((w.q() - q0).frobeniusNorm(), 1e-12);
}

TEST(DisplayModes, TheCycleGoesListClickPickPlaceCompliantAndWraps) {
  DisplayWorld w;
  const std::vector<std::pair<Mode, std::string>> expected = {
      {Mode::Click, "click/idle"},        {Mode::GeneralPick, "pick/idle"},
      {Mode::GeneralPlace, "place/idle"}, {Mode::Compliant, "compliant/idle"},
      {Mode::List, "list/idle"},
  };
  EXPECT_EQ(w.ui->mode(), Mode::List);
  for (const auto& [mode, state] : expected) {
    w.post(InputEvent::cycle(0));
    EXPECT_EQ(w.ui->mode(), mode);
    EXPECT_EQ(w.ui->state(), state);
    EXPECT_EQ(w.ui->view().of(OverlayKind::ModeLabel).at(0).text, to_string(mode));
  }
  // A click on the mode label (top right of the scene view) cycles too.
  const Overlay label = w.ui->view().of(OverlayKind::ModeLabel).at(0);
  EXPECT_DOUBLE_EQ(label.at.get_u() + label.width_px, double(w.frame.cloud.width));
  w.click(vpImagePoint(label.at.get_v() + 5, label.at.get_u() + 20));
  EXPECT_EQ(w.ui->state(), "click/idle");
  // From a selection (the cursor shown) as well.
  w.click(w.object_pixel(0));
  ASSERT_EQ(w.ui->state(), "click/cursor");
  w.post(InputEvent::cycle(0));
  EXPECT_EQ(w.ui->state(), "pick/idle");
  EXPECT_TRUE(w.ui->cursor().empty());
}

TEST(DisplayModes, ACycleWhileTheArmMovesIsIgnored) {
  DisplayWorld w(starting_with(Mode::Click));
  w.click(w.object_pixel(0));
  w.click(w.pixel_w(w.ui->cursor()[w.approach(Approach::Top)].p_w));
  ASSERT_EQ(w.ui->state(), "click/move");
  w.steps(5);
  w.post(InputEvent::cycle(0));
  EXPECT_EQ(w.ui->state(), "click/move");
  EXPECT_EQ(w.ui->mode(), Mode::Click);
}

TEST(DisplayModes, ACycleOrderWithARepeatedModeOrMissingHooksIsRefused) {
  DisplayParams p;
  p.cycle = {Mode::List, Mode::Click, Mode::List};
  try {
    DisplayWorld w(p);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'1D list' twice"), std::string::npos) << e.what();
  }
  p.cycle.clear();
  EXPECT_THROW(p.validate(), Error);
  p = {};
  p.step_length = 0.0;
  EXPECT_THROW(p.validate(), Error);
  DisplayHooks h;
  try {
    DisplayInterface ui(h);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("hand_w"), std::string::npos);
  }
}

TEST(DisplayGeneralPick, AClickGivesAPointAboveThePlaneAndTheTrajectoryIsSteppedThrough) {
  DisplayWorld w(starting_with(Mode::GeneralPick));
  ASSERT_TRUE(w.frame.plane);
  // A click on the bare table next to object 0, 8 cm towards the robot.
  const vpTranslationVector o_w = w.frame.wMk * w.frame.objects[0].centroid;
  const vpTranslationVector table_w(o_w[0] - 0.08, o_w[1], w.scene.table_z);
  w.click(w.pixel_w(table_w));
  ASSERT_EQ(w.ui->state(), "pick/cursor") << w.trace();
  ASSERT_TRUE(w.ui->target());
  EXPECT_FALSE(w.ui->selected_object());
  // The target: the clicked point pick_offset above the table, along its normal.
  const vpTranslationVector t = w.ui->target()->point_w;
  EXPECT_NEAR(t[2], w.scene.table_z + w.ui->params().pick_offset, 0.01);
  EXPECT_NEAR(t[0], table_w[0], 0.01);
  EXPECT_NEAR(t[1], table_w[1], 0.01);
  EXPECT_NEAR(w.ui->target()->normal_w[2], 1.0, 0.01);

  // Commit top by hover and confirm.
  w.hover(w.pixel_w(w.ui->cursor()[w.approach(Approach::Top)].p_w));
  w.post(InputEvent::confirm(0));
  ASSERT_EQ(w.ui->state(), "pick/move") << w.trace();
  const std::size_t n = w.ui->trajectory().size();
  ASSERT_GE(n, 3u);
  // Each step ends paused, the arm still, until a confirm (or a trigger) moves one more.
  for (std::size_t k = 1; k < n; ++k) {
    ASSERT_TRUE(w.run_until("pick/paused")) << w.trace();
    EXPECT_EQ(w.ui->next_waypoint(), k);
    EXPECT_LT((w.hand_w() - w.ui->trajectory()[k - 1].p_w).frobeniusNorm(), 0.01);
    const vpColVector q = w.q();
    w.steps(25);
    EXPECT_LT((w.q() - q).frobeniusNorm(), 1e-12);
    EXPECT_EQ(w.ui->state(), "pick/paused");
    EXPECT_EQ(w.ui->view().robot,
              "paused after step " + std::to_string(k) + " of " + std::to_string(n));
    if (k % 2)
      w.post(InputEvent::confirm(0));
    else
      press(w);
    EXPECT_EQ(w.ui->state(), "pick/move");
  }
  ASSERT_TRUE(w.run_until("pick/reached")) << w.trace();
  EXPECT_LT((w.hand_w() - w.ui->cursor()[w.approach(Approach::Top)].p_w).frobeniusNorm(), 0.01);
}

TEST(DisplayGeneralPlace, ThePlaceOffsetIsItsOwn) {
  DisplayWorld w(starting_with(Mode::GeneralPlace));
  const vpTranslationVector o_w = w.frame.wMk * w.frame.objects[0].centroid;
  w.click(w.pixel_w(vpTranslationVector(o_w[0] - 0.08, o_w[1], w.scene.table_z)));
  ASSERT_EQ(w.ui->state(), "place/cursor") << w.trace();
  EXPECT_NEAR(w.ui->target()->point_w[2], w.scene.table_z + w.ui->params().place_offset, 0.01);
  EXPECT_EQ(w.ui->target()->mode, Mode::GeneralPlace);
}

TEST(DisplayCancel, CancelStopsTheArmInTheSameStepFromEveryState) {
  // Cancel in each state of the pick: the cursor, mid-move, paused, reached, mid-finish.
  for (const std::string at : {"cursor", "move", "paused", "reached", "finish"}) {
    DisplayWorld w(starting_with(Mode::GeneralPick));
    const vpTranslationVector o_w = w.frame.wMk * w.frame.objects[0].centroid;
    w.click(w.pixel_w(vpTranslationVector(o_w[0] - 0.08, o_w[1], w.scene.table_z)));
    ASSERT_EQ(w.ui->state(), "pick/cursor");
    if (at != "cursor") {
      w.click(w.pixel_w(w.ui->cursor()[w.approach(Approach::Top)].p_w));
      ASSERT_EQ(w.ui->state(), "pick/move");
      if (at == "move") {
        const vpColVector q = w.q();
        w.steps(8);
        EXPECT_GT((w.q() - q).frobeniusNorm(), 1e-3);  // moving when the cancel comes
      } else {
        ASSERT_TRUE(w.run_until("pick/paused"));
        if (at != "paused") {
          while (w.ui->state() == "pick/paused" || w.ui->state() == "pick/move") {
            if (w.ui->state() == "pick/paused") w.post(InputEvent::confirm(0));
            w.ui->step(w.loop);
          }
          ASSERT_EQ(w.ui->state(), "pick/reached") << w.trace();
          if (at == "finish") {
            w.post(InputEvent::confirm(0));
            w.steps(5);
          }
        }
      }
    }
    ASSERT_EQ(w.ui->state(), "pick/" + at) << w.trace();
    const vpColVector q_before = w.q();
    const auto r = w.post(InputEvent::cancel(0));
    // The cancel's own step commands nothing.
    EXPECT_LT((w.q() - q_before).frobeniusNorm(), 1e-12) << at;
    EXPECT_EQ(w.ui->state(), "pick/idle") << at;
    EXPECT_EQ(w.ui->status(), DisplayStatus::Stopped) << at;
    EXPECT_NE(r.status, vs::ServoStatus::Running) << at;
    // Zero velocity from that step on: the joints do not move.
    const vpColVector q = w.q();
    w.steps(25);
    EXPECT_LT((w.q() - q).frobeniusNorm(), 1e-12) << at;
    EXPECT_FALSE(w.ui->target()) << at;
    EXPECT_TRUE(w.ui->trajectory().empty()) << at;
  }
}

TEST(DisplayCompliant, TheStatesSelectChooseAlignAdjustAndRunWithTheirHooks) {
  // The surface normal: the table plane's, in k (the real system uses integral normals);
  // align: the hand 20 cm out along the normal; run: 5 cm further (a stand-in for the
  // admittance stage the dynamic arm gives).
  DisplayHooks extra;
  extra.surface_normal = [](const ClickPoint&, const SceneFrame& f) {
    return f.plane ? std::optional<vpTranslationVector>(f.plane->normal) : std::nullopt;
  };
  DisplayWorld* world = nullptr;
  extra.compliant_align = [&world](const CompliantTarget& t) {
    return world->to_point(t.point_w + t.normal_w * 0.20);
  };
  std::vector<CompliantAction> ran;
  extra.compliant_run = [&world, &ran](const CompliantTarget& t, CompliantAction a) {
    ran.push_back(a);
    return world->to_point(t.point_w + t.normal_w * 0.25);
  };
  DisplayWorld w(starting_with(Mode::Compliant), 2, extra);
  world = &w;
  const vpTranslationVector o_w = w.frame.wMk * w.frame.objects[0].centroid;
  w.click(w.pixel_w(vpTranslationVector(o_w[0] - 0.08, o_w[1], w.scene.table_z)));
  ASSERT_EQ(w.ui->state(), "compliant/choose") << w.trace();
  ASSERT_TRUE(w.ui->compliant_target());
  EXPECT_NEAR(w.ui->compliant_target()->normal_w[2], 1.0, 0.01);
  EXPECT_EQ(w.ui->compliant_action(), CompliantAction::PullPush);
  press(w);
  EXPECT_EQ(w.ui->compliant_action(), CompliantAction::Rotate);
  EXPECT_EQ(w.ui->view().of(OverlayKind::CompliantAction).at(0).text, "rotate");
  w.post(InputEvent::confirm(0));
  EXPECT_EQ(w.ui->state(), "compliant/align");
  ASSERT_TRUE(w.run_until("compliant/adjust")) << w.trace();
  w.post(InputEvent::confirm(0));
  EXPECT_EQ(w.ui->state(), "compliant/active");
  w.steps(5);
  // Cancel in the compliant action stops it and keeps the target, to adjust and repeat.
  w.post(InputEvent::cancel(0));
  EXPECT_EQ(w.ui->state(), "compliant/adjust");
  EXPECT_EQ(w.ui->status(), DisplayStatus::Stopped);
  EXPECT_TRUE(w.ui->compliant_target());
  const vpColVector q = w.q();
  w.steps(10);
  EXPECT_LT((w.q() - q).frobeniusNorm(), 1e-12);
  w.post(InputEvent::confirm(0));
  ASSERT_TRUE(w.run_until("compliant/adjust")) << w.trace();
  EXPECT_EQ(w.ui->status(), DisplayStatus::Finished);
  EXPECT_EQ(ran, (std::vector<CompliantAction>{CompliantAction::Rotate, CompliantAction::Rotate}));
  w.post(InputEvent::cancel(0));
  EXPECT_EQ(w.ui->state(), "compliant/idle");
  EXPECT_FALSE(w.ui->compliant_target());
}

TEST(DisplayCompliant, WithoutItsHooksTheModeRefusesOrFailsWithTheArmStill) {
  DisplayWorld w(starting_with(Mode::Compliant));
  const vpColVector q0 = w.q();
  w.click(w.object_pixel(0));
  EXPECT_EQ(w.ui->state(), "compliant/idle");
  EXPECT_EQ(w.ui->status(), DisplayStatus::NoNormal);

  DisplayHooks extra;
  extra.surface_normal = [](const ClickPoint&, const SceneFrame&) {
    return std::optional<vpTranslationVector>(vpTranslationVector(0, 0, -1));
  };
  DisplayWorld v(starting_with(Mode::Compliant), 2, extra);
  v.click(v.object_pixel(0));
  ASSERT_EQ(v.ui->state(), "compliant/choose");
  v.post(InputEvent::confirm(0));
  v.steps(2);
  EXPECT_EQ(v.ui->state(), "compliant/idle") << v.trace();
  EXPECT_EQ(v.ui->status(), DisplayStatus::Failed);
  EXPECT_NE(v.ui->status_text().find("compliant_align"), std::string::npos) << v.ui->status_text();
  EXPECT_LT((v.q() - q0).frobeniusNorm(), 1e-12);
}

TEST(DisplayCompliant, ASingleTriggerUserEntersSelectsChoosesAndRunsWithoutAClick) {
  // A cycle of the two modes a single trigger drives: the 1D list's label leads to
  // Compliant, where the objects are stepped through and a dwell takes each choice.
  DisplayParams p;
  p.cycle = {Mode::List, Mode::Compliant};
  DisplayHooks extra;
  extra.surface_normal = [](const ClickPoint&, const SceneFrame& f) {
    return f.plane ? std::optional<vpTranslationVector>(f.plane->normal) : std::nullopt;
  };
  DisplayWorld* world = nullptr;
  std::vector<CompliantAction> ran;
  extra.compliant_align = [&world](const CompliantTarget& t) {
    return world->to_point(t.point_w + t.normal_w * 0.20);
  };
  extra.compliant_run = [&world, &ran](const CompliantTarget& t, CompliantAction a) {
    ran.push_back(a);
    return world->to_point(t.point_w + t.normal_w * 0.25);
  };
  DisplayWorld w(p, 2, extra);
  world = &w;
  const vpColVector q0 = w.q();
  for (std::size_t k = 0; k <= w.frame.objects.size(); ++k) press(w);  // to the label
  ASSERT_TRUE(w.run_until("compliant/idle", 100)) << w.trace();
  press(w);
  EXPECT_EQ(w.ui->state(), "compliant/browse");
  const std::size_t first = w.ui->list_order().front();
  EXPECT_EQ(*w.ui->highlighted_object(), first);
  ASSERT_TRUE(w.run_until("compliant/choose", 100)) << w.trace();
  // The surface seen at the object's centroid pixel, lifted through the depth.
  ASSERT_TRUE(w.ui->compliant_target() && w.ui->last_click());
  const vpImagePoint c = w.object_pixel(first);
  EXPECT_LE(std::hypot(w.ui->last_click()->u - c.get_u(), w.ui->last_click()->v - c.get_v()),
            w.ui->params().click.search_radius_px + 1.0);
  EXPECT_LT((w.q() - q0).frobeniusNorm(), 1e-12);  // nothing moved yet
  // Waiting in choose does not start the arm; a step toggles, then the dwell takes it.
  w.steps(100);
  EXPECT_EQ(w.ui->state(), "compliant/choose");
  press(w);
  EXPECT_EQ(w.ui->compliant_action(), CompliantAction::Rotate);
  ASSERT_TRUE(w.run_until("compliant/align", 100)) << w.trace();
  ASSERT_TRUE(w.run_until("compliant/adjust")) << w.trace();
  press(w);
  EXPECT_EQ(w.ui->state(), "compliant/active");
  ASSERT_TRUE(w.run_until("compliant/adjust")) << w.trace();
  EXPECT_EQ(w.ui->status(), DisplayStatus::Finished);
  EXPECT_EQ(ran, (std::vector<CompliantAction>{CompliantAction::Rotate}));
}
