#include <vistask/robots/rgbd_sensor.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <vistask/tasks/error.hpp>

// Noise model. Axial noise of a Kinect v1 grows quadratically with depth,
//   sigma_z(z) = 0.0012 + 0.0019 (z - 0.4)^2  [m],
// measured for incidence angles below about 60-70 deg (beyond it an angular term takes over):
// C. V. Nguyen, S. Izadi, D. Lovell, "Modeling Kinect Sensor Noise for Improved 3D
// Reconstruction and Tracking", 3DIMPVT 2012, eq. (6). Depth comes from disparity
// d = f b / z, quantised to 1/8 px with a 7.5 cm baseline, so the depth resolution falls
// off as z^2: K. Khoshelham, S. O. Elberink, "Accuracy and Resolution of Kinect Depth Data
// for Indoor Mapping Applications", Sensors 12(2), 2012. Depth goes missing where the
// projected pattern is not seen back: grazing surfaces and the borders of occluding edges.

namespace vistask::robots {
namespace {

struct V3 {
  double x, y, z;
};

inline V3 add(const V3& a, const V3& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
inline V3 scaled(const V3& a, double s) {
  return {a.x * s, a.y * s, a.z * s};
}
inline double dot(const V3& a, const V3& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}

// --- random numbers ------------------------------------------------------------------------

//! SplitMix64 (Steele, Lea, Flood, "Fast splittable pseudorandom number generators",
//! OOPSLA 2014): one 64-bit output per call, advances the state.
inline std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

//! Tables of the 128-layer ziggurat for the standard normal: G. Marsaglia, W. W. Tsang,
//! "The Ziggurat Method for Generating Random Variables", J. Stat. Softw. 5(8), 2000.
struct ZigguratTables {
  static constexpr double r = 3.442619855899;
  std::int64_t kn[128];
  double wn[128];
  double fn[128];

  ZigguratTables() {
    const double m1 = 2147483648.0;
    const double vn = 9.91256303526217e-3;
    double dn = r, tn = r;
    const double q = vn / std::exp(-0.5 * dn * dn);
    kn[0] = static_cast<std::int64_t>((dn / q) * m1);
    kn[1] = 0;
    wn[0] = q / m1;
    wn[127] = dn / m1;
    fn[0] = 1.0;
    fn[127] = std::exp(-0.5 * dn * dn);
    for (int i = 126; i >= 1; --i) {
      dn = std::sqrt(-2.0 * std::log(vn / dn + std::exp(-0.5 * dn * dn)));
      kn[i + 1] = static_cast<std::int64_t>((dn / tn) * m1);
      tn = dn;
      fn[i] = std::exp(-0.5 * dn * dn);
      wn[i] = dn / m1;
    }
  }
};

const ZigguratTables& ziggurat_tables() {
  static const ZigguratTables tables;
  return tables;
}

//! Standard normal draws from a seeded SplitMix64 stream by the ziggurat method. The layer
//! index and the 32-bit abscissa come from disjoint bits of one 64-bit draw (the fix of
//! Doornik 2005 for the correlation in the original).
class NormalStream {
 public:
  explicit NormalStream(std::uint64_t state) : state_(state), t_(ziggurat_tables()) {}

  double next() {
    for (;;) {
      const std::uint64_t bits = splitmix64(state_);
      const auto hz = static_cast<std::int32_t>(static_cast<std::uint32_t>(bits >> 32));
      const unsigned iz = static_cast<unsigned>(bits & 127u);
      const std::int64_t abs_hz = hz < 0 ? -static_cast<std::int64_t>(hz) : hz;
      if (abs_hz < t_.kn[iz]) return hz * t_.wn[iz];
      if (iz == 0) {
        double x, y;
        do {
          x = -std::log(uniform()) / ZigguratTables::r;
          y = -std::log(uniform());
        } while (y + y < x * x);
        return hz > 0 ? ZigguratTables::r + x : -ZigguratTables::r - x;
      }
      const double x = hz * t_.wn[iz];
      if (t_.fn[iz] + uniform() * (t_.fn[iz - 1] - t_.fn[iz]) < std::exp(-0.5 * x * x)) return x;
    }
  }

 private:
  //! Uniform in (0, 1).
  double uniform() { return (static_cast<double>(splitmix64(state_) >> 11) + 0.5) * 0x1.0p-53; }

  std::uint64_t state_;
  const ZigguratTables& t_;
};

//! The stream of frame n of a sensor seeded with seed.
std::uint64_t frame_stream_state(std::uint64_t seed, std::uint64_t frame) {
  std::uint64_t s = seed;
  std::uint64_t mixed = splitmix64(s) ^ (frame * 0xd1b54a32d192ed03ULL);
  return splitmix64(mixed);
}

// --- scene preparation -----------------------------------------------------------------------

//! A pixel rectangle [i0, i1) x [j0, j1).
struct PixelBox {
  int i0{0}, i1{0}, j0{0}, j1{0};
  bool empty() const { return i1 <= i0 || j1 <= j0; }
};

//! A solid in the form the ray caster uses: everything in the solid's frame o, the viewing
//! ray of pixel (x, y) being o_o + t (x c0 + y c1 + c2) with t the depth along z_k.
struct Prepared {
  Shape shape{Shape::Box};
  std::uint16_t id{0};
  vpRGBa colour;
  V3 o_o{0, 0, 0};                           //!< the sensor centre in o
  V3 c0{0, 0, 0}, c1{0, 0, 0}, c2{0, 0, 0};  //!< columns of oRk
  V3 half{0, 0, 0};                          //!< half sizes (radius for spheres and cylinders)
  V3 light_o{0, 0, 1};                       //!< unit direction to the light, in o
  PixelBox box;
};

//! The screen rectangle covering the solid: the projection of the 8 corners of its bounding
//! box in o (a convex solid lies in their convex hull). Full image when a corner is behind or
//! on the sensor plane, empty when all are.
PixelBox screen_box(const Prepared& p, const vpHomogeneousMatrix& kMo, const vpCameraParameters& K,
                    unsigned width, unsigned height) {
  double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300;
  int behind = 0;
  const double eps = 1e-6;
  for (int c = 0; c < 8; ++c) {
    const V3 q{(c & 1) ? p.half.x : -p.half.x, (c & 2) ? p.half.y : -p.half.y,
               (c & 4) ? p.half.z : -p.half.z};
    const double x = kMo[0][0] * q.x + kMo[0][1] * q.y + kMo[0][2] * q.z + kMo[0][3];
    const double y = kMo[1][0] * q.x + kMo[1][1] * q.y + kMo[1][2] * q.z + kMo[1][3];
    const double z = kMo[2][0] * q.x + kMo[2][1] * q.y + kMo[2][2] * q.z + kMo[2][3];
    if (z <= eps) {
      ++behind;
      continue;
    }
    const double u = K.get_u0() + K.get_px() * x / z;
    const double v = K.get_v0() + K.get_py() * y / z;
    umin = std::min(umin, u);
    umax = std::max(umax, u);
    vmin = std::min(vmin, v);
    vmax = std::max(vmax, v);
  }
  PixelBox b;
  if (behind == 8) return b;
  if (behind > 0) {
    b.i1 = static_cast<int>(height);
    b.j1 = static_cast<int>(width);
    return b;
  }
  // Pixel centres are integers; one pixel of margin against rounding.
  const double lim = 1e7;
  b.j0 = static_cast<int>(std::max(0.0, std::floor(std::max(-lim, umin)) - 1.0));
  b.i0 = static_cast<int>(std::max(0.0, std::floor(std::max(-lim, vmin)) - 1.0));
  b.j1 = static_cast<int>(std::min<double>(width, std::ceil(std::min(lim, umax)) + 2.0));
  b.i1 = static_cast<int>(std::min<double>(height, std::ceil(std::min(lim, vmax)) + 2.0));
  return b;
}

// --- ray-solid intersections, in the solid frame --------------------------------------------
// Each returns true with the depth t > 0 of the nearest entry and the outward unit normal n
// there (facing the sensor), for the ray o + t d.

inline bool hit_plane(const V3& o, const V3& d, const V3& h, double& t) {
  if (d.z == 0.0) return false;
  t = -o.z / d.z;
  if (!(t > 0.0)) return false;
  const double x = o.x + t * d.x, y = o.y + t * d.y;
  return std::abs(x) <= h.x && std::abs(y) <= h.y;
}

inline bool hit_box(const V3& o, const V3& d, const V3& h, double& t, V3& n) {
  const double ix = 1.0 / d.x, iy = 1.0 / d.y, iz = 1.0 / d.z;
  const double ax = (-h.x - o.x) * ix, bx = (h.x - o.x) * ix;
  const double ay = (-h.y - o.y) * iy, by = (h.y - o.y) * iy;
  const double az = (-h.z - o.z) * iz, bz = (h.z - o.z) * iz;
  const double nx = std::min(ax, bx), fx = std::max(ax, bx);
  const double ny = std::min(ay, by), fy = std::max(ay, by);
  const double nz = std::min(az, bz), fz = std::max(az, bz);
  const double tfar = std::min(fx, std::min(fy, fz));
  double tnear = nx;
  int axis = 0;
  if (ny > tnear) {
    tnear = ny;
    axis = 1;
  }
  if (nz > tnear) {
    tnear = nz;
    axis = 2;
  }
  if (!(tnear <= tfar) || !(tnear > 0.0)) return false;
  t = tnear;
  n = {0, 0, 0};
  if (axis == 0) n.x = d.x > 0 ? -1.0 : 1.0;
  if (axis == 1) n.y = d.y > 0 ? -1.0 : 1.0;
  if (axis == 2) n.z = d.z > 0 ? -1.0 : 1.0;
  return true;
}

//! Cylinder of radius h.x about z, from z = -h.z to h.z, with its caps.
inline bool hit_cylinder(const V3& o, const V3& d, const V3& h, double& t, V3& n) {
  const double r = h.x;
  double best = std::numeric_limits<double>::infinity();
  const double a = d.x * d.x + d.y * d.y;
  if (a > 0.0) {
    const double b = o.x * d.x + o.y * d.y;
    const double c = o.x * o.x + o.y * o.y - r * r;
    const double disc = b * b - a * c;
    if (disc >= 0.0) {
      const double ts = (-b - std::sqrt(disc)) / a;
      if (ts > 0.0 && std::abs(o.z + ts * d.z) <= h.z) {
        best = ts;
        n = {(o.x + ts * d.x) / r, (o.y + ts * d.y) / r, 0.0};
      }
    }
  }
  if (d.z != 0.0) {
    // Only the cap facing the sensor can be an entry point.
    const double zc = o.z > 0.0 ? h.z : -h.z;
    const double tc = (zc - o.z) / d.z;
    if (tc > 0.0 && tc < best) {
      const double x = o.x + tc * d.x, y = o.y + tc * d.y;
      if (x * x + y * y <= r * r) {
        best = tc;
        n = {0.0, 0.0, zc > 0.0 ? 1.0 : -1.0};
      }
    }
  }
  if (!(best < std::numeric_limits<double>::infinity())) return false;
  t = best;
  return true;
}

inline bool hit_sphere(const V3& o, const V3& d, const V3& h, double& t, V3& n) {
  const double r = h.x;
  const double a = dot(d, d), b = dot(o, d), c = dot(o, o) - r * r;
  const double disc = b * b - a * c;
  if (disc < 0.0) return false;
  t = (-b - std::sqrt(disc)) / a;
  if (!(t > 0.0)) return false;
  n = scaled(add(o, scaled(d, t)), 1.0 / r);
  return true;
}

vpRGBa shade(const vpRGBa& c, double lambert, double ambient) {
  const double s = ambient + (1.0 - ambient) * std::max(0.0, lambert);
  auto ch = [s](unsigned char v) {
    return static_cast<unsigned char>(std::min(255.0, v * s + 0.5));
  };
  return vpRGBa(ch(c.R), ch(c.G), ch(c.B), 255);
}

std::string num(double v) {
  return std::to_string(v);
}

}  // namespace

// --- parameters ----------------------------------------------------------------------------

void DepthNoiseParams::validate() const {
  auto nonneg = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (!nonneg(axial_a))
    throw Error("DepthNoiseParams: axial_a = " + num(axial_a) + " m is not >= 0");
  if (!nonneg(axial_b)) {
    throw Error("DepthNoiseParams: axial_b = " + num(axial_b) + " 1/m is not >= 0");
  }
  if (!std::isfinite(axial_z0)) {
    throw Error("DepthNoiseParams: axial_z0 = " + num(axial_z0) + " m is not finite");
  }
  if (!nonneg(disparity_step_px)) {
    throw Error("DepthNoiseParams: disparity_step_px = " + num(disparity_step_px) +
                " px is not >= 0");
  }
  if (disparity_step_px > 0.0 && !(std::isfinite(baseline_m) && baseline_m > 0.0)) {
    throw Error("DepthNoiseParams: baseline_m = " + num(baseline_m) + " m is not > 0");
  }
  if (!(grazing_angle_deg > 0.0 && grazing_angle_deg <= 90.0)) {
    throw Error("DepthNoiseParams: grazing_angle_deg = " + num(grazing_angle_deg) +
                " is not in (0, 90]");
  }
  if (discontinuity_px < 0 || discontinuity_px > 64) {
    throw Error("DepthNoiseParams: discontinuity_px = " + std::to_string(discontinuity_px) +
                " is not in [0, 64]");
  }
  if (!(std::isfinite(discontinuity_m) && discontinuity_m > 0.0)) {
    throw Error("DepthNoiseParams: discontinuity_m = " + num(discontinuity_m) + " m is not > 0");
  }
  if (!nonneg(min_range_m)) {
    throw Error("DepthNoiseParams: min_range_m = " + num(min_range_m) + " m is not >= 0");
  }
  if (!(max_range_m > min_range_m) || std::isnan(max_range_m)) {
    throw Error("DepthNoiseParams: max_range_m = " + num(max_range_m) +
                " m is not above min_range_m = " + num(min_range_m) + " m");
  }
}

void RgbdSensorParams::validate() const {
  if (width == 0 || width > 16384) {
    throw Error("RgbdSensorParams: width = " + std::to_string(width) + " px is not in [1, 16384]");
  }
  if (height == 0 || height > 16384) {
    throw Error("RgbdSensorParams: height = " + std::to_string(height) +
                " px is not in [1, 16384]");
  }
  const vpCameraParameters& K = intrinsics;
  if (!(std::isfinite(K.get_px()) && K.get_px() > 0.0 && std::isfinite(K.get_py()) &&
        K.get_py() > 0.0)) {
    throw Error("RgbdSensorParams: intrinsics px = " + num(K.get_px()) +
                ", py = " + num(K.get_py()) + " are not finite positive focal lengths");
  }
  if (!(std::isfinite(K.get_u0()) && std::isfinite(K.get_v0()))) {
    throw Error("RgbdSensorParams: intrinsics u0 = " + num(K.get_u0()) +
                ", v0 = " + num(K.get_v0()) + " are not finite");
  }
  if (K.get_projModel() != vpCameraParameters::perspectiveProjWithoutDistortion) {
    throw Error("RgbdSensorParams: intrinsics with distortion are not supported");
  }
  const double l2 = light_w[0] * light_w[0] + light_w[1] * light_w[1] + light_w[2] * light_w[2];
  if (!(std::isfinite(l2) && l2 > 0.0)) {
    throw Error("RgbdSensorParams: light_w = (" + num(light_w[0]) + ", " + num(light_w[1]) + ", " +
                num(light_w[2]) + ") is not a finite non-zero direction");
  }
  if (!(ambient >= 0.0 && ambient <= 1.0)) {
    throw Error("RgbdSensorParams: ambient = " + num(ambient) + " is not in [0, 1]");
  }
  noise.validate();
}

// --- sensor --------------------------------------------------------------------------------

struct RgbdSensor::Workspace {
  //! Normalised coordinates of the pixel centres: x per column, y per row.
  std::vector<double> x_col, y_row;
  //! 1 / |(x, y, 1)| per pixel.
  std::vector<float> inv_norm;
  //! Noise-free depth of the nearest hit (+inf: nothing), |cos| of its incidence angle.
  std::vector<float> z, cos_inc;
  //! Discontinuity filter: horizontal running min and max of z.
  std::vector<float> hmin, hmax;
  std::vector<Prepared> solids;

  explicit Workspace(const RgbdSensorParams& p) {
    const vpCameraParameters& K = p.intrinsics;
    x_col.resize(p.width);
    y_row.resize(p.height);
    for (unsigned j = 0; j < p.width; ++j) x_col[j] = (j - K.get_u0()) / K.get_px();
    for (unsigned i = 0; i < p.height; ++i) y_row[i] = (i - K.get_v0()) / K.get_py();
    const std::size_t n = static_cast<std::size_t>(p.width) * p.height;
    inv_norm.resize(n);
    for (unsigned i = 0; i < p.height; ++i) {
      for (unsigned j = 0; j < p.width; ++j) {
        const double x = x_col[j], y = y_row[i];
        inv_norm[i * p.width + j] = static_cast<float>(1.0 / std::sqrt(x * x + y * y + 1.0));
      }
    }
    z.resize(n);
    cos_inc.resize(n);
    hmin.resize(n);
    hmax.resize(n);
  }
};

RgbdSensor::RgbdSensor(const RgbdSensorParams& params) : params_(params) {
  params_.validate();
  ws_ = std::make_unique<Workspace>(params_);
}

RgbdSensor::~RgbdSensor() = default;
RgbdSensor::RgbdSensor(RgbdSensor&&) noexcept = default;
RgbdSensor& RgbdSensor::operator=(RgbdSensor&&) noexcept = default;

RgbdSensor::RgbdSensor(const RgbdSensor& other)
    : params_(other.params_),
      frame_index_(other.frame_index_),
      ws_(std::make_unique<Workspace>(other.params_)) {}

RgbdSensor& RgbdSensor::operator=(const RgbdSensor& other) {
  if (this != &other) {
    params_ = other.params_;
    frame_index_ = other.frame_index_;
    ws_ = std::make_unique<Workspace>(params_);
  }
  return *this;
}

RgbdFrame RgbdSensor::render(const RgbdScene& scene, const vpHomogeneousMatrix& wMk) {
  RgbdFrame frame;
  render(scene, wMk, frame);
  return frame;
}

void RgbdSensor::render(const RgbdScene& scene, const vpHomogeneousMatrix& wMk, RgbdFrame& frame) {
  scene.validate();
  Workspace& ws = *ws_;
  const unsigned W = params_.width, H = params_.height;
  const std::size_t n = static_cast<std::size_t>(W) * H;
  const DepthNoiseParams& np = params_.noise;

  if (frame.depth.getWidth() != W || frame.depth.getHeight() != H) frame.depth.resize(H, W);
  if (frame.colour.getWidth() != W || frame.colour.getHeight() != H) frame.colour.resize(H, W);
  if (frame.label.getWidth() != W || frame.label.getHeight() != H) frame.label.resize(H, W);
  frame.intrinsics = params_.intrinsics;
  frame.wMk = wMk;

  const float inf = std::numeric_limits<float>::infinity();
  std::fill(ws.z.begin(), ws.z.end(), inf);
  std::fill(ws.cos_inc.begin(), ws.cos_inc.end(), 0.0f);
  std::fill(frame.label.bitmap, frame.label.bitmap + n, std::uint16_t{0});
  std::fill(frame.colour.bitmap, frame.colour.bitmap + n, params_.background);

  // Prepare the solids: poses, light and screen rectangles.
  const vpHomogeneousMatrix kMw = wMk.inverse();
  const double l_norm =
      std::sqrt(params_.light_w[0] * params_.light_w[0] + params_.light_w[1] * params_.light_w[1] +
                params_.light_w[2] * params_.light_w[2]);
  const V3 light_w{params_.light_w[0] / l_norm, params_.light_w[1] / l_norm,
                   params_.light_w[2] / l_norm};
  ws.solids.clear();
  for (const SceneSolid& s : scene.solids) {
    Prepared p;
    p.shape = s.shape;
    p.id = s.id;
    p.colour = s.colour;
    const vpHomogeneousMatrix kMo = kMw * s.wMo;
    // oRk = kRo^T: its columns are the rows of kRo.
    p.c0 = {kMo[0][0], kMo[0][1], kMo[0][2]};
    p.c1 = {kMo[1][0], kMo[1][1], kMo[1][2]};
    p.c2 = {kMo[2][0], kMo[2][1], kMo[2][2]};
    // o_o = -oRk kto.
    const V3 t{kMo[0][3], kMo[1][3], kMo[2][3]};
    p.o_o = {-(p.c0.x * t.x + p.c1.x * t.y + p.c2.x * t.z),
             -(p.c0.y * t.x + p.c1.y * t.y + p.c2.y * t.z),
             -(p.c0.z * t.x + p.c1.z * t.y + p.c2.z * t.z)};
    // light_o = oRw light_w = (wRo)^T light_w.
    const vpHomogeneousMatrix& M = s.wMo;
    p.light_o = {M[0][0] * light_w.x + M[1][0] * light_w.y + M[2][0] * light_w.z,
                 M[0][1] * light_w.x + M[1][1] * light_w.y + M[2][1] * light_w.z,
                 M[0][2] * light_w.x + M[1][2] * light_w.y + M[2][2] * light_w.z};
    switch (s.shape) {
      case Shape::Plane:
        p.half = {0.5 * s.size[0], 0.5 * s.size[1], 0.0};
        break;
      case Shape::Box:
        p.half = {0.5 * s.size[0], 0.5 * s.size[1], 0.5 * s.size[2]};
        break;
      case Shape::Cylinder:
        p.half = {0.5 * s.size[0], 0.5 * s.size[0], 0.5 * s.size[2]};
        break;
      case Shape::Sphere:
        p.half = {0.5 * s.size[0], 0.5 * s.size[0], 0.5 * s.size[0]};
        break;
    }
    p.box = screen_box(p, kMo, params_.intrinsics, W, H);
    if (!p.box.empty()) ws.solids.push_back(p);
  }

  // Ray casting: each solid over its screen rectangle, the nearest hit wins.
  const double ambient = params_.ambient;
  for (const Prepared& p : ws.solids) {
    const bool plane = p.shape == Shape::Plane;
    // A plane is seen from the side of the sensor: one shade for all its pixels.
    const vpRGBa plane_colour =
        shade(p.colour, (p.o_o.z >= 0.0 ? 1.0 : -1.0) * p.light_o.z, ambient);
    for (int i = p.box.i0; i < p.box.i1; ++i) {
      const double y = ws.y_row[static_cast<std::size_t>(i)];
      const V3 base = add(scaled(p.c1, y), p.c2);
      const std::size_t row = static_cast<std::size_t>(i) * W;
      float* zrow = ws.z.data() + row;
      float* crow = ws.cos_inc.data() + row;
      const float* inrow = ws.inv_norm.data() + row;
      std::uint16_t* lrow = frame.label.bitmap + row;
      vpRGBa* rgb = frame.colour.bitmap + row;
      for (int j = p.box.j0; j < p.box.j1; ++j) {
        const double x = ws.x_col[static_cast<std::size_t>(j)];
        const V3 d{base.x + x * p.c0.x, base.y + x * p.c0.y, base.z + x * p.c0.z};
        double t = 0.0;
        if (plane) {
          if (!hit_plane(p.o_o, d, p.half, t) || !(t < zrow[j])) continue;
          zrow[j] = static_cast<float>(t);
          crow[j] = static_cast<float>(std::abs(d.z) * inrow[j]);
          lrow[j] = p.id;
          rgb[j] = plane_colour;
          continue;
        }
        V3 nrm{0, 0, 0};
        bool hit = false;
        switch (p.shape) {
          case Shape::Box:
            hit = hit_box(p.o_o, d, p.half, t, nrm);
            break;
          case Shape::Cylinder:
            hit = hit_cylinder(p.o_o, d, p.half, t, nrm);
            break;
          case Shape::Sphere:
            hit = hit_sphere(p.o_o, d, p.half, t, nrm);
            break;
          case Shape::Plane:
            break;
        }
        if (!hit || !(t < zrow[j])) continue;
        zrow[j] = static_cast<float>(t);
        crow[j] = static_cast<float>(std::abs(dot(nrm, d)) * inrow[j]);
        lrow[j] = p.id;
        rgb[j] = shade(p.colour, dot(nrm, p.light_o), ambient);
      }
    }
  }

  float* depth = frame.depth.bitmap;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  if (!np.enabled) {
    for (std::size_t k = 0; k < n; ++k) depth[k] = ws.z[k] < inf ? ws.z[k] : nan;
    ++frame_index_;
    return;
  }

  // Discontinuities: a pixel is dropped when its (2r+1)^2 window holds a noise-free depth
  // more than discontinuity_m away from its own (nothing seen counts as +inf).
  const int r = np.discontinuity_px;
  if (r > 0) {
    for (unsigned i = 0; i < H; ++i) {
      const float* zr = ws.z.data() + static_cast<std::size_t>(i) * W;
      float* mn = ws.hmin.data() + static_cast<std::size_t>(i) * W;
      float* mx = ws.hmax.data() + static_cast<std::size_t>(i) * W;
      for (int j = 0; j < static_cast<int>(W); ++j) {
        const int a = std::max(0, j - r), b = std::min(static_cast<int>(W) - 1, j + r);
        float lo = zr[a], hi = zr[a];
        for (int q = a + 1; q <= b; ++q) {
          lo = std::min(lo, zr[q]);
          hi = std::max(hi, zr[q]);
        }
        mn[j] = lo;
        mx[j] = hi;
      }
    }
  }

  NormalStream normal(frame_stream_state(params_.seed, frame_index_));
  const float cos_grazing = static_cast<float>(std::cos(np.grazing_angle_deg * M_PI / 180.0));
  const float jump = static_cast<float>(np.discontinuity_m);
  const double fb = params_.intrinsics.get_px() * np.baseline_m;
  const double step = np.disparity_step_px;
  for (unsigned i = 0; i < H; ++i) {
    const int i0 = std::max(0, static_cast<int>(i) - r);
    const int i1 = std::min(static_cast<int>(H) - 1, static_cast<int>(i) + r);
    for (unsigned j = 0; j < W; ++j) {
      const std::size_t k = static_cast<std::size_t>(i) * W + j;
      const float z = ws.z[k];
      depth[k] = nan;
      if (!(z < inf) || ws.cos_inc[k] < cos_grazing) continue;
      if (r > 0) {
        float lo = z, hi = z;
        for (int q = i0; q <= i1; ++q) {
          const std::size_t kq = static_cast<std::size_t>(q) * W + j;
          lo = std::min(lo, ws.hmin[kq]);
          hi = std::max(hi, ws.hmax[kq]);
        }
        if (hi - z > jump || z - lo > jump) continue;
      }
      const double dz = z - np.axial_z0;
      double zn = z + (np.axial_a + np.axial_b * dz * dz) * normal.next();
      if (step > 0.0) {
        if (!(zn > 0.0)) continue;
        const double dq = std::round(fb / zn / step) * step;
        if (!(dq > 0.0)) continue;
        zn = fb / dq;
      }
      if (zn < np.min_range_m || zn > np.max_range_m) continue;
      depth[k] = static_cast<float>(zn);
    }
  }
  ++frame_index_;
}

}  // namespace vistask::robots
