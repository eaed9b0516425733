#include <vistask/interfaces/display/view_model.hpp>

namespace vistask::interfaces::display {

const char* to_string(OverlayKind kind) {
  switch (kind) {
    case OverlayKind::ObjectRing:
      return "object ring";
    case OverlayKind::ClickPoint:
      return "click point";
    case OverlayKind::CursorRing:
      return "cursor ring";
    case OverlayKind::GraspPoint:
      return "grasp point";
    case OverlayKind::Reachability:
      return "reachability";
    case OverlayKind::ModeLabel:
      return "mode label";
    case OverlayKind::TrajectoryStep:
      return "trajectory step";
    case OverlayKind::CompliantAction:
      return "compliant action";
    case OverlayKind::RobotState:
      return "robot state";
    case OverlayKind::Status:
      return "status";
    case OverlayKind::PresetIcon:
      return "preset icon";
    case OverlayKind::Distance:
      return "distance";
    case OverlayKind::Text:
      return "text";
  }
  return "unknown";
}

const char* to_string(OverlayColour colour) {
  switch (colour) {
    case OverlayColour::Green:
      return "green";
    case OverlayColour::Red:
      return "red";
    case OverlayColour::Blue:
      return "blue";
    case OverlayColour::Purple:
      return "purple";
    case OverlayColour::Grey:
      return "grey";
    case OverlayColour::White:
      return "white";
    case OverlayColour::Yellow:
      return "yellow";
  }
  return "unknown";
}

std::vector<Overlay> ViewModel::of(OverlayKind kind) const {
  std::vector<Overlay> out;
  for (const Overlay& o : overlays)
    if (o.kind == kind) out.push_back(o);
  return out;
}

std::optional<Overlay> ViewModel::find(OverlayKind kind, std::size_t index) const {
  for (const Overlay& o : overlays)
    if (o.kind == kind && o.index && *o.index == index) return o;
  return std::nullopt;
}

}  // namespace vistask::interfaces::display
