#include <vistask/robots/scenes/tabletop_scene.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <visp3/core/vpMath.h>
#include <visp3/core/vpTranslationVector.h>

#include <vistask/core/error.hpp>
#include <vistask/core/look_at.hpp>
#include <vistask/core/random.hpp>

namespace vistask::robots {
namespace {

//! Gap kept between object footprints, and between a footprint and the table edge [m].
constexpr double kMargin = 0.02;
//! The sensor aims at a point this close to the table centre [m].
constexpr double kAimRadius = 0.05;
//! Placement attempts per object before the scene settles for fewer objects.
constexpr int kAttempts = 400;

//! An object's footprint on the table: a disc (radius r) or a rectangle (half sizes hx, hy)
//! rotated by yaw, centred on (x, y) in the table frame.
struct Footprint {
  bool disc{true};
  double x{0}, y{0}, r{0}, hx{0}, hy{0}, yaw{0};

  //! Half extents of the axis-aligned box around it.
  std::array<double, 2> extent() const {
    if (disc) return {{r, r}};
    const double c = std::abs(std::cos(yaw)), s = std::abs(std::sin(yaw));
    return {{c * hx + s * hy, s * hx + c * hy}};
  }
};

//! Distance from (px, py) to the rectangle footprint f (0 inside).
double distance_to_rect(const Footprint& f, double px, double py) {
  const double c = std::cos(f.yaw), s = std::sin(f.yaw);
  const double dx = px - f.x, dy = py - f.y;
  const double lx = c * dx + s * dy, ly = -s * dx + c * dy;
  const double ex = std::max(0.0, std::abs(lx) - f.hx), ey = std::max(0.0, std::abs(ly) - f.hy);
  return std::hypot(ex, ey);
}

//! Half width of the rectangle footprint f projected on the unit axis (ax, ay).
double projected_radius(const Footprint& f, double ax, double ay) {
  const double c = std::cos(f.yaw), s = std::sin(f.yaw);
  return f.hx * std::abs(c * ax + s * ay) + f.hy * std::abs(-s * ax + c * ay);
}

//! True when a and b are at least gap apart (conservative for two rectangles: separation
//! along one of their edge normals).
bool apart(const Footprint& a, const Footprint& b, double gap) {
  if (a.disc && b.disc) return std::hypot(a.x - b.x, a.y - b.y) >= a.r + b.r + gap;
  if (a.disc) return distance_to_rect(b, a.x, a.y) >= a.r + gap;
  if (b.disc) return distance_to_rect(a, b.x, b.y) >= b.r + gap;
  const double yaws[2] = {a.yaw, b.yaw};
  for (double yaw : yaws) {
    for (int k = 0; k < 2; ++k) {
      const double ax = k == 0 ? std::cos(yaw) : -std::sin(yaw);
      const double ay = k == 0 ? std::sin(yaw) : std::cos(yaw);
      const double centre = std::abs((b.x - a.x) * ax + (b.y - a.y) * ay);
      if (centre - projected_radius(a, ax, ay) - projected_radius(b, ax, ay) >= gap) return true;
    }
  }
  return false;
}

//! A saturated colour of hue h in [0, 1).
vpRGBa hue_colour(double h) {
  const double s = 0.75, v = 0.9;
  const double hh = 6.0 * (h - std::floor(h));
  const int sector = static_cast<int>(hh) % 6;
  const double f = hh - std::floor(hh);
  const double p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  double r = 0, g = 0, b = 0;
  switch (sector) {
    case 0:
      r = v, g = t, b = p;
      break;
    case 1:
      r = q, g = v, b = p;
      break;
    case 2:
      r = p, g = v, b = t;
      break;
    case 3:
      r = p, g = q, b = v;
      break;
    case 4:
      r = t, g = p, b = v;
      break;
    default:
      r = v, g = p, b = q;
      break;
  }
  auto c = [](double x) { return static_cast<unsigned char>(std::lround(255.0 * x)); };
  return vpRGBa(c(r), c(g), c(b), 255);
}

//! Distance from the point e_w to the solid (0 inside) [m]: boxes and capped cylinders
//! centred on their frame's origin, axis z_o.
double distance_to_solid(const SceneSolid& s, const vpTranslationVector& e_w) {
  const vpTranslationVector e = s.wMo.inverse() * e_w;
  switch (s.shape) {
    case Shape::Box: {
      double d2 = 0.0;
      for (int i = 0; i < 3; ++i) {
        const double out = std::max(0.0, std::abs(e[i]) - 0.5 * s.size[i]);
        d2 += out * out;
      }
      return std::sqrt(d2);
    }
    case Shape::Cylinder:
      return std::hypot(std::max(0.0, std::hypot(e[0], e[1]) - 0.5 * s.size[0]),
                        std::max(0.0, std::abs(e[2]) - 0.5 * s.size[2]));
    case Shape::Sphere:
      return std::max(0.0, e.frobeniusNorm() - 0.5 * s.size[0]);
    default:
      return std::numeric_limits<double>::infinity();
  }
}

}  // namespace

void TabletopSceneParams::validate() const {
  if (min_objects < 0 || max_objects < min_objects || max_objects > 1000) {
    throw Error("TabletopSceneParams: object count range [" + std::to_string(min_objects) + ", " +
                std::to_string(max_objects) + "] is not a range within [0, 1000]");
  }
  if (!(std::isfinite(min_object_size) && min_object_size > 0.0)) {
    throw Error("TabletopSceneParams: min_object_size = " + format_value(min_object_size) +
                " m is not > 0");
  }
  if (!(std::isfinite(max_object_size) && max_object_size >= min_object_size)) {
    throw Error("TabletopSceneParams: max_object_size = " + format_value(max_object_size) +
                " m is not >= min_object_size = " + format_value(min_object_size) + " m");
  }
  if (!(std::isfinite(table_length) && table_length > 0.0)) {
    throw Error("TabletopSceneParams: table_length = " + format_value(table_length) +
                " m is not > 0");
  }
  if (!(std::isfinite(table_width) && table_width > 0.0)) {
    throw Error("TabletopSceneParams: table_width = " + format_value(table_width) +
                " m is not > 0");
  }
  if (!(std::isfinite(table_height) && table_height > 0.0)) {
    throw Error("TabletopSceneParams: table_height = " + format_value(table_height) +
                " m is not > 0");
  }
  // A box of the largest size, in any yaw, must fit inside the table's margins.
  const double diag = std::sqrt(2.0) * max_object_size;
  if (min_objects > 0 && diag + 2 * kMargin > std::min(table_length, table_width)) {
    throw Error("TabletopSceneParams: max_object_size = " + format_value(max_object_size) +
                " m does not fit on a table of " + format_value(table_length) + " x " +
                format_value(table_width) + " m");
  }
  if (!(std::isfinite(min_distance) && min_distance > kAimRadius)) {
    throw Error("TabletopSceneParams: min_distance = " + format_value(min_distance) +
                " m is not > " + format_value(kAimRadius) + " m");
  }
  if (!(std::isfinite(max_distance) && max_distance >= min_distance)) {
    throw Error("TabletopSceneParams: max_distance = " + format_value(max_distance) +
                " m is not >= min_distance = " + format_value(min_distance) + " m");
  }
  if (!(std::isfinite(min_object_range) && min_object_range >= 0.0)) {
    throw Error("TabletopSceneParams: min_object_range = " + format_value(min_object_range) +
                " m is not finite and >= 0");
  }
  if (!(min_tilt_deg > 0.0 && min_tilt_deg < 90.0)) {
    throw Error("TabletopSceneParams: min_tilt_deg = " + format_value(min_tilt_deg) +
                " is not in (0, 90)");
  }
  if (!(max_tilt_deg >= min_tilt_deg && max_tilt_deg < 90.0)) {
    throw Error("TabletopSceneParams: max_tilt_deg = " + format_value(max_tilt_deg) +
                " is not in [min_tilt_deg, 90)");
  }
}

TabletopScene random_tabletop(std::uint64_t seed, const TabletopSceneParams& params) {
  params.validate();
  Rng64 rng(seed);
  auto uniform = [&rng](double a, double b) { return rng.uniform(a, b); };
  const double size_hi = std::nextafter(params.max_object_size, 1e300);
  auto draw_size = [&]() {
    return std::min(params.max_object_size, uniform(params.min_object_size, size_hi));
  };

  TabletopScene out;
  out.floor_id = 1;
  out.table_id = 2;
  SceneSolid floor;
  floor.id = out.floor_id;
  floor.shape = Shape::Plane;
  floor.size = {{12.0, 12.0, 0.0}};
  floor.colour = vpRGBa(120, 110, 100, 255);
  out.scene.solids.push_back(floor);

  SceneSolid table;
  table.id = out.table_id;
  table.shape = Shape::Plane;
  table.wMo = vpHomogeneousMatrix(0, 0, params.table_height, 0, 0, 0);
  table.size = {{params.table_length, params.table_width, 0.0}};
  table.colour = vpRGBa(181, 140, 95, 255);
  out.scene.solids.push_back(table);

  const int count = rng.uniform_int(params.min_objects, params.max_objects);
  const double hue0 = uniform(0.0, 1.0);
  std::vector<Footprint> placed;
  for (int k = 0; k < count; ++k) {
    for (int attempt = 0; attempt < kAttempts; ++attempt) {
      SceneSolid s;
      const Shape shapes[3] = {Shape::Box, Shape::Cylinder, Shape::Sphere};
      s.shape = shapes[rng.uniform_int(0, 2)];
      Footprint f;
      double height = 0.0;
      switch (s.shape) {
        case Shape::Box:
          s.size = {{draw_size(), draw_size(), draw_size()}};
          f.disc = false;
          f.hx = 0.5 * s.size[0];
          f.hy = 0.5 * s.size[1];
          height = s.size[2];
          break;
        case Shape::Cylinder:
          s.size = {{draw_size(), 0.0, draw_size()}};
          s.size[1] = s.size[0];
          f.r = 0.5 * s.size[0];
          height = s.size[2];
          break;
        default:
          s.size = {{draw_size(), 0.0, 0.0}};
          s.size[1] = s.size[2] = s.size[0];
          f.r = 0.5 * s.size[0];
          height = s.size[0];
          break;
      }
      f.yaw = uniform(-M_PI, M_PI);
      const std::array<double, 2> e = f.extent();
      const double xr = 0.5 * params.table_length - kMargin - e[0];
      const double yr = 0.5 * params.table_width - kMargin - e[1];
      if (xr < 0.0 || yr < 0.0) continue;
      f.x = uniform(-xr, xr);
      f.y = uniform(-yr, yr);
      const bool free = std::all_of(placed.begin(), placed.end(),
                                    [&f](const Footprint& g) { return apart(f, g, kMargin); });
      if (!free) continue;
      placed.push_back(f);
      s.id = static_cast<std::uint16_t>(3 + out.object_ids.size());
      // Spheres and cylinders are symmetric about z, boxes turn by the footprint's yaw.
      s.wMo = vpHomogeneousMatrix(f.x, f.y, params.table_height + 0.5 * height, 0, 0, f.yaw);
      // Golden-ratio hue steps keep the colours apart.
      s.colour = hue_colour(hue0 + 0.6180339887498949 * static_cast<double>(out.object_ids.size()));
      out.object_ids.push_back(s.id);
      out.scene.solids.push_back(s);
      break;
    }
  }
  if (static_cast<int>(out.object_ids.size()) < params.min_objects) {
    throw Error("random_tabletop: seed " + std::to_string(seed) + ": could not place " +
                std::to_string(params.min_objects) + " objects of up to " +
                format_value(params.max_object_size) + " m on the table");
  }

  // Sensor: aimed at a point T near the table centre C, the optical axis tilt degrees below
  // the horizontal, its centre at distance D from C: eye = T + s b with b the unit vector
  // back along the axis and |T - C + s b| = D.
  const vpTranslationVector C(0, 0, params.table_height);
  for (int attempt = 0;; ++attempt) {
    if (attempt == kAttempts) {
      throw Error("random_tabletop: seed " + std::to_string(seed) + ": no sensor pose of " +
                  std::to_string(kAttempts) + " keeps the objects min_object_range = " +
                  format_value(params.min_object_range) + " m away");
    }
    const double distance =
        uniform(params.min_distance, std::nextafter(params.max_distance, 1e300));
    const double D = std::min(distance, params.max_distance);
    const double tilt = vpMath::rad(
        std::min(params.max_tilt_deg,
                 uniform(params.min_tilt_deg, std::nextafter(params.max_tilt_deg, 90.0))));
    const double azimuth = uniform(-M_PI, M_PI);
    const double aim_r = kAimRadius * std::sqrt(uniform(0.0, 1.0)), aim_a = uniform(-M_PI, M_PI);
    const vpTranslationVector o(aim_r * std::cos(aim_a), aim_r * std::sin(aim_a), 0.0);
    const vpTranslationVector b(-std::cos(tilt) * std::cos(azimuth),
                                -std::cos(tilt) * std::sin(azimuth), std::sin(tilt));
    const double ob = o[0] * b[0] + o[1] * b[1] + o[2] * b[2];
    const double s = -ob + std::sqrt(ob * ob - o.sumSquare() + D * D);
    const vpTranslationVector target = C + o;
    const vpTranslationVector eye = target + b * s;
    const bool clear =
        std::all_of(out.scene.solids.begin(), out.scene.solids.end(), [&](const SceneSolid& solid) {
          return solid.shape == Shape::Plane ||
                 distance_to_solid(solid, eye) >= params.min_object_range;
        });
    if (!clear) continue;
    out.wMk = look_at(eye, target, vpTranslationVector(0, 0, 1));
    break;
  }
  return out;
}

}  // namespace vistask::robots
