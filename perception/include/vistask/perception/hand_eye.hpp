#pragma once
//! \file hand_eye.hpp
//! Hand-eye calibration from (robot pose, tag pose) pairs, both configurations:
//! - eye-in-hand: the camera c is fixed on the end-effector e and the tag t is fixed in
//!   the world w; unknown eMc (and wMt). Every sample satisfies
//!   wMt = wMe_i * eMc * cMt_i, the same wMt for all i. Solved by ViSP's
//!   vpHandEyeCalibration (Tsai-Lenz / Procrustes, refined by virtual visual servoing).
//! - eye-to-hand: the camera is fixed in the world and the tag is fixed on the
//!   end-effector; unknown wMc and eMt. Every sample satisfies
//!   wMc * cMt_i = wMe_i * eMt. Solved by OpenCV's cv::calibrateRobotWorldHandEye
//!   (Shah's method), which solves A X = Z B with A = cMt_i, B = eMw_i ... in its own
//!   names (see hand_eye.cpp for the mapping).
//!
//! Any tag frame works as long as it is the same in all samples (the detector's
//! ViSP tag frame, for instance). Degenerate data (fewer than 3 samples, too little
//! rotation between the poses, rotations about one axis only) is refused with a
//! vistask::Error that says why: the hand-eye equations AX = XB leave a translation (or a
//! rotation) undetermined in those cases.

#include <functional>
#include <optional>
#include <vector>

#include <visp3/core/vpHomogeneousMatrix.h>

namespace vistask::perception {

//! A point of the calibration target seen in one image: its coordinates in the target
//! frame t [m] and where it was measured, in normalised image coordinates
//! x = (u - u0) / px, y = (v - v0) / py (undistorted).
struct TargetObservation {
  double X{0}, Y{0}, Z{0};
  double x{0}, y{0};
};

//! What the camera measured of the target in one image: its pose and, for the
//! reprojection refinement, the points it was estimated from.
struct TargetView {
  vpHomogeneousMatrix cMt;
  std::vector<TargetObservation> points{};
};

//! One observation: the robot's end-effector pose and the tag pose seen by the camera.
struct HandEyeSample {
  //! Pose of the end-effector in the world (robot base), from the robot's kinematics.
  vpHomogeneousMatrix wMe;
  //! Pose of the tag in the camera frame, from the tag detector.
  vpHomogeneousMatrix cMt;
  //! The target points behind cMt (empty when only the pose is known).
  std::vector<TargetObservation> points{};
};

//! Thresholds of check_hand_eye_data().
struct HandEyeDataCheck {
  //! Smallest number of samples (>= 3).
  unsigned min_samples{3};
  //! A relative rotation between two samples counts only above this angle [rad], > 0.
  double min_rotation_rad{0.0872664626};  // 5 deg
  //! Rotation axes closer than this angle (or to its opposite) count as one axis [rad],
  //! in (0, pi/2).
  double axis_tolerance_rad{0.0872664626};  // 5 deg

  //! Throws vistask::Error naming the bad value.
  void validate() const;
};

//! Throws vistask::Error when the samples cannot determine a hand-eye transform:
//! fewer than check.min_samples ("needs at least 3 poses, got 2"), a non-rigid pose,
//! no pair of end-effector poses rotated by more than check.min_rotation_rad relative to
//! each other ("rotations too small", e.g. pure translations), or all relative rotations
//! (wMe_i^-1 wMe_j, axes in e_i) about one axis within check.axis_tolerance_rad
//! ("rotations about one axis only").
void check_hand_eye_data(const std::vector<HandEyeSample>& samples,
                         const HandEyeDataCheck& check = {});

//! Eye-in-hand calibration: eMc, the pose of the camera on the end-effector, through
//! vpHandEyeCalibration::calibrate. Checks the data first (check_hand_eye_data) and
//! throws vistask::Error for degenerate data or when ViSP fails.
vpHomogeneousMatrix calibrate_eye_in_hand(const std::vector<HandEyeSample>& samples,
                                          const HandEyeDataCheck& check = {});

//! Result of an eye-to-hand calibration.
struct EyeToHandResult {
  //! Pose of the fixed camera in the world.
  vpHomogeneousMatrix wMc;
  //! Pose of the tag on the end-effector.
  vpHomogeneousMatrix eMt;
};

//! Eye-to-hand calibration: wMc and eMt through cv::calibrateRobotWorldHandEye (Shah).
//! Checks the data first and throws vistask::Error for degenerate data.
EyeToHandResult calibrate_eye_to_hand(const std::vector<HandEyeSample>& samples,
                                      const HandEyeDataCheck& check = {});

//! Outcome of a reprojection refinement.
struct HandEyeRefinement {
  //! RMS reprojection error over all observations before and after, in normalised image
  //! units (multiply by the focal length for pixels).
  double rms_before{0.0};
  double rms_after{0.0};
  unsigned iterations{0};
  std::size_t observations{0};
  //! Observations dropped as outliers (farther than 5 robust sigmas from the first
  //! solution's prediction) before the final solution; rms_after is over the others.
  std::size_t rejected{0};
};

//! An eye-in-hand calibration refined on the images: eMc and the target's world pose wMt
//! that minimise the reprojection error of every observed target point,
//! p_c = (wMe_i eMc)^-1 wMt p_t, over all samples (Levenberg-Marquardt on the 12 pose
//! parameters, twists composed on the right), solved again without the outliers (see
//! HandEyeRefinement::rejected). This is the maximum-likelihood estimate
//! for Gaussian image noise and exact robot poses, where the closed forms
//! (vpHandEyeCalibration, Shah) weigh each sample's pose error, whose rotation is poorly
//! seen for a small target, as much as the rest.
struct EyeInHandRefined {
  vpHomogeneousMatrix eMc;
  vpHomogeneousMatrix wMt;
  HandEyeRefinement report;
};

//! Refines eMc from an initial calibration (calibrate_eye_in_hand), wMt starting at the
//! mean of wMe_i eMc cMt_i. Throws vistask::Error when a sample has no points or fewer
//! than 4, or when the initial eMc is not a rigid transform; checks the data like
//! calibrate_eye_in_hand.
EyeInHandRefined refine_eye_in_hand(const std::vector<HandEyeSample>& samples,
                                    const vpHomogeneousMatrix& eMc,
                                    const HandEyeDataCheck& check = {});

//! The same for eye-to-hand: wMc and eMt minimise the reprojection error of
//! p_c = wMc^-1 wMe_i eMt p_t, starting from calibrate_eye_to_hand's result.
struct EyeToHandRefined {
  EyeToHandResult calibration;
  HandEyeRefinement report;
};
EyeToHandRefined refine_eye_to_hand(const std::vector<HandEyeSample>& samples,
                                    const EyeToHandResult& initial,
                                    const HandEyeDataCheck& check = {});

//! Consistency of a calibration with its samples.
struct HandEyeReport {
  //! RMS distance of the per-sample estimates of the fixed transform from their mean [m].
  double rms_translation_m{0.0};
  //! RMS rotation angle of the per-sample estimates from their mean rotation [rad].
  double rms_rotation_rad{0.0};
};

//! Residuals of an eye-in-hand calibration: spread of wMt_i = wMe_i * eMc * cMt_i.
//! Zero samples give zeros. Never throws.
HandEyeReport eye_in_hand_residuals(const std::vector<HandEyeSample>& samples,
                                    const vpHomogeneousMatrix& eMc);

//! Residuals of an eye-to-hand calibration: spread of eMt_i = wMe_i^-1 * wMc * cMt_i
//! (translation, rotation) about their mean. Zero samples give zeros. Never throws.
HandEyeReport eye_to_hand_residuals(const std::vector<HandEyeSample>& samples,
                                    const EyeToHandResult& calibration);

//! What collect_hand_eye_samples() gathered.
struct HandEyeCollection {
  //! The kept samples, in the order of the targets.
  std::vector<HandEyeSample> samples;
  //! Number of targets tried.
  unsigned attempted{0};
  //! Targets skipped because the move failed (or the robot pose could not be read).
  unsigned move_failures{0};
  //! Targets skipped because the tag was not measured.
  unsigned not_detected{0};
};

//! Drives a robot through `targets` and gathers one sample per target that it reaches
//! and where the tag is measured. The robot and camera are callables, so perception
//! stays robot-free: move_to(target) returns false when the target cannot be reached,
//! read_wMe() gives the end-effector pose after the move, measure_cMt() the tag pose
//! (nothing when the tag is not detected). What a target means (an end-effector pose, a
//! camera pose) is the callables' business. Throws vistask::Error when a callable is
//! empty; exceptions of the callables pass through.
HandEyeCollection collect_hand_eye_samples(
    const std::vector<vpHomogeneousMatrix>& targets,
    const std::function<bool(const vpHomogeneousMatrix& target)>& move_to,
    const std::function<std::optional<vpHomogeneousMatrix>()>& read_wMe,
    const std::function<std::optional<vpHomogeneousMatrix>()>& measure_cMt);

//! The same with a measurement that also gives the target points (TargetView), kept in
//! the samples for refine_eye_in_hand / refine_eye_to_hand.
HandEyeCollection collect_hand_eye_samples(
    const std::vector<vpHomogeneousMatrix>& targets,
    const std::function<bool(const vpHomogeneousMatrix& target)>& move_to,
    const std::function<std::optional<vpHomogeneousMatrix>()>& read_wMe,
    const std::function<std::optional<TargetView>()>& measure_view);

}  // namespace vistask::perception
