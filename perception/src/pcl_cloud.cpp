#include "pcl_cloud.hpp"

#include <cmath>
#include <limits>

namespace vistask::perception {

pcl::PointCloud<pcl::PointXYZRGB> to_pcl(const OrganisedCloud& cloud) {
  pcl::PointCloud<pcl::PointXYZRGB> out;
  to_pcl(cloud, out);
  return out;
}

void to_pcl(const OrganisedCloud& cloud, pcl::PointCloud<pcl::PointXYZRGB>& out) {
  out.resize(cloud.points.size());
  out.width = cloud.width;
  out.height = cloud.height;
  bool dense = true;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    const CloudPoint& p = cloud.points[i];
    pcl::PointXYZRGB& q = out[i];
    q.r = p.r;
    q.g = p.g;
    q.b = p.b;
    q.a = 255;
    if (p.valid()) {
      q.x = p.x;
      q.y = p.y;
      q.z = p.z;
    } else {
      q.x = q.y = q.z = nan;
      dense = false;
    }
  }
  out.is_dense = dense;
}

OrganisedCloud from_pcl(const pcl::PointCloud<pcl::PointXYZRGB>& cloud) {
  OrganisedCloud out;
  out.width = cloud.width;
  out.height = cloud.height;
  if (static_cast<std::size_t>(cloud.width) * cloud.height != cloud.size()) {
    // An inconsistent header: keep the points, as an unorganised cloud.
    out.width = static_cast<unsigned>(cloud.size());
    out.height = 1;
  }
  out.points.resize(cloud.size());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const pcl::PointXYZRGB& q = cloud[i];
    CloudPoint& p = out.points[i];
    p.r = q.r;
    p.g = q.g;
    p.b = q.b;
    if (std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z)) {
      p.x = q.x;
      p.y = q.y;
      p.z = q.z;
    } else {
      p.x = p.y = p.z = nan;
    }
  }
  return out;
}

}  // namespace vistask::perception
