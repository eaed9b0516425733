#include <vistask/perception/hand_eye.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>
#include <string>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpRotationMatrix.h>
#include <visp3/core/vpThetaUVector.h>
#include <visp3/vision/vpHandEyeCalibration.h>

#include <vistask/tasks/error.hpp>

namespace vistask::perception {

namespace {

std::string deg(double rad) {
  std::ostringstream s;
  s.precision(3);
  s << vpMath::deg(rad) << " deg";
  return s.str();
}

bool finite_rigid(const vpHomogeneousMatrix& M) {
  for (unsigned i = 0; i < 4; ++i)
    for (unsigned j = 0; j < 4; ++j)
      if (!std::isfinite(M[i][j])) return false;
  return M.isAnHomogeneousMatrix(1e-6);
}

cv::Mat to_cv_rotation(const vpHomogeneousMatrix& M) {
  cv::Mat R(3, 3, CV_64F);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R.at<double>(i, j) = M[i][j];
  return R;
}

cv::Mat to_cv_translation(const vpHomogeneousMatrix& M) {
  cv::Mat t(3, 1, CV_64F);
  for (int i = 0; i < 3; ++i) t.at<double>(i) = M[i][3];
  return t;
}

vpHomogeneousMatrix from_cv(const cv::Mat& R, const cv::Mat& t) {
  vpRotationMatrix Rv;
  for (unsigned i = 0; i < 3; ++i)
    for (unsigned j = 0; j < 3; ++j) Rv[i][j] = R.at<double>(static_cast<int>(i), static_cast<int>(j));
  // Re-orthonormalise: OpenCV's least-squares rotation is orthonormal to ~1e-12 only.
  Rv = vpRotationMatrix(vpThetaUVector(Rv));
  const vpTranslationVector tv(t.at<double>(0), t.at<double>(1), t.at<double>(2));
  return vpHomogeneousMatrix(tv, Rv);
}

// Spread of a set of estimates of one fixed transform about their mean.
HandEyeReport spread(const std::vector<vpHomogeneousMatrix>& estimates) {
  HandEyeReport report;
  if (estimates.empty()) return report;
  const vpHomogeneousMatrix mean = vpHomogeneousMatrix::mean(estimates);
  const vpRotationMatrix R_mean = mean.getRotationMatrix();
  const vpTranslationVector t_mean = mean.getTranslationVector();
  double sum_t = 0.0, sum_r = 0.0;
  for (const auto& M : estimates) {
    sum_t += (M.getTranslationVector() - t_mean).sumSquare();
    const vpThetaUVector tu(R_mean.t() * M.getRotationMatrix());
    sum_r += tu.sumSquare();
  }
  const double n = static_cast<double>(estimates.size());
  report.rms_translation_m = std::sqrt(sum_t / n);
  report.rms_rotation_rad = std::sqrt(sum_r / n);
  return report;
}

}  // namespace

void HandEyeDataCheck::validate() const {
  if (min_samples < 3)
    throw Error("HandEyeDataCheck::min_samples must be at least 3, got " +
                std::to_string(min_samples));
  if (!std::isfinite(min_rotation_rad) || min_rotation_rad <= 0.0)
    throw Error("HandEyeDataCheck::min_rotation_rad must be positive and finite, got " +
                std::to_string(min_rotation_rad));
  if (!std::isfinite(axis_tolerance_rad) || axis_tolerance_rad <= 0.0 ||
      axis_tolerance_rad >= M_PI / 2)
    throw Error("HandEyeDataCheck::axis_tolerance_rad must be in (0, pi/2), got " +
                std::to_string(axis_tolerance_rad));
}

void check_hand_eye_data(const std::vector<HandEyeSample>& samples, const HandEyeDataCheck& check) {
  check.validate();
  if (samples.size() < check.min_samples)
    throw Error("hand-eye calibration needs at least " + std::to_string(check.min_samples) +
                " poses, got " + std::to_string(samples.size()));
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (!finite_rigid(samples[i].wMe))
      throw Error("hand-eye sample " + std::to_string(i) + ": wMe is not a rigid transform");
    if (!finite_rigid(samples[i].cMt))
      throw Error("hand-eye sample " + std::to_string(i) + ": cMt is not a rigid transform");
  }

  // Rotation axes of the relative motions eiMej = wMe_i^-1 wMe_j, expressed in e_i. For a
  // fixed hand-eye transform X, the camera-side motion has the axis X^-1 (axis), so one
  // common axis leaves the rotation about it (and a translation along it) undetermined.
  std::vector<vpColVector> axes;
  double largest = 0.0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const vpRotationMatrix wRi = samples[i].wMe.getRotationMatrix();
    for (std::size_t j = i + 1; j < samples.size(); ++j) {
      const vpThetaUVector tu(wRi.t() * samples[j].wMe.getRotationMatrix());
      const double angle = std::sqrt(tu.sumSquare());
      largest = std::max(largest, angle);
      if (angle > check.min_rotation_rad) {
        vpColVector axis(3);
        for (unsigned k = 0; k < 3; ++k) axis[k] = tu[k] / angle;
        axes.push_back(axis);
      }
    }
  }
  if (axes.empty())
    throw Error("hand-eye calibration: rotations too small between the " +
                std::to_string(samples.size()) + " poses (largest relative rotation " +
                deg(largest) + ", needs more than " + deg(check.min_rotation_rad) +
                "); pure translations do not determine the transform");
  double widest = 0.0;  // largest angle between two axes, modulo the sign
  for (std::size_t a = 0; a < axes.size(); ++a)
    for (std::size_t b = a + 1; b < axes.size(); ++b) {
      const double c = std::min(1.0, std::fabs(vpColVector::dotProd(axes[a], axes[b])));
      widest = std::max(widest, std::acos(c));
    }
  if (widest <= check.axis_tolerance_rad)
    throw Error("hand-eye calibration: rotations about one axis only (relative rotation axes "
                "within " + deg(widest) + " of each other, need more than " +
                deg(check.axis_tolerance_rad) + "); rotate about a second axis");
}

vpHomogeneousMatrix calibrate_eye_in_hand(const std::vector<HandEyeSample>& samples,
                                          const HandEyeDataCheck& check) {
  check_hand_eye_data(samples, check);
  std::vector<vpHomogeneousMatrix> cMo, wMe;
  cMo.reserve(samples.size());
  wMe.reserve(samples.size());
  for (const auto& s : samples) {
    cMo.push_back(s.cMt);
    wMe.push_back(s.wMe);
  }
  vpHomogeneousMatrix eMc;
  int status = 0;
  {
    // ViSP 3.5 prints its per-pose residuals to std::cout; keep library output quiet.
    std::ostringstream sink;
    std::streambuf* const previous = std::cout.rdbuf(sink.rdbuf());
    try {
      status = vpHandEyeCalibration::calibrate(cMo, wMe, eMc);
    } catch (...) {
      std::cout.rdbuf(previous);
      throw;
    }
    std::cout.rdbuf(previous);
  }
  // ViSP 3.5: returns 0 on success, -1 when no rotation method succeeded.
  if (status != 0)
    throw Error("calibrate_eye_in_hand: vpHandEyeCalibration::calibrate failed on " +
                std::to_string(samples.size()) + " poses");
  return eMc;
}

EyeToHandResult calibrate_eye_to_hand(const std::vector<HandEyeSample>& samples,
                                      const HandEyeDataCheck& check) {
  check_hand_eye_data(samples, check);
  // OpenCV solves cTw = cTg gTb bTw (its names: w the calibration object, g the gripper,
  // b the base) for X = wTb and Z = cTg. Eye-to-hand: cMt = cMw wMe eMt, so its "world"
  // is our tag t, its "gripper" is our world w and its "base" our end-effector e:
  // R/t_world2cam = cMt, R/t_base2gripper = wMe; then base2world = tMe and
  // gripper2cam = cMw.
  std::vector<cv::Mat> R_t2c, t_t2c, R_e2w, t_e2w;
  for (const auto& s : samples) {
    R_t2c.push_back(to_cv_rotation(s.cMt));
    t_t2c.push_back(to_cv_translation(s.cMt));
    R_e2w.push_back(to_cv_rotation(s.wMe));
    t_e2w.push_back(to_cv_translation(s.wMe));
  }
  cv::Mat R_tMe, t_tMe, R_cMw, t_cMw;
  try {
    cv::calibrateRobotWorldHandEye(R_t2c, t_t2c, R_e2w, t_e2w, R_tMe, t_tMe, R_cMw, t_cMw,
                                   cv::CALIB_ROBOT_WORLD_HAND_EYE_SHAH);
  } catch (const cv::Exception& e) {
    throw Error(std::string("calibrate_eye_to_hand: cv::calibrateRobotWorldHandEye failed: ") +
                e.what());
  }
  EyeToHandResult result;
  result.wMc = from_cv(R_cMw, t_cMw).inverse();
  result.eMt = from_cv(R_tMe, t_tMe).inverse();
  return result;
}

HandEyeReport eye_in_hand_residuals(const std::vector<HandEyeSample>& samples,
                                    const vpHomogeneousMatrix& eMc) {
  std::vector<vpHomogeneousMatrix> wMt;
  wMt.reserve(samples.size());
  for (const auto& s : samples) wMt.push_back(s.wMe * eMc * s.cMt);
  return spread(wMt);
}

HandEyeReport eye_to_hand_residuals(const std::vector<HandEyeSample>& samples,
                                    const EyeToHandResult& calibration) {
  std::vector<vpHomogeneousMatrix> eMt;
  eMt.reserve(samples.size());
  for (const auto& s : samples) eMt.push_back(s.wMe.inverse() * calibration.wMc * s.cMt);
  return spread(eMt);
}

HandEyeCollection collect_hand_eye_samples(
    const std::vector<vpHomogeneousMatrix>& targets,
    const std::function<bool(const vpHomogeneousMatrix& target)>& move_to,
    const std::function<std::optional<vpHomogeneousMatrix>()>& read_wMe,
    const std::function<std::optional<vpHomogeneousMatrix>()>& measure_cMt) {
  if (!move_to) throw Error("collect_hand_eye_samples: move_to is empty");
  if (!read_wMe) throw Error("collect_hand_eye_samples: read_wMe is empty");
  if (!measure_cMt) throw Error("collect_hand_eye_samples: measure_cMt is empty");
  HandEyeCollection out;
  for (const auto& target : targets) {
    ++out.attempted;
    if (!move_to(target)) {
      ++out.move_failures;
      continue;
    }
    const std::optional<vpHomogeneousMatrix> wMe = read_wMe();
    if (!wMe) {
      ++out.move_failures;
      continue;
    }
    const std::optional<vpHomogeneousMatrix> cMt = measure_cMt();
    if (!cMt) {
      ++out.not_detected;
      continue;
    }
    out.samples.push_back({*wMe, *cMt});
  }
  return out;
}

}  // namespace vistask::perception
