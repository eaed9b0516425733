// The accuracy-tuned reference tabletop pipeline (thesis §4.3.1.3), built of the stages of
// PCL's textbook sequence: VoxelGrid, SACSegmentation (SACMODEL_PERPENDICULAR_PLANE, RANSAC),
// ProjectInliers + ConvexHull (2D), ExtractPolygonalPrismData, EuclideanClusterExtraction
// (the textbook sequence alone is tabletop_textbook.cpp). Around it, the rules both paths share
// (TabletopParams): the table is the highest accepted plane (the floor often has more voxels),
// accepted by the width of its largest connected patch (Euclidean clusters of its inliers); points
// over unseen table are kept with the prism's; each cluster is mapped back to the full-resolution
// pixels (nearest clustered voxel point) and takes in the low points beside it; objects are
// described by the code the fast path uses.
#include <vistask/perception/tabletop.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/filters/project_inliers.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/extract_polygonal_prism_data.h>
#include <pcl/segmentation/sac_segmentation.h>
#include <pcl/surface/convex_hull.h>

#include "pcl_cloud.hpp"
#include "tabletop_common.hpp"

namespace vistask::perception {

using Point = pcl::PointXYZRGB;
using Cloud = pcl::PointCloud<Point>;

namespace {

//! The bounding box of points (finite: in_range); empty (lo > hi) without any.
struct Box {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  template <class P>
  void add(const P& p) {
    const Eigen::Vector3d q(p.x, p.y, p.z);
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
};

//! The smallest leaf >= `leaf` for which VoxelGrid's indices fit in 32 bits over the box:
//! VoxelGrid refuses (and passes its whole input through) when (1 + extent_x / leaf)
//! (1 + extent_y / leaf)(1 + extent_z / leaf) exceeds 2^31 - 1; half of that leaves room for
//! its float rounding.
double voxel_leaf(const Box& box, double leaf) {
  if (!(box.lo.x() <= box.hi.x())) return leaf;  // no point
  const Eigen::Vector3d extent = box.hi - box.lo;
  constexpr double kLimit = 0.5 * std::numeric_limits<std::int32_t>::max();
  auto cells = [&](double l) {
    return (std::floor(extent.x() / l) + 1.0) * (std::floor(extent.y() / l) + 1.0) *
           (std::floor(extent.z() / l) + 1.0);
  };
  if (cells(leaf) <= kLimit) return leaf;
  // From at or below the answer (the largest extent alone needs this much), up by 1 %
  // steps: a few hundred at most.
  double l = std::max(leaf, extent.maxCoeff() / kLimit);
  while (cells(l) > kLimit) l *= 1.01;
  return l;
}

}  // namespace

TabletopResult segment_tabletop_pcl(const OrganisedCloud& input, const TabletopParams& params) {
  params.validate();
  TabletopResult result;
  result.status = TabletopStatus::EmptyCloud;
  result.voxel_size = params.voxel_size;
  if (input.points.size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
    result.dropped_points = input.points.size();  // beyond PCL's 32-bit indices
    return result;
  }
  // Points beyond kMaxTabletopCoordinate (or with a non-finite x or y) are left out; a
  // cloud whose grid does not match its points is taken as unorganised.
  result.dropped_points = detail::count_out_of_range(input);
  const bool consistent =
      static_cast<std::size_t>(input.width) * input.height == input.points.size();
  OrganisedCloud cleaned;
  if (result.dropped_points > 0 || !consistent) {
    detail::drop_out_of_range(input, cleaned);
    if (!consistent) {
      cleaned.width = static_cast<unsigned>(cleaned.points.size());
      cleaned.height = 1;
    }
  }
  const OrganisedCloud& cloud = result.dropped_points > 0 || !consistent ? cleaned : input;
  if (cloud.valid_count() == 0) return result;
  const Eigen::Vector3d up = detail::unit_up(params);

  // Downsampling (NaN points are dropped by the filter), with a leaf whose voxel indices
  // fit.
  Cloud::Ptr full(new Cloud(to_pcl(cloud)));
  Cloud::Ptr down(new Cloud);
  pcl::VoxelGrid<Point> grid;
  grid.setInputCloud(full);
  Box box;
  for (const CloudPoint& p : cloud.points)
    if (p.valid()) box.add(p);
  result.voxel_size = voxel_leaf(box, params.voxel_size);
  result.voxel_enlarged = result.voxel_size > params.voxel_size;
  const float leaf = static_cast<float>(result.voxel_size);
  grid.setLeafSize(leaf, leaf, leaf);
  grid.filter(*down);

  // The table: the highest accepted plane near up_k, by RANSAC refined by least squares.
  result.status = TabletopStatus::NoPlane;
  if (down->size() < 3) return result;
  const double cos_max = std::cos(params.max_normal_angle_deg * M_PI / 180.0);
  pcl::SACSegmentation<Point> seg;
  seg.setOptimizeCoefficients(true);
  seg.setModelType(pcl::SACMODEL_PERPENDICULAR_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setAxis(up.cast<float>());
  seg.setEpsAngle(params.max_normal_angle_deg * M_PI / 180.0);
  seg.setDistanceThreshold(params.plane_threshold);
  seg.setMaxIterations(params.ransac_iterations);
  seg.setInputCloud(down);
  pcl::IndicesPtr active(new pcl::Indices(down->size()));
  for (std::size_t i = 0; i < down->size(); ++i) (*active)[i] = static_cast<int>(i);
  bool found = false;
  detail::Plane plane;
  std::size_t plane_inliers = 0;
  pcl::PointIndices::Ptr inliers;
  pcl::ModelCoefficients::Ptr coefficients;
  for (int search = 0; search < params.max_plane_searches && active->size() >= 3; ++search) {
    pcl::PointIndices::Ptr in(new pcl::PointIndices);
    pcl::ModelCoefficients::Ptr co(new pcl::ModelCoefficients);
    seg.setIndices(active);
    seg.segment(*in, *co);
    if (in->indices.size() < 3 || co->values.size() != 4) break;
    detail::Plane candidate;
    candidate.n = Eigen::Vector3d(co->values[0], co->values[1], co->values[2]);
    const double norm = candidate.n.norm();
    if (!(norm > 0.0)) break;
    candidate.n /= norm;
    candidate.d = co->values[3] / norm;
    candidate = detail::oriented_like(candidate, up);
    // The least-squares refinement may leave the cone the model was sampled in.
    bool ok = candidate.n.dot(up) >= cos_max;
    std::size_t count = 0;
    if (ok) {
      // The largest connected patch of the inliers must be wider than any object top:
      // Euclidean clusters of the inliers, on a coarser grid of half the link distance.
      Cloud::Ptr coarse(new Cloud);
      pcl::VoxelGrid<Point> coarse_grid;
      coarse_grid.setInputCloud(down);
      coarse_grid.setIndices(in);
      Box inlier_box;
      for (int i : in->indices) inlier_box.add((*down)[static_cast<std::size_t>(i)]);
      const float coarse_leaf =
          static_cast<float>(voxel_leaf(inlier_box, 0.5 * params.plane_patch_link));
      coarse_grid.setLeafSize(coarse_leaf, coarse_leaf, coarse_leaf);
      coarse_grid.filter(*coarse);
      std::vector<pcl::PointIndices> patches;
      pcl::EuclideanClusterExtraction<Point> ec;
      pcl::search::KdTree<Point>::Ptr patch_tree(new pcl::search::KdTree<Point>);
      ec.setClusterTolerance(params.plane_patch_link);
      ec.setMinClusterSize(1);
      ec.setMaxClusterSize(std::numeric_limits<int>::max());
      ec.setSearchMethod(patch_tree);
      ec.setInputCloud(coarse);
      ec.extract(patches);  // sorted by decreasing size
      std::vector<std::array<float, 3>> patch;
      if (!patches.empty())
        for (int i : patches.front().indices) {
          const Point& q = (*coarse)[i];
          patch.push_back({q.x, q.y, q.z});
        }
      count = detail::count_inliers(cloud, candidate, params.plane_threshold);
      ok = detail::accepted(count, detail::in_plane_width(patch, candidate), params);
    }
    pcl::IndicesPtr next(new pcl::Indices);
    if (ok) {
      found = true;
      plane = candidate;
      plane_inliers = count;
      inliers = in;
      coefficients = co;
      // A table may stand on this plane: search above it.
      for (int i : *active) {
        const Point& q = (*down)[i];
        if (plane.n.dot(Eigen::Vector3d(q.x, q.y, q.z)) + plane.d > params.plane_separation)
          next->push_back(i);
      }
    } else if (found) {
      break;  // what stands on the table is not a table
    } else {
      // Not a table: search the other points.
      std::vector<bool> taken(down->size(), false);
      for (int i : in->indices) taken[i] = true;
      for (int i : *active)
        if (!taken[i]) next->push_back(i);
    }
    active = next;
  }
  if (!found) return result;

  // 2D convex hull of the inliers projected on the plane.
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
  std::vector<vpTranslationVector> hull_k;
  hull_k.reserve(hull->size());
  for (const Point& p : *hull) hull_k.emplace_back(p.x, p.y, p.z);
  result.plane = detail::table_plane(plane, plane_inliers, std::move(hull_k));

  // The prism above the hull, between min_height and max_height; PCL orients the hull's
  // normal towards the view point, so it is put far along up_k.
  Eigen::Vector3d above = Eigen::Vector3d::Zero();
  for (const Point& p : *hull) above += Eigen::Vector3d(p.x, p.y, p.z);
  above = above / static_cast<double>(hull->size()) + 100.0 * up;
  pcl::ExtractPolygonalPrismData<Point> prism;
  prism.setInputPlanarHull(hull);
  prism.setHeightLimits(params.min_height, params.max_height);
  prism.setViewPoint(static_cast<float>(above.x()), static_cast<float>(above.y()),
                     static_cast<float>(above.z()));
  prism.setInputCloud(down);
  pcl::PointIndices::Ptr in_prism(new pcl::PointIndices);
  prism.segment(*in_prism);
  // Object points whose foot on the plane the sensor cannot see (out of view, occluded or
  // without depth): the table may continue there.
  const Eigen::Vector3f nf = plane.n.cast<float>();
  const float df = static_cast<float>(plane.d);
  auto out_of_view = [&](const Point& q, pcl::Indices& indices, int i) {
    const Eigen::Vector3f p = q.getVector3fMap();
    const float h = nf.dot(p) + df;
    if (h >= params.min_height && h <= params.max_height &&
        detail::foot_unseen(cloud, p, h, nf, 2.0f * static_cast<float>(params.plane_threshold)))
      indices.push_back(i);
  };
  {
    std::vector<bool> taken(down->size(), false);
    for (int i : in_prism->indices) taken[i] = true;
    for (std::size_t i = 0; i < down->size(); ++i)
      if (!taken[i]) out_of_view((*down)[i], in_prism->indices, static_cast<int>(i));
  }
  result.status = TabletopStatus::NoObjects;
  if (in_prism->indices.empty()) return result;

  // Euclidean clusters of the downsampled points in the prism; their size limits apply
  // to full-resolution points below, so none is dropped here.
  pcl::search::KdTree<Point>::Ptr tree(new pcl::search::KdTree<Point>);
  std::vector<pcl::PointIndices> clusters;
  pcl::EuclideanClusterExtraction<Point> ec;
  ec.setClusterTolerance(params.cluster_tolerance);
  ec.setMinClusterSize(1);
  ec.setMaxClusterSize(std::numeric_limits<int>::max());
  ec.setSearchMethod(tree);
  ec.setInputCloud(down);
  ec.setIndices(in_prism);
  ec.extract(clusters);
  if (clusters.empty()) return result;

  // Full resolution: the valid pixels in the same prism, each given the cluster of the
  // nearest clustered voxel point within cluster_tolerance.
  pcl::PointIndices::Ptr candidates(new pcl::PointIndices);
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    const CloudPoint& p = cloud.points[i];
    if (!p.valid()) continue;
    const double h = plane.n.dot(Eigen::Vector3d(p.x, p.y, p.z)) + plane.d;
    // A margin: the prism's plane is PCL's refit of the hull, close to but not this one.
    if (h >= params.min_height - params.plane_threshold &&
        h <= params.max_height + params.plane_threshold)
      candidates->indices.push_back(static_cast<int>(i));
  }
  pcl::PointIndices full_in_prism;
  if (!candidates->indices.empty()) {
    prism.setInputCloud(full);
    prism.setIndices(candidates);
    prism.segment(full_in_prism);
    std::vector<bool> taken(full->size(), false);
    for (int i : full_in_prism.indices) taken[i] = true;
    for (int i : candidates->indices)
      if (!taken[i]) out_of_view((*full)[i], full_in_prism.indices, i);
  }
  Cloud::Ptr clustered(new Cloud);
  std::vector<int> label;
  for (std::size_t k = 0; k < clusters.size(); ++k)
    for (int i : clusters[k].indices) {
      clustered->push_back((*down)[i]);
      label.push_back(static_cast<int>(k));
    }
  pcl::KdTreeFLANN<Point> nearest;
  nearest.setInputCloud(clustered);
  std::vector<std::vector<std::uint32_t>> members(clusters.size());
  std::vector<int> k_index(1);
  std::vector<float> k_sqr(1);
  const float max_sqr = static_cast<float>(params.cluster_tolerance * params.cluster_tolerance);
  for (int i : full_in_prism.indices) {
    if (nearest.nearestKSearch((*full)[i], 1, k_index, k_sqr) < 1 || k_sqr[0] > max_sqr) continue;
    members[label[k_index[0]]].push_back(static_cast<std::uint32_t>(i));
  }
  // Objects within the size limits; then each takes in the low points (between
  // base_height and min_height) within cluster_tolerance of its nearest point.
  Cloud::Ptr kept(new Cloud);
  std::vector<std::size_t> kept_label;
  std::vector<std::size_t> objects;
  for (std::size_t k = 0; k < members.size(); ++k) {
    if (members[k].size() < static_cast<std::size_t>(params.min_cluster_points) ||
        members[k].size() > static_cast<std::size_t>(params.max_cluster_points))
      continue;
    for (std::uint32_t i : members[k]) {
      kept->push_back((*full)[i]);
      kept_label.push_back(k);
    }
    objects.push_back(k);
  }
  if (!kept->empty() && params.base_height < params.min_height) {
    pcl::KdTreeFLANN<Point> near_object;
    near_object.setInputCloud(kept);
    for (std::size_t i = 0; i < cloud.points.size(); ++i) {
      const CloudPoint& p = cloud.points[i];
      if (!p.valid()) continue;
      const double h = plane.n.dot(Eigen::Vector3d(p.x, p.y, p.z)) + plane.d;
      if (!(h >= params.base_height && h < params.min_height)) continue;
      if (near_object.nearestKSearch((*full)[i], 1, k_index, k_sqr) < 1 || k_sqr[0] > max_sqr)
        continue;
      members[kept_label[k_index[0]]].push_back(static_cast<std::uint32_t>(i));
    }
  }
  for (std::size_t k : objects) {
    std::vector<std::uint32_t>& m = members[k];
    std::sort(m.begin(), m.end());
    m.erase(std::unique(m.begin(), m.end()), m.end());
    result.objects.push_back(detail::describe_object(cloud, std::move(m), plane));
  }
  detail::finish(result);
  return result;
}

}  // namespace vistask::perception
