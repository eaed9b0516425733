#include <vistask/robots/rgbd/rgbd_sensor.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <visp3/core/vpMath.h>

#include <vistask/core/error.hpp>
#include <vistask/robots/rgbd/rgbd_frame.hpp>
#include <vistask/robots/scenes/tabletop_scene.hpp>

#include "../support/count_allocations.hpp"

using namespace vistask::robots;

namespace {

//! A colour as one comparable number (vpRGBa's operator== is not const in ViSP 3.5).
std::uint32_t rgba(const vpRGBa& c) {
  return static_cast<std::uint32_t>(c.R) << 24 | static_cast<std::uint32_t>(c.G) << 16 |
         static_cast<std::uint32_t>(c.B) << 8 | c.A;
}

RgbdSensorParams exact_params() {
  RgbdSensorParams p;
  p.noise.enabled = false;
  return p;
}

SceneSolid solid(std::uint16_t id, Shape shape, const vpHomogeneousMatrix& wMo,
                 std::array<double, 3> size, vpRGBa colour = vpRGBa(200, 150, 100, 255)) {
  SceneSolid s;
  s.id = id;
  s.shape = shape;
  s.wMo = wMo;
  s.size = size;
  s.colour = colour;
  return s;
}

//! A large plane facing the sensor (at the identity pose) at depth z.
SceneSolid wall(std::uint16_t id, double z) {
  return solid(id, Shape::Plane, vpHomogeneousMatrix(0, 0, z, 0, 0, 0), {{20.0, 20.0, 0.0}});
}

//! The ray of pixel (u, v) in k, with z = 1.
vpColVector ray(const vpCameraParameters& K, double u, double v) {
  vpColVector d(3);
  d[0] = (u - K.get_u0()) / K.get_px();
  d[1] = (v - K.get_v0()) / K.get_py();
  d[2] = 1.0;
  return d;
}

vpColVector to_frame(const vpHomogeneousMatrix& aMb, const vpTranslationVector& p_b) {
  vpColVector p(3);
  for (unsigned r = 0; r < 3; ++r) {
    p[r] = aMb[r][0] * p_b[0] + aMb[r][1] * p_b[1] + aMb[r][2] * p_b[2] + aMb[r][3];
  }
  return p;
}

template <typename F>
void expect_throw_naming(F&& f, const std::string& what) {
  try {
    f();
    ADD_FAILURE() << "no vistask::Error thrown, expected one naming " << what;
  } catch (const vistask::Error& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

struct Stats {
  double mean{0}, sd{0};
  std::size_t n{0};
};

Stats depth_stats(const RgbdFrame& f) {
  double s = 0, s2 = 0;
  std::size_t n = 0;
  for (unsigned k = 0; k < f.depth.getSize(); ++k) {
    const double z = f.depth.bitmap[k];
    if (!std::isfinite(z)) continue;
    s += z;
    s2 += z * z;
    ++n;
  }
  Stats st;
  st.n = n;
  st.mean = s / n;
  st.sd = std::sqrt(std::max(0.0, s2 / n - st.mean * st.mean));
  return st;
}

double normal_cdf(double x) {
  return 0.5 * std::erfc(-x / std::sqrt(2.0));
}

//! Mean and standard deviation of fb / (step round(fb / (z + sigma N) / step)): the Gaussian
//! depth noise seen through disparity quantisation, integrated level by level.
Stats quantised_stats(double z, double sigma, double fb, double step) {
  const double d = fb / z;
  const long k0 = std::lround(d / step);
  double m = 0, m2 = 0;
  for (long k = k0 - 200; k <= k0 + 200; ++k) {
    if (k <= 0) continue;
    const double z_lo = fb / ((k + 0.5) * step), z_hi = fb / ((k - 0.5) * step);
    const double p = normal_cdf((z_hi - z) / sigma) - normal_cdf((z_lo - z) / sigma);
    const double zk = fb / (k * step);
    m += p * zk;
    m2 += p * zk * zk;
  }
  Stats st;
  st.mean = m;
  st.sd = std::sqrt(m2 - m * m);
  return st;
}

}  // namespace

TEST(RgbdSensor, FrontoParallelPlaneHasExactDepthAndPixelsRoundTrip) {
  RgbdScene scene;
  scene.solids.push_back(wall(5, 1.5));
  RgbdSensor sensor(exact_params());
  const RgbdFrame f = sensor.render(scene, vpHomogeneousMatrix());
  ASSERT_EQ(f.width(), 640u);
  ASSERT_EQ(f.height(), 480u);
  for (unsigned v = 0; v < f.height(); ++v) {
    for (unsigned u = 0; u < f.width(); ++u) {
      ASSERT_FLOAT_EQ(f.depth[v][u], 1.5f);
      ASSERT_EQ(f.label[v][u], 5);
    }
  }
  for (int v = 0; v < 480; v += 37) {
    for (int u = 0; u < 640; u += 41) {
      const auto p = point_at(f, u, v);
      ASSERT_TRUE(p.has_value());
      EXPECT_NEAR((*p)[2], 1.5, 1e-6);
      const auto px = pixel_of(f, *p);
      ASSERT_TRUE(px.has_value());
      EXPECT_NEAR((*px)[0], u, 1e-9);
      EXPECT_NEAR((*px)[1], v, 1e-9);
    }
  }
  EXPECT_FALSE(point_at(f, -1, 0).has_value());
  EXPECT_FALSE(point_at(f, 640, 0).has_value());
  EXPECT_FALSE(point_at(f, 0, 480).has_value());
  EXPECT_FALSE(pixel_of(f, vpTranslationVector(0.0, 0.0, -1.0)).has_value());
}

TEST(RgbdSensor, TiltedPlanePointsLieOnThePlaneFromBothSides) {
  for (double sign : {1.0, -1.0}) {
    // A plane through (0.1, -0.05, 2) in k, turned 40 deg about y and 25 deg about x; its
    // back is seen when sign < 0 (the plane's z axis then points at the sensor).
    vpHomogeneousMatrix kMo(0.1, -0.05, 2.0, vpMath::rad(25), vpMath::rad(40), 0.3);
    if (sign < 0) kMo = kMo * vpHomogeneousMatrix(0, 0, 0, M_PI, 0, 0);
    RgbdScene scene;
    scene.solids.push_back(solid(9, Shape::Plane, kMo, {{30.0, 30.0, 0.0}}));
    const vpHomogeneousMatrix wMk(0.3, 0.2, -0.4, 0.1, 0.2, -0.3);
    scene.solids[0].wMo = wMk * kMo;
    RgbdSensor sensor(exact_params());
    const RgbdFrame f = sensor.render(scene, wMk);
    const vpHomogeneousMatrix oMk = kMo.inverse();
    int checked = 0;
    for (int v = 0; v < 480; v += 7) {
      for (int u = 0; u < 640; u += 7) {
        const auto p = point_at(f, u, v);
        ASSERT_TRUE(p.has_value()) << u << " " << v;
        EXPECT_EQ(f.label[v][u], 9);
        EXPECT_NEAR(to_frame(oMk, *p)[2], 0.0, 2e-6 * (*p)[2]);
        ++checked;
      }
    }
    EXPECT_GT(checked, 5000);
  }
}

TEST(RgbdSensor, FinitePlaneCoversOnlyItsRectangle) {
  // A 0.4 x 0.2 m rectangle at 1 m in front of a wall at 3 m.
  RgbdScene scene;
  scene.solids.push_back(wall(1, 3.0));
  scene.solids.push_back(
      solid(2, Shape::Plane, vpHomogeneousMatrix(0.05, 0.02, 1.0, 0, 0, 0), {{0.4, 0.2, 0.0}}));
  RgbdSensor sensor(exact_params());
  const RgbdFrame f = sensor.render(scene, vpHomogeneousMatrix());
  for (unsigned v = 0; v < f.height(); ++v) {
    for (unsigned u = 0; u < f.width(); ++u) {
      const vpColVector d = ray(f.intrinsics, u, v);
      const double x = d[0] - 0.05, y = d[1] - 0.02;  // on the rectangle's plane z = 1
      const double margin = 1e-9;
      if (std::abs(x) < 0.2 - margin && std::abs(y) < 0.1 - margin) {
        ASSERT_EQ(f.label[v][u], 2);
        ASSERT_FLOAT_EQ(f.depth[v][u], 1.0f);
      } else if (std::abs(x) > 0.2 + margin || std::abs(y) > 0.1 + margin) {
        ASSERT_EQ(f.label[v][u], 1);
        ASSERT_FLOAT_EQ(f.depth[v][u], 3.0f);
      }
    }
  }
}

TEST(RgbdSensor, SphereDepthMatchesTheRayIntersection) {
  const double radius = 0.15;
  RgbdSensor sensor(exact_params());
  const vpCameraParameters& K = sensor.params().intrinsics;
  // Centre on the ray of pixel (350, 200), 2 m from the sensor centre.
  vpColVector c = ray(K, 350, 200);
  c *= 2.0 / c.frobeniusNorm();
  RgbdScene scene;
  scene.solids.push_back(solid(4, Shape::Sphere, vpHomogeneousMatrix(c[0], c[1], c[2], 0, 0, 0),
                               {{2 * radius, 0, 0}}));
  const RgbdFrame f = sensor.render(scene, vpHomogeneousMatrix());
  // Through the centre, the hit is distance - radius along the ray.
  const auto p = point_at(f, 350, 200);
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(p->frobeniusNorm(), 2.0 - radius, 1e-6);
  EXPECT_NEAR(f.depth[200][350], (2.0 - radius) * c[2] / 2.0, 1e-6);
  // Everywhere: labelled exactly where the ray passes within the radius of the centre, at
  // the nearer root of |t d - c| = r.
  int inside = 0;
  for (unsigned v = 0; v < f.height(); ++v) {
    for (unsigned u = 0; u < f.width(); ++u) {
      const vpColVector d = ray(K, u, v);
      const double dd = d.sumSquare(), dc = vpColVector::dotProd(d, c);
      const double miss2 = c.sumSquare() - dc * dc / dd;  // squared distance ray-centre
      if (miss2 < radius * radius - 1e-6) {
        ++inside;
        ASSERT_EQ(f.label[v][u], 4);
        const double t = (dc - std::sqrt(dd * (radius * radius - miss2))) / dd;
        ASSERT_NEAR(f.depth[v][u], t, 1e-6);
      } else if (miss2 > radius * radius + 1e-6) {
        ASSERT_EQ(f.label[v][u], 0);
        ASSERT_TRUE(std::isnan(f.depth[v][u]));
      }
    }
  }
  // Silhouette area: about pi (f r / z)^2 pixels.
  const double expected = M_PI * std::pow(K.get_px() * radius / 2.0, 2);
  EXPECT_NEAR(inside, expected, 0.05 * expected);
}

TEST(RgbdSensor, BoxFaceHasItsLabelAndDepth) {
  // A 0.3 x 0.2 x 0.1 box, its front face at 1.15 m, turned 20 deg about the optical axis,
  // in front of a wall at 2 m.
  RgbdScene scene;
  scene.solids.push_back(wall(1, 2.0));
  scene.solids.push_back(solid(7, Shape::Box, vpHomogeneousMatrix(0, 0, 1.2, 0, 0, vpMath::rad(20)),
                               {{0.3, 0.2, 0.1}}));
  RgbdSensor sensor(exact_params());
  const RgbdFrame f = sensor.render(scene, vpHomogeneousMatrix());
  EXPECT_EQ(f.label[240][320], 7);
  EXPECT_NEAR(f.depth[240][320], 1.15, 1e-6);
  EXPECT_EQ(f.label[10][10], 1);
  EXPECT_NEAR(f.depth[10][10], 2.0, 1e-6);
  // Front face pixels: the ray at z = 1.15 inside the turned rectangle.
  const double c = std::cos(vpMath::rad(20)), s = std::sin(vpMath::rad(20));
  int face = 0;
  for (unsigned v = 0; v < f.height(); ++v) {
    for (unsigned u = 0; u < f.width(); ++u) {
      const vpColVector d = ray(f.intrinsics, u, v);
      const double x = 1.15 * d[0], y = 1.15 * d[1];
      const double lx = c * x + s * y, ly = -s * x + c * y;
      if (std::abs(lx) < 0.149 && std::abs(ly) < 0.099) {
        ++face;
        ASSERT_EQ(f.label[v][u], 7);
        ASSERT_NEAR(f.depth[v][u], 1.15, 1e-6);
      }
    }
  }
  EXPECT_GT(face, 10000);
}

TEST(RgbdSensor, PointsOfBoxesAndCylindersLieOnTheirSurfaces) {
  // Oblique views show two or three faces of the box and the side and cap of the cylinder.
  const vpHomogeneousMatrix wMk(0.1, -0.2, 0.0, vpMath::rad(10), vpMath::rad(-15), 0.2);
  const vpHomogeneousMatrix wMb = wMk * vpHomogeneousMatrix(-0.15, 0.05, 1.1, 0.5, 0.6, 0.2);
  const vpHomogeneousMatrix wMc = wMk * vpHomogeneousMatrix(0.2, 0.0, 1.3, -0.9, 0.2, 0.0);
  RgbdScene scene;
  scene.solids.push_back(solid(3, Shape::Box, wMb, {{0.2, 0.15, 0.1}}));
  scene.solids.push_back(solid(8, Shape::Cylinder, wMc, {{0.12, 0, 0.25}}));
  RgbdSensor sensor(exact_params());
  const RgbdFrame f = sensor.render(scene, wMk);
  const vpHomogeneousMatrix bMk = wMb.inverse() * wMk, cMk = wMc.inverse() * wMk;
  int box_px = 0, side_px = 0, cap_px = 0;
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) {
      const auto p = point_at(f, u, v);
      if (f.label[v][u] == 0) {
        EXPECT_FALSE(p.has_value());
        continue;
      }
      ASSERT_TRUE(p.has_value());
      if (f.label[v][u] == 3) {
        const vpColVector q = to_frame(bMk, *p);
        const double a = std::abs(q[0]) / 0.1, b = std::abs(q[1]) / 0.075,
                     c = std::abs(q[2]) / 0.05;
        EXPECT_NEAR(std::max({a, b, c}), 1.0, 1e-4);
        ++box_px;
      } else {
        ASSERT_EQ(f.label[v][u], 8);
        const vpColVector q = to_frame(cMk, *p);
        const double rho = std::hypot(q[0], q[1]);
        EXPECT_LE(rho, 0.06 + 1e-5);
        EXPECT_LE(std::abs(q[2]), 0.125 + 1e-5);
        const bool on_side = std::abs(rho - 0.06) < 1e-5,
                   on_cap = std::abs(std::abs(q[2]) - 0.125) < 1e-5;
        EXPECT_TRUE(on_side || on_cap) << rho << " " << q[2];
        side_px += on_side;
        cap_px += on_cap && !on_side;
      }
    }
  }
  EXPECT_GT(box_px, 3000);
  EXPECT_GT(side_px, 1000);
  EXPECT_GT(cap_px, 300);
}

//! The capsule of axis segment [p0, p1] (in k) and radius r against the rays of a frame: the
//! analytic entry depth along each pixel's ray (the nearest of the side, between the ends, and
//! the two end spheres), and the ray's distance to the segment (hit iff below r).
void expect_capsule_depths(const RgbdFrame& f, std::uint16_t id, const vpColVector& p0,
                           const vpColVector& p1, double r, int* hits_out) {
  vpColVector axis = p1 - p0;
  const double length = axis.frobeniusNorm();
  axis /= length;
  int hits = 0;
  for (unsigned v = 0; v < f.height(); ++v) {
    for (unsigned u = 0; u < f.width(); ++u) {
      const vpColVector d = ray(f.intrinsics, u, v);  // d[2] = 1: t is the depth
      // Distance from the ray (a line through the sensor centre, everything is in front) to
      // the segment: closest points of the two lines, the segment parameter clamped.
      const vpColVector dn = d / d.frobeniusNorm();
      const double da = vpColVector::dotProd(dn, axis);
      // Minimising |p0 + s axis - t dn|^2 over s and t: s (1 - da^2) = da (dn . p0) - axis . p0.
      const double s_free =
          std::abs(1.0 - da * da) < 1e-12
              ? 0.0
              : (da * vpColVector::dotProd(dn, p0) - vpColVector::dotProd(axis, p0)) /
                    (1.0 - da * da);
      const double best_s = std::min(length, std::max(0.0, s_free));
      auto dist_at = [&](double s) {
        const vpColVector q = p0 + axis * s;
        const vpColVector off = q - dn * vpColVector::dotProd(q, dn);
        return off.frobeniusNorm();
      };
      // The clamped minimiser of a convex function; checked against the ends.
      const double miss = std::min({dist_at(best_s), dist_at(0.0), dist_at(length)});
      if (miss > r + 1e-6) {
        ASSERT_EQ(f.label[v][u], 0) << u << " " << v;
        ASSERT_TRUE(std::isnan(f.depth[v][u]));
        continue;
      }
      if (miss > r - 1e-6) continue;  // the silhouette itself
      ++hits;
      ASSERT_EQ(f.label[v][u], id) << u << " " << v;
      double t = std::numeric_limits<double>::infinity();
      // Side: |w + t d| = r in the plane normal to the axis, w = -p0, axial coordinate in
      // [0, length].
      const vpColVector w = -p0;
      const vpColVector dp = d - axis * vpColVector::dotProd(d, axis);
      const vpColVector wp = w - axis * vpColVector::dotProd(w, axis);
      const double a = dp.sumSquare(), b = vpColVector::dotProd(wp, dp), c = wp.sumSquare() - r * r;
      if (a > 0.0 && b * b - a * c >= 0.0) {
        const double ts = (-b - std::sqrt(b * b - a * c)) / a;
        const double s_ax = vpColVector::dotProd(w + d * ts, axis);
        if (ts > 0.0 && s_ax >= 0.0 && s_ax <= length) t = std::min(t, ts);
      }
      for (const vpColVector* pc : {&p0, &p1}) {
        const double dc = vpColVector::dotProd(d, *pc), dd = d.sumSquare();
        const double disc = dc * dc - dd * (pc->sumSquare() - r * r);
        if (disc >= 0.0) t = std::min(t, (dc - std::sqrt(disc)) / dd);
      }
      ASSERT_TRUE(std::isfinite(t));
      ASSERT_NEAR(f.depth[v][u], t, 1e-6) << u << " " << v;
    }
  }
  *hits_out = hits;
}

TEST(RgbdSensor, CapsuleSeenSideOnHasItsAnalyticDepth) {
  // Diameter 0.1 m, total length 0.5 m, its axis nearly along x_k (turned 10 deg about the
  // optical axis) at 1.5 m, in front of a wall at 3 m.
  const double r = 0.05, total = 0.5;
  const vpHomogeneousMatrix wMo = vpHomogeneousMatrix(0.05, -0.03, 1.5, 0, 0, vpMath::rad(10)) *
                                  vpHomogeneousMatrix(0, 0, 0, 0, M_PI / 2, 0);
  RgbdScene scene;
  scene.solids.push_back(wall(1, 3.0));
  scene.solids.push_back(solid(6, Shape::Capsule, wMo, {{2 * r, 0, total}}));
  RgbdSensor sensor(exact_params());
  const RgbdFrame f = sensor.render(scene, vpHomogeneousMatrix());
  // The axis segment in k: the cylinder part's ends, total - diameter apart.
  const vpColVector p0 = to_frame(wMo, vpTranslationVector(0, 0, -(0.5 * total - r)));
  const vpColVector p1 = to_frame(wMo, vpTranslationVector(0, 0, 0.5 * total - r));
  // Seen side on, the wall fills what the capsule does not: check the capsule's pixels only.
  RgbdScene alone;
  alone.solids.push_back(scene.solids[1]);
  const RgbdFrame g = sensor.render(alone, vpHomogeneousMatrix());
  int hits = 0;
  expect_capsule_depths(g, 6, p0, p1, r, &hits);
  // About the silhouette's area: a (total - diameter) x diameter rectangle and a disc, at
  // 1.5 m.
  const double scale = f.intrinsics.get_px() / 1.5;
  const double expected = (2 * r * (total - 2 * r) + M_PI * r * r) * scale * scale;
  EXPECT_NEAR(hits, expected, 0.05 * expected);
  // With the wall behind, the capsule's pixels keep its label and depth, the others see the
  // wall.
  for (unsigned v = 0; v < f.height(); ++v) {
    for (unsigned u = 0; u < f.width(); ++u) {
      if (g.label[v][u] == 6) {
        ASSERT_EQ(f.label[v][u], 6);
        ASSERT_EQ(f.depth[v][u], g.depth[v][u]);
      } else {
        ASSERT_EQ(f.label[v][u], 1);
        ASSERT_NEAR(f.depth[v][u], 3.0, 1e-6);
      }
    }
  }
  // Through the middle of the axis, the nearest point is the side, r in front of the axis.
  const auto mid = pixel_of(f, vpTranslationVector(wMo[0][3], wMo[1][3], wMo[2][3]));
  ASSERT_TRUE(mid.has_value());
  const int u = static_cast<int>(std::lround((*mid)[0])),
            v = static_cast<int>(std::lround((*mid)[1]));
  EXPECT_EQ(f.label[v][u], 6);
  EXPECT_NEAR(f.depth[v][u], 1.5 - r, 2e-3);
}

TEST(RgbdSensor, CapsuleSeenEndOnShowsItsCap) {
  // The axis along the ray of pixel (320, 240), the centre 1.5 m from the sensor centre:
  // that pixel sees the tip of the near cap, total / 2 in front of the centre.
  const double r = 0.04, total = 0.3;
  RgbdSensor sensor(exact_params());
  const vpCameraParameters& K = sensor.params().intrinsics;
  vpColVector d = ray(K, 320, 240);
  d /= d.frobeniusNorm();
  // A rotation taking z_o to -d (the far cap away from the sensor does not matter: the
  // capsule is symmetric), built from the axis-angle between z and d.
  vpColVector z(3);
  z[2] = 1.0;
  vpColVector axis = vpColVector::crossProd(z, d);
  const double angle = std::atan2(axis.frobeniusNorm(), vpColVector::dotProd(z, d));
  axis /= axis.frobeniusNorm();
  const vpHomogeneousMatrix wMo(1.5 * d[0], 1.5 * d[1], 1.5 * d[2], angle * axis[0],
                                angle * axis[1], angle * axis[2]);
  ASSERT_NEAR(wMo[0][2] * d[0] + wMo[1][2] * d[1] + wMo[2][2] * d[2], 1.0, 1e-12);
  RgbdScene scene;
  scene.solids.push_back(solid(11, Shape::Capsule, wMo, {{2 * r, 0, total}}));
  const RgbdFrame f = sensor.render(scene, vpHomogeneousMatrix());
  EXPECT_EQ(f.label[240][320], 11);
  EXPECT_NEAR(f.depth[240][320], (1.5 - 0.5 * total) * d[2], 1e-6);
  const vpColVector p0 = to_frame(wMo, vpTranslationVector(0, 0, -(0.5 * total - r)));
  const vpColVector p1 = to_frame(wMo, vpTranslationVector(0, 0, 0.5 * total - r));
  int hits = 0;
  expect_capsule_depths(f, 11, p0, p1, r, &hits);
  // End on, the silhouette is the near end sphere's disc: about pi (f r / distance)^2 px.
  const double dist = 1.5 - (0.5 * total - r);
  const double expected = M_PI * std::pow(K.get_px() * r / dist, 2);
  EXPECT_NEAR(hits, expected, 0.05 * expected);
}

TEST(RgbdSensor, NearestSolidWinsWhateverTheOrder) {
  RgbdScene a;
  a.solids.push_back(wall(1, 2.5));
  a.solids.push_back(
      solid(2, Shape::Sphere, vpHomogeneousMatrix(0.05, 0, 1.5, 0, 0, 0), {{0.4, 0, 0}}));
  a.solids.push_back(
      solid(3, Shape::Box, vpHomogeneousMatrix(-0.1, 0.05, 1.2, 0.3, 0.2, 0.1), {{0.2, 0.2, 0.2}}));
  a.solids.push_back(
      solid(4, Shape::Cylinder, vpHomogeneousMatrix(0.1, -0.1, 1.0, 1.2, 0, 0), {{0.1, 0, 0.3}}));
  RgbdScene b = a;
  std::reverse(b.solids.begin(), b.solids.end());
  RgbdSensor sa(exact_params()), sb(exact_params());
  const RgbdFrame fa = sa.render(a, vpHomogeneousMatrix()),
                  fb = sb.render(b, vpHomogeneousMatrix());
  std::vector<int> count(5, 0);
  for (unsigned k = 0; k < fa.depth.getSize(); ++k) {
    ASSERT_EQ(fa.label.bitmap[k], fb.label.bitmap[k]);
    ASSERT_EQ(fa.depth.bitmap[k], fb.depth.bitmap[k]);
    ASSERT_EQ(rgba(fa.colour.bitmap[k]), rgba(fb.colour.bitmap[k]));
    ++count[fa.label.bitmap[k]];
  }
  for (int id = 1; id <= 4; ++id) EXPECT_GT(count[id], 500) << "id " << id;
}

TEST(RgbdSensor, ColourIsLambertianFromTheLight) {
  RgbdSensorParams params = exact_params();
  params.light_w = vpTranslationVector(0.0, 0.0, 1.0);
  params.ambient = 0.2;
  RgbdSensor sensor(params);
  const vpRGBa colour(200, 100, 50, 255);
  // World z up; the sensor looks straight down at a horizontal plane, then at the same plane
  // turned by 60 deg about x (n . l = cos 60).
  const vpHomogeneousMatrix wMk(0, 0, 2.0, M_PI, 0, 0);
  for (double angle : {0.0, 60.0}) {
    RgbdScene scene;
    scene.solids.push_back(solid(1, Shape::Plane,
                                 vpHomogeneousMatrix(0, 0, 0, vpMath::rad(angle), 0, 0),
                                 {{50, 50, 0}}, colour));
    const RgbdFrame f = sensor.render(scene, wMk);
    const double s = 0.2 + 0.8 * std::cos(vpMath::rad(angle));
    const vpRGBa c = f.colour[240][320];
    EXPECT_EQ(c.R, static_cast<unsigned char>(200 * s + 0.5)) << angle;
    EXPECT_EQ(c.G, static_cast<unsigned char>(100 * s + 0.5)) << angle;
    EXPECT_EQ(c.B, static_cast<unsigned char>(50 * s + 0.5)) << angle;
  }
  // A sphere is brightest where its normal points at the light: its top, seen from above.
  RgbdScene scene;
  scene.solids.push_back(
      solid(2, Shape::Sphere, vpHomogeneousMatrix(0, 0, 0, 0, 0, 0), {{0.6, 0, 0}}, colour));
  const RgbdFrame f = sensor.render(scene, wMk);
  EXPECT_EQ(f.colour[240][320].R, 200);
  EXPECT_LT(f.colour[240][320 + 60].R, f.colour[240][320 + 20].R);
  EXPECT_EQ(rgba(f.colour[0][0]), rgba(params.background));
}

TEST(RgbdSensor, NothingSeenGivesNanAndLabelZero) {
  RgbdSensor sensor;  // noise on
  const RgbdFrame f = sensor.render(RgbdScene{}, vpHomogeneousMatrix());
  for (unsigned k = 0; k < f.depth.getSize(); ++k) {
    ASSERT_TRUE(std::isnan(f.depth.bitmap[k]));
    ASSERT_EQ(f.label.bitmap[k], 0);
  }
  // A solid behind the sensor is not seen either.
  RgbdScene scene;
  scene.solids.push_back(
      solid(3, Shape::Sphere, vpHomogeneousMatrix(0, 0, -2, 0, 0, 0), {{1, 0, 0}}));
  const RgbdFrame g = RgbdSensor(exact_params()).render(scene, vpHomogeneousMatrix());
  EXPECT_EQ(std::count(g.label.bitmap, g.label.bitmap + g.label.getSize(), 0),
            static_cast<long>(g.label.getSize()));
}

TEST(RgbdSensor, AxialNoiseFollowsTheQuadraticModel) {
  // Without quantisation the spread on a fronto-parallel plane is sigma_z(z) itself and
  // Gaussian (68.3% within one sigma).
  RgbdSensorParams params;
  params.noise.disparity_step_px = 0.0;
  for (double z : {1.0, 2.0, 3.0}) {
    RgbdScene scene;
    scene.solids.push_back(wall(1, z));
    RgbdSensor sensor(params);
    const RgbdFrame f = sensor.render(scene, vpHomogeneousMatrix());
    const double sigma = 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4);
    const Stats st = depth_stats(f);
    ASSERT_EQ(st.n, f.depth.getSize());
    EXPECT_NEAR(st.mean, z, 4 * sigma / std::sqrt(st.n) + 1e-7 * z);
    EXPECT_NEAR(st.sd, sigma, 0.02 * sigma) << "z = " << z;
    std::size_t within = 0;
    for (unsigned k = 0; k < f.depth.getSize(); ++k)
      within += std::abs(f.depth.bitmap[k] - z) < sigma;
    EXPECT_NEAR(static_cast<double>(within) / st.n, 0.6827, 0.005) << "z = " << z;
  }
}

TEST(RgbdSensor, QuantisedNoiseMatchesTheModelThroughDisparitySteps) {
  const RgbdSensorParams params;  // Kinect defaults
  const double fb = params.intrinsics.get_px() * params.noise.baseline_m;
  for (double z : {1.0, 1.37, 2.0}) {
    RgbdScene scene;
    scene.solids.push_back(wall(1, z));
    RgbdSensor sensor(params);
    const RgbdFrame f = sensor.render(scene, vpHomogeneousMatrix());
    const double sigma = 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4);
    const Stats expected = quantised_stats(z, sigma, fb, params.noise.disparity_step_px);
    const Stats st = depth_stats(f);
    ASSERT_GT(st.n, 0.999 * f.depth.getSize());
    EXPECT_NEAR(st.sd, expected.sd, 0.03 * expected.sd) << "z = " << z;
    EXPECT_NEAR(st.mean, expected.mean, 5 * expected.sd / std::sqrt(st.n)) << "z = " << z;
    // The quantised spread stays within 10% of the model plus the step's uniform variance.
    const double step_z = z * z / fb * params.noise.disparity_step_px;
    EXPECT_NEAR(st.sd, std::sqrt(sigma * sigma + step_z * step_z / 12), 0.1 * st.sd);
    // Every depth is one of the disparity levels fb / (k step).
    for (unsigned k = 0; k < f.depth.getSize(); k += 97) {
      const double d = fb / f.depth.bitmap[k] / params.noise.disparity_step_px;
      ASSERT_NEAR(d, std::round(d), 1e-3);
    }
  }
}

TEST(RgbdSensor, NoiseIsReproducibleFromSeedAndFrameIndex) {
  const TabletopScene t = random_tabletop(11);
  RgbdSensorParams params;
  params.seed = 42;
  RgbdSensor a(params), b(params);
  params.seed = 43;
  RgbdSensor c(params);
  const RgbdFrame a0 = a.render(t.scene, t.wMk);
  const RgbdFrame a1 = a.render(t.scene, t.wMk);
  const RgbdFrame b0 = b.render(t.scene, t.wMk);
  RgbdSensor b_copy = b;  // continues at frame 1
  const RgbdFrame b1 = b.render(t.scene, t.wMk);
  const RgbdFrame b1_copy = b_copy.render(t.scene, t.wMk);
  const RgbdFrame c0 = c.render(t.scene, t.wMk);
  EXPECT_EQ(a.frame_index(), 2u);
  int diff_frame = 0, diff_seed = 0, valid = 0;
  for (unsigned k = 0; k < a0.depth.getSize(); ++k) {
    const float x = a0.depth.bitmap[k];
    ASSERT_TRUE(x == b0.depth.bitmap[k] || (std::isnan(x) && std::isnan(b0.depth.bitmap[k])));
    const float y = a1.depth.bitmap[k];
    ASSERT_TRUE(y == b1.depth.bitmap[k] || (std::isnan(y) && std::isnan(b1.depth.bitmap[k])));
    ASSERT_TRUE(y == b1_copy.depth.bitmap[k] ||
                (std::isnan(y) && std::isnan(b1_copy.depth.bitmap[k])));
    if (std::isnan(x)) continue;
    ++valid;
    diff_frame += x != y;
    diff_seed += x != c0.depth.bitmap[k];
    // Labels and colours do not depend on the noise.
    ASSERT_EQ(a0.label.bitmap[k], c0.label.bitmap[k]);
    ASSERT_EQ(rgba(a0.colour.bitmap[k]), rgba(a1.colour.bitmap[k]));
  }
  EXPECT_GT(valid, 100000);
  EXPECT_GT(diff_frame, valid / 4);
  EXPECT_GT(diff_seed, valid / 4);
}

TEST(RgbdSensor, AssignedAndMovedSensorsContinueTheSameStream) {
  const TabletopScene t = random_tabletop(12);
  RgbdSensorParams other;
  other.seed = 99;
  other.width = 64;
  other.height = 48;
  RgbdSensor a;
  a.render(t.scene, t.wMk);
  RgbdSensor assigned(other);
  assigned = a;
  RgbdSensor moved = RgbdSensor(a);
  const RgbdFrame fa = a.render(t.scene, t.wMk);
  const RgbdFrame fb = assigned.render(t.scene, t.wMk);
  const RgbdFrame fc = moved.render(t.scene, t.wMk);
  ASSERT_EQ(fb.width(), 640u);
  ASSERT_EQ(fc.width(), 640u);
  for (unsigned k = 0; k < fa.depth.getSize(); ++k) {
    const float x = fa.depth.bitmap[k];
    ASSERT_TRUE(x == fb.depth.bitmap[k] || (std::isnan(x) && std::isnan(fb.depth.bitmap[k])));
    ASSERT_TRUE(x == fc.depth.bitmap[k] || (std::isnan(x) && std::isnan(fc.depth.bitmap[k])));
  }
  EXPECT_EQ(assigned.frame_index(), 2u);
}

TEST(RgbdSensor, LabelsStayNoiseFreeWhereDepthIsMissing) {
  const TabletopScene t = random_tabletop(5);
  const RgbdFrame noisy = RgbdSensor().render(t.scene, t.wMk);
  const RgbdFrame exact = RgbdSensor(exact_params()).render(t.scene, t.wMk);
  int missing_labelled = 0;
  for (unsigned k = 0; k < noisy.label.getSize(); ++k) {
    ASSERT_EQ(noisy.label.bitmap[k], exact.label.bitmap[k]);
    missing_labelled += std::isnan(noisy.depth.bitmap[k]) && noisy.label.bitmap[k] != 0;
  }
  EXPECT_GT(missing_labelled, 100);  // object borders at least
}

TEST(RgbdSensor, DepthIsMissingAtDiscontinuities) {
  // A 0.2 m square plate at 1 m centred on the axis (its sides face away), a wall at 2 m.
  RgbdScene scene;
  scene.solids.push_back(wall(1, 2.0));
  scene.solids.push_back(
      solid(2, Shape::Box, vpHomogeneousMatrix(0, 0, 1.0, 0, 0, 0.3), {{0.2, 0.2, 0.01}}));
  const RgbdFrame exact = RgbdSensor(exact_params()).render(scene, vpHomogeneousMatrix());
  for (int r : {1, 2}) {
    RgbdSensorParams params;
    params.noise.axial_a = params.noise.axial_b = 0.0;
    params.noise.disparity_step_px = 0.0;
    params.noise.discontinuity_px = r;
    const RgbdFrame f = RgbdSensor(params).render(scene, vpHomogeneousMatrix());
    int missing = 0;
    for (int v = 0; v < 480; ++v) {
      for (int u = 0; u < 640; ++u) {
        // The depth jumps by 1 m exactly where the label changes.
        bool edge = false;
        for (int dv = -r; dv <= r; ++dv) {
          for (int du = -r; du <= r; ++du) {
            const int uu = u + du, vv = v + dv;
            if (uu < 0 || vv < 0 || uu >= 640 || vv >= 480) continue;
            edge = edge || exact.label[vv][uu] != exact.label[v][u];
          }
        }
        ASSERT_EQ(std::isnan(f.depth[v][u]), edge) << u << " " << v << " r " << r;
        if (!edge) {
          ASSERT_FLOAT_EQ(f.depth[v][u], exact.depth[v][u]);
        }
        missing += edge;
      }
    }
    // The plate's outline is about 4 x 105 px long; the band is 2r px wide.
    EXPECT_NEAR(missing, 4 * 105 * 2 * r, 0.3 * 4 * 105 * 2 * r) << "r " << r;
  }
}

TEST(RgbdSensor, DepthIsMissingAtGrazingAngles) {
  // A plane through (0, 0, 2) whose normal is 70 deg away from the optical axis: the
  // incidence angle sweeps through the 78 deg limit across the image.
  const vpHomogeneousMatrix kMo(0, 0, 2.0, 0, vpMath::rad(70), 0);
  RgbdScene scene;
  scene.solids.push_back(solid(1, Shape::Plane, kMo, {{40, 40, 0}}));
  RgbdSensorParams params;
  params.noise.discontinuity_px = 0;
  params.noise.max_range_m = 100.0;
  const RgbdFrame f = RgbdSensor(params).render(scene, vpHomogeneousMatrix());
  const RgbdFrame exact = RgbdSensor(exact_params()).render(scene, vpHomogeneousMatrix());
  const vpColVector n{kMo[0][2], kMo[1][2], kMo[2][2]};
  int grazing = 0, seen = 0;
  for (unsigned v = 0; v < 480; v += 3) {
    for (unsigned u = 0; u < 640; ++u) {
      const double z = exact.depth[v][u];
      if (!(z > 0.5 && z < 20.0)) continue;
      vpColVector d = ray(f.intrinsics, u, v);
      d /= d.frobeniusNorm();
      const double incidence = vpMath::deg(std::acos(std::abs(vpColVector::dotProd(n, d))));
      if (std::abs(incidence - 78.0) < 0.05) continue;
      ASSERT_EQ(std::isnan(f.depth[v][u]), incidence > 78.0) << incidence;
      grazing += incidence > 78.0;
      seen += incidence < 78.0;
    }
  }
  EXPECT_GT(grazing, 5000);
  EXPECT_GT(seen, 5000);
}

TEST(RgbdSensor, DepthIsMissingOutsideTheRange) {
  for (double z : {0.3, 4.5}) {
    RgbdScene scene;
    scene.solids.push_back(wall(1, z));
    const RgbdFrame noisy = RgbdSensor().render(scene, vpHomogeneousMatrix());
    const RgbdFrame exact = RgbdSensor(exact_params()).render(scene, vpHomogeneousMatrix());
    for (unsigned k = 0; k < noisy.depth.getSize(); ++k) {
      ASSERT_TRUE(std::isnan(noisy.depth.bitmap[k])) << z;
      ASSERT_FLOAT_EQ(exact.depth.bitmap[k], static_cast<float>(z));
      ASSERT_EQ(noisy.label.bitmap[k], 1);
    }
  }
}

TEST(RgbdSensor, RenderingIntoAFrameReusesItAndMatchesAFreshOne) {
  const TabletopScene t1 = random_tabletop(3), t2 = random_tabletop(4);
  RgbdSensor a, b;
  RgbdFrame reused = a.render(t1.scene, t1.wMk);
  const float* buffer = reused.depth.bitmap;
  a.render(t2.scene, t2.wMk, reused);
  b.render(t1.scene, t1.wMk);
  const RgbdFrame fresh = b.render(t2.scene, t2.wMk);
  EXPECT_EQ(reused.depth.bitmap, buffer);
  EXPECT_EQ(reused.wMk, t2.wMk);
  for (unsigned k = 0; k < fresh.depth.getSize(); ++k) {
    const float x = reused.depth.bitmap[k], y = fresh.depth.bitmap[k];
    ASSERT_TRUE(x == y || (std::isnan(x) && std::isnan(y)));
    ASSERT_EQ(reused.label.bitmap[k], fresh.label.bitmap[k]);
    ASSERT_EQ(rgba(reused.colour.bitmap[k]), rgba(fresh.colour.bitmap[k]));
  }
}

TEST(RgbdSensor, RenderingIntoAFrameDoesNotAllocate) {
  const TabletopScene t = random_tabletop(21);
  for (bool noise : {true, false}) {
    RgbdSensorParams params;
    params.noise.enabled = noise;
    RgbdSensor sensor(params);
    RgbdFrame frame;
    sensor.render(t.scene, t.wMk, frame);  // sizes the frame
    const long before = vistask::test::heap_allocations();
    sensor.render(t.scene, t.wMk, frame);
    sensor.render(t.scene, t.wMk * vpHomogeneousMatrix(0.01, 0, 0, 0, 0.02, 0), frame);
    const long after = vistask::test::heap_allocations();
    EXPECT_EQ(after - before, 0) << "noise " << noise;
  }
}

TEST(RgbdSensor, OtherImageSizesAndIntrinsics) {
  RgbdSensorParams params = exact_params();
  params.width = 160;
  params.height = 120;
  params.intrinsics = vpCameraParameters(140.0, 150.0, 81.0, 58.5);
  RgbdScene scene;
  scene.solids.push_back(wall(1, 3.0));
  scene.solids.push_back(
      solid(2, Shape::Sphere, vpHomogeneousMatrix(0.2, 0.1, 1.5, 0, 0, 0), {{0.2, 0, 0}}));
  const RgbdFrame f = RgbdSensor(params).render(scene, vpHomogeneousMatrix());
  ASSERT_EQ(f.width(), 160u);
  ASSERT_EQ(f.height(), 120u);
  const vpTranslationVector c(0.2, 0.1, 1.5 - 0.1);  // the sphere's nearest point
  const auto px = pixel_of(f, c);
  ASSERT_TRUE(px.has_value());
  EXPECT_NEAR((*px)[0], 81.0 + 140.0 * 0.2 / 1.4, 1e-9);
  const int u = static_cast<int>(std::lround((*px)[0])),
            v = static_cast<int>(std::lround((*px)[1]));
  EXPECT_EQ(f.label[v][u], 2);
  EXPECT_NEAR(f.depth[v][u], 1.4, 2e-3);
}

TEST(RgbdSensor, InvalidParametersAreNamed) {
  auto with = [](auto change) {
    RgbdSensorParams p;
    change(p);
    return p;
  };
  expect_throw_naming([&] { RgbdSensor s(with([](RgbdSensorParams& p) { p.width = 0; })); },
                      "width = 0");
  expect_throw_naming([&] { RgbdSensor s(with([](RgbdSensorParams& p) { p.height = 0; })); },
                      "height = 0");
  expect_throw_naming(
      [&] {
        RgbdSensor s(with(
            [](RgbdSensorParams& p) { p.intrinsics = vpCameraParameters(-1, 525, 320, 240); }));
      },
      "px = -1");
  expect_throw_naming(
      [&] { RgbdSensor s(with([](RgbdSensorParams& p) { p.noise.axial_a = -0.001; })); },
      "axial_a = -0.001");
  expect_throw_naming(
      [&] { RgbdSensor s(with([](RgbdSensorParams& p) { p.noise.axial_b = NAN; })); }, "axial_b");
  expect_throw_naming(
      [&] { RgbdSensor s(with([](RgbdSensorParams& p) { p.noise.baseline_m = 0.0; })); },
      "baseline_m = 0");
  expect_throw_naming(
      [&] { RgbdSensor s(with([](RgbdSensorParams& p) { p.noise.grazing_angle_deg = 95; })); },
      "grazing_angle_deg = 95");
  expect_throw_naming(
      [&] { RgbdSensor s(with([](RgbdSensorParams& p) { p.noise.discontinuity_px = -1; })); },
      "discontinuity_px = -1");
  expect_throw_naming(
      [&] { RgbdSensor s(with([](RgbdSensorParams& p) { p.noise.max_range_m = 0.2; })); },
      "max_range_m = 0.2");
  expect_throw_naming([&] { RgbdSensor s(with([](RgbdSensorParams& p) { p.ambient = 1.5; })); },
                      "ambient = 1.5");
  expect_throw_naming(
      [&] {
        RgbdSensor s(with([](RgbdSensorParams& p) { p.light_w = vpTranslationVector(0, 0, 0); }));
      },
      "light_w");
  // Noise parameters are checked even when the noise is off.
  expect_throw_naming(
      [&] {
        RgbdSensor s(with([](RgbdSensorParams& p) {
          p.noise.enabled = false;
          p.noise.axial_a = -1;
        }));
      },
      "axial_a");
}

TEST(RgbdScene, FindsSolidsById) {
  RgbdScene scene;
  scene.solids.push_back(wall(4, 2.0));
  scene.solids.push_back(solid(9, Shape::Sphere, vpHomogeneousMatrix(), {{0.1, 0, 0}}));
  ASSERT_NE(scene.find(9), nullptr);
  EXPECT_EQ(scene.find(9)->shape, Shape::Sphere);
  EXPECT_EQ(scene.find(4)->shape, Shape::Plane);
  EXPECT_EQ(scene.find(5), nullptr);
  EXPECT_EQ(scene.find(0), nullptr);
  EXPECT_NO_THROW(scene.validate());
}

TEST(RgbdScene, InvalidScenesAreNamed) {
  const SceneSolid good = solid(3, Shape::Box, vpHomogeneousMatrix(), {{0.1, 0.1, 0.1}});
  auto scene_with = [&](SceneSolid s) {
    RgbdScene scene;
    scene.solids.push_back(good);
    scene.solids.push_back(s);
    return scene;
  };
  SceneSolid s = good;
  s.id = 0;
  expect_throw_naming([&] { scene_with(s).validate(); }, "id 0");
  s = good;
  expect_throw_naming([&] { scene_with(s).validate(); }, "id 3 is repeated");
  s = good;
  s.id = 4;
  s.size[1] = -0.1;
  expect_throw_naming([&] { scene_with(s).validate(); }, "size[1] = -0.1");
  s = good;
  s.id = 4;
  s.shape = Shape::Cylinder;
  s.size = {{0.1, 0.0, NAN}};  // size[1] is unused by cylinders
  expect_throw_naming([&] { scene_with(s).validate(); }, "size[2] = nan");
  s = good;
  s.id = 4;
  s.shape = Shape::Plane;
  s.size = {{1.0, 0.0, 0.0}};
  expect_throw_naming([&] { scene_with(s).validate(); }, "solid 1 (id 4, plane): size[1] = 0");
  s = good;
  s.id = 4;
  s.wMo[0][0] = 2.0;  // a scaling, not a rotation
  expect_throw_naming([&] { scene_with(s).validate(); }, "wMo is not a rigid transform");
  s = good;
  s.id = 4;
  s.wMo[1][3] = NAN;
  expect_throw_naming([&] { scene_with(s).validate(); }, "wMo");
  s = good;
  s.id = 4;
  s.wMo[0][0] = -1.0;  // a reflection
  expect_throw_naming([&] { scene_with(s).validate(); }, "wMo is not a rigid transform");
  s = good;
  s.id = 4;
  s.wMo[3][0] = 0.5;
  expect_throw_naming([&] { scene_with(s).validate(); }, "wMo is not a rigid transform");
  s = good;
  s.id = 4;
  s.wMo = vpHomogeneousMatrix(0.1, 0.2, 0.3, 0.4, -0.5, 0.6);
  EXPECT_NO_THROW(scene_with(s).validate());
  // Rendering checks the scene.
  s = good;
  RgbdSensor sensor;
  expect_throw_naming([&] { sensor.render(scene_with(s), vpHomogeneousMatrix()); }, "repeated");
  s.id = 4;
  s.shape = Shape::Sphere;
  s.size = {{0.2, 0.0, 0.0}};
  EXPECT_NO_THROW(scene_with(s).validate());
  // A capsule's total length includes its caps: it cannot be shorter than its diameter.
  s.shape = Shape::Capsule;
  s.size = {{0.2, 0.0, 0.15}};
  expect_throw_naming([&] { scene_with(s).validate(); },
                      "solid 1 (id 4, capsule): size[2] = 0.15 m (total length) is shorter");
  s.size = {{0.2, 0.0, 0.2}};
  EXPECT_NO_THROW(scene_with(s).validate());
  s.size = {{0.0, 0.0, 0.2}};
  expect_throw_naming([&] { scene_with(s).validate(); }, "size[0] = 0");
}
