#include <vistask/interfaces/display/input_event.hpp>

namespace vistask::interfaces::display {

const char* to_string(InputKind kind) {
  switch (kind) {
    case InputKind::Click:
      return "click";
    case InputKind::Hover:
      return "hover";
    case InputKind::Joystick:
      return "joystick";
    case InputKind::ModeCycle:
      return "cycle";
    case InputKind::Confirm:
      return "confirm";
    case InputKind::Cancel:
      return "cancel";
  }
  return "unknown";
}

std::optional<InputKind> input_kind_from_string(const std::string& word) {
  for (InputKind k : {InputKind::Click, InputKind::Hover, InputKind::Joystick, InputKind::ModeCycle,
                      InputKind::Confirm, InputKind::Cancel})
    if (word == to_string(k)) return k;
  return std::nullopt;
}

InputEvent InputEvent::simple(InputKind kind, double time) {
  InputEvent e;
  e.kind = kind;
  e.time = time;
  return e;
}

InputEvent InputEvent::click(double time, double u, double v, std::string view) {
  InputEvent e = simple(InputKind::Click, time);
  e.view = std::move(view);
  e.pixel.set_uv(u, v);
  return e;
}

InputEvent InputEvent::hover(double time, double u, double v, std::string view) {
  InputEvent e = click(time, u, v, std::move(view));
  e.kind = InputKind::Hover;
  return e;
}

InputEvent InputEvent::joystick(double time, double magnitude) {
  InputEvent e = simple(InputKind::Joystick, time);
  e.magnitude = magnitude;
  return e;
}

}  // namespace vistask::interfaces::display
