#include <vistask/robots/cameras/image_renderer.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpColVector.h>
#include <visp3/robot/vpImageSimulator.h>

#include <vistask/core/error.hpp>

namespace vistask::robots {
namespace {

// Sample positions inside a pixel for N x N supersampling, as offsets from its centre. A
// regular N x N grid sees an edge parallel to an image axis at N positions only, so the
// edge's grey value, and any sub-pixel edge or corner measured from it, moves in steps of
// 1/N px (a bias of up to 1/(2N) px that depends on the edge's phase); shifted ("N-rooks")
// grids fix the axes but bunch the samples along a diagonal. This pattern is a ranked
// Hammersley set: sample k of n = N^2 sits at abscissa (k + 1/2) / n and at ordinate
// (r_k + 1/2) / n, r_k being the rank of the base-2 radical inverse of k among those of
// 0..n-1. Every abscissa and ordinate is distinct, and projections on any direction stay
// evenly spread (low discrepancy), so edges of any orientation are drawn to about 1/n px.
class SamplePattern {
 public:
  explicit SamplePattern(int n_side) : n_(n_side) {
    const int n = n_side * n_side;
    std::array<std::pair<double, int>, 256> inverse{};
    for (int k = 0; k < n; ++k) {
      double r = 0.0, f = 0.5;
      for (unsigned b = static_cast<unsigned>(k); b != 0; b >>= 1, f *= 0.5) r += (b & 1u) * f;
      inverse[k] = {r, k};
    }
    std::sort(inverse.begin(), inverse.begin() + n);
    for (int rank = 0; rank < n; ++rank) {
      const int k = inverse[rank].second;
      du_[k] = (k + 0.5) / n - 0.5;
      dv_[k] = (rank + 0.5) / n - 0.5;
    }
  }
  double du(int si, int sj) const { return du_[si * n_ + sj]; }
  double dv(int si, int sj) const { return dv_[si * n_ + sj]; }

 private:
  int n_;
  std::array<double, 256> du_{}, dv_{};
};

struct Vec3 {
  double x, y, z;
};

double dot(const Vec3& a, const Vec3& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
Vec3 scaled(const Vec3& a, double s) {
  return {a.x * s, a.y * s, a.z * s};
}

//! M * p for a point p.
Vec3 apply(const vpHomogeneousMatrix& M, const Vec3& p) {
  return {M[0][0] * p.x + M[0][1] * p.y + M[0][2] * p.z + M[0][3],
          M[1][0] * p.x + M[1][1] * p.y + M[1][2] * p.z + M[1][3],
          M[2][0] * p.x + M[2][1] * p.y + M[2][2] * p.z + M[2][3]};
}
//! The rotation of M applied to a direction v.
Vec3 rotate(const vpHomogeneousMatrix& M, const Vec3& v) {
  return {M[0][0] * v.x + M[0][1] * v.y + M[0][2] * v.z,
          M[1][0] * v.x + M[1][1] * v.y + M[1][2] * v.z,
          M[2][0] * v.x + M[2][1] * v.y + M[2][2] * v.z};
}
Vec3 column(const vpHomogeneousMatrix& M, unsigned c) {
  return {M[0][c], M[1][c], M[2][c]};
}
Vec3 vec(const vpTranslationVector& t) {
  return {t[0], t[1], t[2]};
}

//! A pixel rectangle [i0, i1) x [j0, j1).
struct PixelBox {
  int i0{0}, i1{0}, j0{0}, j1{0};
  bool empty() const { return i1 <= i0 || j1 <= j0; }
};

//! Grows a box around projected points (u, v) by one pixel and clips it to the image.
class BoxBuilder {
 public:
  void add(double u, double v) {
    umin_ = std::min(umin_, u);
    umax_ = std::max(umax_, u);
    vmin_ = std::min(vmin_, v);
    vmax_ = std::max(vmax_, v);
  }
  PixelBox clipped(unsigned width, unsigned height) const {
    // A pixel's footprint reaches half a pixel around its centre; one more pixel of margin
    // covers the polygon-versus-curve gap of dots.
    const double lim = 1e6;
    PixelBox b;
    b.j0 = static_cast<int>(std::max(0.0, std::floor(std::max(-lim, umin_)) - 1.0));
    b.i0 = static_cast<int>(std::max(0.0, std::floor(std::max(-lim, vmin_)) - 1.0));
    b.j1 = static_cast<int>(std::min<double>(width, std::ceil(std::min(lim, umax_)) + 2.0));
    b.i1 = static_cast<int>(std::min<double>(height, std::ceil(std::min(lim, vmax_)) + 2.0));
    return b;
  }

 private:
  double umin_{1e300}, umax_{-1e300}, vmin_{1e300}, vmax_{-1e300};
};

bool intrinsics_usable(const Camera& camera) {
  const vpCameraParameters& c = camera.intrinsics;
  return c.get_px() > 0.0 && c.get_py() > 0.0 && std::isfinite(c.get_px()) &&
         std::isfinite(c.get_py()) && std::isfinite(c.get_u0()) && std::isfinite(c.get_v0());
}

template <typename T>
bool is_valid(const T& item) {
  try {
    item.validate();
    return true;
  } catch (...) {
    return false;
  }
}

//! Φ⁻¹(p): Acklam's rational approximation refined by one Halley step.
double inverse_normal_cdf(double p) {
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                             1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01, -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  const double p_low = 0.02425;
  double x;
  if (p < p_low || p > 1.0 - p_low) {
    const double q = std::sqrt(-2.0 * std::log(p < p_low ? p : 1.0 - p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
    if (p > 1.0 - p_low) x = -x;
  } else {
    const double q = p - 0.5;
    const double r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  }
  const double e = 0.5 * std::erfc(-x / std::sqrt(2.0)) - p;
  const double u = e * std::sqrt(2.0 * M_PI) * std::exp(0.5 * x * x);
  return x - u / (1.0 + 0.5 * x * u);
}

//! 2^16 equiprobable quantiles of N(0, 1), rescaled to unit variance: a 16-bit index from
//! the generator gives one draw, several times faster than std::normal_distribution.
std::vector<float> make_normal_table() {
  const std::size_t n = 1u << 16;
  std::vector<double> q(n);
  double sum2 = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    q[k] = inverse_normal_cdf((static_cast<double>(k) + 0.5) / static_cast<double>(n));
    sum2 += q[k] * q[k];
  }
  const double scale = 1.0 / std::sqrt(sum2 / static_cast<double>(n));
  std::vector<float> table(n);
  for (std::size_t k = 0; k < n; ++k) table[k] = static_cast<float>(q[k] * scale);
  return table;
}

}  // namespace

void RenderParams::validate() const {
  const std::string who = "RenderParams: ";
  if (!(noise_sigma >= 0.0) || !std::isfinite(noise_sigma)) {
    throw Error(who + "noise_sigma = " + std::to_string(noise_sigma) +
                " is not a non-negative number");
  }
  if (!(blur_sigma_px >= 0.0) || !(blur_sigma_px <= 50.0)) {
    throw Error(who + "blur_sigma_px = " + std::to_string(blur_sigma_px) +
                " is not a number in [0, 50]");
  }
  if (supersampling < 1 || supersampling > 16) {
    throw Error(who + "supersampling = " + std::to_string(supersampling) + " is outside [1, 16]");
  }
  if (!(z_min > 0.0) || !std::isfinite(z_min)) {
    throw Error(who + "z_min = " + std::to_string(z_min) + " is not a positive number");
  }
  if (tag_raster != TagRaster::Homography && tag_raster != TagRaster::ImageSimulator) {
    throw Error(who + "tag_raster = " + std::to_string(static_cast<int>(tag_raster)) +
                " is not a TagRaster");
  }
}

ImageRenderer::ImageRenderer(const RenderParams& params) : params_(params) {
  params_.validate();
  rng_ = Rng(params_.seed);
  if (params_.noise_sigma > 0.0) normal_table_ = make_normal_table();
}

RenderResult ImageRenderer::render(const Camera& camera, const vpHomogeneousMatrix& wMe,
                                   const std::vector<DotMarker>& dots,
                                   const std::vector<TagMarker>& tags,
                                   const std::optional<BackgroundPlane>& background,
                                   vpImage<unsigned char>& I) {
  RenderResult result;
  try {
    compose(camera, wMe, dots, tags, background, result);
    I.resize(height_, width_);
    unsigned char* out = I.bitmap;
    const std::size_t n = frame_.size();
    for (std::size_t k = 0; k < n; ++k) {
      // Clamped first, so that truncation of v + 0.5 rounds to nearest (branch-free).
      const float v = std::min(255.0f, std::max(0.0f, frame_[k]));
      out[k] = static_cast<unsigned char>(static_cast<int>(v + 0.5f));
    }
  } catch (...) {
    // Only allocation failures or a ViSP exception from a degenerate pose end up here;
    // the contract is a frame, never an exception.
    I.resize(camera.height, camera.width, params_.background_grey);
  }
  return result;
}

RenderResult ImageRenderer::render(const Camera& camera, const vpHomogeneousMatrix& wMe,
                                   const std::vector<DotMarker>& dots,
                                   const std::vector<TagMarker>& tags,
                                   const std::optional<BackgroundPlane>& background,
                                   vpImage<vpRGBa>& I) {
  const RenderResult result = render(camera, wMe, dots, tags, background, grey_);
  try {
    I.resize(grey_.getHeight(), grey_.getWidth());
    const std::size_t n = grey_.getSize();
    for (std::size_t k = 0; k < n; ++k) {
      const unsigned char g = grey_.bitmap[k];
      I.bitmap[k] = vpRGBa(g, g, g, 255);
    }
  } catch (...) {
  }
  return result;
}

void ImageRenderer::compose(const Camera& camera, const vpHomogeneousMatrix& wMe,
                            const std::vector<DotMarker>& dots, const std::vector<TagMarker>& tags,
                            const std::optional<BackgroundPlane>& background,
                            RenderResult& result) {
  width_ = camera.width;
  height_ = camera.height;
  frame_.assign(static_cast<std::size_t>(width_) * height_,
                static_cast<float>(params_.background_grey));
  if (frame_.empty() || !intrinsics_usable(camera)) {
    add_noise();
    return;
  }
  const vpHomogeneousMatrix cMw = camera.wMc(wMe).inverse();
  if (background && is_valid(*background)) {
    result.background_drawn = draw_background(camera, cMw, *background);
  }

  // Painter's order: the farthest centre first.
  struct Item {
    double depth;
    bool is_dot;
    std::size_t index;
    vpHomogeneousMatrix cMx;
  };
  std::vector<Item> items;
  items.reserve(dots.size() + tags.size());
  const vpHomogeneousMatrix cMe = cMw * wMe;
  for (std::size_t k = 0; k < dots.size(); ++k) {
    if (!is_valid(dots[k])) continue;
    const vpHomogeneousMatrix& cMx = dots[k].attachment == Attachment::World ? cMw : cMe;
    items.push_back({apply(cMx, vec(dots[k].center)).z, true, k, cMx});
  }
  for (std::size_t k = 0; k < tags.size(); ++k) {
    if (!is_valid(tags[k])) continue;
    const vpHomogeneousMatrix cMt =
        (tags[k].attachment == Attachment::World ? cMw : cMe) * tags[k].pose;
    items.push_back({cMt[2][3], false, k, cMt});
  }
  std::stable_sort(items.begin(), items.end(),
                   [](const Item& a, const Item& b) { return a.depth > b.depth; });
  for (const Item& item : items) {
    if (item.is_dot) {
      if (draw_dot(camera, item.cMx, dots[item.index])) ++result.dots_drawn;
    } else {
      if (draw_tag(camera, item.cMx, tags[item.index])) ++result.tags_drawn;
    }
  }
  if (params_.blur_sigma_px > 0.0) blur();
  add_noise();
}

bool ImageRenderer::draw_background(const Camera& camera, const vpHomogeneousMatrix& cMw,
                                    const BackgroundPlane& plane) {
  const vpHomogeneousMatrix cMp = cMw * plane.wMp;
  const Vec3 ex = column(cMp, 0), ey = column(cMp, 1), n = column(cMp, 2), o = column(cMp, 3);
  const double d = dot(n, o);            // plane: n . X = d
  if (std::abs(d) < 1e-9) return false;  // seen edge-on from its own plane
  const double ex_o = dot(ex, o), ey_o = dot(ey, o);
  const double hw = 0.5 * plane.width, hh = 0.5 * plane.height;
  const vpCameraParameters& cam = camera.intrinsics;
  const double px = cam.get_px(), py = cam.get_py(), u0 = cam.get_u0(), v0 = cam.get_v0();

  PixelBox box{0, static_cast<int>(height_), 0, static_cast<int>(width_)};
  bool all_in_front = true;
  BoxBuilder bb;
  for (const double a : {-hw, hw}) {
    for (const double b : {-hh, hh}) {
      const Vec3 p = apply(cMp, {a, b, 0.0});
      if (!(p.z > params_.z_min)) {
        all_in_front = false;
      } else {
        bb.add(u0 + px * p.x / p.z, v0 + py * p.y / p.z);
      }
    }
  }
  if (all_in_front) box = bb.clipped(width_, height_);  // a plane's image is convex
  if (box.empty()) return false;

  const int nx = static_cast<int>(std::ceil(plane.width / plane.cell_m)) + 1;
  const int ny = static_cast<int>(std::ceil(plane.height / plane.cell_m)) + 1;
  const bool noise = plane.texture == BackgroundTexture::Noise;
  if (noise) {
    Rng rng(plane.seed);
    const float lo = plane.dark_grey, hi = plane.light_grey;
    noise_texture_.resize(static_cast<std::size_t>(nx) * ny);
    for (float& g : noise_texture_) g = rng.uniform(lo, hi);
  }
  const float dark = plane.dark_grey, light = plane.light_grey;
  const double inv_cell = 1.0 / plane.cell_m;

  // Per row: plane coordinates of every pixel's hit in a branch-free (vectorisable) pass,
  // then the texture where the hit is on the rectangle and in front of the camera.
  const int span = box.j1 - box.j0;
  plane_a_.resize(static_cast<std::size_t>(span));
  plane_b_.resize(static_cast<std::size_t>(span));
  plane_t_.resize(static_cast<std::size_t>(span));
  float* A = plane_a_.data();
  float* B = plane_b_.data();
  float* T = plane_t_.data();
  bool drawn = false;
  for (int i = box.i0; i < box.i1; ++i) {
    const double y = (i - v0) / py;
    // Along the row the ray is (x0 + k dx, y, 1): every dot product is affine in k.
    const double x0 = (box.j0 - u0) / px, dx = 1.0 / px;
    const float den0 = static_cast<float>(n.x * x0 + n.y * y + n.z),
                dden = static_cast<float>(n.x * dx);
    const float ea0 = static_cast<float>(ex.x * x0 + ex.y * y + ex.z),
                dea = static_cast<float>(ex.x * dx);
    const float eb0 = static_cast<float>(ey.x * x0 + ey.y * y + ey.z),
                deb = static_cast<float>(ey.x * dx);
    const float df = static_cast<float>(d), ao = static_cast<float>(hw - ex_o),
                bo = static_cast<float>(hh - ey_o);
    for (int k = 0; k < span; ++k) {
      const float kf = static_cast<float>(k);
      const float t = df / (den0 + kf * dden);  // depth of the hit: the ray has z = 1
      T[k] = t;
      A[k] = t * (ea0 + kf * dea) + ao;
      B[k] = t * (eb0 + kf * deb) + bo;
    }
    float* row = frame_.data() + static_cast<std::size_t>(i) * width_ + box.j0;
    const float zmin = static_cast<float>(params_.z_min);
    const float W = static_cast<float>(plane.width), H = static_cast<float>(plane.height);
    const float inv_c = static_cast<float>(inv_cell);
    for (int k = 0; k < span; ++k) {
      const float a = A[k], b = B[k];
      if (!(T[k] > zmin && a >= 0.0f && a < W && b >= 0.0f && b < H)) continue;
      const float ca = a * inv_c, cb = b * inv_c;
      if (!noise) {
        const int parity = (static_cast<int>(ca) + static_cast<int>(cb)) & 1;
        row[k] = parity ? light : dark;
      } else {
        const int ia = std::min(static_cast<int>(ca), nx - 2);
        const int ib = std::min(static_cast<int>(cb), ny - 2);
        const float fa = ca - ia, fb = cb - ib;
        const float* g = noise_texture_.data() + static_cast<std::size_t>(ib) * nx + ia;
        row[k] = (1.0f - fb) * ((1.0f - fa) * g[0] + fa * g[1]) +
                 fb * ((1.0f - fa) * g[nx] + fa * g[nx + 1]);
      }
      drawn = true;
    }
  }
  return drawn;
}

bool ImageRenderer::draw_dot(const Camera& camera, const vpHomogeneousMatrix& cMx,
                             const DotMarker& dot_marker) {
  const Vec3 c = apply(cMx, vec(dot_marker.center));
  Vec3 n = rotate(cMx, vec(dot_marker.normal));
  n = scaled(n, 1.0 / std::sqrt(dot(n, n)));
  const double r = dot_marker.radius_m;
  const vpCameraParameters& cam = camera.intrinsics;
  const double px = cam.get_px(), py = cam.get_py(), u0 = cam.get_u0(), v0 = cam.get_v0();

  // The rim, sampled finely enough that the polygon's box plus one pixel holds the ellipse.
  const Vec3 seed = std::abs(n.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  Vec3 e1 = cross(seed, n);
  e1 = scaled(e1, 1.0 / std::sqrt(dot(e1, e1)));
  const Vec3 e2 = cross(n, e1);
  BoxBuilder bb;
  const int rim = 64;
  for (int k = 0; k < rim; ++k) {
    const double th = 2.0 * M_PI * k / rim;
    const double ct = r * std::cos(th), st = r * std::sin(th);
    const Vec3 p{c.x + ct * e1.x + st * e2.x, c.y + ct * e1.y + st * e2.y,
                 c.z + ct * e1.z + st * e2.z};
    if (!(p.z > params_.z_min)) return false;
    bb.add(u0 + px * p.x / p.z, v0 + py * p.y / p.z);
  }
  const PixelBox box = bb.clipped(width_, height_);
  if (box.empty()) return false;

  // Each sample: intersect the ray (x, y, 1) with the disc's plane, test the radius.
  const int N = params_.supersampling;
  const SamplePattern pattern(N);
  const double nc = dot(n, c), r2 = r * r;
  const float grey = dot_marker.grey;
  const float inv_samples = 1.0f / static_cast<float>(N * N);
  bool drawn = false;
  for (int i = box.i0; i < box.i1; ++i) {
    float* row = frame_.data() + static_cast<std::size_t>(i) * width_;
    for (int j = box.j0; j < box.j1; ++j) {
      int inside = 0;
      for (int si = 0; si < N; ++si) {
        for (int sj = 0; sj < N; ++sj) {
          const double y = (i + pattern.dv(si, sj) - v0) / py;
          const double x = (j + pattern.du(si, sj) - u0) / px;
          const double den = n.x * x + n.y * y + n.z;
          if (den == 0.0) continue;
          const double t = nc / den;
          if (!(t > 0.0)) continue;
          const double dx = t * x - c.x, dy = t * y - c.y, dz = t - c.z;
          inside += (dx * dx + dy * dy + dz * dz <= r2);
        }
      }
      if (inside == 0) continue;
      const float cover = inside * inv_samples;
      row[j] = (1.0f - cover) * row[j] + cover * grey;
      drawn = true;
    }
  }
  return drawn;
}

const vpImage<unsigned char>& ImageRenderer::texture(TagFamily family, int id) {
  const auto key = std::make_pair(static_cast<int>(family), id);
  auto it = textures_.find(key);
  if (it != textures_.end()) return it->second;
  // vpImageSimulator maps the rectangle's corners to texel *indices* 0 and W-1 and reads
  // texel floor(u (W-1)) at a fraction u across: a W-texel texture spans W-1 texels of the
  // rectangle. One extra white row and column make the bitmap's W cells fill it exactly,
  // cell k covering [k, k+1) cells from the top-left corner.
  const vpImage<unsigned char> bitmap = tag_bitmap(family, id);
  const unsigned w = bitmap.getWidth() + 1;
  vpImage<unsigned char> tex(w, w, 255);
  for (unsigned r = 0; r + 1 < w; ++r) {
    for (unsigned col = 0; col + 1 < w; ++col) tex[r][col] = bitmap[r][col];
  }
  return textures_.emplace(key, std::move(tex)).first->second;
}

bool ImageRenderer::draw_tag(const Camera& camera, const vpHomogeneousMatrix& cMt,
                             const TagMarker& tag) {
  const TagLayout layout = tag_layout(tag.family);
  const double half = 0.5 * tag.size_m * layout.total_cells / layout.black_cells;
  const vpCameraParameters& cam = camera.intrinsics;
  const double px = cam.get_px(), py = cam.get_py(), u0 = cam.get_u0(), v0 = cam.get_v0();

  // Texture corners: top-left, top-right, bottom-right, bottom-left of the bitmap.
  const std::array<Vec3, 4> corners{Vec3{-half, -half, 0}, Vec3{half, -half, 0},
                                    Vec3{half, half, 0}, Vec3{-half, half, 0}};
  vpColVector X[4];
  BoxBuilder bb;
  for (int k = 0; k < 4; ++k) {
    const Vec3 p = apply(cMt, corners[k]);
    if (!(p.z > params_.z_min)) return false;
    bb.add(u0 + px * p.x / p.z, v0 + py * p.y / p.z);
    X[k].resize(3);
    X[k][0] = corners[k].x;
    X[k][1] = corners[k].y;
    X[k][2] = corners[k].z;
  }
  const PixelBox box = bb.clipped(width_, height_);
  if (box.empty()) return false;
  if (params_.tag_raster == TagRaster::Homography) {
    return draw_tag_homography(camera, cMt, tag, half, box.i0, box.i1, box.j0, box.j1);
  }

  // Supersampled region: sample (I, J) of pixel (i, j) = (I / N, J / N) sits at
  // i + (I mod N + 0.5) / N - 0.5, so the region's camera has focal lengths N px, N py and
  // principal point N (u0 - j0 + 0.5) - 0.5, N (v0 - i0 + 0.5) - 0.5.
  const int N = params_.supersampling;
  const unsigned rows = static_cast<unsigned>((box.i1 - box.i0) * N);
  const unsigned cols = static_cast<unsigned>((box.j1 - box.j0) * N);
  const vpCameraParameters cam_n(N * px, N * py, N * (u0 - box.j0 + 0.5) - 0.5,
                                 N * (v0 - box.i0 + 0.5) - 0.5);
  tag_samples_.resize(rows, cols);
  if (tag_depth_.getRows() != rows || tag_depth_.getCols() != cols) {
    tag_depth_.resize(rows, cols, false);
  }
  std::fill(tag_depth_.data, tag_depth_.data + tag_depth_.size(), -1.0);

  vpImageSimulator sim(vpImageSimulator::GRAY_SCALED);
  sim.setInterpolationType(vpImageSimulator::SIMPLE);  // nearest texel: sharp cell edges
  sim.init(texture(tag.family, tag.id), X);
  sim.setCameraPosition(cMt);
  sim.getImage(tag_samples_, cam_n, tag_depth_);

  const float inv_samples = 1.0f / static_cast<float>(N * N);
  bool drawn = false;
  for (int i = box.i0; i < box.i1; ++i) {
    float* row = frame_.data() + static_cast<std::size_t>(i) * width_;
    for (int j = box.j0; j < box.j1; ++j) {
      int covered = 0;
      int sum = 0;
      for (int si = 0; si < N; ++si) {
        const unsigned I = static_cast<unsigned>((i - box.i0) * N + si);
        const double* depth = tag_depth_[I];
        const unsigned char* value = tag_samples_[I];
        for (int sj = 0; sj < N; ++sj) {
          const unsigned J = static_cast<unsigned>((j - box.j0) * N + sj);
          if (depth[J] >= 0.0) {
            ++covered;
            sum += value[J];
          }
        }
      }
      if (covered == 0) continue;
      const float cover = covered * inv_samples;
      row[j] = (1.0f - cover) * row[j] + sum * inv_samples;
      drawn = true;
    }
  }
  return drawn;
}

bool ImageRenderer::draw_tag_homography(const Camera& camera, const vpHomogeneousMatrix& cMt,
                                        const TagMarker& tag, double half, int i0, int i1, int j0,
                                        int j1) {
  // Front face only: the tag's +z axis points away from the camera.
  if (!(dot(column(cMt, 2), column(cMt, 3)) > 0.0)) return false;
  const vpCameraParameters& cam = camera.intrinsics;
  const double px = cam.get_px(), py = cam.get_py(), u0 = cam.get_u0(), v0 = cam.get_v0();

  // A point (a, b) of the tag plane images at s (x, y, 1) = [r1 r2 t] (a, b, 1), with (x, y)
  // the normalised coordinates of pixel (u, v): (a, b, 1) / s = [r1 r2 t]^-1 K^-1 (u, v, 1).
  // The third component is 1 / s: the hit is in front of the camera where it is positive.
  vpMatrix M(3, 3);
  for (unsigned r = 0; r < 3; ++r) {
    M[r][0] = cMt[r][0];
    M[r][1] = cMt[r][1];
    M[r][2] = cMt[r][3];
  }
  vpMatrix Kinv(3, 3, 0.0);
  Kinv[0][0] = 1.0 / px;
  Kinv[0][2] = -u0 / px;
  Kinv[1][1] = 1.0 / py;
  Kinv[1][2] = -v0 / py;
  Kinv[2][2] = 1.0;
  const vpMatrix H = M.inverseByLU() * Kinv;

  // Texel convention of texture(): a fraction f across the tag reads cell floor(f W) of the
  // W-cell bitmap, the top-left corner (-half, -half) being cell (0, 0). Fold the tag-plane
  // to cell-coordinate map c = (a + half) W / (2 half) into H.
  const vpImage<unsigned char>& tex = texture(tag.family, tag.id);
  const int W = static_cast<int>(tex.getWidth()) - 1;
  const double scale = W / (2.0 * half);
  double G[3][3];
  for (unsigned c = 0; c < 3; ++c) {
    G[0][c] = scale * (H[0][c] + half * H[2][c]);
    G[1][c] = scale * (H[1][c] + half * H[2][c]);
    G[2][c] = H[2][c];
  }

  const int N = params_.supersampling;
  const SamplePattern pattern(N);
  const double Wd = W;
  const float inv_samples = 1.0f / static_cast<float>(N * N);
  // The texel cell of each pixel corner (u, v) = (j - 1/2, i - 1/2), coded as one int:
  // (cx + 1) + (W + 2) (cy + 1) with cx, cy clamped to [-1, W] (outside the tag on that
  // side), or kBehind where the corner's ray misses the tag plane's front.
  const bool adaptive = params_.adaptive_supersampling;
  const int stride = W + 2;
  constexpr int kBehind = -1;
  const std::size_t ncorners = static_cast<std::size_t>(j1 - j0 + 1);
  auto cell_row = [&](double v, std::vector<int>& out) {
    out.resize(ncorners);
    const double g0 = G[0][1] * v + G[0][2], g1 = G[1][1] * v + G[1][2], g2 = G[2][1] * v + G[2][2];
    for (std::size_t k = 0; k < ncorners; ++k) {
      const double u = j0 + static_cast<double>(k) - 0.5;
      const double w = G[2][0] * u + g2;
      if (!(w > 0.0)) {
        out[k] = kBehind;
        continue;
      }
      const double ca = (G[0][0] * u + g0) / w, cb = (G[1][0] * u + g1) / w;
      const int cx = ca < 0.0 ? -1 : (ca >= Wd ? W : static_cast<int>(ca));
      const int cy = cb < 0.0 ? -1 : (cb >= Wd ? W : static_cast<int>(cb));
      out[k] = (cx + 1) + stride * (cy + 1);
    }
  };
  // 0: no sample of the pixel is on the tag; 1: every sample reads texel `value`; 2: sample.
  auto classify = [&](int a, int b, int c, int d, int& value) {
    if (a == kBehind || b == kBehind || c == kBehind || d == kBehind) return 2;
    const int xa = a % stride - 1, xb = b % stride - 1, xc = c % stride - 1, xd = d % stride - 1;
    const int ya = a / stride - 1, yb = b / stride - 1, yc = c / stride - 1, yd = d / stride - 1;
    const int x0 = std::min({xa, xb, xc, xd}), x1 = std::max({xa, xb, xc, xd});
    const int y0 = std::min({ya, yb, yc, yd}), y1 = std::max({ya, yb, yc, yd});
    if (x1 < 0 || x0 >= W || y1 < 0 || y0 >= W) return 0;
    if (x0 < 0 || x1 >= W || y0 < 0 || y1 >= W) return 2;
    value = tex[y0][x0];
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        if (tex[y][x] != value) return 2;
    return 1;
  };
  if (adaptive) cell_row(i0 - 0.5, corner_cells_[0]);
  bool drawn = false;
  for (int i = i0; i < i1; ++i) {
    float* row = frame_.data() + static_cast<std::size_t>(i) * width_;
    const std::vector<int>& top = corner_cells_[(i - i0) % 2];
    std::vector<int>& bottom = corner_cells_[(i - i0 + 1) % 2];
    if (adaptive) cell_row(i + 0.5, bottom);
    for (int j = j0; j < j1; ++j) {
      if (adaptive) {
        const std::size_t k = static_cast<std::size_t>(j - j0);
        int value = 0;
        const int kind = classify(top[k], top[k + 1], bottom[k], bottom[k + 1], value);
        if (kind == 0) continue;
        if (kind == 1) {
          // The sampled path's expression with covered = N^2 and sum = N^2 value: the
          // same float.
          const float cover = (N * N) * inv_samples;
          row[j] = (1.0f - cover) * row[j] + (N * N * value) * inv_samples;
          drawn = true;
          continue;
        }
      }
      int covered = 0;
      int sum = 0;
      for (int si = 0; si < N; ++si) {
        for (int sj = 0; sj < N; ++sj) {
          const double v = i + pattern.dv(si, sj), u = j + pattern.du(si, sj);
          const double g0 = G[0][1] * v + G[0][2], g1 = G[1][1] * v + G[1][2],
                       g2 = G[2][1] * v + G[2][2];
          const double w = G[2][0] * u + g2;
          if (!(w > 0.0)) continue;
          const double inv = 1.0 / w;
          const double ca = (G[0][0] * u + g0) * inv, cb = (G[1][0] * u + g1) * inv;
          if (!(ca >= 0.0 && ca < Wd && cb >= 0.0 && cb < Wd)) continue;
          ++covered;
          sum += tex[static_cast<int>(cb)][static_cast<int>(ca)];
        }
      }
      if (covered == 0) continue;
      const float cover = covered * inv_samples;
      row[j] = (1.0f - cover) * row[j] + sum * inv_samples;
      drawn = true;
    }
  }
  return drawn;
}

void ImageRenderer::blur() {
  const double sigma = params_.blur_sigma_px;
  const int r = static_cast<int>(std::ceil(3.0 * sigma));
  std::vector<float> k(2 * r + 1);
  double sum = 0.0;
  for (int t = -r; t <= r; ++t) sum += std::exp(-0.5 * t * t / (sigma * sigma));
  for (int t = -r; t <= r; ++t) {
    k[t + r] = static_cast<float>(std::exp(-0.5 * t * t / (sigma * sigma)) / sum);
  }
  const int W = static_cast<int>(width_), H = static_cast<int>(height_);
  scratch_.resize(frame_.size());
  // Borders replicate the edge pixel.
  for (int i = 0; i < H; ++i) {
    const float* in = frame_.data() + static_cast<std::size_t>(i) * W;
    float* out = scratch_.data() + static_cast<std::size_t>(i) * W;
    for (int j = 0; j < W; ++j) {
      float acc = 0.0f;
      if (j >= r && j + r < W) {
        const float* p = in + j - r;
        for (int t = 0; t <= 2 * r; ++t) acc += k[t] * p[t];
      } else {
        for (int t = -r; t <= r; ++t) acc += k[t + r] * in[std::clamp(j + t, 0, W - 1)];
      }
      out[j] = acc;
    }
  }
  for (int i = 0; i < H; ++i) {
    float* out = frame_.data() + static_cast<std::size_t>(i) * W;
    std::fill(out, out + W, 0.0f);
    for (int t = -r; t <= r; ++t) {
      const float* in = scratch_.data() + static_cast<std::size_t>(std::clamp(i + t, 0, H - 1)) * W;
      const float w = k[t + r];
      for (int j = 0; j < W; ++j) out[j] += w * in[j];
    }
  }
}

void ImageRenderer::add_noise() {
  if (params_.noise_sigma == 0.0) return;
  const float s = static_cast<float>(params_.noise_sigma);
  const float* table = normal_table_.data();
  const std::size_t n = frame_.size();
  std::size_t k = 0;
  for (; k + 1 < n; k += 2) {
    const std::uint32_t bits = rng_();
    frame_[k] += s * table[bits & 0xFFFFu];
    frame_[k + 1] += s * table[bits >> 16];
  }
  if (k < n) frame_[k] += s * table[rng_() & 0xFFFFu];
}

}  // namespace vistask::robots
