#pragma once
//! \file tabletop.hpp
//! Objects on a table from an organised cloud (thesis §4.3.1.3): the supporting plane, and
//! per object its centroid, oriented bounding box, the point on its top face above the
//! centroid (thesis Fig. 4.7) and its image region. Two implementations return the same
//! result type:
//!   segment_tabletop_pcl   PCL's textbook pipeline, the reference: voxel grid, RANSAC
//!                          plane constrained near the expected normal, 2D convex hull,
//!                          prism above it, Euclidean clustering;
//!   TabletopSegmenter      the fast path for organised clouds, on the image grid.
//! All geometry is in the cloud's frame (the sensor frame k).

#include <cstdint>
#include <string>
#include <vector>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>

#include <vistask/perception/cloud.hpp>

namespace vistask::perception {

struct TabletopParams {
  //! The expected plane normal in the cloud's frame, pointing up (away from the table,
  //! towards the sensor side); with a sensor pose wMk this is wMk^-1 applied to z_w.
  vpColVector up_k{0.0, -1.0, 0.0};
  //! A plane is accepted only if its normal is within this angle of up_k [deg].
  double max_normal_angle_deg{15.0};
  //! RANSAC inlier distance to the plane [m].
  double plane_threshold{0.01};
  int ransac_iterations{200};
  //! Points between min_height and max_height above the plane, inside its hull, belong to
  //! objects [m].
  double min_height{0.01};
  double max_height{0.5};
  //! Euclidean clustering: neighbour distance [m] and cluster size limits [points of the
  //! full-resolution cloud].
  double cluster_tolerance{0.02};
  int min_cluster_points{50};
  int max_cluster_points{500000};
  //! Voxel size of the reference pipeline's downsampling [m].
  double voxel_size{0.01};
  //! Seed of the random plane hypotheses.
  std::uint64_t seed{1};

  //! Throws vistask::Error naming the bad value.
  void validate() const;
};

enum class TabletopStatus {
  Ok,         //!< plane found, at least one object
  EmptyCloud, //!< no valid point
  NoPlane,    //!< no plane near up_k with enough support
  NoObjects,  //!< a plane, nothing on it
};
std::string to_string(TabletopStatus s);

struct TablePlane {
  //! n . p + d = 0 with n unit, pointing like up_k.
  vpColVector normal{0.0, 0.0, 0.0};
  double d{0.0};
  std::size_t inliers{0};
  //! The 2D convex hull of the inliers, as 3D points on the plane, in order.
  std::vector<vpColVector> hull;
};

struct TabletopObject {
  //! Centroid of the object's points [m] (full-resolution points for both paths).
  vpColVector centroid;
  //! Oriented bounding box: kMb places the box frame b (centre, z_b along the plane
  //! normal, x_b and y_b the principal axes in the plane); extents are full lengths along
  //! x_b, y_b, z_b [m]. The box spans from the plane to the highest point.
  vpHomogeneousMatrix kMb;
  vpColVector extents{0.0, 0.0, 0.0};
  //! The point on the box's top face straight above the centroid (thesis Fig. 4.7).
  vpColVector top_point;
  //! The object's pixels in the organised cloud (index v * width + u), sorted.
  std::vector<std::uint32_t> pixels;
};

struct TabletopResult {
  TabletopStatus status{TabletopStatus::EmptyCloud};
  TablePlane plane;
  //! Sorted by decreasing pixel count.
  std::vector<TabletopObject> objects;
};

//! The reference: PCL's pipeline. Never throws on data (an empty or all-NaN cloud gives
//! EmptyCloud); throws vistask::Error on invalid params.
TabletopResult segment_tabletop_pcl(const OrganisedCloud& cloud, const TabletopParams& params);

//! The fast path for organised clouds; keeps its buffers between frames.
class TabletopSegmenter {
 public:
  explicit TabletopSegmenter(const TabletopParams& params = {});
  //! Requires an organised cloud (height > 1); an unorganised one gives EmptyCloud.
  TabletopResult segment(const OrganisedCloud& cloud);
  const TabletopParams& params() const { return params_; }

 private:
  TabletopParams params_;
  std::vector<float> distance_;
  std::vector<std::int32_t> component_;
  std::vector<std::uint32_t> queue_;
};

}  // namespace vistask::perception
