#pragma once
//! \file tabletop.hpp
//! Objects on a table from an organised cloud (thesis §4.3.1.3): the supporting plane, and
//! per object its centroid, oriented bounding box, the point on its top face above the
//! centroid (thesis Fig. 4.7) and its image region. Two implementations return the same
//! result type:
//!   segment_tabletop_pcl   the accuracy-tuned reference, built of PCL's stages (voxel
//!                          grid, RANSAC plane near the expected normal, 2D convex hull,
//!                          prism, Euclidean clustering) with the rules both paths share:
//!                          up to max_plane_searches plane searches for the highest plane
//!                          wide enough to be a table, points over unseen table kept, each
//!                          full-resolution pixel given its cluster by a nearest-neighbour
//!                          search;
//!   TabletopSegmenter      the fast path for organised clouds, on the image grid.
//! PCL's textbook pipeline, without those rules, is segment_tabletop_textbook
//! (tabletop_textbook.hpp), the fast path's yardstick in docs/performance.md.
//! All geometry is in the cloud's frame (the sensor frame k).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpTranslationVector.h>

#include <vistask/perception/cloud.hpp>

namespace vistask::perception {

//! The largest coordinate the segmenters take [m]: a point with depth whose |x|, |y| or |z|
//! is beyond it, or whose x or y is not finite, is left out (counted in
//! TabletopResult::dropped_points). Far beyond any depth sensor's range, and small enough
//! that squared distances and plane heights stay finite in float and PCL's kd-tree and
//! voxel grid get finite input (a finite x of 2.9e38 overflows them).
inline constexpr double kMaxTabletopCoordinate = 1e4;

struct TabletopParams {
  //! The expected plane normal in the cloud's frame, pointing up (away from the table,
  //! towards the sensor side); with a sensor pose wMk this is wMk^-1 applied to z_w.
  vpTranslationVector up_k{0.0, -1.0, 0.0};
  //! A plane is accepted only if its normal is within this angle of up_k [deg].
  double max_normal_angle_deg{15.0};
  //! RANSAC inlier distance to the plane [m].
  double plane_threshold{0.01};
  int ransac_iterations{200};
  //! Points between min_height and max_height above the plane belong to objects [m] if
  //! they are inside the prism over the table's hull, or if the sensor cannot see the plane
  //! at their foot (out of view, occluded, no depth: the table may continue there; only
  //! when the cloud's intrinsics are known): an object cut by the image border or hiding
  //! the table's edge keeps its visible part.
  double min_height{0.01};
  double max_height{0.5};
  //! Objects then take in the points next to them (within cluster_tolerance) between
  //! base_height and min_height: the bottom of their sides, which min_height keeps out of
  //! the prism only so that the table's noise stays out [m]. Lower, more of the objects'
  //! bottom edges and more of the table's noise tail join them: with Kinect noise at
  //! 0.5-2 m (the acceptance test, test_tabletop.cpp) 3 mm gives the best centroids and
  //! overlaps and finds slivers whose bottom is a quarter of them, 2 mm lets the table in
  //! at range; the default keeps noise specks out of the boxes' extents.
  double base_height{0.005};
  //! Euclidean clustering: neighbour distance [m] and cluster size limits [points of the
  //! full-resolution cloud].
  double cluster_tolerance{0.02};
  int min_cluster_points{50};
  int max_cluster_points{500000};
  //! Voxel size of the reference pipeline's downsampling [m].
  double voxel_size{0.01};
  //! Seed of the fast path's random plane hypotheses (each segment() call starts from it;
  //! PCL's RANSAC in the reference uses its own fixed seed).
  std::uint64_t seed{1};
  //! A plane is accepted as a table only with at least this many full-resolution points
  //! within plane_threshold of it...
  int min_plane_points{1000};
  //! ... whose largest connected patch (inlier points linked when closer than
  //! plane_patch_link) is at least this wide in its narrowest in-plane direction [m],
  //! measured as sqrt(12 lambda_min) of its in-plane covariance (the width of a uniform
  //! strip). Wider than any object top (a 20 cm square gives 0.2): the top faces of
  //! objects, alone or coplanar, and the thin band where a near-horizontal plane cuts a
  //! wall, are not tables. On the 200 random scenes of the acceptance test the table's
  //! patch is at least 0.246 wide, and planes found above it at most 0.186.
  double min_plane_width{0.22};
  //! Inlier points closer than this are in the same patch [m].
  double plane_patch_link{0.05};
  //! The table is the highest accepted plane: after a plane is accepted, the points more
  //! than plane_separation above it are searched again (the floor is found first when it
  //! has more support), until a search above an accepted plane finds no table; before one
  //! is accepted, a rejected plane's inliers are left out of the next search (a wall cut in
  //! bands); at most max_plane_searches searches in all.
  double plane_separation{0.1};
  int max_plane_searches{6};

  //! Throws vistask::Error naming the bad value.
  void validate() const;
};

enum class TabletopStatus {
  Ok,          //!< plane found, at least one object
  EmptyCloud,  //!< no valid point
  NoPlane,     //!< no plane near up_k with enough support
  NoObjects,   //!< a plane, nothing on it
};
std::string to_string(TabletopStatus s);

struct TablePlane {
  //! n . p + d = 0 with n unit, pointing like up_k.
  vpTranslationVector normal;
  double d{0.0};
  //! Full-resolution points within plane_threshold of the plane (both paths).
  std::size_t inliers{0};
  //! The 2D convex hull of the inliers, as 3D points on the plane, in order.
  std::vector<vpTranslationVector> hull;
};

struct TabletopObject {
  //! Centroid of the object's points [m] (full-resolution points for both paths).
  vpTranslationVector centroid;
  //! Oriented bounding box: kMb places the box frame b (centre, z_b along the plane
  //! normal, x_b and y_b the principal axes in the plane: those of the smallest-area
  //! rectangle enclosing the points projected on the plane, x_b along its longer side);
  //! extents are full lengths along x_b, y_b, z_b [m] (a size triple, not a point, held in
  //! the same type). The box spans from the plane to the highest point.
  vpHomogeneousMatrix kMb;
  vpTranslationVector extents;
  //! The point on the box's top face straight above the centroid (thesis Fig. 4.7).
  vpTranslationVector top_point;
  //! The mean of the points within 1.5 cm of the highest one: the middle of the top. A
  //! sensor looking down sees a flat top whole but only its near sides, so the centroid
  //! leans towards the sensor by a fraction of the object's depth and this does not; a
  //! grasp aims here.
  vpTranslationVector top_centroid;
  //! The object's pixels in the organised cloud (index v * width + u), sorted.
  std::vector<std::uint32_t> pixels;
};

struct TabletopResult {
  TabletopStatus status{TabletopStatus::EmptyCloud};
  TablePlane plane;
  //! Sorted by decreasing pixel count.
  std::vector<TabletopObject> objects;
  //! Points with depth that were left out: beyond kMaxTabletopCoordinate, or with a
  //! non-finite x or y. EmptyCloud when no other point has depth. A cloud of more than
  //! 2^31 - 1 points (beyond the 32-bit pixel indices) is left out whole.
  std::size_t dropped_points{0};
  //! The reference's voxel leaf [m]: params.voxel_size, or, when PCL's voxel indices would
  //! overflow their 32 bits over the cloud's extent at that size (VoxelGrid's "Leaf size is
  //! too small"), the smallest larger leaf for which they fit, and voxel_enlarged is set.
  //! 0 for the fast path, which has no voxels.
  double voxel_size{0.0};
  bool voxel_enlarged{false};
};

//! The accuracy-tuned reference on PCL (see the file comment). Never throws on data (an empty or
//! all-NaN cloud gives EmptyCloud; see TabletopResult for the points it leaves out and its voxel
//! leaf; a cloud whose width x height is not its number of points is taken as unorganised); throws
//! vistask::Error on invalid params.
TabletopResult segment_tabletop_pcl(const OrganisedCloud& cloud, const TabletopParams& params);

namespace detail {
//! Per slab of a convex polygon (counter-clockwise, plane coordinates a, b), the range of b
//! inside it over the whole slab (TabletopSegmenter's inside test; tabletop_fast.cpp).
struct HullSlabs {
  float a0{0.0f}, inv{0.0f};
  int n{0};
  std::vector<float> lo, hi;
};
}  // namespace detail

//! The fast path for organised clouds; keeps its buffers between frames.
class TabletopSegmenter {
 public:
  explicit TabletopSegmenter(const TabletopParams& params = {});
  //! Requires an organised cloud (height > 1, width x height points); another gives
  //! EmptyCloud. Never throws on data.
  TabletopResult segment(const OrganisedCloud& cloud);
  //! The same into `result`, reusing its memory and the segmenter's: with the segmenter
  //! and one result kept between frames, a frame allocates nothing once frames with as
  //! many objects, hull vertices and object pixels have been seen.
  void segment(const OrganisedCloud& cloud, TabletopResult& result);
  const TabletopParams& params() const { return params_; }

 private:
  TabletopParams params_;
  //! The input without the points it leaves out, when it has any.
  OrganisedCloud in_range_;
  //! Per pixel: component label, or kNotCandidate / kUnlabelled.
  std::vector<std::int32_t> component_;
  std::vector<std::uint32_t> queue_;
  //! The plane search's sample grid (every step-th pixel of every step-th row): the point
  //! of each cell, a label per cell for the inlier patches, the samples still searched
  //! (their points), and the largest patch's points.
  std::vector<std::array<float, 3>> cell_point_;
  std::vector<std::int32_t> grid_label_;
  std::vector<std::array<float, 3>> active_, next_active_;
  std::vector<std::uint32_t> grid_queue_;
  //! The grid cell of each active sample.
  std::vector<std::uint32_t> active_cell_, next_active_cell_;
  std::vector<std::array<float, 3>> patch_;
  //! Per row and per column, the first and last plane inlier (table hull candidates).
  std::vector<std::int32_t> row_first_, row_last_, col_first_, col_last_;
  //! Per component label: its pixel count and first pixel.
  std::vector<std::uint32_t> component_size_, component_first_;
  std::vector<std::int32_t> slot_;
  //! Table hull in plane coordinates (x, y along the plane basis), and its candidates.
  std::vector<std::array<float, 2>> hull_candidates_, hull_;
  //! The candidate pixels by their height, by row (row_start_), and the union-find
  //! forest of their components.
  std::vector<std::uint32_t> candidates_, row_start_;
  //! One row's flags (1 a candidate, 2 a low pixel, else 0), padded with 0 to whole
  //! 8-byte words.
  std::vector<std::uint8_t> row_flags_;
  //! The low pixels (kLow), in index order.
  std::vector<std::uint32_t> lows_;
  std::vector<std::int32_t> parent_;
  //! Per object: pixel count and first pixel; the result's order and each object's rank.
  std::vector<std::uint32_t> object_size_, object_first_;
  std::vector<std::int32_t> order_, rank_;
  //! Object description: per-slice extremes, their hull, the smallest rectangle's input.
  std::vector<std::array<float, 2>> slice_lo_, slice_hi_, extremes_;
  std::vector<std::array<double, 2>> rect_points_, rect_hull_;
  //! Per slab of the table's hull, the range inside it (a fast inside test).
  detail::HullSlabs slabs_;
  //! Result vectors by size (see segment(cloud, result)).
  std::vector<std::vector<vpTranslationVector>> kept_hulls_;
  std::vector<std::vector<TabletopObject>> kept_objects_;
};

}  // namespace vistask::perception
