#pragma once
//! \file tabletop_common.hpp
//! What the reference and the fast tabletop paths share, so that their results differ only
//! in which points they select: the plane's acceptance test, and the description of an
//! object from its pixels. Internal to vistask::perception.

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include <vistask/core/simd.hpp>
#include <vistask/perception/cloud.hpp>
#include <vistask/perception/tabletop.hpp>

namespace vistask::perception::detail {

//! n . p + d = 0, n unit.
struct Plane {
  Eigen::Vector3d n{0.0, 0.0, 1.0};
  double d{0.0};
};

//! The fast path's per-pixel classes in its label image (component labels are >= 0).
constexpr std::int32_t kNotCandidate = -2;
constexpr std::int32_t kUnlabelled = -1;  //!< a candidate, not yet given a component
constexpr std::int32_t kLow = -3;         //!< between base_height and min_height

//! The constants of the fast path's height pass: the plane (n, d), the classes' heights,
//! the inlier threshold, and the row v. Points out of in_range have no class.
struct HeightPass {
  float n[3], d, hbase, hmin, hmax, thr;
  std::int32_t v;
};

//! A row's points with depth out of range, its plane inliers, and its first and last
//! inlier (w and -1 without any).
struct RowCounts {
  std::int32_t out, inliers, first, last;
};

//! One row of the fast path's height pass over w points: each pixel's class in `label`
//! (kUnlabelled for a candidate, kLow or kNotCandidate) and in `flags` (1 for a candidate,
//! 2 for a low pixel, else 0), and each column's first and last inlier row updated with
//! row k.v. Bound by its many masks and selects, it has two builds (core/simd.hpp):
//! branch-free C++ with selects as bit masks, which the compiler vectorises for the
//! baseline, and AVX2 intrinsics (eight points at a time, their coordinates transposed in
//! registers). Both give the same results.
RowCounts height_row(const CloudPoint* row, std::int32_t w, const HeightPass& k,
                     std::int32_t* label, std::uint8_t* flags, std::int32_t* col_first,
                     std::int32_t* col_last, KernelBuild build = KernelBuild::Best);

//! Whether a point with depth can be segmented: every coordinate finite and within
//! kMaxTabletopCoordinate.
inline bool in_range(const CloudPoint& p) {
  const float m = static_cast<float>(kMaxTabletopCoordinate);
  const float ax = std::abs(p.x), ay = std::abs(p.y), az = std::abs(p.z);
  return (ax <= m) & (ay <= m) & (az <= m);  // without a branch; false for NaN
}

//! The number of points with depth (CloudPoint::valid) that are not in_range.
std::size_t count_out_of_range(const OrganisedCloud& cloud);

//! `out` = `cloud` with the points that are not in_range made missing (all NaN).
void drop_out_of_range(const OrganisedCloud& cloud, OrganisedCloud& out);

//! params.up_k as a unit vector (validate() has checked it).
Eigen::Vector3d unit_up(const TabletopParams& params);

//! The plane with its normal turned to point like up (n . up >= 0).
Plane oriented_like(Plane plane, const Eigen::Vector3d& up);

//! An orthonormal basis (e1, e2) of the plane's directions, e1 x e2 = n; a function of n
//! only, so that both paths describe objects in the same axes.
void plane_basis(const Eigen::Vector3d& n, Eigen::Vector3d& e1, Eigen::Vector3d& e2);

//! The number of valid points of the cloud within threshold of the plane.
std::size_t count_inliers(const OrganisedCloud& cloud, const Plane& plane, double threshold);

//! The width of a set of points in its narrowest direction in the plane: sqrt(12 lambda_min)
//! of the in-plane covariance (the width of a uniform strip with that variance) [m].
double in_plane_width(const std::vector<std::array<float, 3>>& points, const Plane& plane);

//! Whether a plane near up_k is a table: inliers full-resolution points within
//! plane_threshold, patch_width the width of its largest connected patch.
bool accepted(std::size_t inliers, double patch_width, const TabletopParams& params);

//! Whether the sensor cannot see the plane at the foot of p (p - h n): the foot projects
//! outside the image (or behind the sensor), or its pixel has no depth or sees something
//! more than `margin` in front of it. False when the intrinsics are unknown.
bool foot_unseen(const OrganisedCloud& cloud, const Eigen::Vector3f& p, float height,
                 const Eigen::Vector3f& n, float margin);

//! The TablePlane of the result (hull given as 3D points on the plane).
TablePlane table_plane(const Plane& plane, std::size_t inliers,
                       std::vector<vpTranslationVector> hull);

//! The object made of these pixels of the cloud (valid points, sorted indices): centroid,
//! box on the plane, top point.
TabletopObject describe_object(const OrganisedCloud& cloud, std::vector<std::uint32_t> pixels,
                               const Plane& plane);

//! The memory describe_object works in, kept by the caller between calls.
struct DescribeScratch {
  std::vector<std::array<float, 2>>&lo, &hi, &extremes;
  std::vector<std::array<double, 2>>&points, &hull;
};

//! describe_object for obj.pixels (set by the caller), into obj: allocates nothing once
//! `scratch` and obj have held objects this large.
void describe_object(const OrganisedCloud& cloud, const Plane& plane, DescribeScratch& scratch,
                     TabletopObject& obj);

//! The smallest-area rectangle enclosing `points` (any order; `hull` is scratch): its
//! centre, its longer side's direction (unit) and its side lengths, longer first. Fewer
//! than 2 distinct points: centre the point (or 0), axis (1, 0), sides 0.
void min_area_rect(const std::vector<std::array<float, 2>>& points,
                   std::vector<std::array<double, 2>>& sorted,
                   std::vector<std::array<double, 2>>& hull, double centre[2], double axis[2],
                   double& length, double& breadth);

//! Sorts by decreasing pixel count (ties: by first pixel), and sets the status.
void finish(TabletopResult& result);

}  // namespace vistask::perception::detail
