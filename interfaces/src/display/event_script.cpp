#include <vistask/interfaces/display/event_script.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <vistask/core/error.hpp>
#include <vistask/interfaces/display/display_interface.hpp>

namespace vistask::interfaces::display {

namespace {

// A number, whole: "0.5" but not "0.5x" nor "nan".
bool parse_number(const std::string& word, double& out) {
  if (word.empty()) return false;
  std::size_t used = 0;
  try {
    out = std::stod(word, &used);
  } catch (const std::exception&) {
    return false;
  }
  return used == word.size() && std::isfinite(out);
}

}  // namespace

std::vector<InputEvent> parse_events(std::istream& in, const std::string& name) {
  std::vector<InputEvent> out;
  std::string line;
  std::size_t number = 0;
  double last_time = -INFINITY;
  while (std::getline(in, line)) {
    ++number;
    const auto fail = [&](const std::string& what) {
      throw Error(name + ":" + std::to_string(number) + ": " + what);
    };
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string s; words >> s;) w.push_back(s);
    if (w.empty()) continue;

    InputEvent e;
    if (!parse_number(w[0], e.time) || e.time < 0.0)
      fail("the time must be a finite number >= 0 [s], got '" + w[0] + "'");
    if (e.time < last_time)
      fail("the time " + w[0] + " is earlier than the previous event's (" +
           format_value(last_time) + ")");
    last_time = e.time;
    if (w.size() < 2) fail("an event word is missing after the time " + w[0]);
    const std::optional<InputKind> kind = input_kind_from_string(w[1]);
    if (!kind)
      fail("unknown event '" + w[1] +
           "' (expected click, hover, joystick, cycle, confirm or cancel)");
    e.kind = *kind;
    const auto expect_args = [&](std::size_t n, const char* usage) {
      if (w.size() != n + 2)
        fail(std::string("'") + w[1] + "' takes " + usage + ", got " +
             std::to_string(w.size() - 2) + " argument(s)");
    };
    switch (e.kind) {
      case InputKind::Click:
      case InputKind::Hover: {
        expect_args(3, "a view and a pixel: <view> <u> <v>");
        double u = 0.0, v = 0.0;
        if (!parse_number(w[3], u))
          fail("the pixel's u must be a finite number, got '" + w[3] + "'");
        if (!parse_number(w[4], v))
          fail("the pixel's v must be a finite number, got '" + w[4] + "'");
        e.view = w[2];
        e.pixel.set_uv(u, v);
        break;
      }
      case InputKind::Joystick:
        expect_args(1, "a magnitude: <magnitude in [0, 1]>");
        if (!parse_number(w[2], e.magnitude) || e.magnitude < 0.0 || e.magnitude > 1.0)
          fail("the joystick magnitude must be a number in [0, 1], got '" + w[2] + "'");
        break;
      case InputKind::ModeCycle:
      case InputKind::Confirm:
      case InputKind::Cancel:
        expect_args(0, "no arguments");
        break;
    }
    out.push_back(e);
  }
  return out;
}

std::vector<InputEvent> read_event_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error("read_event_file: cannot open '" + path + "'");
  return parse_events(in, path);
}

namespace {

// The shortest %g form that reads back as the same double.
std::string shortest(double x) {
  char buf[32];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  return buf;
}

}  // namespace

std::string format_event(const InputEvent& e) {
  std::string s = shortest(e.time) + " " + to_string(e.kind);
  switch (e.kind) {
    case InputKind::Click:
    case InputKind::Hover:
      s += " " + e.view + " " + shortest(e.pixel.get_u()) + " " + shortest(e.pixel.get_v());
      break;
    case InputKind::Joystick:
      s += " " + shortest(e.magnitude);
      break;
    default:
      break;
  }
  return s;
}

std::size_t EventScript::post_due(DisplayInterface& ui, double now) {
  std::size_t n = 0;
  while (next_ < events_.size() && events_[next_].time <= now + 1e-9) {
    ui.post(events_[next_++]);
    ++n;
  }
  return n;
}

}  // namespace vistask::interfaces::display
