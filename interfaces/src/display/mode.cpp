#include <vistask/interfaces/display/mode.hpp>

namespace vistask::interfaces::display {

const char* to_string(Mode mode) {
  switch (mode) {
    case Mode::List:
      return "1D list";
    case Mode::Click:
      return "2D click";
    case Mode::GeneralPick:
      return "general pick";
    case Mode::GeneralPlace:
      return "general place";
    case Mode::Compliant:
      return "compliant";
  }
  return "unknown";
}

const char* state_prefix(Mode mode) {
  switch (mode) {
    case Mode::List:
      return "list";
    case Mode::Click:
      return "click";
    case Mode::GeneralPick:
      return "pick";
    case Mode::GeneralPlace:
      return "place";
    case Mode::Compliant:
      return "compliant";
  }
  return "unknown";
}

std::vector<Mode> default_mode_cycle() {
  return {Mode::List, Mode::Click, Mode::GeneralPick, Mode::GeneralPlace, Mode::Compliant};
}

}  // namespace vistask::interfaces::display
