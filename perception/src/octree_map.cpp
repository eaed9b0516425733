#include <vistask/perception/octree_map.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <memory>
#include <new>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <octomap/OcTree.h>

#ifdef __linux__
#include <sys/mman.h>
#endif

#include <vistask/core/error.hpp>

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
bool read_ray(const vpTranslationVector& origin_w, const vpTranslationVector& direction_w,
              double o[3], double d[3]) {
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

//! The 8 bits of b spread to every third bit of 24 (bit i to bit 3 i).
constexpr std::array<std::uint32_t, 256> spread_table() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t b = 0; b < 256; ++b)
    for (int i = 0; i < 8; ++i) t[b] |= ((b >> i) & 1u) << (3 * i);
  return t;
}
constexpr std::array<std::uint32_t, 256> spread8 = spread_table();

std::uint64_t spread16(unsigned k) {
  return std::uint64_t(spread8[k & 0xff]) | (std::uint64_t(spread8[(k >> 8) & 0xff]) << 24);
}

//! The key's three 16-bit components in one word, k[0] lowest: cheap to compare.
std::uint64_t pack(const octomap::OcTreeKey& k) {
  return std::uint64_t(k[0]) | (std::uint64_t(k[1]) << 16) | (std::uint64_t(k[2]) << 32);
}

//! The Morton code of a packed key: bit b of key[j] at bit 3 b + j (48 bits). Bits 3 l ..
//! 3 l + 2 are OcTree's child index at level l (computeChildIdx(key, l)), so sorted codes
//! list the leaves in the tree's depth-first order and the highest bit in which two codes
//! differ gives their deepest common ancestor.
std::uint64_t morton(std::uint64_t packed) {
  return spread16(unsigned(packed & 0xffff)) | (spread16(unsigned((packed >> 16) & 0xffff)) << 1) |
         (spread16(unsigned((packed >> 32) & 0xffff)) << 2);
}

double t_of(const vpHomogeneousMatrix& M, int i) {
  return M[i][3];
}

constexpr int tree_depth = 16;
constexpr int tree_max_val = 32768;

//! OcTree::coordToKeyChecked for one coordinate, inlined: floor(c / resolution) + 32768
//! when it is in [0, 65536).
inline bool to_key(double c, double factor, octomap::key_type& key) {
  const double v = c * factor;
  if (!(v > -double(tree_max_val) - 1.0 && v < double(tree_max_val) + 1.0)) return false;
  int i = int(v);
  i -= (v < double(i));  // floor
  i += tree_max_val;
  if (i < 0 || i >= 2 * tree_max_val) return false;
  key = octomap::key_type(i);
  return true;
}

constexpr std::size_t kHugePage = std::size_t(1) << 21;

//! Memory for large per-frame buffers: whole 2 MiB pages, aligned to them, with the kernel
//! asked for transparent huge pages (Linux, madvise). A map made for one frame touches a few
//! MB of fresh memory, and on this machine one 4 KiB page fault costs several microseconds:
//! 2 MiB pages make that a few faults per frame instead of a thousand.
void* huge_allocate(std::size_t bytes) {
  bytes = (bytes + kHugePage - 1) & ~(kHugePage - 1);
  void* p = std::aligned_alloc(kHugePage, bytes);
  if (!p) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
  madvise(p, bytes, MADV_HUGEPAGE);  // advice only: small pages if refused
#endif
  return p;
}

struct HugeFree {
  void operator()(std::byte* p) const { std::free(p); }
};
using HugeBlock = std::unique_ptr<std::byte[], HugeFree>;

//! A std::allocator for the per-frame buffers: buffers of 1 MiB or more in huge pages, and
//! elements default-initialised, so that resize() does not write memory the frame then
//! overwrites.
template <class T>
struct FrameAllocator {
  using value_type = T;
  FrameAllocator() = default;
  template <class U>
  FrameAllocator(const FrameAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes >= (std::size_t(1) << 20)) return static_cast<T*>(huge_allocate(bytes));
    if (void* p = std::malloc(bytes == 0 ? 1 : bytes)) return static_cast<T*>(p);
    throw std::bad_alloc();
  }
  void deallocate(T* p, std::size_t) noexcept { std::free(p); }
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
  template <class U>
  bool operator==(const FrameAllocator<U>&) const noexcept {
    return true;
  }
  template <class U>
  bool operator!=(const FrameAllocator<U>&) const noexcept {
    return false;
  }
};
template <class T>
using FrameVector = std::vector<T, FrameAllocator<T>>;

//! Bump allocation in blocks of huge pages, released all at once: reset() keeps the blocks
//! for the next fill, so a tree rebuilt from empty allocates nothing once it has been this
//! large. reserve() on an empty pool sizes one block for a whole tree up front.
class NodePool {
 public:
  void* allocate(std::size_t bytes) {
    bytes = (bytes + 15) & ~std::size_t(15);
    if (blocks_.empty() || used_ + bytes > sizes_[current_]) {
      if (!blocks_.empty()) ++current_;
      if (current_ == blocks_.size()) add_block(std::max(bytes, kHugePage));  // not zeroed
      used_ = 0;
    }
    void* p = blocks_[current_].get() + used_;
    used_ += bytes;
    return p;
  }
  //! With nothing allocated since reset(): makes the first block hold `bytes`.
  void reserve(std::size_t bytes) {
    if (current_ != 0 || used_ != 0) return;
    if (!blocks_.empty() && sizes_[0] >= bytes) return;
    blocks_.clear();
    sizes_.clear();
    add_block(bytes);
  }
  void reset() {
    current_ = 0;
    used_ = 0;
  }

 private:
  void add_block(std::size_t bytes) {
    bytes = (bytes + kHugePage - 1) & ~(kHugePage - 1);
    blocks_.emplace_back(static_cast<std::byte*>(huge_allocate(bytes)));
    sizes_.push_back(bytes);
  }
  std::vector<HugeBlock> blocks_;
  std::vector<std::size_t> sizes_;
  std::size_t current_{0}, used_{0};
};

//! OcTreeNode whose children can be made from a NodePool (array and node).
class PoolNode : public octomap::OcTreeNode {
 public:
  PoolNode* make_child(unsigned pos, NodePool& pool) {
    if (!children) {
      children = static_cast<octomap::AbstractOcTreeNode**>(
          pool.allocate(8 * sizeof(octomap::AbstractOcTreeNode*)));
      std::fill(children, children + 8, nullptr);
    }
    PoolNode* child = new (pool.allocate(sizeof(PoolNode))) PoolNode();
    children[pos] = child;
    return child;
  }
};

//! OctoMap's OcTree with a second way to own its nodes. Filled by OctoMap's own updates
//! (updateNode, insertPointCloud), it is an OcTree: nodes on the heap, freed by clear().
//! Filled by set_leaves() (OccupiedKeys), its nodes come from a NodePool and reset() drops
//! them all at once: OctoMap allocates and frees every node on its own, which is most of
//! the cost of building a map from empty (tests/bench/bench_octree.cpp). A pooled tree is
//! only read by OctoMap (search, castRay, iterators), never changed by it; the two kinds
//! are never mixed (OctreeMapParams::insertion is fixed).
class MapTree : public octomap::OccupancyOcTreeBase<PoolNode> {
 public:
  explicit MapTree(double cell) : octomap::OccupancyOcTreeBase<PoolNode>(cell) {}
  ~MapTree() override { reset(); }  // before OcTreeBaseImpl's destructor deletes the nodes
  MapTree(const MapTree&) = delete;
  MapTree& operator=(const MapTree&) = delete;
  MapTree* create() const override { return new MapTree(resolution); }
  std::string getTreeType() const override { return "OcTree"; }

  //! The root, made from the pool when the tree is empty.
  PoolNode* pooled_root() {
    if (!root) {
      root = new (pool_.allocate(sizeof(PoolNode))) PoolNode();
      tree_size = 1;
      size_changed = true;
      pooled_ = true;
    }
    return root;
  }
  //! On an empty tree: the pool holds `bytes` in one block.
  void reserve_pool(std::size_t bytes) {
    if (!root) pool_.reserve(bytes);
  }
  //! A new child of a pooled node.
  PoolNode* pooled_child(PoolNode* node, unsigned pos) {
    ++tree_size;
    size_changed = true;
    return node->make_child(pos, pool_);
  }
  //! Empties the tree: drops the pooled nodes, or clear() for OctoMap's own.
  void reset() {
    if (!pooled_) {
      clear();
      return;
    }
    root = nullptr;
    tree_size = 0;
    size_changed = true;
    pool_.reset();
    pooled_ = false;
  }

 private:
  NodePool pool_;
  bool pooled_{false};
};

//! Sets the leaves of the sorted Morton codes [begin, end) to `value`, creating the missing
//! nodes, as OcTree::setNodeValue(key, value, lazy_eval = true) does for each, but
//! descending from the deepest ancestor shared with the previous code instead of from the
//! root: in depth-first order every node on the way is visited once. Requires a tree that
//! was never pruned (every node without children is a leaf at the finest depth).
void set_leaves(MapTree& tree, const std::uint64_t* begin, const std::uint64_t* end, float value) {
  if (begin == end) return;
  if (tree.size() == 0) {
    // Into an empty tree every node on the way is new: count them (a code adds the nodes
    // below its deepest common ancestor with the previous one) and size the pool once.
    std::size_t nodes = 1 + tree_depth;
    for (const std::uint64_t* it = begin + 1; it != end; ++it) {
      const std::uint64_t diff = *it ^ it[-1];
      if (diff != 0) nodes += std::size_t(1 + (63 - __builtin_clzll(diff)) / 3);
    }
    const std::size_t leaves = std::size_t(end - begin);
    const std::size_t node_bytes = (sizeof(PoolNode) + 15) & ~std::size_t(15);
    const std::size_t array_bytes =
        (8 * sizeof(octomap::AbstractOcTreeNode*) + 15) & ~std::size_t(15);
    tree.reserve_pool(nodes * node_bytes + (nodes - std::min(nodes, leaves)) * array_bytes);
  }
  PoolNode* path[tree_depth + 1];
  path[0] = tree.pooled_root();
  std::uint64_t previous = 0;
  bool have_previous = false;
  for (const std::uint64_t* it = begin; it != end; ++it) {
    const std::uint64_t code = *it;
    int depth = 0;
    if (have_previous) {
      const std::uint64_t diff = code ^ previous;
      if (diff == 0) continue;
      depth = tree_depth - 1 - (63 - __builtin_clzll(diff)) / 3;
    }
    for (; depth < tree_depth; ++depth) {
      PoolNode* node = path[depth];
      const unsigned pos = unsigned(code >> (3 * (tree_depth - 1 - depth))) & 7u;
      path[depth + 1] = tree.nodeChildExists(node, pos) ? tree.getNodeChild(node, pos)
                                                        : tree.pooled_child(node, pos);
    }
    path[tree_depth]->setLogOdds(value);
    previous = code;
    have_previous = true;
  }
}

}  // namespace

void OctreeMapParams::validate() const {
  if (!(std::isfinite(resolution) && resolution >= 1e-4 && resolution <= 10.0)) {
    std::ostringstream os;
    os << "OctreeMapParams: resolution = " << resolution << " must be in [1e-4, 10] m";
    fail(os.str());
  }
  if (min_points_per_cell < 1 || min_points_per_cell > 4) {
    fail("OctreeMapParams: min_points_per_cell = " + std::to_string(min_points_per_cell) +
         " must be in [1, 4]");
  }
  if (!std::isfinite(max_insert_range)) {
    std::ostringstream os;
    os << "OctreeMapParams: max_insert_range = " << max_insert_range << " must be finite";
    fail(os.str());
  }
}

bool Capsule::contains(const vpTranslationVector& p_w) const {
  const double ab[3] = {b_w[0] - a_w[0], b_w[1] - a_w[1], b_w[2] - a_w[2]};
  const double ap[3] = {p_w[0] - a_w[0], p_w[1] - a_w[1], p_w[2] - a_w[2]};
  const double len2 = ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2];
  double t = len2 > 0.0 ? (ap[0] * ab[0] + ap[1] * ab[1] + ap[2] * ab[2]) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const double d[3] = {ap[0] - t * ab[0], ap[1] - t * ab[1], ap[2] - t * ab[2]};
  return d[0] * d[0] + d[1] * d[1] + d[2] * d[2] <= radius * radius;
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
  } else if (min_cells == 0) {
    os << "SphereSearchParams: min_cells = 0 must be >= 1";
  } else if (exclude.size() > 64) {
    os << "SphereSearchParams: " << exclude.size() << " excluded volumes, at most 64";
  } else {
    for (std::size_t i = 0; i < exclude.size(); ++i) {
      const Capsule& c = exclude[i];
      bool finite = std::isfinite(c.radius) && c.radius >= 0.0;
      for (unsigned j = 0; j < 3; ++j)
        finite = finite && std::isfinite(c.a_w[j]) && std::isfinite(c.b_w[j]);
      if (!finite) {
        os << "SphereSearchParams: exclude[" << i << "] has a non-finite point or a radius "
           << c.radius << " that is not finite and >= 0";
        throw Error(os.str());
      }
    }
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
  explicit Impl(const OctreeMapParams& params)
      : tree(params.resolution), min_points(unsigned(params.min_points_per_cell)) {
    // OctoMap's own reading of "m points": a cell is occupied once m hits have raised its
    // log-odds above the threshold (for OccupiedPerPoint, and net of misses for
    // FreeSpaceRays); OccupiedKeys counts the points itself and sets the clamping maximum,
    // which is above the threshold for m <= 4.
    if (min_points > 1) {
      const double hit = octomap::logodds(tree.getProbHit());
      tree.setOccupancyThres(octomap::probability((double(min_points) - 0.5) * hit));
    }
  }

  //! The common start of ray queries: the ray read and checked (InvalidRay), its origin's
  //! key (OutsideMap), and whether there is anything to hit (Miss otherwise). False with
  //! hit.status set when the query ends there.
  bool start_ray(const vpTranslationVector& origin_w, const vpTranslationVector& direction_w,
                 double o[3], double d[3], octomap::OcTreeKey& origin_key, RayHit& hit) const {
    if (!read_ray(origin_w, direction_w, o, d)) {
      hit.status = RayStatus::InvalidRay;
      return false;
    }
    if (!tree.coordToKeyChecked(o[0], o[1], o[2], origin_key)) {
      hit.status = RayStatus::OutsideMap;
      return false;
    }
    hit.status = RayStatus::Miss;
    return !(bounds.empty() || tree.size() == 0);
  }

  MapTree tree;
  unsigned min_points;
  //! Bounds of the inserted points [m]: rays are clipped to it before traversal.
  Box bounds;
  //! Per-frame buffers, kept between frames.
  FrameVector<std::uint64_t> keys, sort_buffer, row;
  //! The keys met last, by a hash of the key: a cell's points come in a few rows of
  //! pixels, so most repeats are caught here before sorting.
  static constexpr int kRecentBits = 12;
  FrameVector<std::uint64_t> recent;
  std::vector<std::uint32_t> counts;
  octomap::Pointcloud scan;

  //! Transforms the valid points of `cloud` to w and, by mode: appends their keys to
  //! `keys` (sorted and unique on return), updates the tree per point, or fills `scan`.
  //! Grows `bounds`. Returns the number of points taken.
  std::size_t collect(const OrganisedCloud& cloud, const vpHomogeneousMatrix& wMk,
                      OctreeInsertion mode);
  //! collect() for OccupiedKeys with one point per cell, row by row: the keys of a row in
  //! one branch-free loop, then those not met in `recent`.
  std::size_t collect_keys(const OrganisedCloud& cloud, const vpHomogeneousMatrix& wMk);
  //! Sorts `keys` (LSD radix sort of the 48-bit Morton codes, 16 bits a pass) and drops
  //! repeats.
  void sort_unique_keys();
};

std::size_t OctreeMap::Impl::collect_keys(const OrganisedCloud& cloud,
                                          const vpHomogeneousMatrix& wMk) {
  double R[3][3], t[3];
  const double factor = 1.0 / tree.getResolution();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) R[i][j] = wMk[i][j];
    t[i] = wMk[i][3];
  }
  const std::uint64_t none = ~std::uint64_t(0);
  const std::size_t n = cloud.points.size();
  const std::size_t width = std::max<std::size_t>(1, std::min<std::size_t>(cloud.width, n));
  row.resize(width);
  recent.assign(std::size_t(1) << kRecentBits, none);
  keys.resize(n);  // at most one key a point; not written until used
  std::uint64_t* out = keys.data();
  std::size_t inserted = 0;
  unsigned kmin[3] = {~0u, ~0u, ~0u}, kmax[3] = {0u, 0u, 0u};
  const double lo = -double(tree_max_val), hi = double(tree_max_val);
  for (std::size_t start = 0; start < n; start += width) {
    const std::size_t w = std::min(width, n - start);
    const CloudPoint* pts = cloud.points.data() + start;
    std::uint64_t* cur = row.data();
    // floor(c / resolution) + 32768 per axis, as to_key(); NaN and out-of-range coordinates
    // fail the range test (a point without depth has NaN z, so NaN coordinates).
    for (std::size_t u = 0; u < w; ++u) {
      const double px = pts[u].x, py = pts[u].y, pz = pts[u].z;
      // The same arithmetic as the general path (and as OcTree::coordToKey on p_w).
      const double vx = (R[0][0] * px + R[0][1] * py + R[0][2] * pz + t[0]) * factor;
      const double vy = (R[1][0] * px + R[1][1] * py + R[1][2] * pz + t[1]) * factor;
      const double vz = (R[2][0] * px + R[2][1] * py + R[2][2] * pz + t[2]) * factor;
      const bool ok = vx >= lo && vx < hi && vy >= lo && vy < hi && vz >= lo && vz < hi;
      const double cx = ok ? vx : 0.0, cy = ok ? vy : 0.0, cz = ok ? vz : 0.0;
      std::int64_t ix = std::int64_t(cx), iy = std::int64_t(cy), iz = std::int64_t(cz);
      ix -= cx < double(ix);
      iy -= cy < double(iy);
      iz -= cz < double(iz);
      const std::uint64_t k = std::uint64_t(ix + tree_max_val) |
                              (std::uint64_t(iy + tree_max_val) << 16) |
                              (std::uint64_t(iz + tree_max_val) << 32);
      cur[u] = ok ? k : none;
    }
    std::uint64_t left = none;
    for (std::size_t u = 0; u < w; ++u) {
      const std::uint64_t k = cur[u];
      if (k == none) {
        left = none;
        continue;
      }
      ++inserted;
      if (k == left) continue;
      left = k;
      std::uint64_t& slot = recent[(k * 0x9e3779b97f4a7c15ull) >> (64 - kRecentBits)];
      if (slot != k) {
        slot = k;
        *out++ = morton(k);
        const unsigned k0 = unsigned(k & 0xffff), k1 = unsigned((k >> 16) & 0xffff),
                       k2 = unsigned(k >> 32);
        kmin[0] = std::min(kmin[0], k0), kmax[0] = std::max(kmax[0], k0);
        kmin[1] = std::min(kmin[1], k1), kmax[1] = std::max(kmax[1], k1);
        kmin[2] = std::min(kmin[2], k2), kmax[2] = std::max(kmax[2], k2);
      }
    }
  }
  keys.resize(std::size_t(out - keys.data()));
  if (inserted > 0) {
    const double res = tree.getResolution();
    const octomap::OcTreeKey klo{octomap::key_type(kmin[0]), octomap::key_type(kmin[1]),
                                 octomap::key_type(kmin[2])};
    const octomap::OcTreeKey khi{octomap::key_type(kmax[0]), octomap::key_type(kmax[1]),
                                 octomap::key_type(kmax[2])};
    const octomap::point3d a = tree.keyToCoord(klo), b = tree.keyToCoord(khi);
    bounds.add(a.x() - 0.5 * res, a.y() - 0.5 * res, a.z() - 0.5 * res);
    bounds.add(b.x() + 0.5 * res, b.y() + 0.5 * res, b.z() + 0.5 * res);
  }
  sort_unique_keys();
  return inserted;
}

std::size_t OctreeMap::Impl::collect(const OrganisedCloud& cloud, const vpHomogeneousMatrix& wMk,
                                     OctreeInsertion mode) {
  if (mode == OctreeInsertion::OccupiedKeys && min_points == 1) return collect_keys(cloud, wMk);
  double R[3][3], t[3];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) R[i][j] = wMk[i][j];
    t[i] = wMk[i][3];
  }
  keys.clear();
  scan.clear();
  const double factor = 1.0 / tree.getResolution();
  const std::uint64_t none = ~std::uint64_t(0);
  // Neighbouring pixels mostly fall in the same cell: the key of the pixel to the left and
  // of the one above are dropped before sorting.
  const std::size_t width = std::max<std::size_t>(1, cloud.width);
  row.assign(width, none);
  std::size_t inserted = 0, u = 0;
  std::uint64_t left = none;
  unsigned kmin[3] = {~0u, ~0u, ~0u}, kmax[3] = {0u, 0u, 0u};
  // min_points > 1: runs of equal keys along a row are pushed once with their point count
  // in the top 16 bits (the key takes 48).
  std::uint64_t run_key = none, run_count = 0;
  auto flush_run = [&] {
    if (run_key != none)
      keys.push_back(morton(run_key) | (std::min<std::uint64_t>(run_count, 0xffff) << 48));
    run_key = none;
  };
  for (const CloudPoint& p : cloud.points) {
    const std::size_t col = u;
    if (++u == width) u = 0;
    if (!p.valid() || !std::isfinite(p.x) || !std::isfinite(p.y)) {
      row[col] = left = none;
      flush_run();
      continue;
    }
    const double x = R[0][0] * p.x + R[0][1] * p.y + R[0][2] * p.z + t[0];
    const double y = R[1][0] * p.x + R[1][1] * p.y + R[1][2] * p.z + t[1];
    const double z = R[2][0] * p.x + R[2][1] * p.y + R[2][2] * p.z + t[2];
    octomap::OcTreeKey key;
    if (!to_key(x, factor, key[0]) || !to_key(y, factor, key[1]) || !to_key(z, factor, key[2])) {
      row[col] = left = none;  // outside the key range
      flush_run();
      continue;
    }
    ++inserted;
    const std::uint64_t k = pack(key);
    if (k != left) {
      for (int i = 0; i < 3; ++i) {
        kmin[i] = std::min(kmin[i], unsigned(key[i]));
        kmax[i] = std::max(kmax[i], unsigned(key[i]));
      }
    }
    switch (mode) {
      case OctreeInsertion::OccupiedKeys:
        if (min_points == 1) {
          if (k != left && k != row[col]) keys.push_back(morton(k));
        } else if (k == run_key) {
          ++run_count;
        } else {
          flush_run();
          run_key = k;
          run_count = 1;
        }
        break;
      case OctreeInsertion::OccupiedPerPoint:
        tree.updateNode(key, true, true);
        break;
      case OctreeInsertion::FreeSpaceRays:
        scan.push_back(float(x), float(y), float(z));
        break;
    }
    row[col] = left = k;
  }
  flush_run();
  if (inserted > 0) {
    // The cells' outer faces (the points are inside them).
    const double res = tree.getResolution();
    const octomap::OcTreeKey lo{octomap::key_type(kmin[0]), octomap::key_type(kmin[1]),
                                octomap::key_type(kmin[2])};
    const octomap::OcTreeKey hi{octomap::key_type(kmax[0]), octomap::key_type(kmax[1]),
                                octomap::key_type(kmax[2])};
    const octomap::point3d a = tree.keyToCoord(lo), b = tree.keyToCoord(hi);
    bounds.add(a.x() - 0.5 * res, a.y() - 0.5 * res, a.z() - 0.5 * res);
    bounds.add(b.x() + 0.5 * res, b.y() + 0.5 * res, b.z() + 0.5 * res);
  }
  if (mode == OctreeInsertion::OccupiedKeys) sort_unique_keys();
  return inserted;
}

void OctreeMap::Impl::sort_unique_keys() {
  // The codes of one frame share their high bits: only the bits below the highest one in
  // which any two differ are sorted, 11 bits a pass (2048 counters, in L1), the counts of
  // every pass taken in one read.
  const std::uint64_t key_mask = (std::uint64_t(1) << 48) - 1;
  std::uint64_t varying = 0;
  if (!keys.empty()) {
    const std::uint64_t first = keys[0] & key_mask;
    for (std::uint64_t k : keys) varying |= (k & key_mask) ^ first;
  }
  const int bits = varying == 0 ? 0 : 64 - __builtin_clzll(varying);
  constexpr int kDigit = 11;
  constexpr std::uint32_t kBuckets = 1u << kDigit;
  const int passes = (bits + kDigit - 1) / kDigit;
  sort_buffer.resize(keys.size());
  counts.assign(std::size_t(passes) * kBuckets, 0u);
  // Digits of the key's 48 bits only (a point count may ride above them).
  for (std::uint64_t k : keys)
    for (int pass = 0; pass < passes; ++pass)
      ++counts[std::size_t(pass) * kBuckets +
               (((k & key_mask) >> (kDigit * pass)) & (kBuckets - 1))];
  for (int pass = 0; pass < passes; ++pass) {
    std::uint32_t* c = counts.data() + std::size_t(pass) * kBuckets;
    std::uint32_t sum = 0;
    for (std::uint32_t b = 0; b < kBuckets; ++b) {
      const std::uint32_t m = c[b];
      c[b] = sum;
      sum += m;
    }
    const int shift = kDigit * pass;
    std::uint64_t* dst = sort_buffer.data();
    for (std::uint64_t k : keys) dst[c[((k & key_mask) >> shift) & (kBuckets - 1)]++] = k;
    keys.swap(sort_buffer);
  }
  if (min_points == 1) {
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    return;
  }
  // Sum the counts of each key (sorted on its 48 bits, the counts ride along) and keep the
  // keys with enough points.
  std::size_t out = 0;
  for (std::size_t i = 0; i < keys.size();) {
    const std::uint64_t k = keys[i] & key_mask;
    std::uint64_t n = 0;
    for (; i < keys.size() && (keys[i] & key_mask) == k; ++i) n += keys[i] >> 48;
    if (n >= min_points) keys[out++] = k;
  }
  keys.resize(out);
}

OctreeMap::OctreeMap(const OctreeMapParams& params) : params_(params) {
  params_.validate();
  impl_ = std::make_unique<Impl>(params_);
}

OctreeMap::~OctreeMap() = default;
OctreeMap::OctreeMap(OctreeMap&&) noexcept = default;
OctreeMap& OctreeMap::operator=(OctreeMap&&) noexcept = default;

void OctreeMap::clear() {
  impl_->tree.reset();
  impl_->bounds = Box{};
}

std::size_t OctreeMap::build(const OrganisedCloud& cloud, const vpHomogeneousMatrix& wMk) {
  clear();
  return insert(cloud, wMk);
}

std::size_t OctreeMap::insert(const OrganisedCloud& cloud, const vpHomogeneousMatrix& wMk) {
  Impl& m = *impl_;
  MapTree& tree = m.tree;
  const std::size_t inserted = m.collect(cloud, wMk, params_.insertion);
  switch (params_.insertion) {
    case OctreeInsertion::OccupiedKeys:
      // Leaves are set lazily and inner nodes are left as they are: the tree is never
      // pruned, so every inner node has children, and search(), castRay() and the leaf
      // iterators only ever read leaves.
      set_leaves(tree, m.keys.data(), m.keys.data() + m.keys.size(), tree.getClampingThresMaxLog());
      break;
    case OctreeInsertion::OccupiedPerPoint:
      tree.updateInnerOccupancy();
      break;
    case OctreeInsertion::FreeSpaceRays:
      if (!m.scan.size()) break;
      // End points beyond max_insert_range are not marked occupied; the bounds only need to
      // hold the occupied cells, so they stay a superset.
      tree.insertPointCloud(
          m.scan, octomap::point3d(float(t_of(wMk, 0)), float(t_of(wMk, 1)), float(t_of(wMk, 2))),
          params_.max_insert_range, false, true);
      break;
  }
  return inserted;
}

RayHit OctreeMap::cast_ray(const vpTranslationVector& origin_w,
                           const vpTranslationVector& direction_w, double max_range) const {
  RayHit hit;
  double o[3], d[3];
  octomap::OcTreeKey origin_key;
  if (!(std::isfinite(max_range) && max_range > 0.0)) {
    hit.status = RayStatus::InvalidRay;
    return hit;
  }
  if (!impl_->start_ray(origin_w, direction_w, o, d, origin_key, hit)) return hit;
  const MapTree& tree = impl_->tree;
  if (const octomap::OcTreeNode* node = tree.search(origin_key);
      node && tree.isNodeOccupied(node)) {
    const octomap::point3d c = tree.keyToCoord(origin_key);
    hit.status = RayStatus::OriginOccupied;
    hit.cell_w.emplace(c.x(), c.y(), c.z());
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
  hit.cell_w.emplace(c[0], c[1], c[2]);
  hit.point_w.emplace(o[0] + te * d[0], o[1] + te * d[1], o[2] + te * d[2]);
  hit.range = te;
  return hit;
}

RayHit OctreeMap::sphere_search(const vpTranslationVector& origin_w,
                                const vpTranslationVector& direction_w,
                                const SphereSearchParams& params) const {
  params.validate();
  RayHit hit;
  double o[3], d[3];
  octomap::OcTreeKey origin_key;
  if (!impl_->start_ray(origin_w, direction_w, o, d, origin_key, hit)) return hit;
  const MapTree& tree = impl_->tree;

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
    std::size_t counted = 0;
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
      if (dist2 > r2) continue;
      if (!params.exclude.empty()) {
        const vpTranslationVector p(q[0], q[1], q[2]);
        bool inside = false;
        for (const Capsule& volume : params.exclude) inside = inside || volume.contains(p);
        if (inside) {
          ++hit.excluded;
          continue;
        }
      }
      ++counted;
      if (dist2 < best) {
        best = dist2;
        cell[0] = q[0], cell[1] = q[1], cell[2] = q[2];
      }
    }
    if (counted >= params.min_cells) {
      hit.status = RayStatus::Hit;
      hit.cell_w.emplace(cell[0], cell[1], cell[2]);
      hit.point_w = hit.cell_w;
      hit.range = (cell[0] - o[0]) * d[0] + (cell[1] - o[1]) * d[1] + (cell[2] - o[2]) * d[2];
      return hit;
    }
  }
  return hit;
}

bool OctreeMap::occupied(const vpTranslationVector& p_w) const {
  octomap::OcTreeKey key;
  if (!impl_->tree.coordToKeyChecked(p_w[0], p_w[1], p_w[2], key)) return false;
  const octomap::OcTreeNode* node = impl_->tree.search(key);
  return node && impl_->tree.isNodeOccupied(node);
}

std::size_t OctreeMap::occupied_cells() const {
  const MapTree& tree = impl_->tree;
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
