#include <vistask/robots/cameras/marker.hpp>

#include <cmath>

#include <vistask/core/error.hpp>

namespace vistask::robots {

void Marker::validate() const {
  if (name.empty()) throw Error("Marker: empty name");
  for (unsigned i = 0; i < 3; ++i) {
    if (!std::isfinite(position[i])) throw Error("Marker \"" + name + "\": position is not finite");
  }
}

vpTranslationVector Marker::position_w(const vpHomogeneousMatrix& wMe) const {
  if (attachment == Attachment::World) return position;
  return wMe.getRotationMatrix() * position + wMe.getTranslationVector();
}

std::vector<std::string> feature_names(const std::vector<Marker>& markers) {
  std::vector<std::string> names;
  names.reserve(markers.size());
  for (const Marker& m : markers) names.push_back(m.name);
  return names;
}

}  // namespace vistask::robots
