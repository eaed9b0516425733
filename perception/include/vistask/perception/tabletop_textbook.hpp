#pragma once
//! \file tabletop_textbook.hpp
//! PCL's textbook tabletop pipeline, as PCL's tutorials chain it and with their usual
//! parameters: voxel grid, a crop to the working volume (which leaves the floor out: it
//! has more support than the table in most views), RANSAC plane perpendicular to the
//! expected normal, 2D convex hull of the plane's inliers, the polygonal prism above the
//! hull, Euclidean clusters of the points in it. It works on the downsampled cloud only and
//! has none of the guards and rules of segment_tabletop_pcl (one plane search, no
//! table-width test, no return to the full-resolution pixels): it is the yardstick the fast
//! path (TabletopSegmenter) is timed against in tests/bench/bench_tabletop.cpp
//! (docs/performance.md), and a test checks that the two find the same objects on the
//! benchmark's frames. Use TabletopSegmenter or segment_tabletop_pcl in programs.
//! All geometry is in the cloud's frame (the sensor frame k).

#include <cstddef>
#include <optional>
#include <vector>

#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpTranslationVector.h>

#include <vistask/perception/cloud.hpp>
#include <vistask/perception/tabletop.hpp>

namespace vistask::perception {

//! The textbook pipeline's parameters; the defaults are those of TabletopParams where the
//! two share a meaning.
struct TextbookTabletopParams {
  //! Leaf of pcl::VoxelGrid [m].
  double voxel_size{0.01};
  //! The working volume (pcl::CropBox on the voxel points): the points whose height z_w in
  //! the robot's frame w, with the sensor at wMk, is in [crop_min_z, crop_max_z] [m]. No
  //! crop when wMk is unset.
  std::optional<vpHomogeneousMatrix> wMk;
  double crop_min_z{0.3};
  double crop_max_z{3.0};
  //! The expected plane normal in the cloud's frame (SACMODEL_PERPENDICULAR_PLANE's axis).
  vpTranslationVector up_k{0.0, -1.0, 0.0};
  //! The plane's normal is within this angle of up_k [deg] (its eps angle).
  double max_normal_angle_deg{15.0};
  //! RANSAC inlier distance [m] and iterations; the coefficients are refined by least
  //! squares (setOptimizeCoefficients).
  double plane_threshold{0.01};
  int ransac_iterations{200};
  //! The prism's height limits above the plane, towards the sensor [m].
  double min_height{0.01};
  double max_height{0.5};
  //! pcl::EuclideanClusterExtraction: neighbour distance [m] and cluster size limits
  //! [voxels].
  double cluster_tolerance{0.02};
  int min_cluster_size{10};
  int max_cluster_size{25000};

  //! Throws vistask::Error naming the bad value.
  void validate() const;
};

//! One Euclidean cluster of voxel points.
struct TextbookObject {
  //! Mean of the cluster's voxel points [m].
  vpTranslationVector centroid;
  //! Number of voxel points.
  std::size_t voxels{0};
  //! Largest height of a point above the plane [m].
  double height{0.0};
};

struct TextbookTabletopResult {
  //! Ok, EmptyCloud, NoPlane (RANSAC found no plane near up_k, or its hull is degenerate),
  //! NoObjects.
  TabletopStatus status{TabletopStatus::EmptyCloud};
  //! n . p + d = 0 with n unit, the sensor (the origin) on its positive side.
  vpTranslationVector normal;
  double d{0.0};
  //! The plane's inliers among the voxel points.
  std::size_t plane_voxels{0};
  //! pcl::ConvexHull's 2D hull of the inliers projected on the plane, in order: the base of
  //! the prism.
  std::vector<vpTranslationVector> hull;
  //! Voxel points after downsampling and the crop.
  std::size_t voxels{0};
  //! Sorted by decreasing size, as PCL returns them.
  std::vector<TextbookObject> objects;
};

//! Runs the textbook pipeline on the cloud's valid points. Never throws on data; throws
//! vistask::Error on invalid params. No guard against hostile input: VoxelGrid passes its
//! input through (and warns) when its voxel indices would overflow, as PCL does.
TextbookTabletopResult segment_tabletop_textbook(const OrganisedCloud& cloud,
                                                 const TextbookTabletopParams& params);

}  // namespace vistask::perception
