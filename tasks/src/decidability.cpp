#include <vistask/tasks/decidability.hpp>

namespace vistask::tasks {

std::string to_string(Decidability d) {
  switch (d) {
    case Decidability::Projective:
      return "projective";
    case Decidability::Affine:
      return "affine";
    case Decidability::Euclidean:
      return "euclidean";
  }
  return "unknown";
}

}  // namespace vistask::tasks
