#pragma once
//! \file pcl_cloud.hpp
//! Conversions between vistask's OrganisedCloud and pcl::PointCloud<pcl::PointXYZRGB>.
//! Private to perception (PCL types stay inside the module, which links PCL privately):
//! the PCL reference of the tabletop path and the PCD files use it.

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <vistask/perception/cloud.hpp>

namespace vistask::perception {

//! The PCL cloud of an organised cloud: same width, height and point order, NaN x, y, z
//! where depth is missing (is_dense is false then). The intrinsics are not carried.
pcl::PointCloud<pcl::PointXYZRGB> to_pcl(const OrganisedCloud& cloud);
//! The same into an existing PCL cloud, reusing its storage.
void to_pcl(const OrganisedCloud& cloud, pcl::PointCloud<pcl::PointXYZRGB>& out);

//! The organised cloud of a PCL cloud: same width, height (1 for an unorganised cloud) and
//! point order; a point with any non-finite coordinate becomes missing (all NaN).
OrganisedCloud from_pcl(const pcl::PointCloud<pcl::PointXYZRGB>& cloud);

}  // namespace vistask::perception
