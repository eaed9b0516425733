#pragma once
//! \file tag_pose_choice.hpp
//! Choice between the two pose solutions of a planar tag (the fronto-parallel flip).
//!
//! A square seen nearly fronto-parallel, small or far away, has two poses that reproject
//! almost equally well: they mirror the tag's tilt about the line of sight. The residual
//! alone cannot tell them apart; the pose of the same tag at the previous cycle can.

#include <array>
#include <optional>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImagePoint.h>

namespace vistask::perception {

//! One pose solution of a tag and its reprojection residual.
struct PoseCandidate {
  //! Pose of the tag in the camera frame.
  vpHomogeneousMatrix cMt;
  //! Reprojection residual of the 4 corners (vpPose::computeResidual: sum of squared
  //! errors in normalised image coordinates, so dimensionless).
  double residual{0.0};
};

//! The chosen pose of a tag.
struct PoseChoice {
  //! The chosen pose of the tag in the camera frame.
  vpHomogeneousMatrix cMt;
  //! Its reprojection residual.
  double residual{0.0};
  //! True when a distinct second solution exists with a residual within the flip ratio.
  bool ambiguous{false};
  //! The solution not chosen, when a distinct second solution exists.
  std::optional<PoseCandidate> alternative;
};

//! Rotation angle between the orientations of two poses [rad, in [0, pi]]: the angle of
//! aRb^T * aRc, the geodesic distance on SO(3).
double rotation_angle(const vpHomogeneousMatrix& aMb, const vpHomogeneousMatrix& aMc);

//! Two solutions whose rotations differ by less than this are one solution [rad].
inline constexpr double same_solution_angle{1e-6};

//! Chooses between `first` and an optional `second` solution.
//! The pair is ambiguous when `second` exists, its rotation differs from `first`'s by more
//! than same_solution_angle, and the larger residual is at most `flip_ratio` times the
//! smaller (flip_ratio >= 1). Ambiguous with a `previous` pose: the solution whose rotation
//! is closest to `previous` wins; otherwise the lower residual wins (`first` on a tie).
//! Non-finite residuals count as infinitely bad. Never throws.
PoseChoice choose_tag_pose(const PoseCandidate& first, const std::optional<PoseCandidate>& second,
                           const std::optional<vpHomogeneousMatrix>& previous, double flip_ratio);

//! Both pose solutions of a square tag of side tag_size [m] from its four corners
//! (vistask's pixel convention; the order of tag_detector.hpp: (-s/2, -s/2), (s/2, -s/2),
//! (s/2, s/2), (-s/2, s/2) in the tag frame), without distortion, computed by vistask:
//! the homography of the four corners (direct linear transform), its two rotations by IPPE
//! (Collins & Bartoli 2014, infinitesimal plane-based pose estimation: the mirrored tilts
//! of a planar target), each translation by linear least squares, then each pose refined by
//! Levenberg-Marquardt on the reprojection error of the four corners in normalised
//! coordinates (the quantity vpPose's VIRTUAL_VS minimises). `first` is the one with the
//! lower residual; `second` is the other when its refinement converged to a distinct
//! minimum (rotations more than 1e-3 rad apart). Residuals as vpPose::computeResidual (sum
//! of squared errors in normalised coordinates).
//! Writes `first` and, when it exists, `second`, reusing their storage (no allocation when
//! their matrices are already 4x4). Returns the number of solutions written: 0 (degenerate
//! corners, a corner behind the camera, non-finite input), 1 or 2. Never throws.
int planar_tag_poses(const std::array<vpImagePoint, 4>& corners_px, const vpCameraParameters& cam,
                     double tag_size, PoseCandidate& first, PoseCandidate& second);

//! The choice of choose_tag_pose() without building a PoseChoice: whether the second
//! solution is taken and whether the pair is ambiguous (`second` null: no second solution).
//! Allocates nothing. Never throws.
void choose_tag_pose_in_place(const PoseCandidate& first, const PoseCandidate* second,
                              const vpHomogeneousMatrix* previous, double flip_ratio,
                              bool& take_second, bool& ambiguous);

}  // namespace vistask::perception
