// The display window (display/display_window.hpp) under a real X server: the test starts
// Xvfb on a free display (:99 upward), opens the vpDisplayX window on the simulated
// tabletop's scene image with the display interface's own view model, drives it with
// xdotool (XTEST: the pointer moved and clicked, keys pressed, as a person would), and
// checks that the window turned them into the right InputEvents and that the interface
// acted on them. Screenshots are the window read back from the X server
// (vpDisplayX::getImage), saved as PNG in the test's build directory, and their overlays
// are checked by colour at the pixels view_image.hpp states. Skipped only when Xvfb or
// xdotool is not installed (Debian: xvfb, xdotool; scripts/install-deps installs them).
//
// Synchronisation is by conditions: Xvfb's -displayfd says when it accepts connections,
// `xdotool --sync` when the pointer has moved, and the test polls the window until the
// event it caused arrives, with a generous bound on the waiting that is never asserted on.

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include <visp3/io/vpImageIo.h>

#include <vistask/core/error.hpp>
#include <vistask/interfaces/display/display_window.hpp>
#include <vistask/interfaces/display/view_image.hpp>
#include <vistask/report/overlay.hpp>

#include "test_display_world.hpp"

using namespace vistask;
using namespace vistask::interfaces::display;
using vistask::test::DisplayWorld;

namespace {

// The executable `name` on PATH, if any.
std::optional<std::string> find_program(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::string p = (dir.empty() ? "." : dir) + "/" + name;
    if (::access(p.c_str(), X_OK) == 0) return p;
  }
  return std::nullopt;
}

bool exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

// An Xvfb server started by the test and stopped with it (also when the test process dies:
// the server gets SIGTERM from PR_SET_PDEATHSIG).
class Xvfb {
 public:
  explicit Xvfb(std::string binary) : binary_(std::move(binary)) {}
  ~Xvfb() { stop(); }
  Xvfb(const Xvfb&) = delete;
  Xvfb& operator=(const Xvfb&) = delete;

  //! Starts on the first free display from :99; false (and why) when none would start.
  bool start(std::string& why) {
    for (int n = 99; n < 160; ++n) {
      if (exists("/tmp/.X" + std::to_string(n) + "-lock") ||
          exists("/tmp/.X11-unix/X" + std::to_string(n)))
        continue;
      if (start_on(n, why)) return true;
    }
    return false;
  }
  void stop() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGTERM);
    int status = 0;
    for (int k = 0; k < 500 && ::waitpid(pid_, &status, WNOHANG) == 0; ++k)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (::waitpid(pid_, &status, WNOHANG) == 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, &status, 0);
    }
    pid_ = -1;
  }
  const std::string& display() const { return display_; }

 private:
  bool start_on(int n, std::string& why) {
    int fds[2];
    if (::pipe(fds) != 0) {
      why = "pipe() failed";
      return false;
    }
    const std::string name = ":" + std::to_string(n), fd = std::to_string(fds[1]);
    const pid_t pid = ::fork();
    if (pid < 0) {
      why = "fork() failed";
      ::close(fds[0]);
      ::close(fds[1]);
      return false;
    }
    if (pid == 0) {
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);
      ::close(fds[0]);
      const int null = ::open("/dev/null", O_WRONLY);
      if (null >= 0) {
        ::dup2(null, 1);
        ::dup2(null, 2);
      }
      ::execl(binary_.c_str(), "Xvfb", name.c_str(), "-screen", "0", "1280x800x24", "-nolisten",
              "tcp", "-displayfd", fd.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    ::close(fds[1]);
    // Xvfb writes the display number to the pipe once it accepts connections; it closes
    // the pipe (EOF) if it exits, for instance when the display is taken.
    std::string got;
    bool ready = false;
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (!ready && std::chrono::steady_clock::now() < end) {
      pollfd p{fds[0], POLLIN, 0};
      if (::poll(&p, 1, 200) <= 0) continue;
      char buf[16];
      const ssize_t r = ::read(fds[0], buf, sizeof buf);
      if (r <= 0) break;
      got.append(buf, std::size_t(r));
      ready = got.find('\n') != std::string::npos;
    }
    ::close(fds[0]);
    if (!ready) {
      why = "Xvfb did not start on " + name;
      ::kill(pid, SIGKILL);
      int status = 0;
      ::waitpid(pid, &status, 0);
      return false;
    }
    pid_ = pid;
    display_ = name;
    return true;
  }

  std::string binary_;
  pid_t pid_{-1};
  std::string display_;
};

// Runs a command; its standard output.
std::optional<std::string> run(const std::string& command) {
  std::unique_ptr<FILE, int (*)(FILE*)> p(::popen((command + " 2>/dev/null").c_str(), "r"),
                                          ::pclose);
  if (!p) return std::nullopt;
  std::string out;
  std::array<char, 256> buf;
  while (std::fgets(buf.data(), int(buf.size()), p.get())) out += buf.data();
  const int status = ::pclose(p.release());
  if (status != 0) return std::nullopt;
  return out;
}

bool same(const vpRGBa& p, const vpColor& c) {
  return p.R == c.R && p.G == c.G && p.B == c.B;
}

// The fraction of the pixels on the circle of radius r about c that are of colour `c`.
double ring_fraction(const vpImage<vpRGBa>& I, const vpImagePoint& centre, double r,
                     const vpColor& colour) {
  int n = 0, hit = 0;
  for (int k = 0; k < 72; ++k) {
    const double a = 2.0 * M_PI * k / 72.0;
    const long u = std::lround(centre.get_u() + r * std::cos(a));
    const long v = std::lround(centre.get_v() + r * std::sin(a));
    if (u < 0 || v < 0 || u >= long(I.getWidth()) || v >= long(I.getHeight())) continue;
    ++n;
    hit += same(I[unsigned(v)][unsigned(u)], colour);
  }
  return n ? double(hit) / n : 0.0;
}

int differing_pixels(const vpImage<vpRGBa>& a, const vpImage<vpRGBa>& b) {
  if (a.getWidth() != b.getWidth() || a.getHeight() != b.getHeight()) return -1;
  int n = 0;
  for (unsigned v = 0; v < a.getHeight(); ++v)
    for (unsigned u = 0; u < a.getWidth(); ++u)
      n += !(a[v][u].R == b[v][u].R && a[v][u].G == b[v][u].G && a[v][u].B == b[v][u].B);
  return n;
}

const std::string kTitle = "vistask display window test";

DisplayParams click_first() {
  DisplayParams p;
  p.cycle = {Mode::Click, Mode::GeneralPick, Mode::GeneralPlace, Mode::Compliant, Mode::List};
  return p;
}

class DisplayWindowX : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::optional<std::string> xvfb = find_program("Xvfb");
    if (!xvfb) GTEST_SKIP() << "no Xvfb binary on PATH (Debian: apt-get install xvfb)";
    if (!find_program("xdotool"))
      GTEST_SKIP() << "no xdotool binary on PATH (Debian: apt-get install xdotool)";
    const char* old = std::getenv("DISPLAY");
    if (old) old_display_ = old;
    server_ = std::make_unique<Xvfb>(*xvfb);
    std::string why;
    ASSERT_TRUE(server_->start(why)) << why;
    ::setenv("DISPLAY", server_->display().c_str(), 1);

    world_ = std::make_unique<DisplayWorld>(click_first());
    robots::RgbdSensor sensor;
    scene_ = sensor.render(world_->solids, world_->scene.wMk).colour;
    ASSERT_EQ(scene_.getWidth(), world_->frame.cloud.width);
    // The eye-in-hand view beside the scene: a plain gradient stands in for its image.
    hand_.resize(240, 320);
    for (unsigned v = 0; v < hand_.getHeight(); ++v)
      for (unsigned u = 0; u < hand_.getWidth(); ++u)
        hand_[v][u] = vpRGBa(static_cast<unsigned char>(u / 2), 90, static_cast<unsigned char>(v));

    WindowParams p;
    p.title = kTitle;
    p.x = 0;
    p.y = 0;
    p.width = scene_.getWidth();
    p.height = scene_.getHeight();
    p.second = SecondView{"hand", hand_.getWidth(), hand_.getHeight()};
    window_ = std::make_unique<DisplayWindow>(p);
    ASSERT_EQ(window_->show(world_->ui->view(), scene_, &hand_), WindowStatus::Ok);
    const std::optional<std::string> id =
        run("timeout 60 xdotool search --sync --onlyvisible --name '^" + kTitle + "$'");
    ASSERT_TRUE(id && !id->empty()) << "the window was not found by its title";
    window_id_ = id->substr(0, id->find('\n'));
  }

  void TearDown() override {
    window_.reset();  // before the server goes
    server_.reset();
    if (old_display_)
      ::setenv("DISPLAY", old_display_->c_str(), 1);
    else
      ::unsetenv("DISPLAY");
  }

  bool xdotool(const std::string& args) { return run("timeout 60 xdotool " + args).has_value(); }
  // Moves the pointer to the window's pixel (u, v) and waits until it is there.
  bool move_to(double u, double v) {
    return xdotool("mousemove --window " + window_id_ + " --sync " +
                   std::to_string(std::lround(u)) + " " + std::to_string(std::lround(v)));
  }

  // One cycle of the loop as a program runs it: the window's inputs posted, one step of the
  // interface, the view shown.
  void cycle() {
    const std::vector<InputEvent> in = window_->poll(world_->loop.time(), *world_->ui);
    seen_.insert(seen_.end(), in.begin(), in.end());
    world_->ui->step(world_->loop);
    window_->show(world_->ui->view(), scene_, &hand_);
  }
  // Cycles until `done` holds (true), waiting at most 60 s of wall time (false).
  bool until(const std::function<bool()>& done) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (std::chrono::steady_clock::now() < end) {
      cycle();
      if (done()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return done();
  }
  std::vector<InputEvent> of(InputKind kind) const {
    std::vector<InputEvent> out;
    for (const InputEvent& e : seen_)
      if (e.kind == kind) out.push_back(e);
    return out;
  }
  bool has(InputKind kind) const { return !of(kind).empty(); }
  vpImage<vpRGBa> screenshot(const std::string& png) {
    std::optional<vpImage<vpRGBa>> shot = window_->screenshot();
    EXPECT_TRUE(shot) << window_->last_error();
    if (!shot) return window_->frame();
    vpImageIo::write(*shot, png);
    return *shot;
  }

  std::optional<std::string> old_display_;
  std::unique_ptr<Xvfb> server_;
  std::unique_ptr<DisplayWorld> world_;
  vpImage<vpRGBa> scene_, hand_;
  std::unique_ptr<DisplayWindow> window_;
  std::string window_id_;
  std::vector<InputEvent> seen_;
};

}  // namespace

TEST_F(DisplayWindowX, AClickOnAnObjectSelectsItAndTheWindowShowsItsRingRed) {
  ASSERT_GE(world_->frame.objects.size(), 3u);
  EXPECT_EQ(world_->ui->state(), "click/idle");
  const std::size_t target = 1, other = 0;
  const vpImagePoint at = world_->object_pixel(target);
  const double u = std::round(at.get_u()), v = std::round(at.get_v());
  ASSERT_TRUE(xdotool("mousemove --window " + window_id_ + " --sync " + std::to_string(long(u)) +
                      " " + std::to_string(long(v)) + " click 1"));
  ASSERT_TRUE(until([&] { return has(InputKind::Click); })) << "no click came from the window";

  const std::vector<InputEvent> clicks = of(InputKind::Click);
  ASSERT_EQ(clicks.size(), 1u);
  EXPECT_EQ(clicks[0].view, kSceneView);
  EXPECT_NEAR(clicks[0].pixel.get_u(), u, 1.0);
  EXPECT_NEAR(clicks[0].pixel.get_v(), v, 1.0);
  EXPECT_TRUE(has(InputKind::Hover));  // the pointer moved there first
  for (const InputEvent& h : of(InputKind::Hover)) EXPECT_EQ(h.view, kSceneView);
  // The interface took the window's click: the object is selected, its cursor shown.
  ASSERT_TRUE(until([&] { return world_->ui->state() == "click/cursor"; })) << world_->trace();
  ASSERT_TRUE(world_->ui->selected_object());
  EXPECT_EQ(*world_->ui->selected_object(), target);

  // The window as the X server holds it, and the overlays in it.
  cycle();
  const vpImage<vpRGBa> shot = screenshot("display_window_selected.png");
  EXPECT_EQ(differing_pixels(shot, window_->frame()), 0) << "the window is not the frame sent";
  const ViewModel vm = world_->ui->view();
  const std::optional<Overlay> red = vm.find(OverlayKind::ObjectRing, target);
  const std::optional<Overlay> green = vm.find(OverlayKind::ObjectRing, other);
  ASSERT_TRUE(red && green);
  EXPECT_EQ(red->colour, OverlayColour::Red);
  EXPECT_EQ(green->colour, OverlayColour::Green);
  // Most of each ring's circle is in its colour (cursor points may cover some of it), none
  // in the other's.
  EXPECT_GT(ring_fraction(shot, red->at, red->radius_px, overlay_colour(OverlayColour::Red)), 0.6);
  EXPECT_EQ(ring_fraction(shot, red->at, red->radius_px, overlay_colour(OverlayColour::Green)),
            0.0);
  EXPECT_GT(ring_fraction(shot, green->at, green->radius_px, overlay_colour(OverlayColour::Green)),
            0.6);
  EXPECT_EQ(ring_fraction(shot, green->at, green->radius_px, overlay_colour(OverlayColour::Red)),
            0.0);
  // The mode label: a blue box at the top right of the scene view with white text in it.
  const std::optional<Overlay> label =
      vm.of(OverlayKind::ModeLabel).empty()
          ? std::nullopt
          : std::optional<Overlay>(vm.of(OverlayKind::ModeLabel)[0]);
  ASSERT_TRUE(label);
  EXPECT_EQ(label->text, "2D click");
  const unsigned lu = unsigned(label->at.get_u()), lv = unsigned(label->at.get_v());
  EXPECT_TRUE(same(shot[lv + 2][lu + 2], overlay_colour(OverlayColour::Blue)));
  EXPECT_TRUE(same(shot[lv + unsigned(label->height_px) - 2][lu + unsigned(label->width_px) - 2],
                   overlay_colour(OverlayColour::Blue)));
  int white = 0;
  for (unsigned y = lv; y < lv + unsigned(label->height_px); ++y)
    for (unsigned x = lu; x < lu + unsigned(label->width_px); ++x)
      white += shot[y][x].R > 200 && shot[y][x].G > 200 && shot[y][x].B > 200;
  EXPECT_GT(white, 20) << "the label's text (light, anti-aliased glyphs)";
  // The grasp cursor's points, in their colours.
  for (const Overlay& g : vm.of(OverlayKind::GraspPoint)) {
    const vpRGBa& p =
        shot[unsigned(std::lround(g.at.get_v()))][unsigned(std::lround(g.at.get_u()))];
    EXPECT_TRUE(same(p, overlay_colour(g.colour))) << g.text;
  }
}

TEST_F(DisplayWindowX, TheHelpKeyShowsAndHidesTheBindingsPanel) {
  const vpRect box = window_->help_box();
  const unsigned u = unsigned(box.getLeft()) + 4, v = unsigned(box.getTop()) + 4;
  const vpColor& panel = report::legend_panel_colour();
  EXPECT_FALSE(window_->help_shown());
  vpImage<vpRGBa> shot = screenshot("display_window_no_help.png");
  EXPECT_FALSE(same(shot[v][u], panel));

  ASSERT_TRUE(move_to(320, 240));
  ASSERT_TRUE(xdotool("key h"));
  ASSERT_TRUE(until([&] { return window_->help_shown(); })) << "h did not reach the window";
  shot = screenshot("display_window_help.png");
  EXPECT_EQ(differing_pixels(shot, window_->frame()), 0);
  EXPECT_TRUE(same(shot[v][u], panel));
  EXPECT_TRUE(same(shot[unsigned(box.getTop() + box.getHeight() / 2)][unsigned(box.getLeft())],
                   vpColor::white));  // the panel's border
  // The help key is no input to the interface.
  EXPECT_TRUE(seen_.empty() || !has(InputKind::Confirm));
  EXPECT_EQ(world_->ui->state(), "click/idle");

  ASSERT_TRUE(xdotool("key h"));
  ASSERT_TRUE(until([&] { return !window_->help_shown(); }));
  shot = screenshot("display_window_help_closed.png");
  EXPECT_FALSE(same(shot[v][u], panel));
  const vpImage<vpRGBa> plain = render_view(scene_, world_->ui->view());
  EXPECT_TRUE(same(shot[v][u], vpColor(plain[v][u].R, plain[v][u].G, plain[v][u].B)));
}

TEST_F(DisplayWindowX, KeysAndTheRightButtonBecomeConfirmCancelCycleAndAPush) {
  ASSERT_TRUE(move_to(320, 300));
  // Select, then take over with Escape: Cancel, the selection dropped, the arm still.
  ASSERT_TRUE(xdotool("mousemove --window " + window_id_ + " --sync " +
                      std::to_string(std::lround(world_->object_pixel(0).get_u())) + " " +
                      std::to_string(std::lround(world_->object_pixel(0).get_v())) + " click 1"));
  ASSERT_TRUE(until([&] { return world_->ui->state() == "click/cursor"; })) << world_->trace();
  seen_.clear();
  ASSERT_TRUE(xdotool("key Escape"));
  ASSERT_TRUE(until([&] { return has(InputKind::Cancel); }));
  EXPECT_EQ(of(InputKind::Cancel).size(), 1u);
  ASSERT_TRUE(until([&] { return world_->ui->state() == "click/idle"; })) << world_->trace();
  EXPECT_FALSE(world_->ui->selected_object());
  EXPECT_EQ(world_->ui->status(), DisplayStatus::Stopped);

  const auto one = [&](const std::string& action, InputKind kind) {
    seen_.clear();
    EXPECT_TRUE(xdotool(action)) << action;
    EXPECT_TRUE(until([&] { return has(kind); })) << action << " gave no " << to_string(kind);
    EXPECT_EQ(of(kind).size(), 1u) << action;
  };
  one("key space", InputKind::Confirm);
  one("key Return", InputKind::Confirm);
  one("click 3", InputKind::Cancel);
  EXPECT_FALSE(has(InputKind::Click)) << "the right button is no click";
  one("key m", InputKind::ModeCycle);
  ASSERT_TRUE(until([&] { return world_->ui->mode() == Mode::GeneralPick; })) << world_->trace();
  one("key Tab", InputKind::ModeCycle);
  ASSERT_TRUE(until([&] { return world_->ui->mode() == Mode::GeneralPlace; })) << world_->trace();

  // j: the joystick at 1 for push_duration_s of the loop's time, then at 0.
  seen_.clear();
  ASSERT_TRUE(xdotool("key j"));
  ASSERT_TRUE(until([&] {
    const std::vector<InputEvent> j = of(InputKind::Joystick);
    return !j.empty() && j.back().magnitude == 0.0;
  }));
  const std::vector<InputEvent> pushes = of(InputKind::Joystick);
  ASSERT_GE(pushes.size(), 2u);
  const double t0 = pushes.front().time;
  for (std::size_t k = 0; k + 1 < pushes.size(); ++k) {
    EXPECT_EQ(pushes[k].magnitude, 1.0);
    EXPECT_LT(pushes[k].time, t0 + window_->params().push_duration_s);
  }
  EXPECT_GE(pushes.back().time, t0 + window_->params().push_duration_s);

  // In the 1D list (two more cycles: Compliant, then List), the push is long enough for
  // the trigger's hold time: it highlights the list's first object.
  one("key m", InputKind::ModeCycle);
  one("key m", InputKind::ModeCycle);
  ASSERT_TRUE(until([&] { return world_->ui->mode() == Mode::List; })) << world_->trace();
  EXPECT_FALSE(world_->ui->highlighted_object());
  // The trigger re-arms after rearm_time released (the first push ended a few cycles ago).
  ASSERT_TRUE(until([&] { return world_->ui->trigger().state() == TriggerState::Released; }));
  const std::size_t steps = world_->ui->trigger().steps();
  seen_.clear();
  ASSERT_TRUE(xdotool("key j"));
  ASSERT_TRUE(until([&] { return world_->ui->highlighted_object().has_value(); }))
      << world_->trace() << of(InputKind::Joystick).size() << " joystick readings, "
      << world_->ui->trigger().steps() << " trigger steps, state "
      << int(world_->ui->trigger().state());
  EXPECT_EQ(*world_->ui->highlighted_object(), world_->ui->list_order().at(0));
  EXPECT_EQ(world_->ui->trigger().steps(), steps + 1);
}

TEST_F(DisplayWindowX, HoverShowsTheReachabilityDotAndEscapeStopsTheArmInTheSameCycle) {
  const std::size_t target = 1;
  const vpImagePoint at = world_->object_pixel(target);
  ASSERT_TRUE(xdotool("mousemove --window " + window_id_ + " --sync " +
                      std::to_string(std::lround(at.get_u())) + " " +
                      std::to_string(std::lround(at.get_v())) + " click 1"));
  ASSERT_TRUE(until([&] { return world_->ui->state() == "click/cursor"; })) << world_->trace();

  // The pointer over the top grasp point: a Hover, and the green dot in the window.
  std::size_t top = 0;
  while (top < world_->ui->cursor().size() && world_->ui->cursor()[top].approach != Approach::Top)
    ++top;
  ASSERT_LT(top, world_->ui->cursor().size()) << "the cursor has no top approach";
  const vpImagePoint top_px = world_->pixel_w(world_->ui->cursor()[top].p_w);
  ASSERT_TRUE(move_to(top_px.get_u(), top_px.get_v()));
  ASSERT_TRUE(until([&] { return !world_->ui->view().of(OverlayKind::Reachability).empty(); }))
      << "the hover did not reach the interface";
  cycle();
  const Overlay dot = world_->ui->view().of(OverlayKind::Reachability).at(0);
  EXPECT_EQ(dot.colour, OverlayColour::Green);
  const vpImage<vpRGBa> shot = screenshot("display_window_reachable.png");
  EXPECT_TRUE(
      same(shot[unsigned(std::lround(dot.at.get_v()))][unsigned(std::lround(dot.at.get_u()))],
           overlay_colour(OverlayColour::Green)));
  EXPECT_LT((world_->q() - world_->scene.q_home).frobeniusNorm(), 1e-12) << "moved unasked";

  // A click on it commits: the arm moves.
  ASSERT_TRUE(xdotool("click 1"));
  ASSERT_TRUE(until([&] { return world_->ui->state() == "click/move"; })) << world_->trace();
  const vpColVector q_start = world_->q();
  ASSERT_TRUE(until([&] { return (world_->q() - q_start).frobeniusNorm() > 1e-3; }));
  ASSERT_EQ(world_->ui->state(), "click/move") << world_->trace();

  // Escape: the cycle that takes the Cancel commands nothing, nor do the ones after.
  ASSERT_TRUE(xdotool("key Escape"));
  seen_.clear();
  bool cancelled = false;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!cancelled && std::chrono::steady_clock::now() < end) {
    const std::vector<InputEvent> in = window_->poll(world_->loop.time(), *world_->ui);
    cancelled = std::any_of(in.begin(), in.end(),
                            [](const InputEvent& e) { return e.kind == InputKind::Cancel; });
    const vpColVector q_before = world_->q();
    world_->ui->step(world_->loop);
    if (cancelled) {
      EXPECT_LT((world_->q() - q_before).frobeniusNorm(), 1e-12);
      EXPECT_EQ(world_->ui->state(), "click/idle") << world_->trace();
      EXPECT_EQ(world_->ui->status(), DisplayStatus::Stopped);
    }
    window_->show(world_->ui->view(), scene_, &hand_);
  }
  ASSERT_TRUE(cancelled) << "Escape did not reach the window";
  const vpColVector q_stop = world_->q();
  for (int k = 0; k < 25; ++k) cycle();
  EXPECT_LT((world_->q() - q_stop).frobeniusNorm(), 1e-12);
  EXPECT_FALSE(world_->ui->selected_object());
}

TEST_F(DisplayWindowX, AClickInTheSecondViewIsInThatViewsPixels) {
  const unsigned w = scene_.getWidth();
  ASSERT_TRUE(xdotool("mousemove --window " + window_id_ + " --sync " + std::to_string(w + 100) +
                      " 50 click 1"));
  ASSERT_TRUE(until([&] { return has(InputKind::Click); }));
  const InputEvent c = of(InputKind::Click).at(0);
  EXPECT_EQ(c.view, "hand");
  EXPECT_NEAR(c.pixel.get_u(), 100.0, 1.0);
  EXPECT_NEAR(c.pixel.get_v(), 50.0, 1.0);
  // The bindings bar takes no clicks.
  seen_.clear();
  ASSERT_TRUE(xdotool("mousemove --window " + window_id_ + " --sync 100 " +
                      std::to_string(window_->height() - 5) + " click 1"));
  // The hover onto the bar is no event either: wait for the key after it instead.
  ASSERT_TRUE(xdotool("key space"));
  ASSERT_TRUE(until([&] { return has(InputKind::Confirm); }));
  EXPECT_FALSE(has(InputKind::Click));
  // An image of the wrong size is refused, the window unchanged.
  const vpImage<vpRGBa> before = window_->frame();
  EXPECT_EQ(window_->show(world_->ui->view(), hand_), WindowStatus::WrongSize);
  EXPECT_EQ(differing_pixels(before, window_->frame()), 0);
}

TEST(DisplayWindow, WithoutAnXDisplayOpeningFailsNamingTheDisplay) {
  const char* old = std::getenv("DISPLAY");
  const std::optional<std::string> saved = old ? std::optional<std::string>(old) : std::nullopt;
  ::unsetenv("DISPLAY");
  try {
    DisplayWindow w;
    FAIL() << "a window opened without a display";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("DISPLAY is unset"), std::string::npos) << e.what();
  }
  // A display number nothing serves.
  int n = 4711;
  while (exists("/tmp/.X11-unix/X" + std::to_string(n))) ++n;
  const std::string name = ":" + std::to_string(n);
  ::setenv("DISPLAY", name.c_str(), 1);
  try {
    DisplayWindow w;
    FAIL() << "a window opened on " << name;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("\"" + name + "\""), std::string::npos) << e.what();
  }
  if (saved)
    ::setenv("DISPLAY", saved->c_str(), 1);
  else
    ::unsetenv("DISPLAY");
}

TEST(DisplayWindow, ParamsNameTheirBadValue) {
  WindowParams p;
  p.width = 0;
  try {
    p.validate();
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("0 x 480 px"), std::string::npos) << e.what();
  }
  p = WindowParams{};
  p.second = SecondView{kSceneView, 320, 240};
  EXPECT_THROW(p.validate(), Error);
  p = WindowParams{};
  p.push_duration_s = -1.0;
  try {
    p.validate();
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("push_duration_s -1"), std::string::npos) << e.what();
  }
  // Every binding is listed with what it does.
  EXPECT_EQ(bindings().size(), 7u);
  for (const Binding& b : bindings()) EXPECT_FALSE(b.input.empty() || b.action.empty());
}
