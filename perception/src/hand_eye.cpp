#include <vistask/perception/hand_eye.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>

#include <fcntl.h>
#include <unistd.h>

#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpRotationMatrix.h>
#include <visp3/core/vpThetaUVector.h>
#include <visp3/vision/vpHandEyeCalibration.h>
#include <Eigen/Dense>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include <vistask/core/error.hpp>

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
    for (unsigned j = 0; j < 3; ++j)
      Rv[i][j] = R.at<double>(static_cast<int>(i), static_cast<int>(j));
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
    throw Error(
        "hand-eye calibration: rotations about one axis only (relative rotation axes "
        "within " +
        deg(widest) + " of each other, need more than " + deg(check.axis_tolerance_rad) +
        "); rotate about a second axis");
}

namespace {

// ViSP 3.5's vpHandEyeCalibration prints its per-pose residuals, by std::cout and by
// printf, which a program's own output (a table on stdout) cannot have mixed in: while it
// lives, stdout's file descriptor points at /dev/null, with both buffers flushed before and
// after. Without a descriptor to spare, the output is left as it is.
class QuietStdout {
 public:
  QuietStdout() {
    flush();
    saved_ = ::dup(STDOUT_FILENO);
    if (saved_ < 0) return;
    const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (null >= 0) {
      ::dup2(null, STDOUT_FILENO);
      ::close(null);
    }
  }
  ~QuietStdout() {
    if (saved_ < 0) return;
    flush();
    ::dup2(saved_, STDOUT_FILENO);
    ::close(saved_);
  }
  QuietStdout(const QuietStdout&) = delete;
  QuietStdout& operator=(const QuietStdout&) = delete;

 private:
  static void flush() {
    std::cout.flush();
    std::fflush(stdout);
  }
  int saved_{-1};
};

}  // namespace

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
    const QuietStdout quiet;
    status = vpHandEyeCalibration::calibrate(cMo, wMe, eMc);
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
  if (!measure_cMt) throw Error("collect_hand_eye_samples: measure_cMt is empty");
  return collect_hand_eye_samples(
      targets, move_to, read_wMe,
      std::function<std::optional<TargetView>()>([&]() -> std::optional<TargetView> {
        const auto cMt = measure_cMt();
        if (!cMt) return std::nullopt;
        return TargetView{*cMt, {}};
      }));
}

HandEyeCollection collect_hand_eye_samples(
    const std::vector<vpHomogeneousMatrix>& targets,
    const std::function<bool(const vpHomogeneousMatrix& target)>& move_to,
    const std::function<std::optional<vpHomogeneousMatrix>()>& read_wMe,
    const std::function<std::optional<TargetView>()>& measure_view) {
  if (!move_to) throw Error("collect_hand_eye_samples: move_to is empty");
  if (!read_wMe) throw Error("collect_hand_eye_samples: read_wMe is empty");
  if (!measure_view) throw Error("collect_hand_eye_samples: measure_cMt is empty");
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
    std::optional<TargetView> view = measure_view();
    if (!view) {
      ++out.not_detected;
      continue;
    }
    out.samples.push_back({*wMe, view->cMt, std::move(view->points)});
  }
  return out;
}

namespace {

// Levenberg-Marquardt over two poses A and B (twists composed on the right, A <- A
// exp(dA)), for residuals of target points projected through cMt_i = chain(i, A, B).
struct TwoPoseProblem {
  using Chain = std::function<vpHomogeneousMatrix(std::size_t, const vpHomogeneousMatrix&,
                                                  const vpHomogeneousMatrix&)>;
  const std::vector<HandEyeSample>* samples;
  Chain chain;
};

// The predicted minus the measured normalised coordinates of a target point seen at cMt;
// false when the point is not in front of the camera.
bool reprojection_error(const vpHomogeneousMatrix& cMt, const TargetObservation& o, double& ex,
                        double& ey) {
  const double X = cMt[0][0] * o.X + cMt[0][1] * o.Y + cMt[0][2] * o.Z + cMt[0][3];
  const double Y = cMt[1][0] * o.X + cMt[1][1] * o.Y + cMt[1][2] * o.Z + cMt[1][3];
  const double Z = cMt[2][0] * o.X + cMt[2][1] * o.Y + cMt[2][2] * o.Z + cMt[2][3];
  if (!(Z > 0.0)) return false;
  ex = X / Z - o.x;
  ey = Y / Z - o.y;
  return true;
}

std::size_t residual_count(const std::vector<HandEyeSample>& samples) {
  std::size_t n = 0;
  for (const auto& s : samples) n += 2 * s.points.size();
  return n;
}

// Fills r with (x_pred - x, y_pred - y) for every point; false if a point is behind the
// camera.
bool residuals(const TwoPoseProblem& p, const vpHomogeneousMatrix& A, const vpHomogeneousMatrix& B,
               Eigen::VectorXd& r) {
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.samples->size(); ++i) {
    const vpHomogeneousMatrix cMt = p.chain(i, A, B);
    for (const auto& o : (*p.samples)[i].points) {
      double ex = 0.0, ey = 0.0;
      if (!reprojection_error(cMt, o, ex, ey)) return false;
      r[static_cast<Eigen::Index>(k++)] = ex;
      r[static_cast<Eigen::Index>(k++)] = ey;
    }
  }
  return true;
}

vpHomogeneousMatrix compose(const vpHomogeneousMatrix& M, const Eigen::VectorXd& d, int offset) {
  vpColVector v(6);
  for (int j = 0; j < 6; ++j) v[static_cast<unsigned>(j)] = d[offset + j];
  return M * vpExponentialMap::direct(v);
}

HandEyeRefinement levenberg_marquardt(const TwoPoseProblem& p, vpHomogeneousMatrix& A,
                                      vpHomogeneousMatrix& B) {
  const auto n = static_cast<Eigen::Index>(residual_count(*p.samples));
  Eigen::VectorXd r(n), r_try(n), r_plus(n);
  Eigen::MatrixXd J(n, 12);
  HandEyeRefinement rep;
  rep.observations = static_cast<std::size_t>(n / 2);
  if (!residuals(p, A, B, r))
    throw Error("refine hand-eye: a target point is behind the camera at the initial guess");
  double cost = r.squaredNorm();
  rep.rms_before = std::sqrt(cost / static_cast<double>(n));
  double mu = 1e-3;
  const double h = 1e-7;
  for (rep.iterations = 0; rep.iterations < 100; ++rep.iterations) {
    // Forward differences on the 12 twist parameters.
    for (int j = 0; j < 12; ++j) {
      Eigen::VectorXd d = Eigen::VectorXd::Zero(12);
      d[j] = h;
      const vpHomogeneousMatrix Aj = j < 6 ? compose(A, d, 0) : A;
      const vpHomogeneousMatrix Bj = j < 6 ? B : compose(B, d, 6);
      if (!residuals(p, Aj, Bj, r_plus))
        throw Error("refine hand-eye: a target point is behind the camera");
      J.col(j) = (r_plus - r) / h;
    }
    const Eigen::MatrixXd H = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * r;
    bool improved = false;
    for (int attempt = 0; attempt < 10 && !improved; ++attempt) {
      Eigen::MatrixXd Hd = H;
      Hd.diagonal() += mu * H.diagonal().cwiseMax(1e-12);
      const Eigen::VectorXd d = -Hd.ldlt().solve(g);
      const vpHomogeneousMatrix A2 = compose(A, d, 0), B2 = compose(B, d, 6);
      if (d.allFinite() && residuals(p, A2, B2, r_try) && r_try.squaredNorm() < cost) {
        const double gain = cost - r_try.squaredNorm();
        A = A2;
        B = B2;
        r = r_try;
        cost = r.squaredNorm();
        mu = std::max(mu / 10.0, 1e-12);
        improved = true;
        if (gain < 1e-14 * std::max(cost, 1e-300) || d.norm() < 1e-12) {
          rep.rms_after = std::sqrt(cost / static_cast<double>(n));
          ++rep.iterations;
          return rep;
        }
      } else {
        mu *= 10.0;
      }
    }
    if (!improved) break;  // no step lowers the cost: a minimum
  }
  rep.rms_after = std::sqrt(cost / static_cast<double>(n));
  return rep;
}

// Levenberg-Marquardt, then once more without the observations farther than 5 robust
// sigmas from their prediction (a corner detected on the image border, a wrong quad):
// for Gaussian noise the error norm is Rayleigh, median 1.1774 sigma, and 5 sigma is
// passed once in 270000 points.
HandEyeRefinement refine_robust(const std::vector<HandEyeSample>& samples,
                                const TwoPoseProblem::Chain& chain, vpHomogeneousMatrix& A,
                                vpHomogeneousMatrix& B) {
  HandEyeRefinement first = levenberg_marquardt({&samples, chain}, A, B);
  std::vector<double> norms;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const vpHomogeneousMatrix cMt = chain(i, A, B);
    for (const auto& o : samples[i].points) {
      double ex = 0.0, ey = 0.0;
      reprojection_error(cMt, o, ex, ey);  // in front: the solution's residuals exist
      norms.push_back(std::hypot(ex, ey));
    }
  }
  std::vector<double> sorted = norms;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double limit = 5.0 * sorted[sorted.size() / 2] / 1.1774;
  std::vector<HandEyeSample> kept = samples;
  std::size_t k = 0, rejected = 0;
  for (auto& s : kept) {
    std::vector<TargetObservation> points;
    for (const auto& o : s.points) {
      if (norms[k++] <= limit) {
        points.push_back(o);
      } else {
        ++rejected;
      }
    }
    s.points = std::move(points);
  }
  if (rejected == 0) return first;
  HandEyeRefinement second = levenberg_marquardt({&kept, chain}, A, B);
  second.rms_before = first.rms_before;
  second.iterations += first.iterations;
  second.rejected = rejected;
  return second;
}

void check_points(const std::vector<HandEyeSample>& samples, const char* who) {
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (samples[i].points.size() < 4) {
      throw Error(std::string(who) + ": sample " + std::to_string(i) + " has " +
                  std::to_string(samples[i].points.size()) +
                  " target points; the refinement needs at least 4 per sample");
    }
    for (const auto& o : samples[i].points) {
      if (!std::isfinite(o.X) || !std::isfinite(o.Y) || !std::isfinite(o.Z) ||
          !std::isfinite(o.x) || !std::isfinite(o.y))
        throw Error(std::string(who) + ": sample " + std::to_string(i) +
                    " has a non-finite target point");
    }
  }
}

// The mean of rigid transforms: translations averaged, rotation the chordal mean
// (projection of the summed matrices onto SO(3)).
vpHomogeneousMatrix mean_pose(const std::vector<vpHomogeneousMatrix>& M) {
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  for (const auto& m : M) {
    for (int i = 0; i < 3; ++i) {
      t[i] += m[static_cast<unsigned>(i)][3];
      for (int j = 0; j < 3; ++j) S(i, j) += m[static_cast<unsigned>(i)][static_cast<unsigned>(j)];
    }
  }
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(S, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  const Eigen::Matrix3d R = svd.matrixU() * D * svd.matrixV().transpose();
  vpHomogeneousMatrix out;
  for (int i = 0; i < 3; ++i) {
    out[static_cast<unsigned>(i)][3] = t[i] / static_cast<double>(M.size());
    for (int j = 0; j < 3; ++j) out[static_cast<unsigned>(i)][static_cast<unsigned>(j)] = R(i, j);
  }
  return out;
}

}  // namespace

EyeInHandRefined refine_eye_in_hand(const std::vector<HandEyeSample>& samples,
                                    const vpHomogeneousMatrix& eMc, const HandEyeDataCheck& check) {
  check_hand_eye_data(samples, check);
  check_points(samples, "refine_eye_in_hand");
  if (!eMc.isAnHomogeneousMatrix(1e-4))
    throw Error("refine_eye_in_hand: the initial eMc is not a rigid transform");
  std::vector<vpHomogeneousMatrix> wMt;
  for (const auto& s : samples) wMt.push_back(s.wMe * eMc * s.cMt);
  EyeInHandRefined out;
  out.eMc = eMc;
  out.wMt = mean_pose(wMt);
  const TwoPoseProblem::Chain chain = [&samples](std::size_t i, const vpHomogeneousMatrix& eMc_,
                                                 const vpHomogeneousMatrix& wMt_) {
    return (samples[i].wMe * eMc_).inverse() * wMt_;
  };
  out.report = refine_robust(samples, chain, out.eMc, out.wMt);
  return out;
}

EyeToHandRefined refine_eye_to_hand(const std::vector<HandEyeSample>& samples,
                                    const EyeToHandResult& initial, const HandEyeDataCheck& check) {
  check_hand_eye_data(samples, check);
  check_points(samples, "refine_eye_to_hand");
  if (!initial.wMc.isAnHomogeneousMatrix(1e-4) || !initial.eMt.isAnHomogeneousMatrix(1e-4))
    throw Error("refine_eye_to_hand: the initial wMc or eMt is not a rigid transform");
  EyeToHandRefined out;
  out.calibration = initial;
  const TwoPoseProblem::Chain chain = [&samples](std::size_t i, const vpHomogeneousMatrix& wMc,
                                                 const vpHomogeneousMatrix& eMt) {
    return wMc.inverse() * samples[i].wMe * eMt;
  };
  out.report = refine_robust(samples, chain, out.calibration.wMc, out.calibration.eMt);
  return out;
}

}  // namespace vistask::perception
