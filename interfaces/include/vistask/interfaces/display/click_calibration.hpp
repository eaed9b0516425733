#pragma once
//! \file display/click_calibration.hpp
//! Calibration by clicks (thesis §5.2.2.2): the scene sensor k is fixed on the arm's base
//! frame w (both on the wheelchair), and their transform wMk is found by the user. "The arm
//! moves the end-effector through a set of predefined points R_i ... The user then clicks
//! on a known marked point on the robot at each of the i locations on the 2D image. Using
//! the depth data ... the corresponding 3D points K_i are found", 6 of them. Each click is
//! lifted by lift_click (display/click_point.hpp); perception::register_points (Eigen's
//! umeyama, least squares) gives wMk, with the residual of every pair, and of every pair
//! against the transform the others give, so that a wrong click stands out and can be
//! taken again.
//!
//! What the thesis leaves unstated is chosen here: the solver (the least-squares rigid
//! transform), the 6 points (an octahedron of motions along the arm's axes, below), and
//! when a pair is suspect (below). Measured in tests/interfaces/display/
//! test_click_calibration.cpp (the WAM, a simulated Kinect 1.1 m from the points, clicks
//! with 1 px of noise): wMk within 1.5 deg of the truth, no point of the workspace
//! misplaced by more than 12 mm, against the thesis's 1.78 ± 0.67 cm for its whole system.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImagePoint.h>
#include <visp3/core/vpTranslationVector.h>

#include <vistask/interfaces/display/click_point.hpp>
#include <vistask/perception/cloud.hpp>

namespace vistask::interfaces::display {

//! The six points of the calibration, in w: centre_w ± half_span_m along x_w, y_w and z_w
//! (the vertices of an octahedron: "motions along the robot-arm frame of reference"). They
//! span all three directions, so no plane or line of them leaves the rotation free, and
//! each is as far from the centre as any other.
std::vector<vpTranslationVector> octahedron_points(const vpTranslationVector& centre_w,
                                                   double half_span_m);

struct ClickCalibrationParams {
  //! The points the marker visits, in w, in order (at least 3, finite). The default is
  //! octahedron_points((0.7, 0, 0), 0.15): 0.55 to 0.85 m in front of the base of an arm
  //! whose x_w points forward (the Barrett WAM's shoulder: within its 0.91 m reach with the
  //! hand pointing forward, and far enough out for its wrist to keep it so), 30 cm across,
  //! the size of the working area on a table in front of a wheelchair.
  std::vector<vpTranslationVector> points_w{
      octahedron_points(vpTranslationVector(0.7, 0.0, 0.0), 0.15)};
  //! The lift of each click.
  ClickLiftParams lift;
  //! A pair is suspect when its ratio (CalibrationResult::ratios) exceeds suspect_factor
  //! and its leave-one-out residual exceeds min_suspect_m: 8, as a click eight times
  //! further from the others' fit than they are is a mistake rather than noise (in the
  //! tests, with 1 px of click noise and a Kinect's depth noise at 1.1 m, good clicks stay
  //! below 6 and a click 40 px off is above 20); 1 cm, below which no pair is worth a
  //! second click (the thesis's precision is 1.78 cm).
  double suspect_factor{8.0};
  double min_suspect_m{0.01};

  //! Throws vistask::Error naming the bad value (fewer than 3 points, a point that is not
  //! finite, the lift's radius, a factor or a threshold that is not finite and > 0).
  void validate() const;
};

enum class CalibrationClickStatus {
  Recorded,      //!< the pair is stored; the arm may go to the next point
  OutsideImage,  //!< the click is off the image: not stored, click again
  NoDepth,       //!< no depth within the radius of the click: not stored, click again
  BadMarker,     //!< the marker position given is not finite: not stored
  AllTaken,      //!< every point already has its pair (retake one to replace it)
};
//! "recorded", "outside image", "no depth", "bad marker", "all taken".
const char* to_string(CalibrationClickStatus status);

enum class CalibrationStatus {
  Ok,
  NotEnoughPairs,  //!< fewer than 3 pairs
  Degenerate,      //!< the points are (nearly) collinear in w or in k: the message says which
};
//! "ok", "not enough pairs", "degenerate".
const char* to_string(CalibrationStatus status);

struct CalibrationResult {
  CalibrationStatus status{CalibrationStatus::NotEnoughPairs};
  //! Why it failed, naming the points (empty when ok).
  std::string message;
  //! The sensor's pose in the arm's base frame: p_w = wMk p_k.
  vpHomogeneousMatrix wMk;
  //! The steps (indices into points_w) of the pairs used, in order, and per pair:
  //! - residuals_m: |R_i − wMk K_i| [m] under the fit to all pairs;
  //! - loo_residuals_m: |R_i − wMk_(i) K_i| [m], with wMk_(i) fitted to the other pairs
  //!   (empty with fewer than 4 pairs, where 3 others are needed);
  //! - ratios: loo_residuals_m[i] over the median residual of the other pairs under
  //!   wMk_(i) (with fewer than 4 pairs: residuals_m[i] over the median of the others').
  //! A wrong click pulls the full fit towards itself and spreads its error over the others;
  //! the fit without it explains the others to within the noise and misses it by the whole
  //! error, so its ratio stands out, while a good click's fit still carries the wrong one.
  std::vector<std::size_t> steps;
  std::vector<double> residuals_m;
  std::vector<double> loo_residuals_m;
  std::vector<double> ratios;
  double rms_m{0.0};
  double max_m{0.0};
  //! The step with the largest ratio, and that ratio.
  std::size_t worst_step{0};
  double worst_ratio{0.0};
  //! The steps judged suspect (see ClickCalibrationParams::suspect_factor), to click again.
  std::vector<std::size_t> suspect_steps;

  bool ok() const { return status == CalibrationStatus::Ok; }
};

//! wMk from corresponding points R_i (in w) and K_i (in k), with its residuals; `steps`
//! names each pair in the result (0, 1, ... when empty). A status, not an exception, for
//! fewer than 3 pairs or degenerate points; throws vistask::Error when the lists differ in
//! size, a point is not finite, or the params are invalid.
CalibrationResult calibrate_from_pairs(const std::vector<vpTranslationVector>& points_w,
                                       const std::vector<vpTranslationVector>& points_k,
                                       const ClickCalibrationParams& params = {},
                                       std::vector<std::size_t> steps = {});

//! The calibration as the user runs it: the arm takes the marker to target_w(), the user
//! clicks it, add_click stores the pair; after the last point, solve(). A suspect pair is
//! taken again with retake(step): the arm goes back there and the next click replaces it.
class ClickCalibration {
 public:
  //! Throws vistask::Error on invalid params.
  explicit ClickCalibration(ClickCalibrationParams params = {});

  //! The step to click now: the first point without a pair (points().size() when all have
  //! one).
  std::size_t step() const;
  bool done() const { return step() == params_.points_w.size(); }
  //! Where the arm should take the marker now, in w (nullopt when done()).
  std::optional<vpTranslationVector> target_w() const;
  //! The points to visit.
  const std::vector<vpTranslationVector>& points() const { return params_.points_w; }

  //! The user's click on the marker at the current step, lifted through `cloud` (the
  //! registered depth of the sensor's frame at that step). marker_w is where the marker
  //! actually is, from the arm's forward kinematics (the commanded target_w() when the arm
  //! reports nothing better). Stored only when Recorded. Throws only what lift_click throws
  //! on bad configuration (an unorganised cloud, a non-finite click).
  CalibrationClickStatus add_click(const perception::OrganisedCloud& cloud,
                                   const vpImagePoint& click, const vpTranslationVector& marker_w);
  //! Forgets the pair of `step`, so that it is the next to click. Throws vistask::Error
  //! naming a step beyond the points.
  void retake(std::size_t step);

  //! The pair stored for each step so far: the marker in w and the lifted click in k.
  struct Pair {
    vpTranslationVector marker_w;
    ClickPoint click;
  };
  const std::vector<std::optional<Pair>>& pairs() const { return pairs_; }

  //! The calibration from the pairs stored so far (NotEnoughPairs below 3).
  CalibrationResult solve() const;

 private:
  ClickCalibrationParams params_;
  std::vector<std::optional<Pair>> pairs_;
};

}  // namespace vistask::interfaces::display
