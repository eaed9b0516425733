#pragma once
//! \file image_fixture_drawing.hpp
//! The image-space path fixture (fixtures/image_fixture.hpp) wired on the dynamic WAM with a
//! pen, for its tests and the teleoperation study: the WAM behind its joint-velocity drive
//! (1 kHz computed torque under 25 Hz servo periods, the joint loop's stiffness floored at
//! Table 6.1's WAM gains, as the display compliant world does), a table under the pen, a
//! stereo eye-to-hand rig seeing the pen's tip and a point up its axis with seeded pixel
//! noise, and the path clicked in both images. `draw_with_image_fixture` runs the fixture's
//! stage in the servo loop's admittance mode, uncalibrated (Broyden), with the operator's
//! velocity command asked for every servo cycle.
//!
//! The path lies on the table, `length_m` along `axis_w` from `lead_m` behind the pen's
//! start (the tip must start past the path's first point: before it, the distance is to
//! that vertex, whose gradient lies along the path, and the fixture leaves no motion along
//! it), a line or a sinusoid across it of `amplitude_m` and `wavelength_m` in phase 0 under
//! the pen. The rig: two 800 px cameras, 0.55 m to the side of the path's middle (across),
//! 0.3 m either way along it, 0.65 m up, looking at its middle; their true poses are the
//! nominal ones times `rig_offset` (a rig standing where its calibration does not say: the
//! fixture never reads either).

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <visp3/core/vpHomogeneousMatrix.h>

#include <vistask/core/error.hpp>
#include <vistask/core/look_at.hpp>
#include <vistask/interfaces/fixtures/image_fixture.hpp>
#include <vistask/robots/arms/arm_models.hpp>
#include <vistask/robots/arms/dh_kinematics.hpp>
#include <vistask/robots/arms/joint_drive.hpp>
#include <vistask/robots/arms/simulated_arm.hpp>
#include <vistask/robots/cameras/camera_rig.hpp>
#include <vistask/robots/cameras/marker.hpp>
#include <vistask/robots/cameras/pixel_noise.hpp>
#include <vistask/robots/dynamics/arm_models.hpp>
#include <vistask/robots/dynamics/dynamic_joint_drive.hpp>
#include <vistask/robots/dynamics/dynamic_world.hpp>
#include <vistask/robots/dynamics/tool_model.hpp>
#include <vistask/vs/servo_loop.hpp>

#include "recording_drive.hpp"

namespace vistask::examples {

//! The two paths of the drawing tasks.
enum class ImagePathShape { Line, Sinusoid };

struct ImageDrawingParams {
  //! The WAM's start: the pen pointing down (the fixture tests' pose).
  vpColVector q0{std::vector<double>{0.0, 0.5, 0.0, 1.8, 0.0, 0.8, 0.0}};
  //! The path's direction on the table and the direction of the sinusoid's excursion, unit,
  //! horizontal, in w.
  vpTranslationVector axis_w{0.0, 1.0, 0.0};
  vpTranslationVector across_w{1.0, 0.0, 0.0};
  //! The path's length from its first point [m], of which lead_m behind the pen's start.
  double length_m{0.15};
  double lead_m{0.01};
  //! The sinusoid's amplitude and wavelength [m].
  double amplitude_m{0.015};
  double wavelength_m{0.075};
  //! The sinusoid is clicked every this along its axis [m] (the line at its two ends).
  double click_step_m{0.005};
  //! True: the clicks on whole pixels, as a person clicks; false: where the path projects.
  bool whole_pixel_clicks{false};
  //! The pen's tip starts this far above the table [m]: clear of the exploratory moves
  //! (4 mm).
  double start_gap_m{0.008};
  //! The table's Coulomb friction.
  double friction{0.2};
  //! The features' pixel noise [px] and its seed.
  double noise_px{0.2};
  unsigned seed{7};
  //! The rig's true poses are the nominal ones times this.
  vpHomogeneousMatrix rig_offset;
  //! The servo period [s].
  double dt_s{0.04};
  //! The axis marker is this far up the pen from its tip [m].
  double axis_height_m{0.10};
  //! Throws vistask::Error naming the bad value.
  void validate() const {
    const auto positive = [](double v, const char* name) {
      if (!(std::isfinite(v) && v > 0.0))
        throw Error(std::string("ImageDrawingParams.") + name + " = " + format_value(v) +
                    ": must be finite and > 0");
    };
    positive(length_m, "length_m");
    positive(amplitude_m, "amplitude_m");
    positive(wavelength_m, "wavelength_m");
    positive(click_step_m, "click_step_m");
    positive(start_gap_m, "start_gap_m");
    positive(dt_s, "dt_s");
    positive(axis_height_m, "axis_height_m");
    if (!(std::isfinite(lead_m) && lead_m > 0.0 && lead_m < length_m))
      throw Error("ImageDrawingParams.lead_m = " + format_value(lead_m) +
                  ": must be > 0 and under length_m");
    if (q0.size() != 7) throw Error("ImageDrawingParams.q0: 7 joints for the WAM");
  }
};

//! The pen world: the arm, the table, the rig and the markers (the file comment).
class PenWorld {
 public:
  explicit PenWorld(const ImageDrawingParams& params = {})
      : params_((params.validate(), params)),
        drive_(std::make_shared<robots::DynamicJointDrive>(robots::barrett_wam_dynamics(),
                                                           inner_loop())),
        robot(std::make_shared<const robots::DhKinematics>(robots::barrett_wam()),
              vpHomogeneousMatrix(), params_.dt_s),
        world(drive_->arm().world()),
        arm(drive_->arm()),
        noise_(robots::PixelNoise{params_.noise_px, params_.seed}) {
    arm.attach_tool(robots::pen_tool());
    recorder_ = std::make_shared<RecordingDrive>(drive_);
    robot.set_joint_drive(recorder_);
    robot.setPosition(vpRobot::JOINT_STATE, params_.q0);
    robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
    robot.set_eMc(arm.tool().eMt);
    hold(0.2);
    start_w = arm.fMt().getTranslationVector();
    table_z = start_w[2] - params_.start_gap_m;
    const vpTranslationVector ground(start_w[0], start_w[1], table_z);
    const vpTranslationVector mid =
        ground + params_.axis_w * (0.5 * params_.length_m - params_.lead_m);
    world.add_plane("table", vpHomogeneousMatrix(mid[0], mid[1], mid[2], 0, 0, 0), 0.4, 0.4,
                    params_.friction);
    std::vector<robots::Camera> cams;
    for (int side : {-1, 1}) {
      robots::Camera c;
      c.name = side < 0 ? "left" : "right";
      c.intrinsics = vpCameraParameters(800.0, 800.0, 320.0, 240.0);
      const vpTranslationVector eye = mid + params_.across_w * 0.55 +
                                      params_.axis_w * (0.3 * side) +
                                      vpTranslationVector(0.0, 0.0, 0.65);
      c.pose = look_at(eye, mid) * params_.rig_offset;
      cams.push_back(c);
    }
    rig = std::make_unique<robots::CameraRig>(cams);
    const vpTranslationVector tip_e = arm.tool().eMt.getTranslationVector();
    markers = {{"tool_tip", robots::Attachment::EndEffector, tip_e},
               {"tool_axis", robots::Attachment::EndEffector,
                tip_e - vpTranslationVector(0.0, 0.0, params_.axis_height_m)}};
  }

  //! Holds the arm still for `seconds`.
  void hold(double seconds) {
    for (int k = 0; k < static_cast<int>(std::lround(seconds / params_.dt_s)); ++k)
      robot.setVelocity(vpRobot::JOINT_STATE, vpColVector(7, 0.0));
  }

  //! The path's point at arc `s` along its axis from its first point [m].
  vpTranslationVector curve(ImagePathShape shape, double s) const {
    const double x = shape == ImagePathShape::Sinusoid
                         ? params_.amplitude_m *
                               std::sin(2.0 * M_PI * (s - params_.lead_m) / params_.wavelength_m)
                         : 0.0;
    return vpTranslationVector(start_w[0], start_w[1], table_z) +
           params_.axis_w * (s - params_.lead_m) + params_.across_w * x;
  }

  //! The true path on the table, samples `step` apart along its axis, from `from_m` [m].
  std::vector<vpTranslationVector> path(ImagePathShape shape, double step,
                                        double from_m = 0.0) const {
    std::vector<vpTranslationVector> p;
    const double span = params_.length_m - from_m;
    const int n = std::max(1, static_cast<int>(std::lround(span / step)));
    for (int k = 0; k <= n; ++k) p.push_back(curve(shape, from_m + span * k / n));
    return p;
  }

  //! The pixel of a point of w in camera `cam`.
  vpImagePoint pixel(std::size_t cam, const vpTranslationVector& p_w) const {
    const robots::Camera& c = rig->camera(cam);
    const vpTranslationVector p = c.pose.inverse() * p_w;
    return vpImagePoint(c.intrinsics.get_v0() + c.intrinsics.get_py() * p[1] / p[2],
                        c.intrinsics.get_u0() + c.intrinsics.get_px() * p[0] / p[2]);
  }

  //! What the operator clicks in each image: the path's points (the line's two ends, the
  //! sinusoid's every click_step_m), and the table normal's vanishing point.
  std::vector<interfaces::fixtures::FixtureView> clicks(ImagePathShape shape) const {
    const std::vector<vpTranslationVector> pts =
        path(shape, shape == ImagePathShape::Line ? params_.length_m : params_.click_step_m);
    std::vector<interfaces::fixtures::FixtureView> views(2);
    for (std::size_t i = 0; i < 2; ++i) {
      for (const vpTranslationVector& p : pts) {
        vpImagePoint ip = pixel(i, p);
        if (params_.whole_pixel_clicks) ip.set_ij(std::round(ip.get_i()), std::round(ip.get_j()));
        views[i].path_px.push_back(ip);
      }
      const vpRotationMatrix cRw = rig->camera(i).pose.getRotationMatrix().inverse();
      const vpTranslationVector d = cRw * vpTranslationVector(0.0, 0.0, 1.0);
      const vpCameraParameters& K = rig->camera(i).intrinsics;
      views[i].normal_vp = vpColVector{K.get_px() * d[0] + K.get_u0() * d[2],
                                       K.get_py() * d[1] + K.get_v0() * d[2], d[2]};
    }
    return views;
  }

  //! The loop's observation: the rig's noisy pixels of the markers and the arm's own pose
  //! of the tool point (wMc); the tip erased in camera hide_tip_in if set.
  vs::Observe observe() {
    return [this](tasks::Views& views) {
      views = rig->project(arm.fMe(), markers, &noise_);
      views.set_pose("wMc", arm.fMt());
      if (hide_tip_in) views[*hide_tip_in].erase("tool_tip");
      return true;
    };
  }

  //! The table's push on the tip along its normal z_w [N], from the wrist sensor.
  double normal_force() const {
    const vpColVector w = arm.sensor_wrench_e();
    const vpRotationMatrix fRe = arm.fMe().getRotationMatrix();
    return fRe[2][0] * w[0] + fRe[2][1] * w[1] + fRe[2][2] * w[2];
  }

  //! The joint velocity last commanded to the drive.
  const vpColVector& commanded() const { return recorder_->command(); }
  const ImageDrawingParams& params() const { return params_; }

  static robots::InnerLoopParams inner_loop() {
    robots::InnerLoopParams loop;
    loop.min_stiffness = vpColVector({900.0, 2500.0, 600.0, 500.0, 50.0, 50.0, 8.0});
    loop.max_lead = 0.3;
    return loop;
  }

 private:
  ImageDrawingParams params_;
  std::shared_ptr<robots::DynamicJointDrive> drive_;
  std::shared_ptr<RecordingDrive> recorder_;

 public:
  robots::SimulatedArm robot;
  robots::DynamicWorld world;
  robots::DynamicArm& arm;
  std::unique_ptr<robots::CameraRig> rig;
  std::vector<robots::Marker> markers;
  //! The pen's tip at the start, and the table's height, in w [m].
  vpTranslationVector start_w;
  double table_z{0.0};
  std::optional<std::size_t> hide_tip_in;

 private:
  robots::NoiseSource noise_;
};

//! One servo cycle as the operator's callable sees it, before the step.
struct ImageDrawingCycle {
  double time_s{0.0};
  //! Since the first touch [s], once the pen has touched (a normal force over 2 N).
  std::optional<double> since_touch;
  vpTranslationVector tip_w;
};

//! The operator's velocity command for a cycle [m/s, in w]; nothing ends the drawing (the
//! operator is done, or the caller stops it).
using ImageDrawingOperator = std::function<std::optional<vpColVector>(const ImageDrawingCycle&)>;

//! What one drawing gave, sampled every servo cycle from the first touch on.
struct ImageDrawing {
  bool built{false};
  std::string reason;  //!< why not built, or the exploration's failure
  //! The stage's end, when it ended (else the operator stopped the drawing).
  std::optional<vs::StageResult> result;
  std::vector<vpTranslationVector> tip_w;
  std::vector<double> force_n;
  std::vector<double> progress;  //!< the fixture's, in the images (−1 when out of view)
  std::vector<double> since_touch;
  double time_in_contact{0.0};
};

//! Runs the image fixture of `shape` on `pw` (params: the fixture's) until its stage ends or
//! the operator's callable returns nothing. Never throws on the run itself.
inline ImageDrawing draw_with_image_fixture(
    PenWorld& pw, ImagePathShape shape, const ImageDrawingOperator& op,
    const interfaces::fixtures::ImageFixtureParams& params = {}) {
  namespace fx = interfaces::fixtures;
  ImageDrawing d;
  const fx::ImageFixtureBuild b =
      fx::ImageFixture::make(pw.clicks(shape), params, pw.params().dt_s);
  if (!b.ok()) {
    d.reason = b.reason;
    return d;
  }
  d.built = true;
  fx::ImageFixture& fixture = *b.fixture;
  vs::ServoLoop loop(pw.robot, pw.observe(),
                     fixture.servo_params(pw.arm.wrench_sensor(pw.arm.tool().eMt)));
  const vs::ExplorationStatus explored = fixture.prepare(loop);
  if (explored != vs::ExplorationStatus::Ok) {
    d.reason = "the exploration failed";
    d.built = false;
    return d;
  }
  loop.start(fixture.stage());
  std::optional<double> t_touch;
  for (;;) {
    ImageDrawingCycle cycle;
    cycle.time_s = loop.time();
    if (t_touch) cycle.since_touch = loop.time() - *t_touch;
    cycle.tip_w = pw.arm.fMt().getTranslationVector();
    const std::optional<vpColVector> command = op(cycle);
    if (!command) break;
    fixture.set_command(*command);
    const std::optional<vs::StageResult> r = loop.advance();
    const double f = pw.normal_force();
    if (!t_touch && f > 2.0) t_touch = loop.time();
    if (t_touch) {
      d.tip_w.push_back(pw.arm.fMt().getTranslationVector());
      d.force_n.push_back(f);
      d.since_touch.push_back(loop.time() - *t_touch);
      const tasks::Views now = pw.rig->project(pw.arm.fMe(), pw.markers);
      d.progress.push_back(fixture.progress(now).value_or(-1.0));
    }
    if (r) {
      d.result = *r;
      break;
    }
  }
  d.time_in_contact = t_touch ? loop.time() - *t_touch : 0.0;
  return d;
}

}  // namespace vistask::examples
