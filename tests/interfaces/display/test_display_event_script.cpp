// The scripted front end: an event file read into input events (and written back the same),
// its malformed lines refused with the file and the line named, and the events fed to the
// interface as the loop's clock reaches them.

#include <cstdio>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include <vistask/core/error.hpp>
#include <vistask/interfaces/display/event_script.hpp>

#include "test_display_world.hpp"

using namespace vistask;
using namespace vistask::interfaces::display;

namespace {

std::string error_of(const std::string& text, const std::string& name = "session.events") {
  std::istringstream in(text);
  try {
    parse_events(in, name);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(DisplayEventScript, AFileIsReadIntoEvents) {
  std::istringstream in(
      "# a session\n"
      "\n"
      "0.5   click    scene 320 240   # on the cup\n"
      "1     hover    scene 300.5 200\n"
      "1.5   joystick 0.8\n"
      "2     cycle\n"
      "2.5   confirm\n"
      "3e0   cancel\n"
      "3     click    hand 10 20\n");
  const std::vector<InputEvent> ev = parse_events(in, "session.events");
  ASSERT_EQ(ev.size(), 7u);
  EXPECT_EQ(ev[0].kind, InputKind::Click);
  EXPECT_DOUBLE_EQ(ev[0].time, 0.5);
  EXPECT_EQ(ev[0].view, "scene");
  EXPECT_DOUBLE_EQ(ev[0].pixel.get_u(), 320);
  EXPECT_DOUBLE_EQ(ev[0].pixel.get_v(), 240);
  EXPECT_EQ(ev[1].kind, InputKind::Hover);
  EXPECT_DOUBLE_EQ(ev[1].pixel.get_u(), 300.5);
  EXPECT_EQ(ev[2].kind, InputKind::Joystick);
  EXPECT_DOUBLE_EQ(ev[2].magnitude, 0.8);
  EXPECT_EQ(ev[3].kind, InputKind::ModeCycle);
  EXPECT_EQ(ev[4].kind, InputKind::Confirm);
  EXPECT_EQ(ev[5].kind, InputKind::Cancel);
  EXPECT_DOUBLE_EQ(ev[5].time, 3.0);
  EXPECT_EQ(ev[6].view, "hand");

  // Written back and read again, the same events.
  std::string text;
  for (const InputEvent& e : ev) text += format_event(e) + "\n";
  std::istringstream again(text);
  const std::vector<InputEvent> ev2 = parse_events(again, "written");
  ASSERT_EQ(ev2.size(), ev.size());
  for (std::size_t i = 0; i < ev.size(); ++i) {
    EXPECT_EQ(ev2[i].kind, ev[i].kind);
    EXPECT_EQ(ev2[i].time, ev[i].time);
    EXPECT_EQ(ev2[i].view, ev[i].view);
    EXPECT_EQ(ev2[i].pixel, ev[i].pixel);
    EXPECT_EQ(ev2[i].magnitude, ev[i].magnitude);
  }
}

TEST(DisplayEventScript, MalformedLinesNameTheFileAndTheLine) {
  const auto has = [](const std::string& msg, const std::string& part) {
    return msg.find(part) != std::string::npos;
  };
  std::string m = error_of("0 confirm\n1 clik scene 1 2\n");
  EXPECT_TRUE(has(m, "session.events:2: ")) << m;
  EXPECT_TRUE(has(m, "unknown event 'clik'")) << m;

  m = error_of("# header\n\nsoon confirm\n");
  EXPECT_TRUE(has(m, "session.events:3: ")) << m;
  EXPECT_TRUE(has(m, "'soon'")) << m;

  m = error_of("-1 confirm\n");
  EXPECT_TRUE(has(m, "session.events:1: ")) << m;
  m = error_of("nan confirm\n");
  EXPECT_TRUE(has(m, "session.events:1: ")) << m;
  m = error_of("1.5x confirm\n");
  EXPECT_TRUE(has(m, "'1.5x'")) << m;

  m = error_of("2 confirm\n1 cancel\n");
  EXPECT_TRUE(has(m, "session.events:2: ")) << m;
  EXPECT_TRUE(has(m, "earlier")) << m;

  m = error_of("1\n");
  EXPECT_TRUE(has(m, ":1: an event word is missing")) << m;

  m = error_of("1 click scene 10\n");
  EXPECT_TRUE(has(m, ":1: 'click' takes a view and a pixel")) << m;
  EXPECT_TRUE(has(m, "got 2 argument(s)")) << m;
  m = error_of("1 click scene 10 abc\n");
  EXPECT_TRUE(has(m, "v must be a finite number, got 'abc'")) << m;
  m = error_of("1 hover scene inf 3\n");
  EXPECT_TRUE(has(m, "u must be a finite number")) << m;

  m = error_of("1 joystick\n");
  EXPECT_TRUE(has(m, "'joystick' takes a magnitude")) << m;
  m = error_of("1 joystick 1.5\n");
  EXPECT_TRUE(has(m, "magnitude must be a number in [0, 1], got '1.5'")) << m;
  m = error_of("1 joystick nan\n");
  EXPECT_TRUE(has(m, "got 'nan'")) << m;

  m = error_of("0 confirm\n0 cancel now\n");
  EXPECT_TRUE(has(m, "session.events:2: 'cancel' takes no arguments")) << m;
}

TEST(DisplayEventScript, AFileThatCannotBeOpenedIsNamed) {
  try {
    read_event_file("/nonexistent/session.events");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/session.events"), std::string::npos);
  }
  const std::string path = ::testing::TempDir() + "display_bad.events";
  {
    std::ofstream f(path);
    f << "0 confirm\n0.5 cycle\n1 jump\n";
  }
  try {
    read_event_file(path);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ":3: ", 0), 0u) << e.what();
  }
  std::remove(path.c_str());
}

// A whole session from an event file, on the simulated tabletop: the list mode's trigger
// is cycled past, a click selects an object, a hover shows its top approach and a click
// commits it; the arm reaches it.
TEST(DisplayEventScript, AScriptedSessionSelectsAnObjectAndTheArmReachesIt) {
  vistask::test::DisplayWorld w;
  const vpImagePoint object = w.object_pixel(2);
  const std::string path = ::testing::TempDir() + "display_session.events";
  {
    std::ofstream f(path);
    f << "# list mode: a spasm, then the mode label\n"
      << "0.10 joystick 1.0\n0.20 joystick 0.0\n0.30 joystick 1.0\n0.40 joystick 0.0\n"
      << "0.50 cycle\n"
      << "1.00 click scene " << object.get_u() << " " << object.get_v() << "\n";
  }
  std::vector<InputEvent> events = read_event_file(path);
  std::remove(path.c_str());
  EventScript script(events);
  EXPECT_DOUBLE_EQ(script.end_time(), 1.0);
  while (!script.finished()) {
    script.post_due(*w.ui, w.loop.time());
    w.ui->step(w.loop);
  }
  w.steps(2);
  ASSERT_EQ(w.ui->state(), "click/cursor") << w.trace();
  EXPECT_EQ(w.ui->trigger().steps(), 0u);
  ASSERT_TRUE(w.ui->selected_object());
  EXPECT_EQ(*w.ui->selected_object(), 2u);

  // The second part of the script is written against the cursor the session shows.
  const vpImagePoint top = w.pixel_w(w.ui->cursor()[w.approach(Approach::Top)].p_w);
  const double t0 = w.loop.time();
  std::stringstream more;
  more << t0 + 0.2 << " hover scene " << top.get_u() + 2 << " " << top.get_v() << "\n"
       << t0 + 0.4 << " click scene " << top.get_u() << " " << top.get_v() << "\n";
  EventScript second(parse_events(more, "more"));
  for (int k = 0; k < 4000 && w.ui->state() != "click/reached"; ++k) {
    second.post_due(*w.ui, w.loop.time());
    w.ui->step(w.loop);
  }
  EXPECT_TRUE(second.finished());
  ASSERT_EQ(w.ui->state(), "click/reached") << w.trace();
  EXPECT_LT((w.hand_w() - w.ui->cursor()[w.approach(Approach::Top)].p_w).frobeniusNorm(), 0.01);
}
