#include <vistask/robots/cameras/camera.hpp>

#include <cmath>
#include <string>

#include <vistask/core/error.hpp>

namespace vistask::robots {

void Camera::validate() const {
  const std::string who = "Camera \"" + name + "\": ";
  if (name.empty()) throw Error("Camera: empty name");
  if (width == 0 || height == 0) {
    throw Error(who + "image size " + std::to_string(width) + "x" + std::to_string(height) +
                " is empty");
  }
  if (!(intrinsics.get_px() > 0.0) || !(intrinsics.get_py() > 0.0)) {
    throw Error(who + "focal lengths px = " + std::to_string(intrinsics.get_px()) +
                ", py = " + std::to_string(intrinsics.get_py()) + " are not positive");
  }
  if (!std::isfinite(intrinsics.get_u0()) || !std::isfinite(intrinsics.get_v0())) {
    throw Error(who + "principal point is not finite");
  }
  if (intrinsics.get_projModel() != vpCameraParameters::perspectiveProjWithoutDistortion) {
    throw Error(who +
                "intrinsics have a distortion model; only the pinhole model without "
                "distortion is simulated");
  }
  if (!pose.isAnHomogeneousMatrix()) {
    throw Error(who + (mount == Mount::EyeToHand ? "wMc" : "eMc") + " is not a rigid transform");
  }
}

vpHomogeneousMatrix Camera::wMc(const vpHomogeneousMatrix& wMe) const {
  return mount == Mount::EyeToHand ? pose : wMe * pose;
}

}  // namespace vistask::robots
