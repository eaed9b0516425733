#include <vistask/interfaces/display/display_window.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <utility>

#include <visp3/core/vpConfig.h>
#include <visp3/core/vpException.h>
#include <visp3/core/vpImageDraw.h>
#include <visp3/core/vpMouseButton.h>
#if defined(VISP_HAVE_X11)
#include <visp3/gui/vpDisplayX.h>
#endif

#include <vistask/core/error.hpp>
#include <vistask/interfaces/display/display_interface.hpp>
#include <vistask/report/overlay.hpp>

namespace vistask::interfaces::display {

namespace {

// At most this many events of one kind are taken per poll, so that a flood cannot hold the
// loop.
constexpr int kMaxEventsPerPoll = 256;
constexpr double kHelpPad = 10.0, kHelpRow = 20.0, kHelpColumnGap = 16.0;

std::string display_name() {
  const char* env = std::getenv("DISPLAY");
  return env ? env : "";
}

void blit(vpImage<vpRGBa>& dst, const vpImage<vpRGBa>& src, unsigned u0, unsigned v0) {
  for (unsigned v = 0; v < src.getHeight() && v0 + v < dst.getHeight(); ++v)
    for (unsigned u = 0; u < src.getWidth() && u0 + u < dst.getWidth(); ++u)
      dst[v0 + v][u0 + u] = src[v][u];
}

// The bottom line: every binding in short, or only the help key when that does not fit.
std::string bar_text(unsigned width) {
  const std::string full =
      "click: select   space/enter: confirm   esc/right click: stop   m/tab: mode   j: push   "
      "h: help";
  if (report::text_size(full).get_u() + 8.0 <= width) return full;
  return "h: help (the bindings)";
}

}  // namespace

struct DisplayWindow::Impl {
#if defined(VISP_HAVE_X11)
  vpDisplayX display;
#endif
};

void WindowParams::validate() const {
  if (width == 0 || height == 0)
    throw Error("WindowParams: the scene view's size " + std::to_string(width) + " x " +
                std::to_string(height) + " px must not be zero");
  if (second) {
    if (second->width == 0 || second->height == 0)
      throw Error("WindowParams: the second view \"" + second->name + "\"'s size " +
                  std::to_string(second->width) + " x " + std::to_string(second->height) +
                  " px must not be zero");
    if (second->name.empty() || second->name == kSceneView)
      throw Error("WindowParams: the second view's name \"" + second->name +
                  "\" must be neither empty nor \"" + kSceneView + "\"");
  }
  if (!std::isfinite(push_duration_s) || push_duration_s <= 0.0)
    throw Error("WindowParams: push_duration_s " + format_value(push_duration_s) +
                " must be positive and finite");
  render.validate();
}

const std::vector<Binding>& bindings() {
  static const std::vector<Binding> b = {
      {"left click", "select the object or the point under the pointer"},
      {"pointer motion", "hover: the reachability of the point under it"},
      {"space / Enter", "confirm"},
      {"Escape / right click", "cancel: the arm stops"},
      {"m / Tab", "the next mode"},
      {"j", "a joystick push (the single trigger)"},
      {"h", "this help on or off"},
  };
  return b;
}

const char* to_string(WindowStatus status) {
  switch (status) {
    case WindowStatus::Ok:
      return "ok";
    case WindowStatus::WrongSize:
      return "an image's size is not its view's";
    case WindowStatus::DisplayError:
      return "display error";
  }
  return "unknown";
}

DisplayWindow::DisplayWindow(WindowParams params) : params_(std::move(params)) {
  params_.validate();
  const unsigned w2 = params_.second ? params_.second->width : 0;
  const unsigned h2 = params_.second ? params_.second->height : 0;
  frame_.resize(std::max(params_.height, h2) + params_.bar_height_px, params_.width + w2,
                vpRGBa(0, 0, 0));
  scene_view_.resize(params_.height, params_.width, vpRGBa(60, 60, 60));
  if (params_.second) second_view_.resize(h2, w2, vpRGBa(60, 60, 60));
  compose();

  const std::string name = display_name();
  if (name.empty())
    throw Error("DisplayWindow: no X display to open the window on: DISPLAY is unset");
#if defined(VISP_HAVE_X11)
  try {
    impl_ = std::make_unique<Impl>();
    impl_->display.init(frame_, params_.x, params_.y, params_.title);
  } catch (const vpException& e) {
    impl_.reset();
    throw Error("DisplayWindow: cannot open the X display \"" + name + "\": " + e.getMessage());
  }
  redraw();
#else
  throw Error(
      "DisplayWindow: ViSP was built without X11 (VISP_HAVE_X11): no window on the "
      "X display \"" +
      name + "\"");
#endif
}

DisplayWindow::~DisplayWindow() {
#if defined(VISP_HAVE_X11)
  if (impl_) {
    try {
      vpDisplay::close(frame_);
    } catch (const std::exception&) {
      // Closing a window whose server went away: nothing left to release.
    }
  }
#endif
}

vpRect DisplayWindow::help_box() const {
  double input_w = 0.0, action_w = 0.0;
  for (const Binding& b : bindings()) {
    input_w = std::max(input_w, report::text_size(b.input).get_u());
    action_w = std::max(action_w, report::text_size(b.action).get_u());
  }
  const double width = 2 * kHelpPad + input_w + kHelpColumnGap + action_w;
  const double height = 2 * kHelpPad + kHelpRow * double(bindings().size() + 1);
  const double left = std::max(0.0, std::floor(0.5 * (params_.width - width)));
  const double top = std::max(0.0, std::floor(0.5 * (params_.height - height)));
  return vpRect(left, top, std::min(width, double(params_.width)),
                std::min(height, double(params_.height)));
}

void DisplayWindow::compose() {
  blit(frame_, scene_view_, 0, 0);
  if (params_.second) blit(frame_, second_view_, params_.width, 0);
  const unsigned bar_top = frame_.getHeight() - params_.bar_height_px;
  // The space beside the shorter view, and the bar.
  const vpRGBa panel(report::legend_panel_colour().R, report::legend_panel_colour().G,
                     report::legend_panel_colour().B);
  for (unsigned v = 0; v < frame_.getHeight(); ++v)
    for (unsigned u = 0; u < frame_.getWidth(); ++u) {
      const bool in_scene = u < params_.width && v < params_.height;
      const bool in_second = params_.second && u >= params_.width && v < params_.second->height;
      if (v >= bar_top || (!in_scene && !in_second)) frame_[v][u] = panel;
    }
  report::draw_text(frame_, bar_text(frame_.getWidth()), {bar_top + 3.0, 4.0}, vpColor::white);

  if (!help_) return;
  const vpRect box = help_box();
  vpImageDraw::drawRectangle(frame_, box, report::legend_panel_colour(), true);
  vpImageDraw::drawRectangle(frame_, box, vpColor::white, false, 2);
  double input_w = 0.0;
  for (const Binding& b : bindings())
    input_w = std::max(input_w, report::text_size(b.input).get_u());
  const double left = box.getLeft() + kHelpPad;
  double v = box.getTop() + kHelpPad;
  report::draw_text(frame_, "Bindings (h: close)", {v, left}, vpColor::white);
  for (const Binding& b : bindings()) {
    v += kHelpRow;
    report::draw_text(frame_, b.input, {v, left}, vpColor(255, 220, 0));
    report::draw_text(frame_, b.action, {v, left + input_w + kHelpColumnGap}, vpColor::white);
  }
}

void DisplayWindow::redraw() {
#if defined(VISP_HAVE_X11)
  if (!impl_) return;
  try {
    vpDisplay::display(frame_);
    vpDisplay::flush(frame_);
  } catch (const vpException& e) {
    last_error_ = e.getMessage();
  }
#endif
}

WindowStatus DisplayWindow::show(const ViewModel& vm, const vpImage<vpRGBa>& scene,
                                 const vpImage<vpRGBa>* second) {
  if (scene.getWidth() != params_.width || scene.getHeight() != params_.height)
    return WindowStatus::WrongSize;
  if (second && (!params_.second || second->getWidth() != params_.second->width ||
                 second->getHeight() != params_.second->height))
    return WindowStatus::WrongSize;
  try {
    scene_view_ = scene;
    draw_view(scene_view_, vm, kSceneView, params_.render);
    if (second) {
      second_view_ = *second;
      draw_view(second_view_, vm, params_.second->name, params_.render);
    }
    compose();
  } catch (const std::exception& e) {
    last_error_ = e.what();
    return WindowStatus::DisplayError;
  }
  last_error_.clear();
  redraw();
  return last_error_.empty() ? WindowStatus::Ok : WindowStatus::DisplayError;
}

std::optional<InputEvent> DisplayWindow::at_pixel(InputKind kind, double time,
                                                  const vpImagePoint& p) const {
  const double u = p.get_u(), v = p.get_v();
  if (!(u >= 0.0 && v >= 0.0)) return std::nullopt;
  InputEvent e;
  e.kind = kind;
  e.time = time;
  if (u < params_.width && v < params_.height) {
    e.view = kSceneView;
    e.pixel = p;
    return e;
  }
  if (params_.second && u >= params_.width && u < params_.width + params_.second->width &&
      v < params_.second->height) {
    e.view = params_.second->name;
    e.pixel = vpImagePoint(v, u - params_.width);
    return e;
  }
  return std::nullopt;
}

std::vector<InputEvent> DisplayWindow::poll(double time) {
  std::vector<InputEvent> out;
#if defined(VISP_HAVE_X11)
  if (!impl_) return out;
  try {
    vpImagePoint ip;
    std::optional<vpImagePoint> moved;
    for (int k = 0; k < kMaxEventsPerPoll && vpDisplay::getPointerMotionEvent(frame_, ip); ++k)
      moved = ip;
    if (moved && (!last_pointer_ || *last_pointer_ != *moved)) {
      last_pointer_ = moved;
      if (auto e = at_pixel(InputKind::Hover, time, *moved)) out.push_back(*e);
    }
    vpMouseButton::vpMouseButtonType button = vpMouseButton::none;
    for (int k = 0; k < kMaxEventsPerPoll && vpDisplay::getClick(frame_, ip, button, false); ++k) {
      if (button == vpMouseButton::button1) {
        if (auto e = at_pixel(InputKind::Click, time, ip)) out.push_back(*e);
      } else if (button == vpMouseButton::button3) {
        out.push_back(InputEvent::cancel(time));
      }
    }
    for (int k = 0; k < kMaxEventsPerPoll && vpDisplay::getClickUp(frame_, ip, button, false);
         ++k) {
    }
    std::string key;
    for (int k = 0; k < kMaxEventsPerPoll && vpDisplay::getKeyboardEvent(frame_, key, false); ++k) {
      const char c = key.empty() ? '\0' : key[0];
      switch (c) {
        case ' ':
        case '\r':
        case '\n':
          out.push_back(InputEvent::confirm(time));
          break;
        case '\x1b':
          out.push_back(InputEvent::cancel(time));
          break;
        case 'm':
        case '\t':
          out.push_back(InputEvent::cycle(time));
          break;
        case 'j':
          push_until_ = time + params_.push_duration_s;
          break;
        case 'h':
          help_ = !help_;
          compose();
          redraw();
          break;
        default:
          break;
      }
      key.clear();
    }
  } catch (const std::exception& e) {
    last_error_ = e.what();
  }
#endif
  if (push_until_) {
    if (time < *push_until_) {
      out.push_back(InputEvent::joystick(time, 1.0));
    } else {
      out.push_back(InputEvent::joystick(time, 0.0));
      push_until_.reset();
    }
  }
  return out;
}

std::vector<InputEvent> DisplayWindow::poll(double time, DisplayInterface& ui) {
  std::vector<InputEvent> events = poll(time);
  for (const InputEvent& e : events) ui.post(e);
  return events;
}

std::optional<vpImage<vpRGBa>> DisplayWindow::screenshot() {
#if defined(VISP_HAVE_X11)
  if (impl_) {
    try {
      vpImage<vpRGBa> I;
      impl_->display.getImage(I);
      if (I.getWidth() == frame_.getWidth() && I.getHeight() == frame_.getHeight()) return I;
      last_error_ = "the window read back is " + std::to_string(I.getWidth()) + " x " +
                    std::to_string(I.getHeight()) + " px";
    } catch (const vpException& e) {
      last_error_ = e.getMessage();
    }
  }
#endif
  return std::nullopt;
}

}  // namespace vistask::interfaces::display
