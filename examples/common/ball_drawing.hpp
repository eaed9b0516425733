#pragma once
//! \file ball_drawing.hpp
//! Writing on a ball (issue 15's example 14): the scene of examples/common/path_drawing.hpp
//! with a ball in place of the paper. A fixed ball (robots::DynamicWorld::add_ball) in
//! front of the WAM, seen by the remote RGB-D sensor (robots::RgbdSensor, a ray cast of the
//! ball on a table); the path is clicked on the sensor's image where the intended curve on
//! the ball projects, and lifted by fixtures::clicked_path (the integral-image normals,
//! towards the sensor). draw_path then draws it as on the paper.
//!
//! The intended curves lie on the ball, over its top, along the great circle that runs
//! away from the arm's base (PathScene::curve's arcs): the "line" is an arc of that great
//! circle, `arc_rad` long, centred on the top; the "sinusoid" swings across it along the
//! meridians, by `amplitude_m` of arc every `wavelength_m` of arc. The pen starts 5 mm
//! above the path's start along the ball's normal there, the tool at the path frame's
//! orientation [ŝ, t̂, −n̂] (the joints by robots::solve_ik on the WAM's kinematics).

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImagePoint.h>

#include <vistask/core/error.hpp>
#include <vistask/core/look_at.hpp>
#include <vistask/interfaces/fixtures/clicked_path.hpp>
#include <vistask/perception/cloud.hpp>
#include <vistask/perception/normals.hpp>
#include <vistask/robots/arms/arm_models.hpp>
#include <vistask/robots/arms/kinematics.hpp>
#include <vistask/robots/rgbd/rgbd_scene.hpp>
#include <vistask/robots/rgbd/rgbd_sensor.hpp>

#include "common/path_drawing.hpp"

namespace vistask::examples {

struct BallDrawingParams {
  //! The ball's radius [m]: 10 cm, a ball the WAM reaches over with the pen held along
  //! its normal (the pen tilts by arc_rad / 2 either side of the top).
  double radius_m{0.10};
  //! The arc the path spans along its great circle [rad]: 70°, centred on the top (the
  //! pen's axis turns through 70° as it draws).
  double arc_rad{70.0 * M_PI / 180.0};
  //! Where the arc's middle is, from the top along the great circle [rad].
  double arc_centre_rad{0.0};
  //! The great circle's heading over the top, from the direction away from the arm's base
  //! turned about the vertical [rad].
  double heading_rad{0.0};
  //! The sinusoid: its amplitude and wavelength, arcs on the ball [m].
  double amplitude_m{0.01};
  double wavelength_m{0.04};
  //! Clicked every this of arc along the great circle [m] (a curve on a ball has no
  //! straight image: both paths are clicked along their length).
  double click_step_m{0.005};
  //! The pen starts this far above the path's start, along the ball's normal [m].
  double lift_m{0.005};
  //! The ball's Coulomb friction: 0.05, a felt pen on a lacquered ball. With the paper's
  //! 0.1 the friction takes μ F₀ / K_pt = 2.7 cm/s off uni-VF's drive, more than the
  //! operator's 2 cm/s, and uni-VF stalled on the sinusoid (9.6 of 122 mm drawn in 15 s,
  //! measured); 0.05 takes 1.3 cm/s.
  double friction{0.05};
  //! The remote RGB-D sensor: this far from the ball's top [m], tilted this much from the
  //! vertical towards the arm's base [rad] (the paper's sensor of example 13).
  double sensor_distance_m{0.8};
  double sensor_tilt_rad{M_PI / 6.0};
  unsigned image_width{640}, image_height{480};
  double focal_px{600.0};
  //! The sensor's Kinect-like depth noise and missing data (robots::DepthNoiseParams'
  //! defaults), and its seed; off: exact depth, as example 13's paper.
  bool depth_noise{false};
  std::uint64_t depth_seed{1};

  //! Throws vistask::Error naming the bad value.
  void validate() const {
    const auto positive = [](double v, const char* name) {
      if (!(std::isfinite(v) && v > 0.0))
        throw Error(std::string("BallDrawingParams.") + name + " = " + format_value(v) +
                    ": must be finite and > 0");
    };
    positive(radius_m, "radius_m");
    positive(amplitude_m, "amplitude_m");
    positive(wavelength_m, "wavelength_m");
    positive(click_step_m, "click_step_m");
    positive(lift_m, "lift_m");
    positive(sensor_distance_m, "sensor_distance_m");
    positive(focal_px, "focal_px");
    if (!(std::isfinite(arc_rad) && arc_rad > 0.0 && arc_rad < 0.6 * M_PI))
      throw Error("BallDrawingParams.arc_rad = " + format_value(arc_rad) +
                  ": must be within (0, 0.6 pi): the pen cannot follow the normal further round");
    if (!(std::isfinite(friction) && friction >= 0.0))
      throw Error("BallDrawingParams.friction = " + format_value(friction) + ": must be >= 0");
    if (!(std::isfinite(sensor_tilt_rad) && std::abs(sensor_tilt_rad) < 1.2))
      throw Error("BallDrawingParams.sensor_tilt_rad = " + format_value(sensor_tilt_rad) +
                  ": must be within ±1.2 rad");
    if (image_width < 16 || image_height < 16)
      throw Error("BallDrawingParams.image_width x image_height = " + std::to_string(image_width) +
                  " x " + std::to_string(image_height) + ": must be at least 16 x 16");
  }
};

//! The ball's top, under the pen's tip fMt0 at path_drawing_start_q() (lift_m below it).
inline vpTranslationVector ball_top_w(const vpHomogeneousMatrix& fMt0, const BallDrawingParams& p) {
  vpTranslationVector top = fMt0.getTranslationVector();
  top[2] -= p.lift_m;
  return top;
}

//! The sensor's frame of the ball scene (the sensor images of the scene are rendered in
//! make_ball_scene); also the cloud and normals clicked_path lifts from.
struct BallView {
  perception::OrganisedCloud cloud;
  perception::NormalImage normals;
};
inline BallView ball_view(const PathScene& s) {
  BallView v;
  v.cloud = perception::cloud_from_depth(s.depth, s.colour, s.cam);
  v.normals = perception::integral_image_normals(v.cloud, {});
  return v;
}

//! The scene of `shape` on the ball, for a pen whose tip is at fMt0 at
//! path_drawing_start_q(): the ball's top lift_m under the tip, the path centred on the
//! top, the sensor's image of the ball on a table, the clicks where the intended curve
//! projects (to the nearest pixel), lifted by fixtures::clicked_path, and the arm's start
//! over the path's start. Throws vistask::Error when the clicks cannot be lifted or the
//! start cannot be reached.
inline PathScene make_ball_scene(const vpHomogeneousMatrix& fMt0, PathShape shape,
                                 const BallDrawingParams& p) {
  namespace fx = interfaces::fixtures;
  p.validate();
  PathScene s;
  s.shape = shape;
  const double R = p.radius_m;
  const vpTranslationVector top = ball_top_w(fMt0, p);
  s.surface.kind = DrawingSurface::Kind::Ball;
  s.surface.name = "ball";
  s.surface.centre_w = top - vpTranslationVector(0.0, 0.0, R);
  s.surface.radius_m = R;
  s.surface.friction = p.friction;
  // The great circle over the top, away from the base; the path from -arc/2 to +arc/2.
  vpTranslationVector radial(top[0], top[1], 0.0);
  radial = radial / radial.frobeniusNorm();
  const vpTranslationVector up(0.0, 0.0, 1.0);
  const vpTranslationVector away = radial * std::cos(p.heading_rad) +
                                   vpTranslationVector::cross(up, radial) * std::sin(p.heading_rad);
  const double a0 = p.arc_centre_rad - 0.5 * p.arc_rad;
  s.normal_w = up * std::cos(a0) + away * std::sin(a0);
  s.axis_w = away * std::cos(a0) - up * std::sin(a0);
  s.across_w = vpTranslationVector::cross(s.normal_w, s.axis_w);
  s.start_w = s.surface.centre_w + s.normal_w * R;
  s.plane_z = std::numeric_limits<double>::quiet_NaN();  // no plane
  s.length_m = R * p.arc_rad;
  s.amplitude_m = p.amplitude_m;
  s.wavelength_m = p.wavelength_m;

  // The sensor, as example 13's: looking at the top from sensor_distance_m, tilted from the
  // vertical towards the base.
  const vpTranslationVector eye =
      top + (up * std::cos(p.sensor_tilt_rad) - radial * std::sin(p.sensor_tilt_rad)) *
                p.sensor_distance_m;
  s.wMk = look_at(eye, top, radial);
  s.cam = vpCameraParameters(p.focal_px, p.focal_px, 0.5 * (p.image_width - 1.0),
                             0.5 * (p.image_height - 1.0));
  robots::RgbdScene scene;
  robots::SceneSolid ball;
  ball.id = 1;
  ball.shape = robots::Shape::Sphere;
  ball.wMo = vpHomogeneousMatrix(s.surface.centre_w, vpRotationMatrix());
  ball.size = {{2.0 * R, 2.0 * R, 2.0 * R}};
  ball.colour = vpRGBa(230, 200, 120, 255);
  robots::SceneSolid table;
  table.id = 2;
  table.shape = robots::Shape::Plane;
  table.wMo = vpHomogeneousMatrix(s.surface.centre_w - vpTranslationVector(0.0, 0.0, R),
                                  vpRotationMatrix());
  table.size = {{0.6, 0.6, 0.0}};
  table.colour = vpRGBa(120, 110, 100, 255);
  scene.solids = {ball, table};
  robots::RgbdSensorParams sp;
  sp.width = p.image_width;
  sp.height = p.image_height;
  sp.intrinsics = s.cam;
  sp.noise.enabled = p.depth_noise;
  sp.seed = p.depth_seed;
  robots::RgbdSensor sensor(sp);
  const robots::RgbdFrame frame = sensor.render(scene, s.wMk);
  s.depth = frame.depth;
  s.colour = frame.colour;

  const BallView view = ball_view(s);
  for (double x = 0.0; x <= s.length_m + 1e-9; x += p.click_step_m) {
    vpImagePoint ip;
    if (!s.project(s.curve(x), ip))
      throw Error("make_ball_scene: the path's point " + format_value(x) +
                  " m along it is behind the sensor");
    s.clicks.emplace_back(std::round(ip.get_i()), std::round(ip.get_j()));
  }
  s.path =
      fx::check_reach(fx::clicked_path(s.clicks, view.cloud, view.normals, s.wMk), wam_pen_reach());
  if (!s.path.ok())
    throw Error("make_ball_scene: the clicked " + std::string(to_string(shape)) +
                " was not lifted: " + s.path.reason);
  for (double x = 0.0; x <= s.length_m + 1e-9; x += 0.0005) s.truth.push_back(s.curve(x));

  // The arm's start: the pen lift_m above the path's start along the normal, the tool in
  // the path frame of the intended curve there ([ŝ, t̂, −n̂]).
  const vpTranslationVector t0 = (s.curve(1e-4) - s.curve(0.0)) / 1e-4;
  vpTranslationVector t_hat = t0 - s.normal_w * detail::dot(t0, s.normal_w);
  t_hat = t_hat / t_hat.frobeniusNorm();
  const vpTranslationVector s_hat = vpTranslationVector::cross(s.normal_w, t_hat);
  vpRotationMatrix wRt;
  for (unsigned i = 0; i < 3; ++i) {
    wRt[i][0] = s_hat[i];
    wRt[i][1] = t_hat[i];
    wRt[i][2] = -s.normal_w[i];
  }
  const vpHomogeneousMatrix fMt_start(s.start_w + s.normal_w * p.lift_m, wRt);
  const vpHomogeneousMatrix eMt = robots::pen_tool().eMt;
  const std::optional<vpColVector> q =
      robots::solve_ik(robots::barrett_wam(), fMt_start * eMt.inverse(), path_drawing_start_q());
  if (!q)
    throw Error("make_ball_scene: the pen's start over the path's start, " +
                vistask::detail::to_text(fMt_start.getTranslationVector()) +
                ", is out of the WAM's reach");
  s.start_q = *q;
  return s;
}

//! How the lifted path of a ball scene sits on the sphere: each sample's distance to it,
//! its normal's angle to the sphere's, the normal's turn from the first sample to the last,
//! and the size of a pixel on the ball under the path (the depth over f, over the cosine of
//! the incidence: the footprint along the slope).
struct PathFrameCheck {
  double radial_max_m{0.0};
  double normal_mean_rad{0.0}, normal_max_rad{0.0};
  double normal_turn_rad{0.0};
  double pixel_min_m{0.0}, pixel_max_m{0.0}, pixel_mean_m{0.0};
};
inline PathFrameCheck check_path_frames(const PathScene& s) {
  PathFrameCheck out;
  const vpTranslationVector c = s.surface.centre_w, eye = s.wMk.getTranslationVector();
  out.pixel_min_m = std::numeric_limits<double>::infinity();
  const auto& samples = s.path.samples;
  for (const interfaces::fixtures::PathSample& smp : samples) {
    const vpTranslationVector n = s.surface.normal_at(smp.p_w);
    out.radial_max_m =
        std::max(out.radial_max_m, std::abs((smp.p_w - c).frobeniusNorm() - s.surface.radius_m));
    const double e = std::acos(std::clamp(detail::dot(n, smp.n_w), -1.0, 1.0));
    out.normal_mean_rad += e / double(samples.size());
    out.normal_max_rad = std::max(out.normal_max_rad, e);
    const vpTranslationVector ray = eye - smp.p_w;
    const double dist = ray.frobeniusNorm(), cos_i = detail::dot(n, ray) / dist;
    const double z = (s.wMk.inverse() * smp.p_w)[2];
    const double pixel = z / s.cam.get_px() / std::max(cos_i, 1e-3);
    out.pixel_min_m = std::min(out.pixel_min_m, pixel);
    out.pixel_max_m = std::max(out.pixel_max_m, pixel);
    out.pixel_mean_m += pixel / double(samples.size());
  }
  if (!samples.empty())
    out.normal_turn_rad =
        std::acos(std::clamp(detail::dot(samples.front().n_w, samples.back().n_w), -1.0, 1.0));
  return out;
}

//! What the path's frames do towards the ball's rim: clicks along the image from the
//! ball's top towards the far silhouette, lifted by clicked_path; per sample the angle of
//! the sensor's ray to the ball's true normal (the incidence), the lifted normal's error
//! to it and the sample's distance to the sphere; and what happens to clicks beyond.
struct RimSample {
  double incidence_rad{0.0};
  double normal_error_rad{0.0};
  double radial_error_m{0.0};
};
struct RimProbe {
  //! Clicks from the top to `last_ok_rad` of arc towards the far rim, lifted.
  interfaces::fixtures::ClickedPath to_rim;
  double last_ok_rad{0.0};
  std::vector<RimSample> samples;
  //! One click more, on the rim's last pixel of depth; then one past the silhouette (on
  //! the table behind); then one on no depth (the image's corner, beyond the table).
  interfaces::fixtures::ClickedPath at_rim, past_rim, no_depth;
};

//! The rim probe of a ball scene `s` (the line's or the sinusoid's: only its sensor and
//! ball are used): clicks every `step_rad` of arc along the far half of the great circle
//! while the incidence stays under `max_incidence_rad`.
inline RimProbe probe_rim(const PathScene& s, double step_rad = 5.0 * M_PI / 180.0,
                          double max_incidence_rad = 85.0 * M_PI / 180.0) {
  namespace fx = interfaces::fixtures;
  const BallView view = ball_view(s);
  const vpTranslationVector c = s.surface.centre_w;
  const double R = s.surface.radius_m;
  const vpTranslationVector eye = s.wMk.getTranslationVector();
  // The top and the far direction: the great circle of the path, beyond its end.
  const vpTranslationVector up(0.0, 0.0, 1.0);
  vpTranslationVector away = s.axis_w - up * detail::dot(s.axis_w, up);
  away = away / away.frobeniusNorm();
  const auto at = [&](double a) { return c + (up * std::cos(a) + away * std::sin(a)) * R; };
  const auto incidence = [&](const vpTranslationVector& p) {
    const vpTranslationVector n = (p - c) / R, ray = (eye - p) / (eye - p).frobeniusNorm();
    return std::acos(std::clamp(detail::dot(n, ray), -1.0, 1.0));
  };
  RimProbe out;
  std::vector<vpImagePoint> clicks;
  for (double a = 0.0; incidence(at(a)) < max_incidence_rad; a += step_rad) {
    vpImagePoint ip;
    if (!s.project(at(a), ip)) break;
    clicks.emplace_back(std::round(ip.get_i()), std::round(ip.get_j()));
    out.last_ok_rad = a;
  }
  out.to_rim = fx::clicked_path(clicks, view.cloud, view.normals, s.wMk);
  for (const fx::PathSample& smp : out.to_rim.samples) {
    RimSample r;
    const vpTranslationVector n = (smp.p_w - c) / (smp.p_w - c).frobeniusNorm();
    r.incidence_rad = incidence(smp.p_w);
    r.normal_error_rad = std::acos(std::clamp(detail::dot(n, smp.n_w), -1.0, 1.0));
    r.radial_error_m = std::abs((smp.p_w - c).frobeniusNorm() - R);
    out.samples.push_back(r);
  }
  // The rim's last pixel with depth on the image line from the last click outwards (the
  // direction of the far rim's image), and the first past it with the table's depth.
  vpImagePoint top_px;
  s.project(at(0.0), top_px);
  const double du = clicks.back().get_u() - top_px.get_u(),
               dv = clicks.back().get_v() - top_px.get_v(), dn = std::hypot(du, dv);
  vpImagePoint last_ball = clicks.back(), first_table = clicks.back();
  const vpTranslationVector c_k = s.wMk.inverse() * c;
  for (double k = 1.0; k < 200.0; k += 1.0) {
    const double u = std::round(clicks.back().get_u() + du / dn * k),
                 v = std::round(clicks.back().get_v() + dv / dn * k);
    if (u < 0 || v < 0 || u >= s.depth.getWidth() || v >= s.depth.getHeight()) break;
    const float z = s.depth[unsigned(v)][unsigned(u)];
    if (!std::isfinite(z)) continue;
    // On the ball when the pixel's point is within 1 mm of the sphere.
    const vpTranslationVector p_k((u - s.cam.get_u0()) / s.cam.get_px() * z,
                                  (v - s.cam.get_v0()) / s.cam.get_py() * z, z);
    if (std::abs((p_k - c_k).frobeniusNorm() - R) < 1e-3) {
      last_ball = vpImagePoint(v, u);
    } else {
      // Two pixels further out than the first pixel off the ball: on the table.
      first_table = vpImagePoint(std::round(v + 2.0 * dv / dn), std::round(u + 2.0 * du / dn));
      break;
    }
  }
  std::vector<vpImagePoint> more = clicks;
  more.push_back(last_ball);
  out.at_rim = fx::clicked_path(more, view.cloud, view.normals, s.wMk);
  more.back() = first_table;
  out.past_rim = fx::clicked_path(more, view.cloud, view.normals, s.wMk);
  // A click on the image's corner: beyond the table, no depth.
  std::vector<vpImagePoint> none{vpImagePoint(2, 2), clicks.front()};
  out.no_depth = fx::clicked_path(none, view.cloud, view.normals, s.wMk);
  return out;
}

//! The rim probe's samples in brief: the largest incidence, the normals' largest error
//! below and above 60° of incidence, the samples' largest distance to the sphere.
struct RimSummary {
  double incidence_max_rad{0.0};
  double normal_max_below_rad{0.0}, normal_max_above_rad{0.0};
  double radial_max_m{0.0};
  //! With the click on the rim's last pixel: the last sample's incidence and normal error.
  double rim_incidence_rad{0.0}, rim_normal_error_rad{0.0};
};
inline RimSummary summarise_rim(const RimProbe& rim, const PathScene& s) {
  RimSummary out;
  if (rim.at_rim.ok() && !rim.at_rim.samples.empty()) {
    const interfaces::fixtures::PathSample& last = rim.at_rim.samples.back();
    const vpTranslationVector n = s.surface.normal_at(last.p_w);
    const vpTranslationVector ray = s.wMk.getTranslationVector() - last.p_w;
    out.rim_incidence_rad =
        std::acos(std::clamp(detail::dot(n, ray) / ray.frobeniusNorm(), -1.0, 1.0));
    out.rim_normal_error_rad = std::acos(std::clamp(detail::dot(n, last.n_w), -1.0, 1.0));
  }
  for (const RimSample& r : rim.samples) {
    out.incidence_max_rad = std::max(out.incidence_max_rad, r.incidence_rad);
    double& worst =
        r.incidence_rad < M_PI / 3.0 ? out.normal_max_below_rad : out.normal_max_above_rad;
    worst = std::max(worst, r.normal_error_rad);
    out.radial_max_m = std::max(out.radial_max_m, r.radial_error_m);
  }
  return out;
}

}  // namespace vistask::examples
