#pragma once
//! \file cloud.hpp
//! Organised point clouds: one 3D point per pixel of a depth image, in the sensor frame k,
//! NaN where depth is missing. This is vistask's own light type so that headers need not
//! include PCL (perception converts to and from pcl::PointCloud<pcl::PointXYZRGB> inside,
//! src/pcl_cloud.hpp).

#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpRGBa.h>
#include <visp3/core/vpTranslationVector.h>

namespace vistask::perception {

//! A point of an organised cloud [m]; x, y, z are NaN when the pixel has no depth.
struct CloudPoint {
  float x, y, z;
  std::uint8_t r, g, b;

  bool valid() const { return std::isfinite(z); }
};

//! Row-major, width x height points (index = v * width + u). An unorganised cloud (a PCD
//! file written without its grid) has height 1.
struct OrganisedCloud {
  unsigned width{0};
  unsigned height{0};
  std::vector<CloudPoint> points;
  //! The intrinsics of the depth image the cloud came from, when known (for pixel <-> 3D).
  std::optional<vpCameraParameters> intrinsics;

  bool empty() const { return points.empty(); }
  bool organised() const { return height > 1; }
  const CloudPoint& at(unsigned u, unsigned v) const { return points[v * width + u]; }
  CloudPoint& at(unsigned u, unsigned v) { return points[v * width + u]; }
  //! Number of points with depth.
  std::size_t valid_count() const;
};

//! The cloud of a depth image [m, NaN = missing] with its registered colour (same size),
//! through pinhole intrinsics without distortion. Throws vistask::Error if the sizes
//! differ.
OrganisedCloud cloud_from_depth(const vpImage<float>& depth, const vpImage<vpRGBa>& colour,
                                const vpCameraParameters& intrinsics);
//! The same into an existing cloud, reusing its storage (the per-cycle form).
void cloud_from_depth(const vpImage<float>& depth, const vpImage<vpRGBa>& colour,
                      const vpCameraParameters& intrinsics, OrganisedCloud& cloud);

//! The point at pixel (u, v), nullopt outside the grid or where depth is missing.
std::optional<vpTranslationVector> point_at(const OrganisedCloud& cloud, int u, int v);

}  // namespace vistask::perception
