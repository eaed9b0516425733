// The view model drawn on a view's image (display/view_image.hpp): each overlay in its
// colour at the pixels the header states, the overlays of another view left out, shapes
// partly or wholly off the image clipped, an empty image refused.

#include <cmath>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include <vistask/core/error.hpp>
#include <vistask/interfaces/display/view_image.hpp>
#include <vistask/report/overlay.hpp>

using namespace vistask;
using namespace vistask::interfaces::display;

namespace {

const vpRGBa kBackground(40, 40, 40);

vpImage<vpRGBa> grey_image(unsigned width = 320, unsigned height = 240) {
  return vpImage<vpRGBa>(height, width, kBackground);
}

Overlay make(OverlayKind kind, OverlayColour colour, double u, double v, double radius = 0.0) {
  Overlay o;
  o.kind = kind;
  o.colour = colour;
  o.at.set_uv(u, v);
  o.radius_px = radius;
  return o;
}

bool is(const vpRGBa& p, OverlayColour c) {
  const vpColor e = overlay_colour(c);
  return p.R == e.R && p.G == e.G && p.B == e.B;
}

::testing::AssertionResult pixel_is(const vpImage<vpRGBa>& I, double u, double v, OverlayColour c) {
  const vpRGBa& p = I[static_cast<unsigned>(v)][static_cast<unsigned>(u)];
  if (is(p, c)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "pixel (" << u << ", " << v << ") is (" << int(p.R) << ", " << int(p.G) << ", "
         << int(p.B) << "), not " << to_string(c);
}

bool untouched(const vpImage<vpRGBa>& I, double u, double v) {
  const vpRGBa& p = I[static_cast<unsigned>(v)][static_cast<unsigned>(u)];
  return p.R == kBackground.R && p.G == kBackground.G && p.B == kBackground.B;
}

// The number of pixels in the box [u0, u1) x [v0, v1) that differ from the background.
int changed(const vpImage<vpRGBa>& I, unsigned u0, unsigned v0, unsigned u1, unsigned v1) {
  int n = 0;
  for (unsigned v = v0; v < v1; ++v)
    for (unsigned u = u0; u < u1; ++u) n += !untouched(I, u, v);
  return n;
}

}  // namespace

TEST(ViewImage, RingsAreDrawnOnTheirRadiusInTheirColourAndLeaveTheInside) {
  ViewModel vm;
  vm.overlays.push_back(make(OverlayKind::ObjectRing, OverlayColour::Green, 80, 100, 20));
  Overlay sel = make(OverlayKind::ObjectRing, OverlayColour::Red, 200, 100, 25);
  sel.highlighted = true;
  vm.overlays.push_back(sel);
  const vpImage<vpRGBa> I = render_view(grey_image(), vm);
  for (const auto& [u, v, r, c] : {std::tuple{80.0, 100.0, 20.0, OverlayColour::Green},
                                   std::tuple{200.0, 100.0, 25.0, OverlayColour::Red}}) {
    EXPECT_TRUE(pixel_is(I, u + r, v, c));
    EXPECT_TRUE(pixel_is(I, u - r, v, c));
    EXPECT_TRUE(pixel_is(I, u, v + r, c));
    EXPECT_TRUE(pixel_is(I, u, v - r, c));
    // 3 px thick, centred on the radius: r +- 1 is the ring, r +- 3 is not.
    EXPECT_TRUE(pixel_is(I, u + r + 1, v, c));
    EXPECT_TRUE(pixel_is(I, u + r - 1, v, c));
    EXPECT_TRUE(untouched(I, u + r + 3, v));
    EXPECT_TRUE(untouched(I, u + r - 3, v));
    EXPECT_TRUE(untouched(I, u, v));  // the object itself stays visible
  }
  // The ring's thickness is a parameter.
  RenderParams thick;
  thick.ring_thickness_px = 7.0;
  const vpImage<vpRGBa> J = render_view(grey_image(), vm, kSceneView, thick);
  EXPECT_TRUE(pixel_is(J, 80 + 20 + 3, 100, OverlayColour::Green));
  EXPECT_TRUE(untouched(J, 80 + 20 + 5, 100));
}

TEST(ViewImage, TheCursorRingIsDrawnUnderItsApproaches) {
  ViewModel vm;
  vm.overlays.push_back(make(OverlayKind::CursorRing, OverlayColour::Blue, 100, 60, 3));
  vm.overlays.push_back(make(OverlayKind::CursorRing, OverlayColour::Blue, 130, 60, 3));
  vm.overlays.push_back(make(OverlayKind::GraspPoint, OverlayColour::Purple, 130, 60, 6));
  const vpImage<vpRGBa> I = render_view(grey_image(), vm);
  EXPECT_TRUE(pixel_is(I, 100, 60, OverlayColour::Blue));
  EXPECT_TRUE(pixel_is(I, 100 + 3, 60, OverlayColour::Blue));
  EXPECT_TRUE(untouched(I, 100 + 5, 60));
  // A sphere under an approach's dot is hidden by it.
  EXPECT_TRUE(pixel_is(I, 130, 60, OverlayColour::Purple));
}

TEST(ViewImage, GraspPointsReachabilityClickPointAndStepsAreFilledDiscs) {
  ViewModel vm;
  Overlay top = make(OverlayKind::GraspPoint, OverlayColour::Blue, 100, 60, 6);
  top.highlighted = true;
  top.index = 1;
  vm.overlays.push_back(top);
  vm.overlays.push_back(make(OverlayKind::GraspPoint, OverlayColour::Purple, 40, 60, 6));
  // The reachability dot sits on the highlighted grasp point, drawn over it.
  vm.overlays.push_back(make(OverlayKind::Reachability, OverlayColour::Green, 100, 60, 4));
  vm.overlays.push_back(make(OverlayKind::ClickPoint, OverlayColour::Red, 160, 60, 4));
  vm.overlays.push_back(make(OverlayKind::Reachability, OverlayColour::Grey, 220, 60, 4));
  const vpImage<vpRGBa> I = render_view(grey_image(), vm);

  EXPECT_TRUE(pixel_is(I, 100, 60, OverlayColour::Green));      // the dot's centre
  EXPECT_TRUE(pixel_is(I, 100 + 4, 60, OverlayColour::Green));  // its edge
  EXPECT_TRUE(pixel_is(I, 100 + 5, 60, OverlayColour::Blue));   // the grasp point around it
  EXPECT_TRUE(pixel_is(I, 100, 60 - 6, OverlayColour::Blue));
  // Highlighted: a white ring at radius + 3.
  EXPECT_TRUE(pixel_is(I, 100 + 9, 60, OverlayColour::White));
  EXPECT_TRUE(pixel_is(I, 100, 60 + 9, OverlayColour::White));
  EXPECT_TRUE(untouched(I, 100 + 7, 60));
  EXPECT_TRUE(untouched(I, 100 + 11, 60));
  // A side grasp point, not highlighted: purple, no white ring.
  EXPECT_TRUE(pixel_is(I, 40, 60, OverlayColour::Purple));
  EXPECT_TRUE(pixel_is(I, 40 + 6, 60, OverlayColour::Purple));
  EXPECT_TRUE(untouched(I, 40 + 9, 60));
  EXPECT_TRUE(pixel_is(I, 160, 60, OverlayColour::Red));
  EXPECT_TRUE(untouched(I, 160 + 6, 60));
  EXPECT_TRUE(pixel_is(I, 220, 60, OverlayColour::Grey));

  // A red (unreachable) dot.
  ViewModel red;
  red.overlays.push_back(make(OverlayKind::Reachability, OverlayColour::Red, 50, 50, 4));
  EXPECT_TRUE(pixel_is(render_view(grey_image(), red), 50, 50, OverlayColour::Red));
}

TEST(ViewImage, TrajectoryStepsAreJoinedInOrderAndTheNextOneIsHighlighted) {
  ViewModel vm;
  for (std::size_t k = 0; k < 3; ++k) {
    Overlay s = make(OverlayKind::TrajectoryStep, OverlayColour::Yellow, 60.0 + 80.0 * k, 120, 3);
    s.index = k;
    s.highlighted = k == 1;
    vm.overlays.push_back(s);
  }
  const vpImage<vpRGBa> I = render_view(grey_image(), vm);
  for (double u : {60.0, 140.0, 220.0}) EXPECT_TRUE(pixel_is(I, u, 120, OverlayColour::Yellow));
  EXPECT_TRUE(pixel_is(I, 100, 120, OverlayColour::Yellow));  // the segment between 0 and 1
  EXPECT_TRUE(pixel_is(I, 180, 120, OverlayColour::Yellow));  // between 1 and 2
  EXPECT_TRUE(untouched(I, 100, 123));
  EXPECT_TRUE(pixel_is(I, 140, 120 - 6, OverlayColour::White));  // the next step's ring
  EXPECT_TRUE(untouched(I, 60, 120 - 6));
}

TEST(ViewImage, TheModeLabelIsAFilledBoxWithItsTextAndTheTextsSitWhereTheCoreSaysAt) {
  ViewModel vm;
  Overlay label = make(OverlayKind::ModeLabel, OverlayColour::Blue, 160, 0);
  label.width_px = 160;
  label.height_px = 32;
  label.text = "2D click";
  vm.overlays.push_back(label);
  Overlay robot = make(OverlayKind::RobotState, OverlayColour::White, 10, 240 - 24);
  robot.text = "still";
  vm.overlays.push_back(robot);
  Overlay status = make(OverlayKind::Status, OverlayColour::Yellow, 10, 10);
  status.text = "no depth at the click";
  vm.overlays.push_back(status);
  const vpImage<vpRGBa> I = render_view(grey_image(), vm);

  // The box's corners and edges are blue; its text (white on the report's panel) inside.
  EXPECT_TRUE(pixel_is(I, 161, 1, OverlayColour::Blue));
  EXPECT_TRUE(pixel_is(I, 319, 31, OverlayColour::Blue));
  EXPECT_TRUE(pixel_is(I, 162, 20, OverlayColour::Blue));
  EXPECT_TRUE(untouched(I, 159, 10));
  EXPECT_TRUE(untouched(I, 200, 33));
  const vpColor panel = report::legend_panel_colour();
  const vpRGBa& inside = I[8 + 1][160 + 8];  // the text's top-left corner, on the panel
  EXPECT_EQ(inside.R, panel.R);
  EXPECT_EQ(inside.G, panel.G);
  EXPECT_EQ(inside.B, panel.B);
  bool white = false;
  const vpImagePoint size = report::text_size("2D click");
  for (unsigned v = 8; v < 8 + size.get_v(); ++v)
    for (unsigned u = 168; u < 168 + size.get_u(); ++u)
      white = white || is(I[v][u], OverlayColour::White);
  EXPECT_TRUE(white) << "the label's text";

  // The robot and status lines: panels at their `at`, with text in their colour.
  const auto text_in = [&](double u0, double v0, const std::string& text, OverlayColour c) {
    const vpImagePoint s = report::text_size(text);
    bool panel_seen = false, colour_seen = false;
    for (unsigned v = unsigned(v0); v < v0 + s.get_v(); ++v)
      for (unsigned u = unsigned(u0); u < u0 + s.get_u(); ++u) {
        const vpRGBa& p = I[v][u];
        panel_seen = panel_seen || (p.R == panel.R && p.G == panel.G && p.B == panel.B);
        colour_seen = colour_seen || is(p, c);
      }
    return panel_seen && colour_seen;
  };
  EXPECT_TRUE(text_in(10, 240 - 24, "robot: still", OverlayColour::White));
  EXPECT_TRUE(text_in(10, 10, "no depth at the click", OverlayColour::Yellow));
  EXPECT_TRUE(untouched(I, 8, 240 - 26));
  EXPECT_TRUE(untouched(I, 8, 8));
}

TEST(ViewImage, CompliantActionDistancePresetAndTextAreDrawn) {
  ViewModel vm;
  Overlay action = make(OverlayKind::CompliantAction, OverlayColour::Blue, 60, 60);
  action.text = "pull/push";
  vm.overlays.push_back(action);
  Overlay distance = make(OverlayKind::Distance, OverlayColour::Yellow, 60, 140);
  distance.text = "0.231 m";
  vm.overlays.push_back(distance);
  Overlay icon = make(OverlayKind::PresetIcon, OverlayColour::White, 200, 40);
  icon.width_px = 64;
  icon.height_px = 48;
  icon.text = "shelf";
  icon.highlighted = true;
  vm.overlays.push_back(icon);
  Overlay text = make(OverlayKind::Text, OverlayColour::Green, 200, 180);
  text.text = "residual 3 mm";
  vm.overlays.push_back(text);
  const vpImage<vpRGBa> I = render_view(grey_image(), vm);

  EXPECT_TRUE(pixel_is(I, 60, 60, OverlayColour::Blue));  // the cross's centre
  EXPECT_TRUE(pixel_is(I, 60 + 5, 60, OverlayColour::Blue));
  EXPECT_TRUE(pixel_is(I, 60, 140, OverlayColour::Yellow));
  EXPECT_GT(changed(I, 70, 70, 140, 90), 50);    // the action's text
  EXPECT_GT(changed(I, 70, 150, 140, 170), 50);  // the distance's text
  // The icon: a 4 px outline (highlighted), the inside left, the name below.
  EXPECT_TRUE(pixel_is(I, 200, 40, OverlayColour::White));
  EXPECT_TRUE(pixel_is(I, 203, 60, OverlayColour::White));
  EXPECT_TRUE(pixel_is(I, 263, 87, OverlayColour::White));
  EXPECT_TRUE(untouched(I, 205, 60));
  EXPECT_TRUE(untouched(I, 199, 60));
  EXPECT_GT(changed(I, 200, 90, 240, 105), 30);
  EXPECT_GT(changed(I, 200, 180, 290, 196), 50);
}

TEST(ViewImage, OnlyTheNamedViewsOverlaysAreDrawn) {
  ViewModel vm;
  Overlay hand = make(OverlayKind::ObjectRing, OverlayColour::Red, 100, 100, 20);
  hand.view = "hand";
  vm.overlays.push_back(hand);
  Overlay hand_text = make(OverlayKind::Text, OverlayColour::White, 10, 10);
  hand_text.view = "hand";
  hand_text.text = "straw";
  vm.overlays.push_back(hand_text);
  vm.overlays.push_back(make(OverlayKind::Reachability, OverlayColour::Green, 200, 100, 4));

  const vpImage<vpRGBa> scene = render_view(grey_image(), vm);
  EXPECT_TRUE(untouched(scene, 120, 100));
  EXPECT_EQ(changed(scene, 0, 0, 80, 40), 0);
  EXPECT_TRUE(pixel_is(scene, 200, 100, OverlayColour::Green));

  const vpImage<vpRGBa> in_hand = render_view(grey_image(), vm, "hand");
  EXPECT_TRUE(pixel_is(in_hand, 120, 100, OverlayColour::Red));
  EXPECT_GT(changed(in_hand, 0, 0, 80, 40), 0);
  EXPECT_TRUE(untouched(in_hand, 200, 100));
}

TEST(ViewImage, OverlaysOffTheImageAreClippedWithoutACrash) {
  ViewModel vm;
  // A ring whose centre is outside: the arc inside is drawn.
  vm.overlays.push_back(make(OverlayKind::ObjectRing, OverlayColour::Green, -10, 100, 30));
  // Wholly outside, huge, and non-finite overlays draw nothing and do not crash.
  vm.overlays.push_back(make(OverlayKind::ObjectRing, OverlayColour::Red, 5000, -5000, 40));
  vm.overlays.push_back(make(OverlayKind::GraspPoint, OverlayColour::Blue, -1e12, 1e12, 6));
  vm.overlays.push_back(make(OverlayKind::Reachability, OverlayColour::Red,
                             std::numeric_limits<double>::quiet_NaN(), 10, 4));
  vm.overlays.push_back(make(OverlayKind::ClickPoint, OverlayColour::Red, 10, 10,
                             std::numeric_limits<double>::infinity()));
  Overlay box = make(OverlayKind::ModeLabel, OverlayColour::Blue, 300, 230);
  box.width_px = 160;
  box.height_px = 32;
  vm.overlays.push_back(box);
  Overlay far_text = make(OverlayKind::Text, OverlayColour::White, 1e9, -1e9);
  far_text.text = "far";
  vm.overlays.push_back(far_text);
  Overlay icon = make(OverlayKind::PresetIcon, OverlayColour::White, -30, -30);
  icon.width_px = 64;
  icon.height_px = 48;
  vm.overlays.push_back(icon);
  for (std::size_t k = 0; k < 2; ++k) {
    Overlay s =
        make(OverlayKind::TrajectoryStep, OverlayColour::Yellow, -100.0 + 500.0 * k, 120, 3);
    s.index = k;
    vm.overlays.push_back(s);
  }

  const vpImage<vpRGBa> I = render_view(grey_image(), vm);
  EXPECT_TRUE(pixel_is(I, 20, 100, OverlayColour::Green));    // -10 + 30
  EXPECT_TRUE(pixel_is(I, 305, 235, OverlayColour::Blue));    // the label's visible corner
  EXPECT_TRUE(pixel_is(I, 160, 120, OverlayColour::Yellow));  // the clipped segment
  EXPECT_TRUE(pixel_is(I, 0, 17, OverlayColour::White));      // the icon's bottom edge
  // The far text is kept inside the image (at its top-right corner).
  EXPECT_GT(changed(I, 280, 0, 320, 20), 0);
}

TEST(ViewImage, AnEmptyImageIsRefused) {
  ViewModel vm;
  vm.overlays.push_back(make(OverlayKind::ObjectRing, OverlayColour::Green, 10, 10, 5));
  vpImage<vpRGBa> empty;
  EXPECT_EQ(draw_view(empty, vm), RenderStatus::EmptyImage);
  try {
    render_view(empty, vm, "hand");
    FAIL() << "an empty image was drawn on";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("view \"hand\" is empty (0 x 0 px)"), std::string::npos)
        << e.what();
  }
  RenderParams bad;
  bad.ring_thickness_px = 0.0;
  try {
    render_view(grey_image(), vm, kSceneView, bad);
    FAIL() << "a ring thickness of 0 was taken";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("ring_thickness_px 0"), std::string::npos) << e.what();
  }
  vpImage<vpRGBa> I = grey_image();
  EXPECT_EQ(draw_view(I, vm), RenderStatus::Ok);
  EXPECT_TRUE(pixel_is(I, 15, 10, OverlayColour::Green));
}
