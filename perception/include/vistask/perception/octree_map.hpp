#pragma once
//! \file octree_map.hpp
//! An occupancy octree of the scene (OctoMap's OcTree) built from an organised cloud, for
//! pointing (thesis §4.3.1.1): a ray from the user's arm is cast into it, either voxel by
//! voxel (OcTree::castRay, the default) or with the thesis's search over spheres stepped
//! along the ray (eq 4.2), kept for comparison. The map is in the world frame w; the cloud
//! is in the sensor frame k and is placed with the sensor pose wMk.
//!
//! The pointing line of eq 4.1, I = J_upper + t (J_hand - J_upper) with J_upper the head
//! (LHH) or the elbow (LEH), is the ray origin_w = J_upper, direction_w = J_hand - J_upper.
//! The user's arm is in the cloud too: start the search past the hand
//! (SphereSearchParams::start_range, or cast_ray from a point a few centimetres beyond
//! J_hand along the line; from inside the hand's cells it returns OriginOccupied).

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpTranslationVector.h>

#include <vistask/perception/cloud.hpp>

namespace vistask::perception {

//! How the cells of a frame enter the map.
enum class OctreeInsertion {
  //! Occupied cells only, the default and the fastest (tests/bench/bench_octree.cpp): the
  //! keys of the points, deduplicated and sorted in the tree's depth-first (Morton) order,
  //! set to the occupancy clamping maximum. The nodes come from a pool of the map's own,
  //! not one heap allocation each: a build into an empty map counts the nodes first and
  //! sizes the pool in one block (in 2 MiB pages where the system gives them), and emptying
  //! the map keeps the pool, so a kept map allocates nothing per frame once it has been
  //! that large. Inner nodes carry no occupancy (the tree is never pruned; every query
  //! reads leaves).
  OccupiedKeys,
  //! Occupied cells only, as OctoMap's own per-point update: OcTree::updateNode(point,
  //! true) for every point into an emptied tree, kept as the reference for OccupiedKeys.
  OccupiedPerPoint,
  //! OcTree::insertPointCloud from the sensor origin: free space along every ray as well as
  //! the end points (OctoMap's full sensor model, several hundred times slower).
  FreeSpaceRays,
};

struct OctreeMapParams {
  //! Edge of the finest cells [m].
  double resolution{0.01};
  OctreeInsertion insertion{OctreeInsertion::OccupiedKeys};
  //! A cell is occupied when at least this many points of a frame fall in it, in [1, 4].
  //! 2 drops the cells that hold only the noise's tail: with Kinect noise at 1.5 m (sigma
  //! 3.5 mm) and 1 cm cells, single points 5 mm off a surface make cells whose centres are
  //! more than a cell from it, which a ray then hits first (test_snapping.cpp). Thin or far
  //! surfaces with fewer points per cell vanish with it.
  int min_points_per_cell{1};
  //! FreeSpaceRays only: rays are cut at this range, end points beyond it are left out
  //! [m, <= 0: no limit].
  double max_insert_range{-1.0};

  //! Throws vistask::Error naming the bad value.
  void validate() const;
};

enum class RayStatus {
  Hit,             //!< an occupied cell is on the ray within max_range
  Miss,            //!< no occupied cell within max_range (or an empty map)
  OriginOccupied,  //!< the origin is inside an occupied cell (the user's own hand, say)
  OutsideMap,      //!< the origin is outside the octree's key range (about +/- 327 m at 1 cm)
  InvalidRay,      //!< non-finite origin or direction, zero direction, or max_range <= 0
};
std::string to_string(RayStatus s);

//! The result of a ray query, in the world frame.
struct RayHit {
  RayStatus status{RayStatus::Miss};
  //! Centre of the occupied cell hit (set when Hit or OriginOccupied, else none) [m].
  std::optional<vpTranslationVector> cell_w;
  //! Where the ray enters that cell (set when Hit; the origin when OriginOccupied; else
  //! none): the point of the surface, to within a cell [m].
  std::optional<vpTranslationVector> point_w;
  //! Distance from the origin to point_w along the ray [m].
  double range{0.0};
  //! Sphere search: occupied cells met inside the excluded volumes, over the spheres
  //! searched (a cell met by several spheres counts each time).
  std::size_t excluded{0};

  bool hit() const { return status == RayStatus::Hit; }
};

//! A segment with a radius, in the map's frame: a volume the sphere search ignores (a
//! person's arm, torso or head, who is in the cloud too).
struct Capsule {
  vpTranslationVector a_w, b_w;
  double radius{0.0};  //!< [m]
  //! True when p_w is within radius of the segment [a_w, b_w].
  bool contains(const vpTranslationVector& p_w) const;
};

//! The sphere search of thesis eq 4.2: spheres of `radius` centred on the ray at
//! t = start_range, start_range + step, ... <= max_range; the first sphere that holds the
//! centres of at least min_cells occupied cells outside every `exclude` capsule gives the
//! hit, the counted cell whose centre is closest to the sphere's centre.
struct SphereSearchParams {
  double radius{0.02};  //!< [m]
  double step{0.01};    //!< [m], at most 2 radius so the spheres overlap
  //! First sphere centre, from the origin [m]: skips the cells of the pointing arm itself.
  double start_range{0.0};
  double max_range{3.0};  //!< [m]
  //! Occupied cells a sphere must hold to be the hit (the k of "the first sphere holding at
  //! least k points", at the map's resolution) [>= 1].
  std::size_t min_cells{1};
  //! Cells inside these volumes are not counted (at most 64).
  std::vector<Capsule> exclude;

  //! Throws vistask::Error naming the bad value.
  void validate() const;
};

//! The occupancy octree, kept between frames: build() replaces its content, reusing the
//! memory of the last one.
class OctreeMap {
 public:
  //! Throws vistask::Error on invalid params.
  explicit OctreeMap(const OctreeMapParams& params = {});
  ~OctreeMap();
  OctreeMap(OctreeMap&&) noexcept;
  OctreeMap& operator=(OctreeMap&&) noexcept;
  OctreeMap(const OctreeMap&) = delete;
  OctreeMap& operator=(const OctreeMap&) = delete;

  //! Replaces the map by the cells of `cloud` (in k) seen from wMk: afterwards the occupied
  //! cells are exactly those of this cloud. Points without depth are skipped; an empty or
  //! all-NaN cloud gives a map with no occupied cell. Returns the number of points
  //! inserted. Never throws on data.
  std::size_t build(const OrganisedCloud& cloud, const vpHomogeneousMatrix& wMk);
  //! Adds the cells of `cloud` to the map without clearing it (several views).
  std::size_t insert(const OrganisedCloud& cloud, const vpHomogeneousMatrix& wMk);
  //! Empties the map, keeping its parameters.
  void clear();

  //! The first occupied cell along the ray from origin_w in direction_w (any length > 0)
  //! within max_range [m], with OctoMap's voxel traversal (OcTree::castRay). Never throws.
  RayHit cast_ray(const vpTranslationVector& origin_w, const vpTranslationVector& direction_w,
                  double max_range) const;

  //! The same ray searched with spheres stepped along it (thesis eq 4.2). Hit carries the
  //! chosen cell's centre in both cell_w and point_w, and range its distance along the ray
  //! (the projection of the centre on the ray). Never throws on data; throws
  //! vistask::Error on invalid params.
  RayHit sphere_search(const vpTranslationVector& origin_w, const vpTranslationVector& direction_w,
                       const SphereSearchParams& params) const;

  //! True when the cell holding p_w is occupied.
  bool occupied(const vpTranslationVector& p_w) const;
  //! Number of occupied leaves at the finest resolution.
  std::size_t occupied_cells() const;
  //! Number of nodes of the tree (inner nodes and free leaves included).
  std::size_t size() const;
  //! True when no cell is occupied.
  bool empty() const { return occupied_cells() == 0; }
  //! Bytes used by the tree's nodes (OcTree::memoryUsage); with OccupiedKeys the map also
  //! keeps the memory of the largest tree it has built, for the next build.
  std::size_t memory_usage() const;
  const OctreeMapParams& params() const { return params_; }

 private:
  struct Impl;
  OctreeMapParams params_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vistask::perception
