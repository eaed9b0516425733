#include <vistask/perception/octree_map.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <vector>

#include <octomap/OcTree.h>

#include <vistask/tasks/error.hpp>

namespace vistask::perception {

namespace {

[[noreturn]] void fail(const std::string& what) {
  throw vistask::Error(what);
}

//! An axis-aligned box [m].
struct Box {
  double lo[3]{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
               std::numeric_limits<double>::infinity()};
  double hi[3]{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
               -std::numeric_limits<double>::infinity()};

  bool empty() const { return !(lo[0] <= hi[0]); }
  void add(double x, double y, double z) {
    lo[0] = std::min(lo[0], x), hi[0] = std::max(hi[0], x);
    lo[1] = std::min(lo[1], y), hi[1] = std::max(hi[1], y);
    lo[2] = std::min(lo[2], z), hi[2] = std::max(hi[2], z);
  }
};

//! The parameter interval [t0, t1] of the ray o + t d inside the box grown by `margin`,
//! intersected with [t0, t1] on entry; false when empty (slab method).
bool clip_to_box(const Box& b, double margin, const double o[3], const double d[3], double& t0,
                 double& t1) {
  for (int i = 0; i < 3; ++i) {
    const double lo = b.lo[i] - margin, hi = b.hi[i] + margin;
    if (d[i] == 0.0) {
      if (o[i] < lo || o[i] > hi) return false;
      continue;
    }
    double ta = (lo - o[i]) / d[i], tb = (hi - o[i]) / d[i];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

//! Origin and unit direction of a ray; false when they are not usable.
bool read_ray(const vpColVector& origin_w, const vpColVector& direction_w, double o[3],
              double d[3]) {
  if (origin_w.size() != 3 || direction_w.size() != 3) return false;
  double n2 = 0.0;
  for (int i = 0; i < 3; ++i) {
    o[i] = origin_w[i];
    d[i] = direction_w[i];
    if (!std::isfinite(o[i]) || !std::isfinite(d[i])) return false;
    n2 += d[i] * d[i];
  }
  const double n = std::sqrt(n2);
  if (!(n > 1e-12) || !std::isfinite(n)) return false;
  for (int i = 0; i < 3; ++i) d[i] /= n;
  return true;
}

vpColVector vec3(double x, double y, double z) {
  vpColVector v(3);
  v[0] = x, v[1] = y, v[2] = z;
  return v;
}

std::uint64_t pack(const octomap::OcTreeKey& k) {
  return std::uint64_t(k[0]) | (std::uint64_t(k[1]) << 16) | (std::uint64_t(k[2]) << 32);
}

octomap::OcTreeKey unpack(std::uint64_t p) {
  return octomap::OcTreeKey(octomap::key_type(p & 0xffff), octomap::key_type((p >> 16) & 0xffff),
                            octomap::key_type((p >> 32) & 0xffff));
}

}  // namespace

void OctreeMapParams::validate() const {
  if (!(std::isfinite(resolution) && resolution >= 1e-4 && resolution <= 10.0)) {
    std::ostringstream os;
    os << "OctreeMapParams: resolution = " << resolution << " must be in [1e-4, 10] m";
    fail(os.str());
  }
  if (!std::isfinite(max_insert_range)) {
    std::ostringstream os;
    os << "OctreeMapParams: max_insert_range = " << max_insert_range << " must be finite";
    fail(os.str());
  }
}

void SphereSearchParams::validate() const {
  std::ostringstream os;
  if (!(std::isfinite(radius) && radius > 0.0)) {
    os << "SphereSearchParams: radius = " << radius << " must be finite and > 0";
  } else if (!(std::isfinite(step) && step > 0.0 && step <= 2.0 * radius)) {
    os << "SphereSearchParams: step = " << step << " must be in (0, 2 radius = " << 2.0 * radius
       << "]";
  } else if (!(std::isfinite(start_range) && start_range >= 0.0)) {
    os << "SphereSearchParams: start_range = " << start_range << " must be finite and >= 0";
  } else if (!(std::isfinite(max_range) && max_range > start_range)) {
    os << "SphereSearchParams: max_range = " << max_range
       << " must be finite and > start_range = " << start_range;
  } else if (max_range - start_range > 1e5 * step) {
    os << "SphereSearchParams: step = " << step
       << " gives more than 1e5 spheres up to max_range = " << max_range;
  } else {
    return;
  }
  fail(os.str());
}

std::string to_string(RayStatus s) {
  switch (s) {
    case RayStatus::Hit:
      return "Hit";
    case RayStatus::Miss:
      return "Miss";
    case RayStatus::OriginOccupied:
      return "OriginOccupied";
    case RayStatus::OutsideMap:
      return "OutsideMap";
    case RayStatus::InvalidRay:
      return "InvalidRay";
  }
  return "Unknown";
}

struct OctreeMap::Impl {
  explicit Impl(double resolution) : tree(resolution) {}

  octomap::OcTree tree;
  //! Bounds of the inserted points [m]: rays are clipped to it before traversal.
  Box bounds;
  //! Per-frame buffers, kept between frames.
  std::vector<std::uint64_t> keys;
  octomap::Pointcloud scan;
};

OctreeMap::OctreeMap(const OctreeMapParams& params) : params_(params) {
  params_.validate();
  impl_ = std::make_unique<Impl>(params_.resolution);
}

OctreeMap::~OctreeMap() = default;
OctreeMap::OctreeMap(OctreeMap&&) noexcept = default;
OctreeMap& OctreeMap::operator=(OctreeMap&&) noexcept = default;

void OctreeMap::clear() {
  impl_->tree.clear();
  impl_->bounds = Box{};
}

std::size_t OctreeMap::build(const OrganisedCloud& cloud, const vpHomogeneousMatrix& wMk) {
  clear();
  return insert(cloud, wMk);
}

std::size_t OctreeMap::insert(const OrganisedCloud& cloud, const vpHomogeneousMatrix& wMk) {
  Impl& m = *impl_;
  double R[3][3], t[3];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) R[i][j] = wMk[i][j];
    t[i] = wMk[i][3];
  }
  octomap::OcTree& tree = m.tree;
  const OctreeInsertion mode = params_.insertion;
  m.keys.clear();
  m.scan.clear();
  std::size_t inserted = 0;
  std::uint64_t previous = ~std::uint64_t(0);
  for (const CloudPoint& p : cloud.points) {
    if (!p.valid() || !std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    const double x = R[0][0] * p.x + R[0][1] * p.y + R[0][2] * p.z + t[0];
    const double y = R[1][0] * p.x + R[1][1] * p.y + R[1][2] * p.z + t[1];
    const double z = R[2][0] * p.x + R[2][1] * p.y + R[2][2] * p.z + t[2];
    octomap::OcTreeKey key;
    if (!tree.coordToKeyChecked(x, y, z, key)) continue;  // outside the key range
    ++inserted;
    m.bounds.add(x, y, z);
    switch (mode) {
      case OctreeInsertion::OccupiedKeys: {
        // Neighbouring pixels mostly fall in the same cell: drop runs before sorting.
        const std::uint64_t k = pack(key);
        if (k != previous) m.keys.push_back(k);
        previous = k;
        break;
      }
      case OctreeInsertion::OccupiedPerPoint:
        tree.updateNode(key, true, true);
        break;
      case OctreeInsertion::FreeSpaceRays:
        m.scan.push_back(float(x), float(y), float(z));
        break;
    }
  }

  switch (mode) {
    case OctreeInsertion::OccupiedKeys: {
      std::sort(m.keys.begin(), m.keys.end());
      m.keys.erase(std::unique(m.keys.begin(), m.keys.end()), m.keys.end());
      const float occupied = tree.getClampingThresMaxLog();
      for (std::uint64_t k : m.keys) tree.setNodeValue(unpack(k), occupied, true);
      tree.updateInnerOccupancy();
      break;
    }
    case OctreeInsertion::OccupiedPerPoint:
      tree.updateInnerOccupancy();
      break;
    case OctreeInsertion::FreeSpaceRays:
      if (!m.scan.size()) break;
      // End points beyond max_insert_range are not marked occupied; the bounds only need to
      // hold the occupied cells, so they stay a superset.
      tree.insertPointCloud(m.scan, octomap::point3d(float(t[0]), float(t[1]), float(t[2])),
                            params_.max_insert_range, false, true);
      break;
  }
  return inserted;
}

RayHit OctreeMap::cast_ray(const vpColVector& origin_w, const vpColVector& direction_w,
                           double max_range) const {
  RayHit hit;
  double o[3], d[3];
  if (!read_ray(origin_w, direction_w, o, d) || !(std::isfinite(max_range) && max_range > 0.0)) {
    hit.status = RayStatus::InvalidRay;
    return hit;
  }
  const octomap::OcTree& tree = impl_->tree;
  octomap::OcTreeKey origin_key;
  if (!tree.coordToKeyChecked(o[0], o[1], o[2], origin_key)) {
    hit.status = RayStatus::OutsideMap;
    return hit;
  }
  hit.status = RayStatus::Miss;
  if (impl_->bounds.empty() || tree.size() == 0) return hit;
  if (const octomap::OcTreeNode* node = tree.search(origin_key);
      node && tree.isNodeOccupied(node)) {
    const octomap::point3d c = tree.keyToCoord(origin_key);
    hit.status = RayStatus::OriginOccupied;
    hit.cell_w = vec3(c.x(), c.y(), c.z());
    hit.point_w = origin_w;
    return hit;
  }

  // Traverse only the part of the ray inside the occupied bounds, grown by a cell so that
  // the traversal starts in a cell that cannot be occupied.
  const double res = tree.getResolution();
  double t0 = 0.0, t1 = max_range;
  if (!clip_to_box(impl_->bounds, res, o, d, t0, t1)) return hit;
  const octomap::point3d start(float(o[0] + t0 * d[0]), float(o[1] + t0 * d[1]),
                               float(o[2] + t0 * d[2]));
  octomap::point3d end;
  if (!tree.castRay(start, octomap::point3d(float(d[0]), float(d[1]), float(d[2])), end, true,
                    t1 - t0 + res)) {
    return hit;
  }
  // Where the ray enters the cell (slab method on the cell's cube).
  const double h = 0.5 * res;
  double te = 0.0, tx = std::numeric_limits<double>::infinity();
  const double c[3] = {end.x(), end.y(), end.z()};
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0.0) continue;
    double ta = (c[i] - h - o[i]) / d[i], tb = (c[i] + h - o[i]) / d[i];
    if (ta > tb) std::swap(ta, tb);
    te = std::max(te, ta);
    tx = std::min(tx, tb);
  }
  if (te > max_range) return hit;
  hit.status = RayStatus::Hit;
  hit.cell_w = vec3(c[0], c[1], c[2]);
  hit.point_w = vec3(o[0] + te * d[0], o[1] + te * d[1], o[2] + te * d[2]);
  hit.range = te;
  return hit;
}

RayHit OctreeMap::sphere_search(const vpColVector& origin_w, const vpColVector& direction_w,
                                const SphereSearchParams& params) const {
  params.validate();
  RayHit hit;
  double o[3], d[3];
  if (!read_ray(origin_w, direction_w, o, d)) {
    hit.status = RayStatus::InvalidRay;
    return hit;
  }
  const octomap::OcTree& tree = impl_->tree;
  octomap::OcTreeKey origin_key;
  if (!tree.coordToKeyChecked(o[0], o[1], o[2], origin_key)) {
    hit.status = RayStatus::OutsideMap;
    return hit;
  }
  hit.status = RayStatus::Miss;
  if (impl_->bounds.empty() || tree.size() == 0) return hit;

  // Spheres that cannot reach the occupied bounds are skipped without a tree query.
  const double res = tree.getResolution();
  const double r = params.radius, r2 = r * r;
  double t0 = params.start_range, t1 = params.max_range;
  if (!clip_to_box(impl_->bounds, r + res, o, d, t0, t1)) return hit;
  // The first sphere centre at or after t0 on the grid start_range + k step.
  const double k0 = std::max(0.0, std::floor((t0 - params.start_range) / params.step));
  for (double k = k0;; k += 1.0) {
    const double t = params.start_range + k * params.step;
    if (t > params.max_range || t > t1 + params.step) break;
    const double s[3] = {o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2]};
    const octomap::point3d lo(float(s[0] - r), float(s[1] - r), float(s[2] - r));
    const octomap::point3d hi(float(s[0] + r), float(s[1] + r), float(s[2] + r));
    double best = std::numeric_limits<double>::infinity();
    double cell[3] = {0.0, 0.0, 0.0};
    for (auto it = tree.begin_leafs_bbx(lo, hi), end = tree.end_leafs_bbx(); it != end; ++it) {
      if (!tree.isNodeOccupied(*it)) continue;
      // The point of the leaf's cube closest to the sphere centre: the centre itself for a
      // finest leaf's centre test, a face point for a pruned (coarser) leaf.
      const octomap::point3d c = it.getCoordinate();
      const double size = it.getSize();
      double q[3];
      if (size <= 1.5 * res) {
        q[0] = c.x(), q[1] = c.y(), q[2] = c.z();
      } else {
        const double h = 0.5 * size, cc[3] = {c.x(), c.y(), c.z()};
        for (int i = 0; i < 3; ++i) q[i] = std::clamp(s[i], cc[i] - h, cc[i] + h);
        const octomap::point3d f = tree.keyToCoord(
            tree.coordToKey(octomap::point3d(float(q[0]), float(q[1]), float(q[2]))));
        q[0] = f.x(), q[1] = f.y(), q[2] = f.z();
      }
      const double dist2 = (q[0] - s[0]) * (q[0] - s[0]) + (q[1] - s[1]) * (q[1] - s[1]) +
                           (q[2] - s[2]) * (q[2] - s[2]);
      if (dist2 <= r2 && dist2 < best) {
        best = dist2;
        cell[0] = q[0], cell[1] = q[1], cell[2] = q[2];
      }
    }
    if (std::isfinite(best)) {
      hit.status = RayStatus::Hit;
      hit.cell_w = vec3(cell[0], cell[1], cell[2]);
      hit.point_w = hit.cell_w;
      hit.range = (cell[0] - o[0]) * d[0] + (cell[1] - o[1]) * d[1] + (cell[2] - o[2]) * d[2];
      return hit;
    }
  }
  return hit;
}

bool OctreeMap::occupied(const vpColVector& p_w) const {
  if (p_w.size() != 3) return false;
  octomap::OcTreeKey key;
  if (!impl_->tree.coordToKeyChecked(p_w[0], p_w[1], p_w[2], key)) return false;
  const octomap::OcTreeNode* node = impl_->tree.search(key);
  return node && impl_->tree.isNodeOccupied(node);
}

std::size_t OctreeMap::occupied_cells() const {
  const octomap::OcTree& tree = impl_->tree;
  const unsigned max_depth = tree.getTreeDepth();
  std::size_t n = 0;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (tree.isNodeOccupied(*it)) n += std::size_t(1) << (3 * (max_depth - it.getDepth()));
  }
  return n;
}

std::size_t OctreeMap::size() const {
  return impl_->tree.size();
}

std::size_t OctreeMap::memory_usage() const {
  return impl_->tree.memoryUsage();
}

}  // namespace vistask::perception
