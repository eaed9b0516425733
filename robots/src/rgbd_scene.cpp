#include <vistask/robots/rgbd_scene.hpp>

#include <cmath>
#include <set>
#include <string>

#include <vistask/tasks/error.hpp>

namespace vistask::robots {
namespace {

const char* shape_name(Shape shape) {
  switch (shape) {
    case Shape::Plane:
      return "plane";
    case Shape::Box:
      return "box";
    case Shape::Cylinder:
      return "cylinder";
    case Shape::Sphere:
      return "sphere";
  }
  return "unknown shape";
}

//! The size components a shape uses (see Shape).
std::array<bool, 3> used_sizes(Shape shape) {
  switch (shape) {
    case Shape::Plane:
      return {{true, true, false}};
    case Shape::Box:
      return {{true, true, true}};
    case Shape::Cylinder:
      return {{true, false, true}};
    case Shape::Sphere:
      return {{true, false, false}};
  }
  return {{false, false, false}};
}

bool is_rigid(const vpHomogeneousMatrix& M) {
  for (unsigned r = 0; r < 4; ++r) {
    for (unsigned c = 0; c < 4; ++c) {
      if (!std::isfinite(M[r][c])) return false;
    }
  }
  return M.isAnHomogeneousMatrix(1e-6);
}

}  // namespace

const SceneSolid* RgbdScene::find(std::uint16_t id) const {
  for (const SceneSolid& s : solids) {
    if (s.id == id) return &s;
  }
  return nullptr;
}

void RgbdScene::validate() const {
  std::set<std::uint16_t> ids;
  for (std::size_t k = 0; k < solids.size(); ++k) {
    const SceneSolid& s = solids[k];
    const std::string who = "RgbdScene: solid " + std::to_string(k) + " (id " +
                            std::to_string(s.id) + ", " + shape_name(s.shape) + ")";
    if (s.id == 0) throw Error(who + ": id 0 is reserved for 'nothing'");
    if (!ids.insert(s.id).second)
      throw Error(who + ": id " + std::to_string(s.id) + " is repeated");
    const int shape = static_cast<int>(s.shape);
    if (shape < 0 || shape > static_cast<int>(Shape::Sphere)) {
      throw Error(who + ": invalid shape value " + std::to_string(shape));
    }
    const std::array<bool, 3> used = used_sizes(s.shape);
    for (unsigned c = 0; c < 3; ++c) {
      if (used[c] && !(std::isfinite(s.size[c]) && s.size[c] > 0.0)) {
        throw Error(who + ": size[" + std::to_string(c) + "] = " + std::to_string(s.size[c]) +
                    " m is not a finite positive length");
      }
    }
    if (!is_rigid(s.wMo)) throw Error(who + ": wMo is not a rigid transform");
  }
}

}  // namespace vistask::robots
