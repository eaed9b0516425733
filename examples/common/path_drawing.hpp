#pragma once
//! \file path_drawing.hpp
//! The path-fixture drawing of thesis chapter 6, wired for the examples and the study: a
//! dynamic WAM with a pen (robots::pen_tool, behind its wrist sensor) over a plane of
//! paper, the remote RGB-D sensor looking at it, the path clicked on the sensor's image
//! and lifted by fixtures::clicked_path, the simulated operator (fixtures/operator_model)
//! and one of the four configurations of the study (thesis §6.2, Fig. 6.2):
//!   uni     the operator's thumb on the gamepad, whose deflection is a force on the pen
//!           (τ = g(q) + fJtᵀ [F − D ẋ; −K_o e_o − D_o ω]), no fixture;
//!   uni-VF  the Cartesian fixture (fixtures/cartesian_fixture) in torque mode, the
//!           gamepad's velocity giving its tangential drive (v_d = velocity · t̂);
//!   bi      the operator's hand on the master, a second dynamic WAM coupled joint to
//!           joint to the remote one with force feedback (fixtures/master), no fixture;
//!   bi-VF   the same, with the fixture's wrench added on the remote WAM, its tangential
//!           drive the master handle's velocity.
//! Everything is seeded: the operator's tremor (PathDrawingParams::op.seed); the scene
//! has no noise. One drawing is a few seconds of simulated time at 1 kHz.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpImagePoint.h>
#include <visp3/core/vpRGBa.h>
#include <visp3/core/vpThetaUVector.h>

#include <vistask/core/error.hpp>
#include <vistask/core/look_at.hpp>
#include <vistask/interfaces/fixtures/cartesian_fixture.hpp>
#include <vistask/interfaces/fixtures/clicked_path.hpp>
#include <vistask/interfaces/fixtures/gamepad.hpp>
#include <vistask/interfaces/fixtures/master.hpp>
#include <vistask/interfaces/fixtures/metrics.hpp>
#include <vistask/interfaces/fixtures/operator_model.hpp>
#include <vistask/perception/cloud.hpp>
#include <vistask/perception/normals.hpp>
#include <vistask/robots/arms/arm_models.hpp>
#include <vistask/robots/arms/kinematics.hpp>
#include <vistask/robots/dynamics/dynamic_arm.hpp>
#include <vistask/robots/dynamics/dynamic_world.hpp>
#include <vistask/robots/dynamics/joint_control.hpp>
#include <vistask/robots/dynamics/pen_trace.hpp>
#include <vistask/robots/dynamics/tool_model.hpp>
#include <vistask/robots/dynamics/wrist_sensor.hpp>

namespace vistask::examples {

namespace detail {
inline double dot(const vpTranslationVector& a, const vpTranslationVector& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
}  // namespace detail

//! The four configurations of the study.
enum class DrawingConfig { Uni, UniVF, Bi, BiVF };
inline const char* to_string(DrawingConfig c) {
  switch (c) {
    case DrawingConfig::Uni:
      return "uni";
    case DrawingConfig::UniVF:
      return "uni-VF";
    case DrawingConfig::Bi:
      return "bi";
    case DrawingConfig::BiVF:
      return "bi-VF";
  }
  return "?";
}
inline bool has_fixture(DrawingConfig c) {
  return c == DrawingConfig::UniVF || c == DrawingConfig::BiVF;
}
inline bool is_bilateral(DrawingConfig c) {
  return c == DrawingConfig::Bi || c == DrawingConfig::BiVF;
}
inline const std::vector<DrawingConfig>& all_configs() {
  static const std::vector<DrawingConfig> all{DrawingConfig::Uni, DrawingConfig::UniVF,
                                              DrawingConfig::Bi, DrawingConfig::BiVF};
  return all;
}

//! The thesis's two paths: a line and a sinusoid, on the plane.
enum class PathShape { Line, Sinusoid };
inline const char* to_string(PathShape s) {
  return s == PathShape::Line ? "line" : "sinusoid";
}

struct PathDrawingParams {
  //! The path's extent along its axis [m] (the axis runs away from the arm's base, from
  //! where the pen starts): 6 cm, short enough for a few seconds of drawing at 2 cm/s.
  double length_m{0.06};
  //! The sinusoid's amplitude and wavelength [m]: 1 cm and 4 cm (slopes up to 58°).
  double amplitude_m{0.01};
  double wavelength_m{0.04};
  //! The sinusoid is clicked every this along its axis [m] (the line at its two ends).
  double click_step_m{0.005};
  //! The pen starts this far above the paper [m].
  double lift_m{0.005};
  //! The paper's Coulomb friction: 0.1, a felt pen on coated paper (as the fixture tests);
  //! make_path_scene gives it to the scene's surface.
  double friction{0.1};
  //! The remote RGB-D sensor: this far from the path's middle [m], tilted this much from
  //! the paper's normal towards the arm's base [rad] (the operator watches its image, so a
  //! path along its line of sight is seen compressed, fixtures/operator_model.hpp).
  double sensor_distance_m{0.8};
  double sensor_tilt_rad{M_PI / 6.0};
  unsigned image_width{640}, image_height{480};
  double focal_px{600.0};
  //! The operator (wMv is set to the sensor's pose; the seed is the operator's tremor).
  interfaces::fixtures::OperatorParams op;
  //! The uni remote's Cartesian damping [N s/m] and orientation stiffness and damping
  //! [N m/rad, N m s/rad]: what the simulated WAM's light wrist takes at 1 kHz
  //! (docs/fixtures.md, "The simulated operator"); the gamepad is scaled to match.
  double remote_damping{40.0};
  double remote_orientation_k{7.0};
  double remote_orientation_d{0.05};
  //! uni-VF: the fixture's null-space joint damping on the 7-joint WAM [N m s/rad].
  double null_damping{0.5};
  //! bi-VF: the fixture's tangential drive is the master handle's velocity through a
  //! first-order low-pass of this cut-off [Hz] (the raw velocity's backward difference, the
  //! tangential law's K_dt v̇_d, shook the light wrist: force spread 14.6 N and 3 losses of
  //! contact on the line, measured); the null space is left to the coupling, whose joint PD
  //! holds the slave's elbow to the master's (the null-space damping added to the
  //! coupling's gave a spread of 11.1 N and 2 losses on the sinusoid).
  double drive_filter_hz{10.0};
  //! The fixture (Table 6.1's gains, F₀ = 4 N).
  interfaces::fixtures::CartesianFixtureParams fixture;
  //! A calibration error of the remote sensor (the study's): the fixture's path is lifted
  //! through the sensor pose D wMk instead of the true wMk, so that it lands moved by the
  //! rigid motion D of w (moved_path). Unset: the true pose. The operator still sees the
  //! path where it was clicked, on the sensor's image, and the error is measured to the
  //! intended curve.
  std::optional<vpHomogeneousMatrix> calibration_error_w;
  //! A drawing not done by then is stopped [s of simulated time].
  double max_time_s{15.0};
  //! After the operator's Done the drawing runs on this long [s], >= 0, their hands holding
  //! still (the gamepad centred, the hand's intended position kept), so that the tip's speed
  //! profile ends at rest: SPARC is defined from rest to rest, and a profile cut while the
  //! pen moves is made less smooth by the cut. The force and the losses of contact are
  //! measured up to Done. 0: the drawing ends at Done (example 13).
  double settle_s{0.0};
  //! The samples kept for the plots, the trace and the measures [Hz].
  double record_hz{100.0};

  //! Throws vistask::Error naming the bad value.
  void validate() const {
    const auto positive = [](double v, const char* name) {
      if (!(std::isfinite(v) && v > 0.0))
        throw Error(std::string("PathDrawingParams.") + name + " = " + format_value(v) +
                    ": must be finite and > 0");
    };
    positive(length_m, "length_m");
    positive(amplitude_m, "amplitude_m");
    positive(wavelength_m, "wavelength_m");
    positive(click_step_m, "click_step_m");
    positive(lift_m, "lift_m");
    positive(sensor_distance_m, "sensor_distance_m");
    positive(focal_px, "focal_px");
    positive(remote_damping, "remote_damping");
    positive(max_time_s, "max_time_s");
    if (!(std::isfinite(settle_s) && settle_s >= 0.0))
      throw Error("PathDrawingParams.settle_s = " + format_value(settle_s) + ": must be >= 0");
    positive(record_hz, "record_hz");
    positive(drive_filter_hz, "drive_filter_hz");
    if (!(std::isfinite(friction) && friction >= 0.0))
      throw Error("PathDrawingParams.friction = " + format_value(friction) + ": must be >= 0");
    if (!(std::isfinite(sensor_tilt_rad) && std::abs(sensor_tilt_rad) < 1.2))
      throw Error("PathDrawingParams.sensor_tilt_rad = " + format_value(sensor_tilt_rad) +
                  ": must be within ±1.2 rad");
    if (image_width < 16 || image_height < 16)
      throw Error("PathDrawingParams.image_width x image_height = " + std::to_string(image_width) +
                  " x " + std::to_string(image_height) + ": must be at least 16 x 16");
    op.validate();
    fixture.validate();
  }
};

//! The WAM's start: the pen pointing down over the floor of its workspace, turned about
//! its axis so that y_t runs along the path (the fixture tests' pose).
inline vpColVector path_drawing_start_q() {
  return vpColVector(std::vector<double>{0.0, 0.5, 0.0, 1.8, 0.0, 0.8, M_PI / 2});
}

//! The pen's tip fMt at path_drawing_start_q(), from the dynamic WAM's kinematics.
inline vpHomogeneousMatrix path_drawing_start_tip() {
  robots::DynamicWorld world;
  robots::DynamicArm arm(world, robots::barrett_wam_dynamics(), path_drawing_start_q());
  arm.attach_tool(robots::pen_tool());
  return arm.fMt();
}

//! The WAM with the pen can take the tool pose wMt (w the WAM's base frame), up to its roll
//! about the pen's axis, which the fixture leaves free (orientation gains diag(7, 7, 0),
//! Table 6.1), and with the axis within `max_tilt_rad` of z_t, which its orientation spring
//! yields (example 14 drew the ball's far end with the pen up to 4.6° off the normal, the
//! wrist on its limit). Its inverse kinematics on the DH model (robots::solve_ik, within
//! the joint limits): the axis z_t, then tilted by half and all of max_tilt_rad in eight
//! directions; for each, the roll of the last pose taken, the pose's own and rolls 30°
//! apart; each from the last solution (so that a path checked in drawing order is taken by
//! continuous joints) and then from q_seed (the damped Gauss-Newton steps can stall from a
//! seed near the joint limits). For fixtures::check_reach.
inline interfaces::fixtures::ToolPoseReachable wam_pen_reach(
    vpColVector q_seed = path_drawing_start_q(), double max_tilt_rad = 10.0 * M_PI / 180.0) {
  struct State {
    robots::DhKinematics arm = robots::barrett_wam();
    vpColVector seed, q;
    double roll{0.0};
  };
  auto st = std::make_shared<State>();
  st->seed = q_seed;
  st->q = std::move(q_seed);
  const vpHomogeneousMatrix tMe = robots::pen_tool().eMt.inverse();
  std::vector<vpHomogeneousMatrix> tilts{vpHomogeneousMatrix()};
  for (double tilt : {0.5 * max_tilt_rad, max_tilt_rad})
    for (int k = 0; k < 8; ++k) {
      const double a = k * M_PI / 4.0;
      tilts.emplace_back(0.0, 0.0, 0.0, tilt * std::cos(a), tilt * std::sin(a), 0.0);
    }
  // From a seed on the path (the last pose's solution) the steps converge in a few tens
  // of iterations; a candidate that has not converged by then is left for the next.
  constexpr unsigned kIterations = 60;
  std::vector<double> turns{0.0};  // the pose's own roll, then 30° apart
  for (int k = 1; k <= 6; ++k) {
    turns.push_back(k * M_PI / 6.0);
    if (k < 6) turns.push_back(-k * M_PI / 6.0);
  }
  return [st, tMe, tilts, turns](const vpHomogeneousMatrix& wMt) {
    const auto take = [&](const vpHomogeneousMatrix& tilt, const vpColVector& seed, double roll) {
      const vpHomogeneousMatrix turn(0.0, 0.0, 0.0, 0.0, 0.0, roll);
      const std::optional<vpColVector> q =
          robots::solve_ik(st->arm, wMt * tilt * turn * tMe, seed, kIterations);
      if (!q) return false;
      st->q = *q;
      st->roll = roll;
      return true;
    };
    for (const vpHomogeneousMatrix& tilt : tilts)
      for (const vpColVector* seed : {&st->q, &st->seed}) {
        const vpColVector from = *seed;  // take() moves st->q
        if (take(tilt, from, st->roll)) return true;
        for (double roll : turns)
          if (take(tilt, from, roll)) return true;
      }
    return false;
  };
}

//! The shapes and configurations named on a command line ("line", "sinusoid"; "uni", "uni-VF",
//! "bi", "bi-VF"), in their order; unknown names are left out (CLI11 checks them).
inline std::vector<PathShape> shapes_named(const std::vector<std::string>& names) {
  std::vector<PathShape> out;
  for (const std::string& n : names)
    for (PathShape s : {PathShape::Line, PathShape::Sinusoid})
      if (n == to_string(s)) out.push_back(s);
  return out;
}
inline std::vector<DrawingConfig> configs_named(const std::vector<std::string>& names) {
  std::vector<DrawingConfig> out;
  for (const std::string& n : names)
    for (DrawingConfig c : all_configs())
      if (n == to_string(c)) out.push_back(c);
  return out;
}

//! The surface drawn on, as draw_path puts it into the world: a plane (the paper) or a
//! ball, with its outward normal at a point.
struct DrawingSurface {
  enum class Kind { Plane, Ball };
  Kind kind{Kind::Plane};
  //! The body's name in the world.
  std::string name{"paper"};
  //! A plane: the pose of its frame s in w (z_s its normal, out of the surface) and its
  //! extent along x_s and y_s [m].
  vpHomogeneousMatrix wMs;
  double size_x_m{0.4}, size_y_m{0.4};
  //! A ball: its centre in w and its radius [m].
  vpTranslationVector centre_w{0.0, 0.0, 0.0};
  double radius_m{0.0};
  //! Coulomb friction.
  double friction{0.1};

  //! The outward unit normal at p_w, a point on or near the surface (the ball's radial
  //! direction through it).
  vpTranslationVector normal_at(const vpTranslationVector& p_w) const {
    if (kind == Kind::Plane) {
      const vpRotationMatrix R = wMs.getRotationMatrix();
      return vpTranslationVector(R[0][2], R[1][2], R[2][2]);
    }
    const vpTranslationVector d = p_w - centre_w;
    return d / d.frobeniusNorm();
  }
  //! Puts the surface into `world` as a fixed body.
  void add_to(robots::DynamicWorld& world) const {
    if (kind == Kind::Plane)
      world.add_plane(name, wMs, size_x_m, size_y_m, friction);
    else
      world.add_ball(name, centre_w, radius_m, friction);
  }
};

//! The scene: the surface, the sensor's image, the clicks and the clicked path, and the
//! ground truth (the intended curve).
struct PathScene {
  PathShape shape{PathShape::Line};
  //! What is drawn on: the paper (make_path_scene) or a ball (ball_drawing.hpp).
  DrawingSurface surface;
  //! The path's start (under the pen), its axis and across it on the surface (on a ball:
  //! the tangent of the great circle the path runs along, at the start), the surface's
  //! normal at the start (the paper's: up), in w.
  vpTranslationVector start_w, axis_w, across_w, normal_w{0.0, 0.0, 1.0};
  double plane_z{0.0};
  //! The path's extent along its axis [m] (on a ball, the arc along the great circle).
  double length_m{0.0}, amplitude_m{0.0}, wavelength_m{0.0};
  //! The sensor k: its pose, intrinsics and its colour and depth images.
  vpHomogeneousMatrix wMk;
  vpCameraParameters cam;
  vpImage<vpRGBa> colour;
  vpImage<float> depth;
  //! The operator's clicks on the image and their lift.
  std::vector<vpImagePoint> clicks;
  interfaces::fixtures::ClickedPath path;
  //! The intended curve, 0.5 mm apart along the axis.
  std::vector<vpTranslationVector> truth;
  //! The arm's start (and the master's), the pen over the path's start; empty:
  //! path_drawing_start_q().
  vpColVector start_q;

  //! The intended curve's point x along the axis [m]. On a ball, x and the offset across
  //! are arcs: along the great circle through start_w with tangent axis_w, and across it
  //! along the meridian of across_w.
  vpTranslationVector curve(double x) const {
    const double y =
        shape == PathShape::Line ? 0.0 : amplitude_m * std::sin(2.0 * M_PI * x / wavelength_m);
    if (surface.kind == DrawingSurface::Kind::Ball) {
      const double R = surface.radius_m, a = x / R, b = y / R;
      return surface.centre_w + (normal_w * (std::cos(b) * std::cos(a)) +
                                 axis_w * (std::cos(b) * std::sin(a)) + across_w * std::sin(b)) *
                                    R;
    }
    return start_w + axis_w * x + across_w * y;
  }
  //! A point's coordinates on the paper: along the axis and across it [m] (on a ball, the
  //! arcs of curve(): the inverse of its map, for a point on or near the ball).
  std::pair<double, double> on_paper(const vpTranslationVector& p) const {
    if (surface.kind == DrawingSurface::Kind::Ball) {
      const vpTranslationVector d = surface.normal_at(p);
      const double R = surface.radius_m;
      return {R * std::atan2(detail::dot(d, axis_w), detail::dot(d, normal_w)),
              R * std::asin(std::clamp(detail::dot(d, across_w), -1.0, 1.0))};
    }
    const vpTranslationVector d = p - start_w;
    return {detail::dot(d, axis_w), detail::dot(d, across_w)};
  }
  //! A point's pixel in the sensor's image (nullopt behind it).
  bool project(const vpTranslationVector& p_w, vpImagePoint& ip) const {
    const vpTranslationVector p = wMk.inverse() * p_w;
    if (p[2] <= 1e-6) return false;
    ip.set_uv(cam.get_u0() + cam.get_px() * p[0] / p[2], cam.get_v0() + cam.get_py() * p[1] / p[2]);
    return true;
  }
};

//! The scene of `shape` for a pen whose tip is at fMt (the arm's start): the paper lift_m
//! under the tip, the path from under it away from the base, the sensor ray-cast onto the
//! paper (white, 0.4 m square, on a grey table at the same height), the clicks where the
//! intended curve projects (to the nearest pixel, as a person clicks), lifted by
//! fixtures::clicked_path. Throws vistask::Error when the clicks cannot be lifted.
inline PathScene make_path_scene(const vpHomogeneousMatrix& fMt, PathShape shape,
                                 const PathDrawingParams& p) {
  p.validate();
  PathScene s;
  s.shape = shape;
  s.length_m = p.length_m;
  s.amplitude_m = p.amplitude_m;
  s.wavelength_m = p.wavelength_m;
  s.start_w = fMt.getTranslationVector();
  s.plane_z = s.start_w[2] - p.lift_m;
  s.start_w[2] = s.plane_z;
  vpTranslationVector axis(s.start_w[0], s.start_w[1], 0.0);
  s.axis_w = axis / axis.frobeniusNorm();
  s.across_w = vpTranslationVector::cross(s.normal_w, s.axis_w);
  const vpTranslationVector middle = s.start_w + s.axis_w * (0.5 * p.length_m);
  s.surface.wMs = vpHomogeneousMatrix(middle[0], middle[1], s.plane_z, 0, 0, 0);
  s.surface.friction = p.friction;
  const vpTranslationVector eye =
      middle + (s.normal_w * std::cos(p.sensor_tilt_rad) - s.axis_w * std::sin(p.sensor_tilt_rad)) *
                   p.sensor_distance_m;
  s.wMk = look_at(eye, middle, s.axis_w);
  s.cam = vpCameraParameters(p.focal_px, p.focal_px, 0.5 * (p.image_width - 1.0),
                             0.5 * (p.image_height - 1.0));
  const unsigned W = p.image_width, H = p.image_height;
  s.depth.resize(H, W, std::numeric_limits<float>::quiet_NaN());
  s.colour.resize(H, W, vpRGBa(90, 90, 90, 255));
  const vpRotationMatrix wRk = s.wMk.getRotationMatrix();
  const vpTranslationVector o = s.wMk.getTranslationVector();
  for (unsigned v = 0; v < H; ++v)
    for (unsigned u = 0; u < W; ++u) {
      const vpTranslationVector r_k((u - s.cam.get_u0()) / s.cam.get_px(),
                                    (v - s.cam.get_v0()) / s.cam.get_py(), 1.0);
      const vpTranslationVector r_w = wRk * r_k;
      if (r_w[2] >= -1e-9) continue;
      const double t = (s.plane_z - o[2]) / r_w[2];  // depth along z_k (r_k's z is 1)
      if (!(t > 0.0)) continue;
      s.depth[v][u] = float(t);
      const vpTranslationVector x = o + r_w * t - middle;
      const bool paper = std::abs(x[0]) < 0.2 && std::abs(x[1]) < 0.2;
      s.colour[v][u] = paper ? vpRGBa(235, 235, 228, 255) : vpRGBa(120, 110, 100, 255);
    }
  const perception::OrganisedCloud cloud = perception::cloud_from_depth(s.depth, s.colour, s.cam);
  const perception::NormalImage normals = perception::integral_image_normals(cloud, {});
  const double step = shape == PathShape::Line ? p.length_m : p.click_step_m;
  for (double x = 0.0; x <= p.length_m + 1e-9; x += step) {
    vpImagePoint ip;
    if (!s.project(s.curve(x), ip))
      throw Error("make_path_scene: the path's point " + format_value(x) +
                  " m along it is behind the sensor");
    s.clicks.emplace_back(std::round(ip.get_i()), std::round(ip.get_j()));
  }
  s.path = interfaces::fixtures::check_reach(
      interfaces::fixtures::clicked_path(s.clicks, cloud, normals, s.wMk), wam_pen_reach());
  if (!s.path.ok())
    throw Error("make_path_scene: the clicked " + std::string(to_string(shape)) +
                " was not lifted: " + s.path.reason);
  for (double x = 0.0; x <= p.length_m + 1e-9; x += 0.0005) s.truth.push_back(s.curve(x));
  return s;
}

//! `path` lifted through a sensor pose wrong by D (D wMk for wMk): every sample moved by the
//! rigid motion D of w, its frame turned with it. The lift itself happens in the sensor's
//! frame, so this is the path clicked_path would give through D wMk.
inline interfaces::fixtures::ClickedPath moved_path(const interfaces::fixtures::ClickedPath& path,
                                                    const vpHomogeneousMatrix& D) {
  interfaces::fixtures::ClickedPath out = path;
  const vpRotationMatrix R = D.getRotationMatrix();
  for (vpTranslationVector& c : out.clicks_w) c = D * c;
  for (interfaces::fixtures::PathSample& s : out.samples) {
    s.p_w = D * s.p_w;
    s.n_w = R * s.n_w;
    s.t_w = R * s.t_w;
    s.s_w = R * s.s_w;
    s.wRt = R * s.wRt;
  }
  return out;
}

//! One recorded sample of a drawing.
struct DrawingSample {
  double t{0.0};              //!< [s]
  vpTranslationVector tip_w;  //!< the pen's tip [m]
  double force_n{0.0};        //!< the surface's push on the pen along its normal [N]
  double side_m{0.0};         //!< the tip's distance to the intended curve [m]
  double tilt_rad{0.0};       //!< the pen's axis z_t to the surface's −n̂ at the tip [rad]
  interfaces::fixtures::OperatorStatus status{interfaces::fixtures::OperatorStatus::Waiting};
};

//! What a drawing gave: fixtures/metrics.hpp's measures from the first touch on.
struct DrawingResult {
  DrawingConfig config{DrawingConfig::Uni};
  PathShape shape{PathShape::Line};
  bool touched{false};
  //! The operator said Done (at the path's end, or stopped short of it) before max_time_s.
  bool done{false};
  //! From the first touch to Done (or to the run's end) [s].
  double time_s{0.0};
  //! The drawn line (the pen's trace on the paper) against the intended curve.
  interfaces::fixtures::TrajectoryError error;
  //! How far along the intended curve's axis the drawn line reached [m].
  double reached_m{0.0};
  std::size_t losses{0};
  std::size_t strokes{0};
  //! SPARC of the tip's speed from the first touch to the end.
  double sparc{0.0};
  double force_mean_n{0.0}, force_sd_n{0.0};
  //! The pen's axis to the surface's −n̂ at the tip, from the first touch to the end [rad].
  double tilt_mean_rad{0.0}, tilt_max_rad{0.0};
  //! The pen's trace, and the samples at record_hz from the start.
  std::vector<vpTranslationVector> drawn_w;
  std::vector<DrawingSample> samples;
  //! The first joint-torque or coupling problem, if any.
  std::string note;
};

namespace detail {

inline vpTranslationVector top3(const vpColVector& v) {
  return vpTranslationVector(v[0], v[1], v[2]);
}

//! The uni remote: a Cartesian force controller about gravity compensation, holding the
//! pen's start orientation fRt_held (docs/fixtures.md, the operators' test wiring).
inline vpColVector cartesian_force_torque(const robots::DynamicArm& arm,
                                          const vpTranslationVector& force_f,
                                          const vpRotationMatrix& fRt_held,
                                          const PathDrawingParams& p) {
  const vpMatrix J = arm.fJt();
  const vpColVector twist = J * arm.qdot();
  const vpThetaUVector tu(arm.fMt().getRotationMatrix() * fRt_held.t());
  vpColVector F(6, 0.0);
  for (unsigned i = 0; i < 3; ++i) {
    F[i] = force_f[i] - p.remote_damping * twist[i];
    F[3 + i] = -p.remote_orientation_k * tu[i] - p.remote_orientation_d * twist[3 + i];
  }
  return robots::gravity_compensation(arm) + J.t() * F;
}

}  // namespace detail

//! One drawing of `scene`'s path in `config` by the operator of p.op (its seed). Never
//! throws on the run itself; invalid params throw vistask::Error.
inline DrawingResult draw_path(DrawingConfig config, const PathScene& scene,
                               const PathDrawingParams& p) {
  namespace fx = interfaces::fixtures;
  p.validate();
  DrawingResult r;
  r.config = config;
  r.shape = scene.shape;

  robots::DynamicWorld world, master_world;
  const vpColVector q0 = scene.start_q.size() > 0 ? scene.start_q : path_drawing_start_q();
  robots::DynamicArm arm(world, robots::barrett_wam_dynamics(), q0);
  arm.attach_tool(robots::pen_tool());
  scene.surface.add_to(world);
  std::optional<robots::DynamicArm> master;
  if (is_bilateral(config)) {
    master.emplace(master_world, robots::barrett_wam_dynamics(), q0);
  }
  const vpHomogeneousMatrix eMt = arm.tool().eMt;
  const fx::BilateralCoupling coupling;

  fx::OperatorParams op_params = p.op;
  op_params.wMv = scene.wMk;
  op_params.dt_s = arm.params().time_step;
  fx::SimulatedOperator op(op_params);
  op.set_path(fx::seen_path(scene.path));
  fx::OperatorHand hand(fx::HandParams{}, arm.params().time_step);

  fx::GamepadParams pad_params;
  pad_params.wRg = vpRotationMatrix();  // the sticks in the base's axes
  if (config == DrawingConfig::Uni)     // its full force over its full speed is the remote's D
    pad_params.full_speed_mps = pad_params.full_force_n / p.remote_damping;
  const fx::Gamepad pad(pad_params);
  std::optional<fx::CartesianFixture> fixture;
  if (has_fixture(config)) {
    fx::CartesianFixtureParams fp = p.fixture;
    fixture.emplace(
        p.calibration_error_w ? moved_path(scene.path, *p.calibration_error_w) : scene.path, fp);
  }

  const vpRotationMatrix R0 = arm.fMt().getRotationMatrix();
  const double dt = arm.params().time_step;
  const int record_every = std::max(1, int(std::lround(1.0 / (p.record_hz * dt))));
  robots::PenTrace trace;
  vpTranslationVector drive_w(0.0, 0.0, 0.0);
  std::vector<vpTranslationVector> tips;
  std::vector<double> force, tilt;
  double t_touch = -1.0, t_done = -1.0;
  const auto handle_jacobian = [&]() {
    return fx::handle_jacobian(master->fJe(), master->fMe(), eMt);
  };
  for (int k = 0; k * dt < p.max_time_s; ++k) {
    const double t = k * dt;
    const vpHomogeneousMatrix fMt = arm.fMt();
    fx::OperatorCommand c = op.follow(t, fMt.getTranslationVector());
    if (c.status == fx::OperatorStatus::Done || t_done >= 0.0) {
      if (t_done < 0.0) t_done = t;
      if (t - t_done >= p.settle_s) break;
      c = fx::OperatorCommand{};  // the hands held still
      c.status = fx::OperatorStatus::Done;
    }
    vpColVector tau;
    vpTranslationVector handle_velocity(0.0, 0.0, 0.0);
    if (!is_bilateral(config)) {
      const fx::GamepadCommand g = pad.read(fx::gamepad_axes(c, pad.params()));
      if (!fixture) {
        tau = detail::cartesian_force_torque(arm, g.force_w, R0, p);
      } else {
        fx::FixtureInput in;
        in.wMt = fMt;
        const vpMatrix J = arm.fJt();
        in.v_w = J * arm.qdot();
        in.wrench_t = robots::change_wrench_frame(arm.sensor_wrench_e(), eMt);
        in.command.velocity_w = g.velocity_w;
        const fx::FixtureOutput out = fixture->update(in, dt);
        if (!out.ok() && r.note.empty()) r.note = out.reason;
        tau = fx::fixture_joint_torque(J, out.wrench_w, arm.gravity_torque(), arm.qdot(),
                                       p.null_damping)
                  .tau;
      }
    } else {
      const vpMatrix Jh = handle_jacobian();
      const vpTranslationVector handle = (master->fMe() * eMt).getTranslationVector();
      handle_velocity = detail::top3(Jh * master->qdot());
      const vpTranslationVector f_hand = hand.force(c, handle, handle_velocity);
      const fx::CouplingTorques ct =
          coupling.torques({master->q(), master->qdot()}, {arm.q(), arm.qdot()});
      if (!ct.ok() && r.note.empty()) r.note = ct.reason;
      vpColVector F(6, 0.0);
      for (unsigned i = 0; i < 3; ++i) F[i] = f_hand[i];
      master->set_torque(robots::gravity_compensation(*master) + ct.master_tau + Jh.t() * F);
      tau = robots::gravity_compensation(arm) + ct.slave_tau;
      if (fixture) {
        fx::FixtureInput in;
        in.wMt = fMt;
        const vpMatrix J = arm.fJt();
        in.v_w = J * arm.qdot();
        in.wrench_t = robots::change_wrench_frame(arm.sensor_wrench_e(), eMt);
        // The drive is the handle's velocity, low-passed: its backward difference (the
        // tangential law's v̇_d) at 1 kHz of the raw velocity shakes the light wrist.
        const double a = dt / (dt + 1.0 / (2.0 * M_PI * p.drive_filter_hz));
        drive_w = drive_w * (1.0 - a) + handle_velocity * a;
        in.command.velocity_w = drive_w;
        const fx::FixtureOutput out = fixture->update(in, dt);
        if (!out.ok() && r.note.empty()) r.note = out.reason;
        tau +=
            fx::fixture_joint_torque(J, out.wrench_w, vpColVector(arm.dof(), 0.0), arm.qdot(), 0.0)
                .tau;
      }
      master->step();
    }
    arm.set_torque(tau);
    arm.step();
    trace.record(world);
    const vpTranslationVector f_contact =
        arm.fMe().getRotationMatrix() * detail::top3(arm.contact_wrench_e());
    const vpTranslationVector n_w = scene.surface.normal_at(arm.fMt().getTranslationVector());
    const double f_n = detail::dot(f_contact, n_w);
    if (t_touch < 0.0 && f_n > 0.5) t_touch = arm.time();
    if ((k + 1) % record_every == 0) {
      DrawingSample smp;
      smp.t = arm.time();
      smp.tip_w = arm.fMt().getTranslationVector();
      smp.force_n = f_n;
      smp.side_m = fx::distance_to_polyline(smp.tip_w, scene.truth);
      const vpRotationMatrix R = arm.fMt().getRotationMatrix();
      smp.tilt_rad = std::acos(
          std::clamp(-(R[0][2] * n_w[0] + R[1][2] * n_w[1] + R[2][2] * n_w[2]), -1.0, 1.0));
      smp.status = c.status;
      r.samples.push_back(smp);
      if (t_touch >= 0.0) {
        tips.push_back(smp.tip_w);
        if (t_done < 0.0) {
          force.push_back(f_n);
          tilt.push_back(smp.tilt_rad);
        }
      }
    }
  }
  r.done = t_done >= 0.0;
  r.touched = t_touch >= 0.0;
  r.time_s = r.touched ? (r.done ? t_done : arm.time()) - t_touch : 0.0;
  for (const robots::TracePoint& tp : trace.points()) r.drawn_w.push_back(tp.point_f);
  r.strokes = trace.strokes().size();
  if (!r.drawn_w.empty()) {
    r.error = fx::trajectory_error(r.drawn_w, scene.truth);
    for (const vpTranslationVector& d : r.drawn_w)
      r.reached_m = std::max(r.reached_m, scene.on_paper(d).first);
  }
  if (!force.empty()) {
    r.losses = fx::count_contact_losses(force, p.record_hz);
    // The force's mean and spread once the touch has settled (its first 0.3 s left out).
    const std::size_t skip = std::min(force.size() - 1, std::size_t(0.3 * p.record_hz));
    double s = 0.0, s2 = 0.0;
    for (std::size_t i = skip; i < force.size(); ++i) s += force[i], s2 += force[i] * force[i];
    const double n = double(force.size() - skip);
    r.force_mean_n = s / n;
    r.force_sd_n = std::sqrt(std::max(0.0, s2 / n - r.force_mean_n * r.force_mean_n));
  }
  for (double a : tilt) {
    r.tilt_mean_rad += a / double(tilt.size());
    r.tilt_max_rad = std::max(r.tilt_max_rad, a);
  }
  if (tips.size() > 2) {
    const std::vector<double> v = fx::speed_profile(tips, p.record_hz);
    if (std::any_of(v.begin(), v.end(), [](double x) { return x > 0.0; }))
      r.sparc = fx::sparc(v, p.record_hz);
  }
  return r;
}

}  // namespace vistask::examples
