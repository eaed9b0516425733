#pragma once
//! \file hand_eye_bench.hpp
//! The simulated hand-eye calibration set-up of 04_hand_eye_calibration (also run by the
//! integration tests): a Viper850 driven by inverse kinematics through calibration
//! viewpoints, a 3 x 3 board of 36h11 tags, rendered views, detection, and the board pose
//! from all corners with optional Gaussian corner noise. Ground truth is exposed for
//! checking the calibration; the calibration itself never sees it.

#include <array>
#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImageConvert.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpPixelMeterConversion.h>
#include <visp3/core/vpPoint.h>
#include <visp3/vision/vpPose.h>

#include <vistask/core/look_at.hpp>
#include <vistask/core/random.hpp>
#include <vistask/perception/calibration_poses.hpp>
#include <vistask/perception/hand_eye.hpp>
#include <vistask/perception/tag_detector.hpp>
#include <vistask/report/overlay.hpp>
#include <vistask/robots/arms/arm_models.hpp>
#include <vistask/robots/arms/kinematics.hpp>
#include <vistask/robots/arms/simulated_arm.hpp>
#include <vistask/robots/cameras/camera.hpp>
#include <vistask/robots/cameras/image_renderer.hpp>
#include <vistask/robots/cameras/render_scene.hpp>
#include <vistask/robots/scenes/hexagon_scene.hpp>

namespace vistask::examples {

// A 3 x 3 board of 36h11 tags (ids 0..8): one tag's pose from 4 corners at 0.3 px is
// good to a few tenths of a degree only, the board's from 36 corners over 0.19 m is not.
inline const double tag_size = 0.05;   // black square [m]
inline const double tag_pitch = 0.07;  // centre to centre [m]
inline const vpCameraParameters intrinsics(800.0, 800.0, 320.0, 240.0);

// Ground truth of the two set-ups (the calibration does not see these).
inline const vpHomogeneousMatrix eMc_true(0.04, -0.03, 0.07, vpMath::rad(4.0), vpMath::rad(-6.0),
                                          vpMath::rad(92.0));
// Eye-to-hand camera: in front of the arm, looking back at the tool.
inline const vpTranslationVector eye_w(0.95, 0.08, 0.29);
inline const vpTranslationVector target_w(0.55, 0.0, 0.40);
inline const vpHomogeneousMatrix eMt_doc_true =  // tag on the flange, face along +z_e
    vpHomogeneousMatrix(0.02, 0.01, 0.05, 0.0, 0.0, vpMath::rad(30.0)) *
    vpHomogeneousMatrix(0, 0, 0, M_PI, 0, 0);

struct Errors {
  double translation_m{0.0};
  double rotation_rad{0.0};
  unsigned kept{0};
};

inline Errors compare(const vpHomogeneousMatrix& estimate, const vpHomogeneousMatrix& truth) {
  Errors e;
  e.translation_m =
      (estimate.getTranslationVector() - truth.getTranslationVector()).frobeniusNorm();
  const vpThetaUVector tu(truth.getRotationMatrix().t() * estimate.getRotationMatrix());
  e.rotation_rad = std::sqrt(tu.sumSquare());
  return e;
}

// The simulated robot, camera and tag of one configuration, and the measurement chain.
class Bench {
 public:
  Bench(robots::Mount mount, double corner_noise_px, unsigned seed)
      : arm_(robots::viper850()),
        renderer_(render_params(seed)),
        detector_(detector_params()),
        corner_noise_(seed + 1000u),  // the stream of the published hand-eye figures
        corner_sigma_(corner_noise_px) {
    arm_.init();
    camera_.intrinsics = intrinsics;
    camera_.mount = mount;
    // tag_ is the board's centre tag: its frame is the board frame.
    tag_.id = 4;
    tag_.size_m = tag_size;
    if (mount == robots::Mount::EyeInHand) {
      camera_.pose = eMc_true;
      tag_.attachment = robots::Attachment::World;
      tag_.pose = vpHomogeneousMatrix(0.55, 0.05, 0.0, M_PI, 0.0, 0.0);  // flat, face up
    } else {
      camera_.pose = look_at(eye_w, target_w);
      tag_.attachment = robots::Attachment::EndEffector;
      tag_.pose = eMt_doc_true;
    }
    for (int k = 0; k < 9; ++k) {
      robots::TagMarker t = tag_;
      t.id = k;
      const double ox = tag_pitch * (k % 3 - 1), oy = tag_pitch * (k / 3 - 1);  // document axes
      t.pose = tag_.pose * vpHomogeneousMatrix(ox, oy, 0.0, 0.0, 0.0, 0.0);
      board_.push_back(t);
      board_offset_.push_back({ox, -oy});  // in the detector's frame (y flipped)
    }
    // An elbow-up configuration near the work area: IK from q = 0 (arm stretched up) fails.
    q_nominal_ = vpColVector({0.0, -1.6, 3.75, 0.0, 0.03, 0.0});
    q_ = q_nominal_;
  }

  // Calibration targets: desired wMe for each viewpoint.
  std::vector<vpHomogeneousMatrix> targets(unsigned count, unsigned seed) const {
    perception::CalibrationPoseParams p;
    p.count = count;
    p.seed = seed;
    p.max_tilt_rad = vpMath::rad(35.0);
    p.max_roll_rad = vpMath::rad(40.0);
    std::vector<vpHomogeneousMatrix> wMe;
    if (camera_.mount == robots::Mount::EyeInHand) {
      // Camera viewpoints around the tag's outward normal, then through the nominal eMc.
      p.radius = 0.4;
      const vpHomogeneousMatrix wMo = tag_.pose * robots::visp_tag_frame();
      for (const auto& wMv : perception::calibration_poses(wMo, p))
        wMe.push_back(wMv * eMc_true.inverse());
    } else {
      // Tag orientations facing "virtual viewers" spread around the direction towards the
      // camera; the tag moves laterally with the viewer so the views spread in the image.
      p.radius = 0.6;
      const vpTranslationVector P = target_w;
      const vpHomogeneousMatrix wMo = look_at(P, eye_w);  // z_o towards the eye
      const vpTranslationVector axis_end = P + wMo.getRotationMatrix().getCol(2) * p.radius;
      for (const auto& wMv : perception::calibration_poses(wMo, p)) {
        const vpTranslationVector shift = (wMv.getTranslationVector() - axis_end) * 0.3;
        const vpHomogeneousMatrix wMt_doc(P + shift, wMv.getRotationMatrix());
        wMe.push_back(wMt_doc * tag_.pose.inverse());
      }
    }
    return wMe;
  }

  bool move_to(const vpHomogeneousMatrix& wMe) {
    auto q = robots::solve_ik(arm_.kinematics(), wMe, q_, 500);
    if (!q) q = robots::solve_ik(arm_.kinematics(), wMe, q_nominal_, 500);
    if (!q) return false;
    q_ = *q;
    arm_.setPosition(vpRobot::JOINT_STATE, q_);
    return true;
  }

  std::optional<vpHomogeneousMatrix> read_wMe() const { return arm_.wMe(); }

  // The board's pose and the corners it was estimated from.
  std::optional<perception::TargetView> measure() {
    vpImage<unsigned char> I;
    renderer_.render(camera_, arm_.wMe(), {}, board_, std::nullopt, I);
    const perception::TagResult r = detector_.detect(I, intrinsics);
    if (r.tags.size() < 3) return std::nullopt;
    return board_view(r.tags);
  }

  // The current view for a report: the board rendered without noise (by a renderer of its
  // own, so that the measurements' noise stream is untouched), the board's corners projected
  // by the true model, and the corners the detector finds in that image, with a legend.
  vpImage<vpRGBa> report_view(const std::string& caption) const {
    robots::ImageRenderer viewer;
    vpImage<vpRGBa> C;
    viewer.render(camera_, arm_.wMe(), {}, board_, std::nullopt, C);
    vpImage<unsigned char> I;
    vpImageConvert::convert(C, I);
    perception::TagDetector detector(detector_params());
    const perception::TagResult r = detector.detect(I, intrinsics);
    for (const auto& t : board_)
      if (const auto corners = robots::project_tag_corners(camera_, arm_.wMe(), t))
        for (const auto& p : *corners)
          report::draw_mark(C, report::Mark::Cross, p, report::target_colour(), 12, 2);
    for (const auto& d : r.tags) {
      for (const auto& p : d.corners_px)
        report::draw_mark(C, report::Mark::Circle, p, report::trajectory_colours()[0], 10, 2);
      if (d.id >= 0 && d.id <= 8)
        report::draw_text(C, "id " + std::to_string(d.id),
                          vpImagePoint(d.corners_px[3].get_v() - 22, d.corners_px[3].get_u()),
                          vpColor::white);
    }
    report::draw_legend(C,
                        {{report::Mark::Cross, report::target_colour(), "tag corners, true model"},
                         {report::Mark::Circle, report::trajectory_colours()[0],
                          "corners detected (" + std::to_string(r.tags.size()) + " tags)"}},
                        caption, report::Corner::TopRight);
    return C;
  }

  // Ground truth in the detector's tag frame.
  vpHomogeneousMatrix eMc() const { return camera_.pose; }
  vpHomogeneousMatrix wMc() const { return camera_.pose; }
  vpHomogeneousMatrix eMt() const { return tag_.pose * robots::visp_tag_frame(); }

 private:
  static robots::RenderParams render_params(unsigned seed) {
    robots::RenderParams p;
    p.noise_sigma = 2.0;
    p.seed = seed;
    p.supersampling = 4;
    return p;
  }
  static perception::TagDetectorParams detector_params() {
    perception::TagDetectorParams p;
    p.tag_size = tag_size;
    return p;
  }

  // Board pose from all detected corners plus N(0, sigma^2) px, by virtual visual
  // servoing from the first detected tag's pose.
  perception::TargetView board_view(const std::vector<perception::TagDetection>& tags) {
    perception::TargetView view;
    const double h = tag_size / 2.0;
    const double X[4][2] = {{-h, -h}, {h, -h}, {h, h}, {-h, h}};  // tag_detector.hpp order
    vpPose pose;
    std::optional<vpHomogeneousMatrix> cMb;
    for (const auto& d : tags) {
      if (d.id < 0 || d.id > 8) continue;
      // A quad whose refined edges are far from libapriltag's corners (a tag cut by the
      // image border, typically) is not measured.
      if (d.refinement && *d.refinement == perception::QuadRefinement::Rejected) continue;
      const auto& o = board_offset_[static_cast<std::size_t>(d.id)];
      if (!cMb) cMb = d.cMt * vpHomogeneousMatrix(-o[0], -o[1], 0.0, 0.0, 0.0, 0.0);
      for (int k = 0; k < 4; ++k) {
        vpPoint P(o[0] + X[k][0], o[1] + X[k][1], 0.0);
        double x = 0.0, y = 0.0;
        const vpImagePoint ip(d.corners_px[k].get_i() + corner_sigma_ * corner_noise_.normal(),
                              d.corners_px[k].get_j() + corner_sigma_ * corner_noise_.normal());
        vpPixelMeterConversion::convertPoint(intrinsics, ip, x, y);
        P.set_x(x);
        P.set_y(y);
        pose.addPoint(P);
        view.points.push_back({P.get_oX(), P.get_oY(), P.get_oZ(), x, y});
      }
    }
    // From all points (Lagrange, then VVS): a flipped single-tag pose as the
    // start would converge to the wrong board pose.
    view.cMt = *cMb;
    pose.computePose(vpPose::LAGRANGE_VIRTUAL_VS, view.cMt);
    return view;
  }

  robots::SimulatedArm arm_;
  robots::Camera camera_;
  robots::TagMarker tag_;
  std::vector<robots::TagMarker> board_;
  std::vector<std::array<double, 2>> board_offset_;
  robots::ImageRenderer renderer_;
  perception::TagDetector detector_;
  Rng corner_noise_;
  double corner_sigma_;
  vpColVector q_nominal_;
  vpColVector q_;
};

inline perception::HandEyeCollection collect(Bench& bench, unsigned poses, unsigned seed) {
  return perception::collect_hand_eye_samples(
      bench.targets(poses, seed), [&](const vpHomogeneousMatrix& T) { return bench.move_to(T); },
      [&] { return bench.read_wMe(); },
      std::function<std::optional<perception::TargetView>()>([&] { return bench.measure(); }));
}

}  // namespace vistask::examples
