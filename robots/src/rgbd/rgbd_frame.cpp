#include <vistask/robots/rgbd/rgbd_frame.hpp>

#include <cmath>

namespace vistask::robots {

std::optional<vpTranslationVector> point_at(const RgbdFrame& frame, int u, int v) {
  if (u < 0 || v < 0 || u >= static_cast<int>(frame.width()) ||
      v >= static_cast<int>(frame.height())) {
    return std::nullopt;
  }
  const double z = frame.depth[static_cast<unsigned>(v)][static_cast<unsigned>(u)];
  if (!std::isfinite(z)) return std::nullopt;
  const vpCameraParameters& K = frame.intrinsics;
  return vpTranslationVector(z * (u - K.get_u0()) / K.get_px(), z * (v - K.get_v0()) / K.get_py(),
                             z);
}

std::optional<std::array<double, 2>> pixel_of(const RgbdFrame& frame,
                                              const vpTranslationVector& p_k) {
  const double z = p_k[2];
  if (!(z > 0.0) || !std::isfinite(p_k[0]) || !std::isfinite(p_k[1]) || !std::isfinite(z)) {
    return std::nullopt;
  }
  const vpCameraParameters& K = frame.intrinsics;
  return std::array<double, 2>{
      {K.get_u0() + K.get_px() * p_k[0] / z, K.get_v0() + K.get_py() * p_k[1] / z}};
}

}  // namespace vistask::robots
