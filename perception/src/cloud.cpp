#include <vistask/perception/cloud.hpp>

#include <limits>
#include <string>

#include <vistask/core/error.hpp>

namespace vistask::perception {

std::size_t OrganisedCloud::valid_count() const {
  std::size_t n = 0;
  for (const CloudPoint& p : points) n += p.valid() ? 1 : 0;
  return n;
}

OrganisedCloud cloud_from_depth(const vpImage<float>& depth, const vpImage<vpRGBa>& colour,
                                const vpCameraParameters& intrinsics) {
  OrganisedCloud cloud;
  cloud_from_depth(depth, colour, intrinsics, cloud);
  return cloud;
}

void cloud_from_depth(const vpImage<float>& depth, const vpImage<vpRGBa>& colour,
                      const vpCameraParameters& intrinsics, OrganisedCloud& cloud) {
  const unsigned w = depth.getWidth(), h = depth.getHeight();
  if (colour.getWidth() != w || colour.getHeight() != h)
    throw Error("cloud_from_depth: colour image is " + std::to_string(colour.getWidth()) + "x" +
                std::to_string(colour.getHeight()) + ", depth image is " + std::to_string(w) + "x" +
                std::to_string(h));
  cloud.width = w;
  cloud.height = h;
  cloud.points.resize(static_cast<std::size_t>(w) * h);
  cloud.intrinsics = intrinsics;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  // Normalised coordinates x = (u - u0) / px, y = (v - v0) / py, as vpPixelMeterConversion
  // without distortion, precomputed per column and per row.
  const double u0 = intrinsics.get_u0(), v0 = intrinsics.get_v0();
  const double inv_px = 1.0 / intrinsics.get_px(), inv_py = 1.0 / intrinsics.get_py();
  for (unsigned v = 0; v < h; ++v) {
    const float y = static_cast<float>((v - v0) * inv_py);
    const float* drow = depth[v];
    const vpRGBa* crow = colour[v];
    CloudPoint* out = &cloud.points[static_cast<std::size_t>(v) * w];
    for (unsigned u = 0; u < w; ++u) {
      const float z = drow[u];
      CloudPoint& p = out[u];
      p.r = crow[u].R;
      p.g = crow[u].G;
      p.b = crow[u].B;
      if (std::isfinite(z) && z > 0.0f) {
        const float x = static_cast<float>((u - u0) * inv_px);
        p.x = x * z;
        p.y = y * z;
        p.z = z;
      } else {
        p.x = p.y = p.z = nan;
      }
    }
  }
}

std::optional<vpTranslationVector> point_at(const OrganisedCloud& cloud, int u, int v) {
  if (u < 0 || v < 0 || static_cast<unsigned>(u) >= cloud.width ||
      static_cast<unsigned>(v) >= cloud.height)
    return std::nullopt;
  const std::size_t i = static_cast<std::size_t>(v) * cloud.width + static_cast<std::size_t>(u);
  if (i >= cloud.points.size() || !cloud.points[i].valid()) return std::nullopt;
  const CloudPoint& p = cloud.points[i];
  return vpTranslationVector(p.x, p.y, p.z);
}

}  // namespace vistask::perception
