// PCL's textbook tabletop pipeline (tabletop_textbook.hpp): the sequence of PCL's
// tutorials (voxel grid, planar segmentation, convex hull, polygonal prism, Euclidean
// cluster extraction), with no rule or guard of the project's own.
#include <vistask/perception/tabletop_textbook.hpp>

#include <cmath>
#include <string>

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/filters/crop_box.h>
#include <pcl/filters/project_inliers.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/extract_polygonal_prism_data.h>
#include <pcl/segmentation/sac_segmentation.h>
#include <pcl/surface/convex_hull.h>

#include <vistask/core/error.hpp>

#include "pcl_cloud.hpp"

namespace vistask::perception {

namespace {

using Point = pcl::PointXYZRGB;
using Cloud = pcl::PointCloud<Point>;

void require(bool ok, const std::string& what, double value) {
  if (!ok) throw Error("TextbookTabletopParams: " + what + " (got " + format_value(value) + ")");
}

}  // namespace

void TextbookTabletopParams::validate() const {
  require(std::isfinite(voxel_size) && voxel_size > 0.0, "voxel_size must be > 0", voxel_size);
  const double up2 = up_k.sumSquare();
  require(std::isfinite(up2) && up2 > 1e-12, "up_k must be a finite non-zero vector", up2);
  require(std::isfinite(crop_min_z), "crop_min_z must be finite", crop_min_z);
  require(std::isfinite(crop_max_z) && crop_max_z > crop_min_z,
          "crop_max_z must be finite and > crop_min_z", crop_max_z);
  require(std::isfinite(max_normal_angle_deg) && max_normal_angle_deg > 0.0 &&
              max_normal_angle_deg < 90.0,
          "max_normal_angle_deg must be in (0, 90)", max_normal_angle_deg);
  require(std::isfinite(plane_threshold) && plane_threshold > 0.0, "plane_threshold must be > 0",
          plane_threshold);
  require(ransac_iterations >= 1, "ransac_iterations must be >= 1", ransac_iterations);
  require(std::isfinite(min_height) && min_height >= 0.0, "min_height must be >= 0", min_height);
  require(std::isfinite(max_height) && max_height > min_height,
          "max_height must be finite and > min_height", max_height);
  require(std::isfinite(cluster_tolerance) && cluster_tolerance > 0.0,
          "cluster_tolerance must be > 0", cluster_tolerance);
  require(min_cluster_size >= 1, "min_cluster_size must be >= 1", min_cluster_size);
  require(max_cluster_size >= min_cluster_size, "max_cluster_size must be >= min_cluster_size",
          max_cluster_size);
}

TextbookTabletopResult segment_tabletop_textbook(const OrganisedCloud& cloud,
                                                 const TextbookTabletopParams& params) {
  params.validate();
  TextbookTabletopResult result;
  result.status = TabletopStatus::EmptyCloud;
  if (cloud.valid_count() == 0) return result;

  // 1. Downsampling (VoxelGrid drops the NaN points of missing depth).
  Cloud::Ptr full(new Cloud(to_pcl(cloud)));
  Cloud::Ptr down(new Cloud);
  pcl::VoxelGrid<Point> grid;
  const float leaf = static_cast<float>(params.voxel_size);
  grid.setInputCloud(full);
  grid.setLeafSize(leaf, leaf, leaf);
  grid.filter(*down);

  // 2. The working volume, by height in w.
  if (params.wMk) {
    Eigen::Matrix4f wMk;
    for (unsigned r = 0; r < 4; ++r)
      for (unsigned c = 0; c < 4; ++c) wMk(r, c) = static_cast<float>((*params.wMk)[r][c]);
    constexpr float kFar = static_cast<float>(kMaxTabletopCoordinate);
    pcl::CropBox<Point> crop;
    crop.setInputCloud(down);
    crop.setTransform(Eigen::Affine3f(wMk));
    crop.setMin(Eigen::Vector4f(-kFar, -kFar, static_cast<float>(params.crop_min_z), 1.0f));
    crop.setMax(Eigen::Vector4f(kFar, kFar, static_cast<float>(params.crop_max_z), 1.0f));
    Cloud::Ptr cropped(new Cloud);
    crop.filter(*cropped);
    down = cropped;
  }
  result.voxels = down->size();

  // 3. The dominant plane near up_k: RANSAC, coefficients refined by least squares.
  result.status = TabletopStatus::NoPlane;
  if (down->size() < 3) return result;
  const double up_norm = std::sqrt(params.up_k.sumSquare());
  const Eigen::Vector3f up(static_cast<float>(params.up_k[0] / up_norm),
                           static_cast<float>(params.up_k[1] / up_norm),
                           static_cast<float>(params.up_k[2] / up_norm));
  pcl::SACSegmentation<Point> seg;
  seg.setOptimizeCoefficients(true);
  seg.setModelType(pcl::SACMODEL_PERPENDICULAR_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setAxis(up);
  seg.setEpsAngle(params.max_normal_angle_deg * M_PI / 180.0);
  seg.setDistanceThreshold(params.plane_threshold);
  seg.setMaxIterations(params.ransac_iterations);
  seg.setInputCloud(down);
  pcl::PointIndices::Ptr inliers(new pcl::PointIndices);
  pcl::ModelCoefficients::Ptr coefficients(new pcl::ModelCoefficients);
  seg.segment(*inliers, *coefficients);
  if (inliers->indices.size() < 3 || coefficients->values.size() != 4) return result;
  Eigen::Vector3d n(coefficients->values[0], coefficients->values[1], coefficients->values[2]);
  double d = coefficients->values[3];
  const double norm = n.norm();
  if (!(norm > 0.0)) return result;
  n /= norm;
  d /= norm;
  if (d < 0.0) {  // the sensor, at the origin, on the positive side
    n = -n;
    d = -d;
  }
  result.normal = vpTranslationVector(n.x(), n.y(), n.z());
  result.d = d;
  result.plane_voxels = inliers->indices.size();

  // 4. The 2D convex hull of the inliers projected on the plane.
  Cloud::Ptr projected(new Cloud);
  pcl::ProjectInliers<Point> project;
  project.setModelType(pcl::SACMODEL_PLANE);
  project.setInputCloud(down);
  project.setIndices(inliers);
  project.setModelCoefficients(coefficients);
  project.filter(*projected);
  Cloud::Ptr hull(new Cloud);
  pcl::ConvexHull<Point> chull;
  chull.setDimension(2);
  chull.setInputCloud(projected);
  chull.reconstruct(*hull);
  if (hull->size() < 3) return result;
  for (const Point& p : *hull) result.hull.emplace_back(p.x, p.y, p.z);

  // 5. The points in the prism above the hull (PCL orients its normal towards the view
  // point, the origin by default: the sensor).
  pcl::ExtractPolygonalPrismData<Point> prism;
  prism.setInputCloud(down);
  prism.setInputPlanarHull(hull);
  prism.setHeightLimits(params.min_height, params.max_height);
  pcl::PointIndices::Ptr in_prism(new pcl::PointIndices);
  prism.segment(*in_prism);
  result.status = TabletopStatus::NoObjects;
  if (in_prism->indices.empty()) return result;

  // 6. Euclidean clusters of the points in the prism.
  pcl::search::KdTree<Point>::Ptr tree(new pcl::search::KdTree<Point>);
  std::vector<pcl::PointIndices> clusters;
  pcl::EuclideanClusterExtraction<Point> ec;
  ec.setClusterTolerance(params.cluster_tolerance);
  ec.setMinClusterSize(params.min_cluster_size);
  ec.setMaxClusterSize(params.max_cluster_size);
  ec.setSearchMethod(tree);
  ec.setInputCloud(down);
  ec.setIndices(in_prism);
  ec.extract(clusters);
  for (const pcl::PointIndices& c : clusters) {
    TextbookObject o;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int i : c.indices) {
      const Eigen::Vector3d p =
          (*down)[static_cast<std::size_t>(i)].getVector3fMap().cast<double>();
      sum += p;
      o.height = std::max(o.height, n.dot(p) + d);
    }
    o.voxels = c.indices.size();
    sum /= static_cast<double>(o.voxels);
    o.centroid = vpTranslationVector(sum.x(), sum.y(), sum.z());
    result.objects.push_back(o);
  }
  if (!result.objects.empty()) result.status = TabletopStatus::Ok;
  return result;
}

}  // namespace vistask::perception
