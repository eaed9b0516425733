#include "tabletop_common.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <string>

#include <Eigen/Eigenvalues>

#include <visp3/core/vpTranslationVector.h>

#include <vistask/core/error.hpp>

namespace vistask::perception {

namespace {
template <class T>
std::string str(T value) {
  std::ostringstream s;
  s << value;
  return s.str();
}

void require(bool ok, const std::string& what, const std::string& value) {
  if (!ok) throw Error("TabletopParams: " + what + " (got " + value + ")");
}
}  // namespace

void TabletopParams::validate() const {
  require(std::isfinite(up_k.sumSquare()) && up_k.sumSquare() > 1e-12,
          "up_k must be a finite non-zero vector",
          str(up_k[0]) + ", " + str(up_k[1]) + ", " + str(up_k[2]));
  require(std::isfinite(max_normal_angle_deg) && max_normal_angle_deg > 0.0 &&
              max_normal_angle_deg < 90.0,
          "max_normal_angle_deg must be in (0, 90)", str(max_normal_angle_deg));
  require(std::isfinite(plane_threshold) && plane_threshold > 0.0, "plane_threshold must be > 0",
          str(plane_threshold));
  require(ransac_iterations >= 1, "ransac_iterations must be >= 1", str(ransac_iterations));
  require(std::isfinite(min_height) && min_height >= 0.0, "min_height must be >= 0",
          str(min_height));
  require(std::isfinite(max_height) && max_height > min_height,
          "max_height must be finite and > min_height " + str(min_height), str(max_height));
  require(std::isfinite(base_height) && base_height >= 0.0 && base_height <= min_height,
          "base_height must be in [0, min_height " + str(min_height) + "]", str(base_height));
  require(std::isfinite(cluster_tolerance) && cluster_tolerance > 0.0,
          "cluster_tolerance must be > 0", str(cluster_tolerance));
  require(min_cluster_points >= 1, "min_cluster_points must be >= 1", str(min_cluster_points));
  require(max_cluster_points >= min_cluster_points,
          "max_cluster_points must be >= min_cluster_points " + str(min_cluster_points),
          str(max_cluster_points));
  require(std::isfinite(voxel_size) && voxel_size > 0.0, "voxel_size must be > 0", str(voxel_size));
  require(min_plane_points >= 3, "min_plane_points must be >= 3", str(min_plane_points));
  require(std::isfinite(min_plane_width) && min_plane_width >= 0.0, "min_plane_width must be >= 0",
          str(min_plane_width));
  require(std::isfinite(plane_patch_link) && plane_patch_link > 0.0, "plane_patch_link must be > 0",
          str(plane_patch_link));
  require(std::isfinite(plane_separation) && plane_separation >= plane_threshold,
          "plane_separation must be >= plane_threshold " + str(plane_threshold),
          str(plane_separation));
  require(max_plane_searches >= 1, "max_plane_searches must be >= 1", str(max_plane_searches));
}

std::string to_string(TabletopStatus s) {
  switch (s) {
    case TabletopStatus::Ok:
      return "Ok";
    case TabletopStatus::EmptyCloud:
      return "EmptyCloud";
    case TabletopStatus::NoPlane:
      return "NoPlane";
    case TabletopStatus::NoObjects:
      return "NoObjects";
  }
  return "unknown";
}

namespace detail {

std::size_t count_out_of_range(const OrganisedCloud& cloud) {
  std::size_t n = 0;
  for (const CloudPoint& p : cloud.points) n += p.valid() && !in_range(p) ? 1 : 0;
  return n;
}

void drop_out_of_range(const OrganisedCloud& cloud, OrganisedCloud& out) {
  out = cloud;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (CloudPoint& p : out.points)
    if (!in_range(p)) p.x = p.y = p.z = nan;
}

Eigen::Vector3d unit_up(const TabletopParams& params) {
  return Eigen::Vector3d(params.up_k[0], params.up_k[1], params.up_k[2]).normalized();
}

Plane oriented_like(Plane plane, const Eigen::Vector3d& up) {
  if (plane.n.dot(up) < 0.0) {
    plane.n = -plane.n;
    plane.d = -plane.d;
  }
  return plane;
}

void plane_basis(const Eigen::Vector3d& n, Eigen::Vector3d& e1, Eigen::Vector3d& e2) {
  // The axis least aligned with n, so that the cross product is well conditioned.
  Eigen::Index k = 0;
  n.cwiseAbs().minCoeff(&k);
  e1 = n.cross(Eigen::Vector3d::Unit(k)).normalized();
  e2 = n.cross(e1);
}

std::size_t count_inliers(const OrganisedCloud& cloud, const Plane& plane, double threshold) {
  const Eigen::Vector3f n = plane.n.cast<float>();
  const float d = static_cast<float>(plane.d), thr = static_cast<float>(threshold);
  std::size_t count = 0;
  for (const CloudPoint& p : cloud.points)
    count += p.valid() && std::abs(n.x() * p.x + n.y() * p.y + n.z() * p.z + d) <= thr ? 1 : 0;
  return count;
}

double in_plane_width(const std::vector<std::array<float, 3>>& points, const Plane& plane) {
  if (points.size() < 2) return 0.0;
  Eigen::Vector3d e1, e2;
  plane_basis(plane.n, e1, e2);
  // Moments relative to the first point, in double.
  const Eigen::Vector3d origin(points[0][0], points[0][1], points[0][2]);
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  for (const std::array<float, 3>& p : points) {
    const Eigen::Vector3d q = Eigen::Vector3d(p[0], p[1], p[2]) - origin;
    const double a = e1.dot(q), b = e2.dot(q);
    sa += a;
    sb += b;
    saa += a * a;
    sbb += b * b;
    sab += a * b;
  }
  const double m = static_cast<double>(points.size());
  const double caa = saa / m - (sa / m) * (sa / m), cbb = sbb / m - (sb / m) * (sb / m);
  const double cab = sab / m - (sa / m) * (sb / m);
  // Smallest eigenvalue of [[caa, cab], [cab, cbb]].
  const double half_trace = 0.5 * (caa + cbb);
  const double disc = std::sqrt(std::max(0.0, 0.25 * (caa - cbb) * (caa - cbb) + cab * cab));
  return std::sqrt(12.0 * std::max(0.0, half_trace - disc));
}

bool accepted(std::size_t inliers, double patch_width, const TabletopParams& params) {
  return inliers >= static_cast<std::size_t>(params.min_plane_points) &&
         patch_width >= params.min_plane_width;
}

bool foot_unseen(const OrganisedCloud& cloud, const Eigen::Vector3f& p, float height,
                 const Eigen::Vector3f& n, float margin) {
  if (!cloud.intrinsics || !cloud.organised()) return false;
  const Eigen::Vector3f f = p - height * n;
  if (!(f.z() > 0.0f)) return true;
  const vpCameraParameters& cam = *cloud.intrinsics;
  const double u = std::round(cam.get_u0() + cam.get_px() * f.x() / f.z());
  const double v = std::round(cam.get_v0() + cam.get_py() * f.y() / f.z());
  if (!(u >= 0.0 && v >= 0.0 && u < cloud.width && v < cloud.height)) return true;
  const CloudPoint& seen = cloud.at(static_cast<unsigned>(u), static_cast<unsigned>(v));
  return !seen.valid() || seen.z < f.z() - margin;
}

TablePlane table_plane(const Plane& plane, std::size_t inliers,
                       std::vector<vpTranslationVector> hull) {
  TablePlane t;
  t.normal.set(plane.n.x(), plane.n.y(), plane.n.z());
  t.d = plane.d;
  t.inliers = inliers;
  t.hull = std::move(hull);
  return t;
}

void min_area_rect(const std::vector<std::array<float, 2>>& points,
                   std::vector<std::array<double, 2>>& sorted,
                   std::vector<std::array<double, 2>>& hull, double centre[2], double axis[2],
                   double& length, double& breadth) {
  centre[0] = centre[1] = 0.0;
  axis[0] = 1.0, axis[1] = 0.0;
  length = breadth = 0.0;
  sorted.clear();
  for (const std::array<float, 2>& p : points) sorted.push_back({p[0], p[1]});
  if (sorted.empty()) return;
  // Andrew's monotone chain: the convex hull, counter-clockwise, collinear points dropped.
  std::sort(sorted.begin(), sorted.end());
  sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
  if (sorted.size() == 1) {
    centre[0] = sorted[0][0], centre[1] = sorted[0][1];
    return;
  }
  auto turn = [](const std::array<double, 2>& o, const std::array<double, 2>& a,
                 const std::array<double, 2>& b) {
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
  };
  hull.resize(2 * sorted.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    while (k >= 2 && turn(hull[k - 2], hull[k - 1], sorted[i]) <= 0.0) --k;
    hull[k++] = sorted[i];
  }
  for (std::size_t i = sorted.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && turn(hull[k - 2], hull[k - 1], sorted[i]) <= 0.0) --k;
    hull[k++] = sorted[i];
  }
  hull.resize(k - 1);  // the last point is the first
  // The smallest rectangle has a side on a hull edge: try each.
  double best = std::numeric_limits<double>::infinity();
  const std::size_t m = hull.size();
  for (std::size_t i = 0; i < m; ++i) {
    const std::array<double, 2>&a = hull[i], &b = hull[(i + 1) % m];
    double dx = b[0] - a[0], dy = b[1] - a[1];
    const double len = std::hypot(dx, dy);
    if (!(len > 0.0)) continue;
    dx /= len, dy /= len;
    double umin = std::numeric_limits<double>::infinity(), umax = -umin, vmin = umin, vmax = -umin;
    for (const std::array<double, 2>& p : hull) {
      const double u = dx * p[0] + dy * p[1], v = -dy * p[0] + dx * p[1];
      umin = std::min(umin, u), umax = std::max(umax, u);
      vmin = std::min(vmin, v), vmax = std::max(vmax, v);
    }
    const double area = (umax - umin) * (vmax - vmin);
    if (!(area < best)) continue;
    best = area;
    const double su = umax - umin, sv = vmax - vmin, cu = 0.5 * (umin + umax),
                 cv = 0.5 * (vmin + vmax);
    centre[0] = cu * dx - cv * dy, centre[1] = cu * dy + cv * dx;
    if (su >= sv) {
      axis[0] = dx, axis[1] = dy, length = su, breadth = sv;
    } else {
      axis[0] = -dy, axis[1] = dx, length = sv, breadth = su;
    }
  }
}

namespace {

//! slot = p when c, without a branch (an integer select).
void take_if(bool c, const std::array<float, 2>& p, std::array<float, 2>& slot) {
  static_assert(sizeof p == sizeof(std::uint64_t));
  std::uint64_t q = 0, s = 0;
  std::memcpy(&q, p.data(), sizeof q);
  std::memcpy(&s, slot.data(), sizeof s);
  s = c ? q : s;
  std::memcpy(slot.data(), &s, sizeof s);
}

}  // namespace

void describe_object(const OrganisedCloud& cloud, const Plane& plane, DescribeScratch& scratch,
                     TabletopObject& obj) {
  const std::vector<std::uint32_t>& pixels = obj.pixels;
  const Eigen::Vector3d& n = plane.n;
  Eigen::Vector3d e1, e2;
  plane_basis(n, e1, e2);

  // One pass: the centroid, the range along e1 and the highest point above the plane.
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  double a_lo = std::numeric_limits<double>::infinity(), a_hi = -a_lo, hmax = 0.0;
  for (std::uint32_t i : pixels) {
    const CloudPoint& p = cloud.points[i];
    const Eigen::Vector3d q(p.x, p.y, p.z);
    c += q;
    const double a = e1.dot(q);
    a_lo = std::min(a_lo, a);
    a_hi = std::max(a_hi, a);
    hmax = std::max(hmax, n.dot(q) + plane.d);
  }
  c /= static_cast<double>(std::max<std::size_t>(1, pixels.size()));
  // In-plane coordinates relative to the centroid.
  const double amin = a_lo - e1.dot(c), amax = a_hi - e1.dot(c);
  // The smallest rectangle only depends on the points' convex hull: keep, per 1 mm wide
  // slice along e1 (at most 4096 slices), the lowest and highest point along e2. The hull
  // of those differs from the full one by less than a slice width, and the rectangle is
  // then found on a few hundred points instead of every pixel of the object. The same pass
  // takes the middle of the top: the points within kTopBand of the highest one.
  constexpr double kTopBand = 0.015;
  Eigen::Vector3d tc = Eigen::Vector3d::Zero();
  std::size_t top_count = 0;
  std::vector<std::array<float, 2>>& extremes = scratch.extremes;
  extremes.clear();
  if (!pixels.empty()) {
    const double width = std::max(1e-3, (amax - amin) / 4095.0);
    const std::size_t slices = static_cast<std::size_t>((amax - amin) / width) + 1;
    std::vector<std::array<float, 2>>&lo = scratch.lo, &hi = scratch.hi;
    lo.assign(slices, {0.f, std::numeric_limits<float>::max()});
    hi.assign(slices, {0.f, -std::numeric_limits<float>::max()});
    for (std::uint32_t i : pixels) {
      const CloudPoint& p = cloud.points[i];
      const Eigen::Vector3d q0(p.x, p.y, p.z);
      const Eigen::Vector3d q = q0 - c;
      const float a = static_cast<float>(e1.dot(q)), b = static_cast<float>(e2.dot(q));
      const std::size_t k = std::min(slices - 1, static_cast<std::size_t>((a - amin) / width));
      // A select on the pair as one 64-bit word, not a branch: whether a pixel is its
      // slice's lowest or highest yet changes from pixel to pixel.
      const std::array<float, 2> ab{a, b};
      take_if(b < lo[k][1], ab, lo[k]);
      take_if(b > hi[k][1], ab, hi[k]);
      if (n.dot(q0) + plane.d >= hmax - kTopBand) {
        tc += q0;
        ++top_count;
      }
    }
    for (std::size_t k = 0; k < slices; ++k) {
      if (lo[k][1] > hi[k][1]) continue;  // empty slice
      extremes.push_back(lo[k]);
      if (hi[k] != lo[k]) extremes.push_back(hi[k]);
    }
  }
  double length = 0.0, breadth = 0.0, centre[2] = {0.0, 0.0}, axis_xy[2] = {1.0, 0.0};
  if (extremes.size() >= 2)
    min_area_rect(extremes, scratch.points, scratch.hull, centre, axis_xy, length, breadth);
  Eigen::Vector2d axis(axis_xy[0], axis_xy[1]);
  // x_b's sign is free: take it towards +e1 (or +e2 if x_b is along e2), for both paths.
  if (axis.x() < -1e-9 || (std::abs(axis.x()) <= 1e-9 && axis.y() < 0.0)) axis = -axis;
  const Eigen::Vector3d xb = (axis.x() * e1 + axis.y() * e2).normalized();
  const Eigen::Vector3d zb = n;
  const Eigen::Vector3d yb = zb.cross(xb);

  const double hc = n.dot(c) + plane.d;  // the centroid's height above the plane
  const Eigen::Vector3d foot = c - hc * n;
  const Eigen::Vector3d box_centre = foot + centre[0] * e1 + centre[1] * e2 + 0.5 * hmax * n;
  const Eigen::Vector3d top = foot + hmax * n;
  tc = top_count > 0 ? Eigen::Vector3d(tc / static_cast<double>(top_count)) : top;

  // Written in place: ViSP's vectors and matrices allocate when made.
  for (unsigned r = 0; r < 3; ++r) {
    obj.kMb[r][0] = xb[r];
    obj.kMb[r][1] = yb[r];
    obj.kMb[r][2] = zb[r];
    obj.kMb[r][3] = box_centre[r];
    obj.kMb[3][r] = 0.0;
  }
  obj.kMb[3][3] = 1.0;
  obj.centroid.set(c.x(), c.y(), c.z());
  obj.extents.set(length, breadth, hmax);
  obj.top_point.set(top.x(), top.y(), top.z());
  obj.top_centroid.set(tc.x(), tc.y(), tc.z());
}

TabletopObject describe_object(const OrganisedCloud& cloud, std::vector<std::uint32_t> pixels,
                               const Plane& plane) {
  TabletopObject obj;
  obj.pixels = std::move(pixels);
  std::vector<std::array<float, 2>> lo, hi, extremes;
  std::vector<std::array<double, 2>> points, hull;
  DescribeScratch scratch{lo, hi, extremes, points, hull};
  describe_object(cloud, plane, scratch, obj);
  return obj;
}

void finish(TabletopResult& result) {
  std::sort(result.objects.begin(), result.objects.end(),
            [](const TabletopObject& a, const TabletopObject& b) {
              if (a.pixels.size() != b.pixels.size()) return a.pixels.size() > b.pixels.size();
              return a.pixels.front() < b.pixels.front();
            });
  result.status = result.objects.empty() ? TabletopStatus::NoObjects : TabletopStatus::Ok;
}

}  // namespace detail
}  // namespace vistask::perception
