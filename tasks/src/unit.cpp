#include <vistask/tasks/unit.hpp>

namespace vistask::tasks {

std::string to_string(Unit u) {
  switch (u) {
    case Unit::Pixel:
      return "px";
    case Unit::Metre:
      return "m";
    case Unit::Radian:
      return "rad";
    case Unit::Newton:
      return "N";
  }
  return "unknown";
}

}  // namespace vistask::tasks
