// The fast tabletop path for organised clouds: the thesis pipeline (§4.3.1.3) on the image
// grid instead of a kd-tree. RANSAC plane hypotheses from pixel triples of a subsampled
// grid, scored on a coarser grid and refined by least squares; per-pixel signed height;
// the table's 2D hull from the first and last inlier of each row and column (the table is
// a plane seen through a projective map, which keeps convex hulls); connected components
// of the candidate pixels on the grid, 8-neighbours joined when their 3D distance is within
// the cluster tolerance. Objects are described by the same code as the reference.
#include <vistask/perception/tabletop.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include <Eigen/Eigenvalues>

#include <vistask/core/random.hpp>

#include "tabletop_common.hpp"

#if VISTASK_AVX2_BUILDS
#include <immintrin.h>
#endif

namespace vistask::perception {

namespace detail {

namespace {

// height_row on the pixels [u0, w) of the row, in plain C++ the compiler vectorises: the
// baseline build, and the last few pixels of the AVX2 one.
VISTASK_KERNEL_INLINE RowCounts height_row_body(const CloudPoint* __restrict row, std::int32_t u0,
                                                std::int32_t w, const HeightPass& k,
                                                std::int32_t* __restrict label,
                                                std::uint8_t* __restrict flags,
                                                std::int32_t* __restrict col_first,
                                                std::int32_t* __restrict col_last) {
  const float finite = std::numeric_limits<float>::max();
  const float nx = k.n[0], ny = k.n[1], nz = k.n[2], d = k.d;
  const float hbase = k.hbase, hmin = k.hmin, hmax = k.hmax, thr = k.thr;
  const std::int32_t vi = k.v;
  std::int32_t out = 0, inliers = 0, first = w, last = -1;
  for (std::int32_t u = u0; u < w; ++u) {
    const CloudPoint& p = row[u];
    const bool in = in_range(p);             // false for NaN
    out += (std::abs(p.z) <= finite) & !in;  // with depth, out of range
    const float h = nx * p.x + ny * p.y + nz * p.z + d;
    const bool low = in & (h >= hbase) & (h < hmin);
    const bool candidate = in & (h >= hmin) & (h <= hmax);
    const bool inlier = in & (std::abs(h) <= thr);
    label[u] = candidate ? kUnlabelled : low ? kLow : kNotCandidate;
    flags[u] = static_cast<std::uint8_t>(candidate | (low << 1));
    const std::int32_t m = -static_cast<std::int32_t>(inlier);  // all ones for an inlier
    inliers -= m;
    first = std::min(first, (u & m) | (w & ~m));
    last = std::max(last, u | ~m);
    const std::int32_t cf = col_first[u], cl = col_last[u];
    col_first[u] = cf ^ ((cf ^ vi) & m & -static_cast<std::int32_t>(cf < 0));
    col_last[u] = cl ^ ((cl ^ vi) & m);
  }
  return {out, inliers, first, last};
}

RowCounts height_row_baseline(const CloudPoint* row, std::int32_t w, const HeightPass& k,
                              std::int32_t* label, std::uint8_t* flags, std::int32_t* col_first,
                              std::int32_t* col_last) {
  return height_row_body(row, 0, w, k, label, flags, col_first, col_last);
}

#if VISTASK_AVX2_BUILDS
//! The points p[0] and p[4] in one register (x, y, z and the colour's bytes of each).
VISTASK_AVX2_TARGET inline __m256 load_pair(const CloudPoint* p) {
  return _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(&p[0].x)), _mm_loadu_ps(&p[4].x),
                              1);
}

// Eight points at a time: loaded as the pairs (u, u + 4), (u + 1, u + 5), ... so that
// an in-lane transpose gives x, y and z in pixel order; the same operations in the same
// order as height_row_body (no fused multiply-add), so the same results.
VISTASK_AVX2_TARGET RowCounts height_row_avx2(const CloudPoint* row, std::int32_t w,
                                              const HeightPass& k, std::int32_t* label,
                                              std::uint8_t* flags, std::int32_t* col_first,
                                              std::int32_t* col_last) {
  static_assert(sizeof(CloudPoint) == 4 * sizeof(float), "a point is 16 bytes, x first");
  const __m256 abs_mask = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff));
  const __m256 lim = _mm256_set1_ps(static_cast<float>(kMaxTabletopCoordinate)),
               finite = _mm256_set1_ps(std::numeric_limits<float>::max());
  const __m256 nx = _mm256_set1_ps(k.n[0]), ny = _mm256_set1_ps(k.n[1]),
               nz = _mm256_set1_ps(k.n[2]);
  const __m256 d = _mm256_set1_ps(k.d), thr = _mm256_set1_ps(k.thr);
  const __m256 hbase = _mm256_set1_ps(k.hbase), hmin = _mm256_set1_ps(k.hmin),
               hmax = _mm256_set1_ps(k.hmax);
  const __m256i row_v = _mm256_set1_epi32(k.v), zero = _mm256_setzero_si256();
  const __m256i unlabelled = _mm256_set1_epi32(kUnlabelled), low_label = _mm256_set1_epi32(kLow),
                not_candidate = _mm256_set1_epi32(kNotCandidate);
  const __m256i one = _mm256_set1_epi32(1), two = _mm256_set1_epi32(2);
  RowCounts c{0, 0, w, -1};
  std::int32_t u = 0;
  for (; u + 8 <= w; u += 8) {
    const __m256 r0 = load_pair(row + u), r1 = load_pair(row + u + 1), r2 = load_pair(row + u + 2),
                 r3 = load_pair(row + u + 3);
    const __m256 t0 = _mm256_unpacklo_ps(r0, r1), t1 = _mm256_unpacklo_ps(r2, r3);
    const __m256 t2 = _mm256_unpackhi_ps(r0, r1), t3 = _mm256_unpackhi_ps(r2, r3);
    const __m256 x = _mm256_shuffle_ps(t0, t1, _MM_SHUFFLE(1, 0, 1, 0));
    const __m256 y = _mm256_shuffle_ps(t0, t1, _MM_SHUFFLE(3, 2, 3, 2));
    const __m256 z = _mm256_shuffle_ps(t2, t3, _MM_SHUFFLE(1, 0, 1, 0));
    const __m256 az = _mm256_and_ps(z, abs_mask);
    const __m256 in =
        _mm256_and_ps(_mm256_and_ps(_mm256_cmp_ps(_mm256_and_ps(x, abs_mask), lim, _CMP_LE_OQ),
                                    _mm256_cmp_ps(_mm256_and_ps(y, abs_mask), lim, _CMP_LE_OQ)),
                      _mm256_cmp_ps(az, lim, _CMP_LE_OQ));
    const __m256 out = _mm256_andnot_ps(in, _mm256_cmp_ps(az, finite, _CMP_LE_OQ));
    c.out += __builtin_popcount(static_cast<unsigned>(_mm256_movemask_ps(out)));
    const __m256 h =
        _mm256_add_ps(_mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(nx, x), _mm256_mul_ps(ny, y)),
                                    _mm256_mul_ps(nz, z)),
                      d);
    const __m256 low = _mm256_and_ps(
        in, _mm256_and_ps(_mm256_cmp_ps(h, hbase, _CMP_GE_OQ), _mm256_cmp_ps(h, hmin, _CMP_LT_OQ)));
    const __m256 candidate = _mm256_and_ps(
        in, _mm256_and_ps(_mm256_cmp_ps(h, hmin, _CMP_GE_OQ), _mm256_cmp_ps(h, hmax, _CMP_LE_OQ)));
    const __m256 inlier =
        _mm256_and_ps(in, _mm256_cmp_ps(_mm256_and_ps(h, abs_mask), thr, _CMP_LE_OQ));
    const __m256i lm = _mm256_castps_si256(low), cm = _mm256_castps_si256(candidate),
                  im = _mm256_castps_si256(inlier);
    _mm256_storeu_si256(
        reinterpret_cast<__m256i*>(label + u),
        _mm256_blendv_epi8(_mm256_blendv_epi8(not_candidate, low_label, lm), unlabelled, cm));
    const __m256i f = _mm256_or_si256(_mm256_and_si256(cm, one), _mm256_and_si256(lm, two));
    const __m128i f16 = _mm_packs_epi32(_mm256_castsi256_si128(f), _mm256_extracti128_si256(f, 1));
    _mm_storel_epi64(reinterpret_cast<__m128i*>(flags + u), _mm_packus_epi16(f16, f16));
    const unsigned bits = static_cast<unsigned>(_mm256_movemask_ps(inlier));
    if (bits != 0) {
      c.inliers += __builtin_popcount(bits);
      c.first = std::min(c.first, u + __builtin_ctz(bits));
      c.last = std::max(c.last, u + 31 - __builtin_clz(bits));
    }
    __m256i* cf_at = reinterpret_cast<__m256i*>(col_first + u);
    __m256i* cl_at = reinterpret_cast<__m256i*>(col_last + u);
    const __m256i cf = _mm256_loadu_si256(cf_at), cl = _mm256_loadu_si256(cl_at);
    const __m256i set_first = _mm256_and_si256(im, _mm256_cmpgt_epi32(zero, cf));
    _mm256_storeu_si256(cf_at, _mm256_blendv_epi8(cf, row_v, set_first));
    _mm256_storeu_si256(cl_at, _mm256_blendv_epi8(cl, row_v, im));
  }
  const RowCounts t = height_row_body(row, u, w, k, label, flags, col_first, col_last);
  c.out += t.out;
  c.inliers += t.inliers;
  c.first = std::min(c.first, t.first);
  c.last = std::max(c.last, t.last);
  return c;
}

#endif

}  // namespace

RowCounts height_row(const CloudPoint* row, std::int32_t w, const HeightPass& k,
                     std::int32_t* label, std::uint8_t* flags, std::int32_t* col_first,
                     std::int32_t* col_last, KernelBuild build) {
#if VISTASK_AVX2_BUILDS
  if (build == KernelBuild::Best && cpu_has_avx2())
    return height_row_avx2(row, w, k, label, flags, col_first, col_last);
#else
  (void)build;
#endif
  return height_row_baseline(row, w, k, label, flags, col_first, col_last);
}

}  // namespace detail

namespace {

using detail::kLow;
using detail::kNotCandidate;
using detail::kUnlabelled;

// Breadth-first growth on the grid from queue[head, tail): every 8-neighbour of a queued
// pixel whose label is `from` and whose point is within sqrt(tol2) of it takes that
// pixel's label and is queued. Returns the new tail.
std::size_t grow(const OrganisedCloud& cloud, std::vector<std::int32_t>& component,
                 std::vector<std::uint32_t>& queue, std::size_t head, std::size_t tail,
                 std::int32_t from, float tol2) {
  const unsigned W = cloud.width, H = cloud.height;
  for (; head < tail; ++head) {
    const std::uint32_t i = queue[head];
    const unsigned u = i % W, v = i / W;
    const CloudPoint& p = cloud.points[i];
    const unsigned u0 = u > 0 ? u - 1 : 0, u1 = u + 1 < W ? u + 1 : u;
    const unsigned v0 = v > 0 ? v - 1 : 0, v1 = v + 1 < H ? v + 1 : v;
    for (unsigned vv = v0; vv <= v1; ++vv)
      for (unsigned uu = u0; uu <= u1; ++uu) {
        const std::uint32_t j = vv * W + uu;
        if (component[j] != from) continue;
        const CloudPoint& q = cloud.points[j];
        const float dx = q.x - p.x, dy = q.y - p.y, dz = q.z - p.z;
        if (dx * dx + dy * dy + dz * dz > tol2) continue;
        component[j] = component[i];
        queue[tail++] = j;
      }
  }
  return tail;
}

using Point2 = std::array<float, 2>;
using Point3 = std::array<float, 3>;

float cross(const Point2& o, const Point2& a, float x, float y) {
  return (a[0] - o[0]) * (y - o[1]) - (a[1] - o[1]) * (x - o[0]);
}

//! Whether (x, y) is inside (or on) the convex polygon h, counter-clockwise, in O(log n).
bool inside_convex(const std::vector<Point2>& h, float x, float y) {
  const std::size_t m = h.size();
  if (cross(h[0], h[1], x, y) < 0.0f || cross(h[0], h[m - 1], x, y) > 0.0f) return false;
  std::size_t lo = 1, hi = m - 1;  // the fan triangle (h0, h[lo], h[lo + 1]) holding the point
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    if (cross(h[0], h[mid], x, y) >= 0.0f)
      lo = mid;
    else
      hi = mid;
  }
  return cross(h[lo], h[lo + 1], x, y) >= 0.0f;
}

//! Fills `s` for the convex polygon h (counter-clockwise, plane coordinates a, b): per
//! slab of a, the range of b inside the polygon over the whole slab, shrunk by a margin.
void build_slabs(const std::vector<Point2>& h, detail::HullSlabs& s) {
  float amin = h[0][0], amax = h[0][0];
  for (const Point2& p : h) amin = std::min(amin, p[0]), amax = std::max(amax, p[0]);
  constexpr int kSlabs = 256;
  constexpr float kMargin = 1e-4f;  // [m], far above float rounding at these ranges
  s.a0 = amin;
  s.n = amax > amin ? kSlabs : 0;
  s.inv = s.n > 0 ? static_cast<float>(kSlabs) / (amax - amin) : 0.0f;
  s.lo.resize(static_cast<std::size_t>(s.n));
  s.hi.resize(static_cast<std::size_t>(s.n));
  // The polygon's range of b at a (a convex lower bound, a concave upper one).
  auto range = [&](double a, double& lo, double& hi) {
    lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::size_t k = 0; k < h.size(); ++k) {
      const Point2 &p = h[k], &q = h[(k + 1) % h.size()];
      const double pa = p[0], qa = q[0];
      if (a < std::min(pa, qa) || a > std::max(pa, qa)) continue;
      if (pa == qa) {
        lo = std::min({lo, static_cast<double>(p[1]), static_cast<double>(q[1])});
        hi = std::max({hi, static_cast<double>(p[1]), static_cast<double>(q[1])});
        continue;
      }
      const double b = p[1] + (a - pa) * (static_cast<double>(q[1]) - p[1]) / (qa - pa);
      lo = std::min(lo, b), hi = std::max(hi, b);
    }
  };
  double lo0 = 0.0, hi0 = 0.0;
  range(amin, lo0, hi0);
  for (int k = 0; k < s.n; ++k) {
    double lo1 = 0.0, hi1 = 0.0;
    const double a1 =
        k + 1 == s.n ? amax : amin + (k + 1) * (static_cast<double>(amax) - amin) / s.n;
    range(a1, lo1, hi1);
    // A convex lower bound is highest at an end of the slab, a concave upper one lowest.
    s.lo[k] = static_cast<float>(std::max(lo0, lo1)) + kMargin;
    s.hi[k] = static_cast<float>(std::min(hi0, hi1)) - kMargin;
    lo0 = lo1, hi0 = hi1;
  }
}

//! inside_convex(h, a, b), answered from the slabs for the points well inside.
bool inside_hull(const detail::HullSlabs& s, const std::vector<Point2>& h, float a, float b) {
  const float t = (a - s.a0) * s.inv;
  if (t >= 1.0f && t < static_cast<float>(s.n - 1)) {  // not the end slabs: no rounding
    const std::size_t k = static_cast<std::size_t>(t);
    if (b >= s.lo[k] && b <= s.hi[k]) return true;
  }
  return inside_convex(h, a, b);
}

//! The convex hull of `points`, counter-clockwise, collinear points dropped (Andrew's
//! monotone chain, in double); `points` is reordered.
void convex_hull(std::vector<Point2>& points, std::vector<Point2>& hull) {
  std::sort(points.begin(), points.end());
  points.erase(std::unique(points.begin(), points.end()), points.end());
  hull.clear();
  if (points.size() < 3) {
    hull.assign(points.begin(), points.end());
    return;
  }
  auto turn = [](const Point2& o, const Point2& a, const Point2& b) {
    return (static_cast<double>(a[0]) - o[0]) * (static_cast<double>(b[1]) - o[1]) -
           (static_cast<double>(a[1]) - o[1]) * (static_cast<double>(b[0]) - o[0]);
  };
  hull.resize(2 * points.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    while (k >= 2 && turn(hull[k - 2], hull[k - 1], points[i]) <= 0.0) --k;
    hull[k++] = points[i];
  }
  for (std::size_t i = points.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && turn(hull[k - 2], hull[k - 1], points[i]) <= 0.0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);
}

//! Gives v n elements, swapping vectors with `kept` (kept[k] holds a vector of k elements,
//! or none): the elements of ViSP types allocate when made, so a frame makes none once
//! every size it needs has been seen.
template <class T>
void take_sized(std::vector<T>& v, std::size_t n, std::vector<std::vector<T>>& kept) {
  if (v.size() == n) return;
  const std::size_t need = std::max(v.size(), n) + 1;
  if (kept.size() < need) kept.resize(need);
  std::vector<T>& home = kept[v.size()];
  if (home.empty())
    std::swap(v, home);
  else
    v.clear();
  if (kept[n].size() == n)
    std::swap(v, kept[n]);
  else
    v.resize(n);
}

//! Least-squares plane of the points within threshold of `plane`, oriented like up; false
//! with fewer than 3 points.
bool refit(const Point3* points, std::size_t n_points, std::size_t stride,
           const detail::Plane& plane, double threshold, const Eigen::Vector3d& up,
           detail::Plane& out) {
  const Eigen::Vector3f n = plane.n.cast<float>();
  const float d = static_cast<float>(plane.d), thr = static_cast<float>(threshold);
  // Moments relative to a point of the plane, in double; without a branch (an outlier adds
  // zeros), which these mixed samples would mispredict.
  const Eigen::Vector3d origin = -plane.d * plane.n;
  const double ox = origin.x(), oy = origin.y(), oz = origin.z();
  double sx = 0, sy = 0, sz = 0, sxx = 0, sxy = 0, sxz = 0, syy = 0, syz = 0, szz = 0;
  std::size_t count = 0;
  for (std::size_t k = 0; k < n_points; k += stride) {
    const Point3& q = points[k];
    const bool inlier = std::abs(n.x() * q[0] + n.y() * q[1] + n.z() * q[2] + d) <= thr;
    const double w = inlier ? 1.0 : 0.0;
    const double x = q[0] - ox, y = q[1] - oy, z = q[2] - oz;
    const double wx = w * x, wy = w * y, wz = w * z;
    sx += wx, sy += wy, sz += wz;
    sxx += wx * x, sxy += wx * y, sxz += wx * z;
    syy += wy * y, syz += wy * z, szz += wz * z;
    count += inlier;
  }
  const Eigen::Vector3d s(sx, sy, sz);
  Eigen::Matrix3d ss;
  ss << sxx, sxy, sxz, sxy, syy, syz, sxz, syz, szz;
  if (count < 3) return false;
  const Eigen::Vector3d mean = s / static_cast<double>(count);
  const Eigen::Matrix3d cov = ss / static_cast<double>(count) - mean * mean.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  detail::Plane fit;
  fit.n = eig.eigenvectors().col(0).normalized();
  fit.d = -fit.n.dot(mean + origin);
  out = detail::oriented_like(fit, up);
  return true;
}

}  // namespace

TabletopSegmenter::TabletopSegmenter(const TabletopParams& params) : params_(params) {
  params_.validate();
}

TabletopResult TabletopSegmenter::segment(const OrganisedCloud& cloud) {
  TabletopResult result;
  segment(cloud, result);
  return result;
}

void TabletopSegmenter::segment(const OrganisedCloud& input, TabletopResult& result) {
  result.status = TabletopStatus::EmptyCloud;
  result.dropped_points = 0;
  result.voxel_size = 0.0;
  result.voxel_enlarged = false;
  result.plane.normal.set(0.0, 0.0, 0.0);
  result.plane.d = 0.0;
  result.plane.inliers = 0;
  take_sized(result.plane.hull, 0, kept_hulls_);
  take_sized(result.objects, 0, kept_objects_);
  const unsigned W = input.width, H = input.height;
  const std::size_t N = static_cast<std::size_t>(W) * H;
  if (!input.organised() || input.points.size() != N) return;
  if (N > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
    result.dropped_points = N;  // beyond the pixel indices
    return;
  }
  // Points beyond kMaxTabletopCoordinate (or with a non-finite x or y) are left out: the
  // plane search samples only points in range, the height pass counts the others and gives
  // them no height, and from there on the cloud without them is read (in_range_) if there
  // are any. An early return counts them on its own.
  const OrganisedCloud* cloud_ptr = &input;
  const Eigen::Vector3d up = detail::unit_up(params_);
  const Eigen::Vector3f upf = up.cast<float>();
  const float cos_max = static_cast<float>(std::cos(params_.max_normal_angle_deg * M_PI / 180.0));
  const float thr = static_cast<float>(params_.plane_threshold);

  // The sample grid: every step-th pixel of every step-th row, about 20 000 cells at most.
  const unsigned step =
      static_cast<unsigned>(std::clamp(std::sqrt(static_cast<double>(N) / 19200.0), 1.0, 4.0));
  const unsigned gw = (W + step - 1) / step, gh = (H + step - 1) / step;
  const std::size_t n_cells = static_cast<std::size_t>(gw) * gh;
  // The samples are copied out of the frame (to be read again from a compact array), with
  // no branch, so that many of these first reads of the frame are in flight at once.
  cell_point_.resize(n_cells);
  // The samples still searched are the first n_active of active_ (the vectors keep their
  // size from frame to frame, so that none is filled anew).
  for (auto* list : {&active_, &next_active_}) list->resize(std::max(list->size(), n_cells));
  for (auto* list : {&active_cell_, &next_active_cell_})
    list->resize(std::max(list->size(), n_cells));
  std::size_t n_in = 0;
  for (unsigned gv = 0; gv < gh; ++gv) {
    const std::uint32_t row = gv * step * W, cell0 = gv * gw;
    for (unsigned gu = 0; gu < gw; ++gu) {
      const std::uint32_t i = row + gu * step;
#if defined(__GNUC__)
      if (gv + 2 < gh) __builtin_prefetch(&input.points[i + 2 * step * W]);
#endif
      const CloudPoint& p = input.points[i];
      const bool in = detail::in_range(p);
      cell_point_[cell0 + gu] = {p.x, p.y, p.z};
      active_[n_in] = {p.x, p.y, p.z};
      active_cell_[n_in] = cell0 + gu;
      n_in += in;
    }
  }
  std::size_t n_active = n_in;
  if (n_active == 0 && std::none_of(input.points.begin(), input.points.end(),
                                    [](const CloudPoint& p) { return detail::in_range(p); })) {
    result.dropped_points = detail::count_out_of_range(input);
    return;
  }
  result.status = TabletopStatus::NoPlane;
  const OrganisedCloud& cloud = input;

  // The table: the highest accepted plane (see TabletopParams::max_plane_searches).
  FastRng rng(params_.seed);
  bool found = false;
  detail::Plane plane;
  std::size_t plane_inliers = 0;
  const float link2 = static_cast<float>(params_.plane_patch_link * params_.plane_patch_link);
  for (int search = 0; search < params_.max_plane_searches && n_active >= 3; ++search) {
    // RANSAC on the active samples, scored on about 4000 of them.
    const std::uint32_t n_drawn = static_cast<std::uint32_t>(n_active);
    const std::size_t stride = std::max<std::size_t>(1, n_active / 3000);
    const std::size_t n_scored = (n_active + stride - 1) / stride;
    double needed = std::numeric_limits<double>::infinity();
    std::size_t best_score = 0;
    detail::Plane best;
    for (int it = 0; it < params_.ransac_iterations; ++it) {
      const std::uint32_t i0 = rng.below(n_drawn), i1 = rng.below(n_drawn), i2 = rng.below(n_drawn);
      if (i0 == i1 || i1 == i2 || i0 == i2) continue;
      const Point3 &a = active_[i0], &b = active_[i1], &c = active_[i2];
      const Eigen::Vector3f p0(a[0], a[1], a[2]), p1(b[0], b[1], b[2]), p2(c[0], c[1], c[2]);
      Eigen::Vector3f n = (p1 - p0).cross(p2 - p0);
      const float norm = n.norm();
      if (!(norm > 1e-9f)) continue;
      n /= norm;
      if (n.dot(upf) < 0.0f) n = -n;
      if (n.dot(upf) < cos_max) continue;
      const float d = -n.dot(p0);
      std::size_t score = 0;
      for (std::size_t k = 0; k < n_active; k += stride) {
        const Point3& p = active_[k];
        score += std::abs(n.x() * p[0] + n.y() * p[1] + n.z() * p[2] + d) <= thr ? 1 : 0;
      }
      if (score > best_score) {
        best_score = score;
        best.n = n.cast<double>();
        best.d = d;
        // Adaptive stop (as PCL's RANSAC, probability 0.99): enough draws to have found an
        // all-inlier triple of a plane with this inlier ratio.
        const double w = static_cast<double>(score) / static_cast<double>(n_scored);
        const double p_fail = 1.0 - w * w * w;
        if (p_fail <= 0.0) break;
        needed = std::min(needed, std::log(0.01) / std::log(p_fail));
      }
      if (static_cast<double>(it + 1) >= needed) break;
    }
    if (best_score < 3) break;
    detail::Plane candidate = best;
    bool ok = true;
    for (int k = 0; k < 2 && ok; ++k)
      ok = refit(active_.data(), n_active, std::max<std::size_t>(1, n_active / 8000), candidate,
                 params_.plane_threshold, up, candidate);
    if (!ok) candidate = best;
    ok = ok && candidate.n.dot(up) >= static_cast<double>(cos_max);
    const Eigen::Vector3f cn = candidate.n.cast<float>();
    const float cd = static_cast<float>(candidate.d);
    auto height = [&](const Point3& p) {
      return cn.x() * p[0] + cn.y() * p[1] + cn.z() * p[2] + cd;
    };
    std::size_t count = 0;
    if (ok) {
      // The largest connected patch of inlier samples (4-neighbours on the sample grid).
      grid_label_.assign(n_cells, kNotCandidate);
      for (std::size_t k = 0; k < n_active; ++k)
        if (std::abs(height(active_[k])) <= thr) grid_label_[active_cell_[k]] = kUnlabelled;
      grid_queue_.resize(n_cells);
      std::size_t best_start = 0, best_size = 0;
      std::size_t used = 0;  // the queue keeps every patch, one after the other
      for (std::size_t cell = 0; cell < n_cells; ++cell) {
        if (grid_label_[cell] != kUnlabelled) continue;
        const std::size_t start = used;
        grid_queue_[used++] = static_cast<std::uint32_t>(cell);
        grid_label_[cell] = 0;
        for (std::size_t head = start; head < used; ++head) {
          const std::uint32_t c0 = grid_queue_[head];
          const unsigned gu = c0 % gw, gv = c0 / gw;
          const Point3& p = cell_point_[c0];
          const std::uint32_t nb[4] = {gu > 0 ? c0 - 1 : c0, gu + 1 < gw ? c0 + 1 : c0,
                                       gv > 0 ? c0 - gw : c0, gv + 1 < gh ? c0 + gw : c0};
          for (std::uint32_t c1 : nb) {
            if (grid_label_[c1] != kUnlabelled) continue;
            const Point3& q = cell_point_[c1];
            const float dx = q[0] - p[0], dy = q[1] - p[1], dz = q[2] - p[2];
            if (dx * dx + dy * dy + dz * dz > link2) continue;
            grid_label_[c1] = 0;
            grid_queue_[used++] = c1;
          }
        }
        if (used - start > best_size) {
          best_size = used - start;
          best_start = start;
        }
      }
      patch_.clear();
      for (std::size_t k = best_start; k < best_start + best_size; ++k)
        patch_.push_back(cell_point_[grid_queue_[k]]);
      // Full-resolution inliers, estimated from the sample grid (counted exactly below).
      std::size_t sampled = 0;
      for (std::int32_t label : grid_label_) sampled += label == 0 ? 1 : 0;
      count = sampled * step * step;
      ok = detail::accepted(count, detail::in_plane_width(patch_, candidate), params_);
    }
    std::size_t n_next = 0;
    auto keep = [&](std::size_t k) {
      next_active_[n_next] = active_[k];
      next_active_cell_[n_next++] = active_cell_[k];
    };
    if (ok) {
      found = true;
      plane = candidate;
      plane_inliers = count;
      const float above = static_cast<float>(params_.plane_separation);
      for (std::size_t k = 0; k < n_active; ++k)  // a table may stand on this plane
        if (height(active_[k]) > above) keep(k);
    } else if (found) {
      break;  // what stands on the table is not a table
    } else {
      for (std::size_t k = 0; k < n_active; ++k)  // not a table: search the others
        if (std::abs(height(active_[k])) > thr) keep(k);
    }
    active_.swap(next_active_);
    active_cell_.swap(next_active_cell_);
    n_active = n_next;
  }
  if (!found) {
    result.dropped_points = detail::count_out_of_range(input);
    return;
  }

  // Per-pixel height and class (kNotCandidate, kLow, or kUnlabelled: a candidate by its
  // height, listed by row in candidates_); the first and last inlier of each row and
  // column. Points out of range get no height and are counted.
  Eigen::Vector3d e1d, e2d;
  detail::plane_basis(plane.n, e1d, e2d);
  const Eigen::Vector3f n = plane.n.cast<float>(), e1 = e1d.cast<float>(), e2 = e2d.cast<float>();
  const float d = static_cast<float>(plane.d);
  const float hmin = static_cast<float>(params_.min_height);
  const float hmax = static_cast<float>(params_.max_height);
  const float hbase = static_cast<float>(params_.base_height);
  component_.resize(N);
  candidates_.resize(N + 1);
  row_start_.resize(static_cast<std::size_t>(H) + 1);
  plane_inliers = 0;
  row_first_.assign(H, -1);
  row_last_.assign(H, -1);
  col_first_.assign(W, -1);
  col_last_.assign(W, -1);
  row_flags_.assign((W + 7) / 8 * 8, 0);
  lows_.resize(N + 1);
  std::size_t n_low = 0;
  std::uint8_t* flags = row_flags_.data();
  std::size_t dropped = 0, n_listed = 0;
  // Each row's height pass (height_row), then its candidates listed.
  std::int32_t *col_first = col_first_.data(), *col_last = col_last_.data();
  const std::int32_t w = static_cast<std::int32_t>(W);
  detail::HeightPass pass{{n.x(), n.y(), n.z()}, d, hbase, hmin, hmax, thr, 0};
  for (unsigned v = 0; v < H; ++v) {
    pass.v = static_cast<std::int32_t>(v);
    row_start_[v] = static_cast<std::uint32_t>(n_listed);
    const std::size_t base = static_cast<std::size_t>(v) * W;
    const CloudPoint* row = &cloud.points[base];
    std::int32_t* label = &component_[base];
    const detail::RowCounts c = detail::height_row(row, w, pass, label, flags, col_first, col_last);
    dropped += static_cast<std::size_t>(c.out);
    plane_inliers += static_cast<std::size_t>(c.inliers);
    if (c.inliers > 0) row_first_[v] = c.first, row_last_[v] = c.last;
    // The candidates and the low pixels, eight flags at a time: most words have none.
    // The flags past W are 0, and both lists have room for one past the last.
    for (unsigned u0 = 0; u0 < W; u0 += 8) {
      std::uint64_t word = 0;
      std::memcpy(&word, flags + u0, sizeof word);
      if (word == 0) continue;
      for (unsigned u = u0; u < u0 + 8; ++u) {
        const std::uint32_t i = static_cast<std::uint32_t>(base + u);
        candidates_[n_listed] = i;
        lows_[n_low] = i;
        n_listed += flags[u] & 1u;
        n_low += flags[u] >> 1;
      }
    }
  }
  row_start_[H] = static_cast<std::uint32_t>(n_listed);
  result.dropped_points = dropped;
  if (dropped > 0) {
    detail::drop_out_of_range(input, in_range_);
    cloud_ptr = &in_range_;
  }
  const OrganisedCloud& kept = *cloud_ptr;

  hull_candidates_.clear();
  auto add = [&](std::size_t i) {
    const CloudPoint& p = kept.points[i];
    const Eigen::Vector3f q(p.x, p.y, p.z);
    hull_candidates_.push_back(Point2{e1.dot(q), e2.dot(q)});
  };
  for (unsigned v = 0; v < H; ++v)
    if (row_first_[v] >= 0) {
      add(static_cast<std::size_t>(v) * W + row_first_[v]);
      if (row_last_[v] != row_first_[v]) add(static_cast<std::size_t>(v) * W + row_last_[v]);
    }
  for (unsigned u = 0; u < W; ++u)
    if (col_first_[u] >= 0) {
      add(static_cast<std::size_t>(col_first_[u]) * W + u);
      if (col_last_[u] != col_first_[u]) add(static_cast<std::size_t>(col_last_[u]) * W + u);
    }
  if (hull_candidates_.size() < 3) return;
  convex_hull(hull_candidates_, hull_);
  if (hull_.size() < 3) return;
  take_sized(result.plane.hull, hull_.size(), kept_hulls_);
  for (std::size_t k = 0; k < hull_.size(); ++k) {
    const Point2& h = hull_[k];
    const Eigen::Vector3d q =
        static_cast<double>(h[0]) * e1d + static_cast<double>(h[1]) * e2d - plane.d * plane.n;
    result.plane.hull[k].set(q.x(), q.y(), q.z());
  }
  result.plane.normal.set(plane.n.x(), plane.n.y(), plane.n.z());
  result.plane.d = plane.d;
  result.plane.inliers = plane_inliers;
  result.status = TabletopStatus::NoObjects;
  build_slabs(hull_, slabs_);

  // Candidates: in the prism above the hull, or where the table at their foot is not seen.
  // Then connected components of the candidates on the grid, 8-neighbours joined when
  // within the tolerance, in one raster pass with union-find: each candidate is joined
  // to its left, upper-left, upper and upper-right neighbours.
  const float tol2 = static_cast<float>(params_.cluster_tolerance * params_.cluster_tolerance);
  parent_.clear();
  auto find = [&](std::int32_t x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  };
  auto near = [&](const CloudPoint& p, std::uint32_t j) {
    const CloudPoint& q = kept.points[j];
    const float dx = q.x - p.x, dy = q.y - p.y, dz = q.z - p.z;
    return dx * dx + dy * dy + dz * dz <= tol2;
  };
  for (unsigned v = 0; v < H; ++v) {
    const std::uint32_t base = v * W;
    for (std::uint32_t k = row_start_[v]; k < row_start_[v + 1]; ++k) {
      const std::uint32_t i = candidates_[k];
      const CloudPoint& p = kept.points[i];
      const Eigen::Vector3f q(p.x, p.y, p.z);
      if (!inside_hull(slabs_, hull_, e1.dot(q), e2.dot(q)) &&
          !detail::foot_unseen(kept, q, n.dot(q) + d, n, 2.0f * thr)) {
        component_[i] = kNotCandidate;
        continue;
      }
      const unsigned u = i - base;
      std::int32_t label = -1;
      // Inside an object the neighbours mostly carry the label taken already: those need
      // neither the distance nor the forest.
      auto join = [&](std::uint32_t j) {
        const std::int32_t other = component_[j];
        if (other < 0 || other == label || !near(p, j)) return;
        if (label < 0) {
          label = other;
          return;
        }
        const std::int32_t ra = find(label), rb = find(other);
        if (ra != rb) parent_[std::max(ra, rb)] = std::min(ra, rb);
      };
      if (u > 0) join(i - 1);
      if (v > 0) {
        if (u > 0) join(i - W - 1);
        join(i - W);
        if (u + 1 < W) join(i - W + 1);
      }
      if (label < 0) {
        label = static_cast<std::int32_t>(parent_.size());
        parent_.push_back(label);
      }
      component_[i] = label;
    }
  }
  if (parent_.empty()) return;

  // Component sizes, by root; components within the size limits become objects.
  const std::size_t n_labels = parent_.size();
  component_size_.assign(n_labels, 0);
  component_first_.resize(n_labels);
  for (std::size_t x = 0; x < n_labels; ++x)
    parent_[x] = parent_[x] == static_cast<std::int32_t>(x) ? parent_[x] : find(parent_[x]);
  for (std::size_t k = 0; k < n_listed; ++k) {  // in index order: the first is the lowest
    const std::uint32_t i = candidates_[k];
    if (component_[i] < 0) continue;
    const std::int32_t root = parent_[component_[i]];
    component_[i] = root;
    if (component_size_[root]++ == 0) component_first_[root] = i;
  }
  slot_.assign(n_labels, -1);
  std::size_t n_objects = 0;
  object_size_.clear();
  object_first_.clear();
  for (std::size_t x = 0; x < n_labels; ++x)
    if (component_size_[x] >= static_cast<std::uint32_t>(params_.min_cluster_points) &&
        component_size_[x] <= static_cast<std::uint32_t>(params_.max_cluster_points)) {
      slot_[x] = static_cast<std::int32_t>(n_objects++);
      object_size_.push_back(component_size_[x]);
      object_first_.push_back(component_first_[x]);
    }
  if (n_objects == 0) return;

  // The objects take in the low points next to them (8-neighbours within the tolerance),
  // growing from their pixels in index order; only pixels with a low neighbour can.
  queue_.resize(N);
  std::size_t tail = 0;
  // The seeds: the objects' pixels beside a low pixel, found from the few low pixels.
  for (std::size_t k = 0; k < n_low; ++k) {
    const std::uint32_t i = lows_[k];
    const unsigned u = i % W, v = i / W;
    const unsigned u0 = u > 0 ? u - 1 : 0, u1 = u + 1 < W ? u + 1 : u;
    const unsigned v0 = v > 0 ? v - 1 : 0, v1 = v + 1 < H ? v + 1 : v;
    for (unsigned vv = v0; vv <= v1; ++vv)
      for (unsigned uu = u0; uu <= u1; ++uu) {
        const std::uint32_t j = vv * W + uu;
        const std::int32_t c = component_[j];
        if (c >= 0 && slot_[c] >= 0) queue_[tail++] = j;
      }
  }
  std::sort(queue_.begin(), queue_.begin() + static_cast<std::ptrdiff_t>(tail));
  tail = static_cast<std::size_t>(
      std::unique(queue_.begin(), queue_.begin() + static_cast<std::ptrdiff_t>(tail)) -
      queue_.begin());
  const std::size_t grown = grow(kept, component_, queue_, 0, tail, kLow, tol2);
  // Each object's size and first pixel, with the low pixels it took in.
  for (std::size_t k = tail; k < grown; ++k) {
    const std::uint32_t i = queue_[k];
    const std::int32_t o = slot_[component_[i]];
    ++object_size_[o];
    object_first_[o] = std::min(object_first_[o], i);
  }
  // The result's order: decreasing pixel count, ties by first pixel.
  order_.resize(n_objects);
  for (std::size_t k = 0; k < n_objects; ++k) order_[k] = static_cast<std::int32_t>(k);
  std::sort(order_.begin(), order_.end(), [&](std::int32_t a, std::int32_t b) {
    if (object_size_[a] != object_size_[b]) return object_size_[a] > object_size_[b];
    return object_first_[a] < object_first_[b];
  });
  rank_.resize(n_objects);
  for (std::size_t k = 0; k < n_objects; ++k) rank_[order_[k]] = static_cast<std::int32_t>(k);
  take_sized(result.objects, n_objects, kept_objects_);
  for (std::size_t k = 0; k < n_objects; ++k) {
    std::vector<std::uint32_t>& pixels = result.objects[rank_[k]].pixels;
    const std::size_t m = object_size_[k];
    if (pixels.capacity() < m) pixels.reserve(m + m / 4);
    pixels.clear();
  }
  // Each object's pixels in index order: its candidates (listed in index order) merged with
  // the low pixels it took in (sorted), without a pass over the whole frame.
  std::sort(queue_.begin() + static_cast<std::ptrdiff_t>(tail),
            queue_.begin() + static_cast<std::ptrdiff_t>(grown));
  std::size_t next_low = tail;
  auto append = [&](std::uint32_t i) {
    const std::int32_t c = component_[i];
    if (c >= 0 && slot_[c] >= 0) result.objects[rank_[slot_[c]]].pixels.push_back(i);
  };
  for (std::size_t k = 0; k < n_listed; ++k) {
    const std::uint32_t i = candidates_[k];
    for (; next_low < grown && queue_[next_low] < i; ++next_low) append(queue_[next_low]);
    append(i);
  }
  for (; next_low < grown; ++next_low) append(queue_[next_low]);
  detail::DescribeScratch scratch{slice_lo_, slice_hi_, extremes_, rect_points_, rect_hull_};
  for (TabletopObject& o : result.objects) detail::describe_object(kept, plane, scratch, o);
  result.status = TabletopStatus::Ok;
}

}  // namespace vistask::perception
