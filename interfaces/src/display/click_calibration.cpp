#include <vistask/interfaces/display/click_calibration.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <vistask/core/error.hpp>
#include <vistask/perception/registration.hpp>

namespace vistask::interfaces::display {

namespace {

bool finite(const vpTranslationVector& p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}

std::string text(const vpTranslationVector& p) {
  return "(" + format_value(p[0]) + ", " + format_value(p[1]) + ", " + format_value(p[2]) + ")";
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

std::vector<vpTranslationVector> octahedron_points(const vpTranslationVector& centre_w,
                                                   double half_span_m) {
  if (!finite(centre_w) || !std::isfinite(half_span_m) || half_span_m <= 0.0)
    throw Error("octahedron_points: centre_w " + text(centre_w) +
                " must be finite and half_span_m > 0, got " + format_value(half_span_m));
  std::vector<vpTranslationVector> points;
  for (unsigned axis = 0; axis < 3; ++axis) {
    for (double sign : {1.0, -1.0}) {
      vpTranslationVector p = centre_w;
      p[axis] += sign * half_span_m;
      points.push_back(p);
    }
  }
  return points;
}

void ClickCalibrationParams::validate() const {
  if (points_w.size() < 3)
    throw Error("ClickCalibrationParams: points_w needs at least 3 points, got " +
                std::to_string(points_w.size()));
  for (std::size_t i = 0; i < points_w.size(); ++i)
    if (!finite(points_w[i]))
      throw Error("ClickCalibrationParams: points_w[" + std::to_string(i) + "] " +
                  text(points_w[i]) + " is not finite");
  lift.validate();
  if (!std::isfinite(suspect_factor) || suspect_factor <= 0.0)
    throw Error("ClickCalibrationParams: suspect_factor must be finite and > 0, got " +
                format_value(suspect_factor));
  if (!std::isfinite(min_suspect_m) || min_suspect_m <= 0.0)
    throw Error("ClickCalibrationParams: min_suspect_m must be finite and > 0, got " +
                format_value(min_suspect_m));
}

const char* to_string(CalibrationClickStatus status) {
  switch (status) {
    case CalibrationClickStatus::Recorded:
      return "recorded";
    case CalibrationClickStatus::OutsideImage:
      return "outside image";
    case CalibrationClickStatus::NoDepth:
      return "no depth";
    case CalibrationClickStatus::BadMarker:
      return "bad marker";
    case CalibrationClickStatus::AllTaken:
      return "all taken";
  }
  return "unknown";
}

const char* to_string(CalibrationStatus status) {
  switch (status) {
    case CalibrationStatus::Ok:
      return "ok";
    case CalibrationStatus::NotEnoughPairs:
      return "not enough pairs";
    case CalibrationStatus::Degenerate:
      return "degenerate";
  }
  return "unknown";
}

CalibrationResult calibrate_from_pairs(const std::vector<vpTranslationVector>& points_w,
                                       const std::vector<vpTranslationVector>& points_k,
                                       const ClickCalibrationParams& params,
                                       std::vector<std::size_t> steps) {
  params.validate();
  if (points_w.size() != points_k.size())
    throw Error("calibrate_from_pairs: " + std::to_string(points_w.size()) + " points in w, " +
                std::to_string(points_k.size()) + " in k");
  for (std::size_t i = 0; i < points_w.size(); ++i)
    if (!finite(points_w[i]) || !finite(points_k[i]))
      throw Error("calibrate_from_pairs: pair " + std::to_string(i) +
                  " is not finite: " + text(points_w[i]) + " in w, " + text(points_k[i]) + " in k");
  if (steps.empty())
    for (std::size_t i = 0; i < points_w.size(); ++i) steps.push_back(i);
  if (steps.size() != points_w.size())
    throw Error("calibrate_from_pairs: " + std::to_string(steps.size()) + " steps for " +
                std::to_string(points_w.size()) + " pairs");

  CalibrationResult out;
  out.steps = steps;
  const std::size_t n = points_w.size();
  if (n < 3) {
    out.status = CalibrationStatus::NotEnoughPairs;
    out.message = "calibration needs at least 3 pairs, got " + std::to_string(n);
    return out;
  }
  perception::Registration reg;
  try {
    reg = perception::register_points(points_w, points_k);
  } catch (const Error& e) {
    // Sizes and finiteness are checked above: what is left is degenerate geometry.
    out.status = CalibrationStatus::Degenerate;
    out.message = e.what();
    return out;
  }
  out.status = CalibrationStatus::Ok;
  out.wMk = reg.aMb;
  out.residuals_m = reg.residuals_m;
  out.rms_m = reg.rms_m;
  out.max_m = reg.max_m;

  // Per pair: the fit without it, its residual under that fit, and the others' median
  // residual under the same fit. A wrong click is far from a fit that explains the others
  // well; a good click is not, and its fit carries the wrong one's error.
  std::vector<double> judged = out.residuals_m;
  std::vector<double> scale(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<double> others;
    for (std::size_t j = 0; j < n; ++j)
      if (j != i) others.push_back(out.residuals_m[j]);
    scale[i] = median(others);
  }
  if (n >= 4) {
    for (std::size_t i = 0; i < n; ++i) {
      std::vector<vpTranslationVector> w, k;
      for (std::size_t j = 0; j < n; ++j) {
        if (j == i) continue;
        w.push_back(points_w[j]);
        k.push_back(points_k[j]);
      }
      double loo = std::numeric_limits<double>::infinity();
      try {
        const auto fit = perception::register_points(w, k);
        loo = (points_w[i] - fit.aMb * points_k[i]).frobeniusNorm();
        scale[i] = median(fit.residuals_m);
      } catch (const Error&) {
        // The others alone are degenerate: nothing tells this pair apart from them.
        scale[i] = 0.0;
      }
      out.loo_residuals_m.push_back(loo);
    }
    judged = out.loo_residuals_m;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double ratio = scale[i] > 0.0
                             ? judged[i] / scale[i]
                             : (judged[i] > 0.0 ? std::numeric_limits<double>::infinity() : 0.0);
    out.ratios.push_back(ratio);
    if (judged[i] > params.min_suspect_m && ratio > params.suspect_factor)
      out.suspect_steps.push_back(steps[i]);
  }
  const auto worst = static_cast<std::size_t>(
      std::max_element(out.ratios.begin(), out.ratios.end()) - out.ratios.begin());
  out.worst_step = steps[worst];
  out.worst_ratio = out.ratios[worst];
  return out;
}

ClickCalibration::ClickCalibration(ClickCalibrationParams params) : params_(std::move(params)) {
  params_.validate();
  pairs_.resize(params_.points_w.size());
}

std::size_t ClickCalibration::step() const {
  for (std::size_t i = 0; i < pairs_.size(); ++i)
    if (!pairs_[i]) return i;
  return pairs_.size();
}

std::optional<vpTranslationVector> ClickCalibration::target_w() const {
  const std::size_t s = step();
  if (s == pairs_.size()) return std::nullopt;
  return params_.points_w[s];
}

CalibrationClickStatus ClickCalibration::add_click(const perception::OrganisedCloud& cloud,
                                                   const vpImagePoint& click,
                                                   const vpTranslationVector& marker_w) {
  const std::size_t s = step();
  if (s == pairs_.size()) return CalibrationClickStatus::AllTaken;
  const ClickPoint p = lift_click(cloud, click, params_.lift);
  if (p.status == ClickStatus::OutsideImage) return CalibrationClickStatus::OutsideImage;
  if (p.status == ClickStatus::NoDepth) return CalibrationClickStatus::NoDepth;
  if (!finite(marker_w)) return CalibrationClickStatus::BadMarker;
  pairs_[s] = Pair{marker_w, p};
  return CalibrationClickStatus::Recorded;
}

void ClickCalibration::retake(std::size_t step) {
  if (step >= pairs_.size())
    throw Error("ClickCalibration::retake: step " + std::to_string(step) + " is beyond the " +
                std::to_string(pairs_.size()) + " points");
  pairs_[step].reset();
}

CalibrationResult ClickCalibration::solve() const {
  std::vector<vpTranslationVector> w, k;
  std::vector<std::size_t> steps;
  for (std::size_t i = 0; i < pairs_.size(); ++i) {
    if (!pairs_[i]) continue;
    w.push_back(pairs_[i]->marker_w);
    k.push_back(pairs_[i]->click.p_k);
    steps.push_back(i);
  }
  if (steps.empty()) {
    CalibrationResult out;
    out.status = CalibrationStatus::NotEnoughPairs;
    out.message = "calibration needs at least 3 pairs, got 0";
    return out;
  }
  return calibrate_from_pairs(w, k, params_, steps);
}

}  // namespace vistask::interfaces::display
