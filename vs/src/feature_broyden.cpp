#include <vistask/vs/feature_broyden.hpp>

#include <algorithm>
#include <cmath>
#include <utility>

#include <vistask/core/error.hpp>
#include <vistask/tasks/target.hpp>

#include "detail.hpp"

namespace vistask::vs {

std::shared_ptr<FeatureBroyden> FeatureBroyden::make(std::vector<std::string> features,
                                                     std::size_t cameras, BroydenParams params) {
  return std::shared_ptr<FeatureBroyden>(
      new FeatureBroyden(std::move(features), cameras, std::move(params)));
}

FeatureBroyden::FeatureBroyden(std::vector<std::string> features, std::size_t cameras,
                               BroydenParams params)
    : features_(std::move(features)), cameras_(cameras), estimator_(std::move(params)) {
  if (features_.empty()) throw Error("FeatureBroyden: no feature given");
  if (cameras_ == 0) throw Error("FeatureBroyden: no camera given");
  for (std::size_t i = 0; i < features_.size(); ++i) {
    if (features_[i].empty())
      throw Error("FeatureBroyden: feature " + std::to_string(i) + " has an empty name");
    for (std::size_t k = 0; k < i; ++k)
      if (features_[k] == features_[i])
        throw Error("FeatureBroyden: the feature '" + features_[i] + "' is given twice");
  }
  // e = (0, 0) - p per feature and camera: the pixels, negated (initialise undoes it).
  for (const std::string& f : features_)
    pixels_ = pixels_ && tasks::point_to_target(f, tasks::Target::fixed(vpImagePoint(0.0, 0.0)));
  const unsigned rows = static_cast<unsigned>(2 * features_.size() * cameras_);
  s_.resize(rows, true);
  s_prev_.resize(rows, true);
  ds_.resize(rows, true);
}

std::size_t FeatureBroyden::rank(std::size_t dof) const {
  const std::size_t n = features_.size();
  const std::size_t body = n == 1 ? 3 : n == 2 ? 5 : 6;
  return std::min({body, 2 * n * cameras_, dof});
}

ExplorationStatus FeatureBroyden::initialise(ServoLoop& loop) {
  const ExplorationStatus s = loop.initialise(pixels_);
  if (s != ExplorationStatus::Ok) return s;
  vpMatrix J = loop.jacobian();
  for (unsigned i = 0; i < J.getRows(); ++i)
    for (unsigned j = 0; j < J.getCols(); ++j) J[i][j] = -J[i][j];
  reset(J);
  return s;
}

void FeatureBroyden::reset(const vpMatrix& J) {
  if (J.getRows() != s_.size())
    throw Error("FeatureBroyden: the estimate has " + std::to_string(J.getRows()) +
                " rows, 2 per feature and camera make " + std::to_string(s_.size()));
  estimator_.reset(J, rank(J.getCols()));  // throws on a non-finite entry
  has_prev_ = false;
  last_ = UpdateStatus::SkippedInvalidInput;
}

bool FeatureBroyden::feature_motion(std::size_t camera, const std::string& feature,
                                    vpMatrix& J) const {
  if (!initialised() || camera >= cameras_) return false;
  const auto it = std::find(features_.begin(), features_.end(), feature);
  if (it == features_.end()) return false;
  const unsigned row =
      static_cast<unsigned>(2 * (std::size_t(it - features_.begin()) * cameras_ + camera));
  const vpMatrix& E = estimator_.jacobian();
  J.resize(2, E.getCols(), false);
  for (unsigned k = 0; k < 2; ++k)
    for (unsigned j = 0; j < E.getCols(); ++j) J[k][j] = E[row + k][j];
  return true;
}

FeatureMotion FeatureBroyden::motion() const {
  std::shared_ptr<const FeatureBroyden> self = shared_from_this();
  return [self](std::size_t camera, const std::string& feature, const vpImagePoint&, vpMatrix& J) {
    return self->feature_motion(camera, feature, J);
  };
}

bool FeatureBroyden::read(const tasks::Views& views, vpColVector& s) const {
  if (views.camera_count() < cameras_) return false;
  unsigned r = 0;
  for (const std::string& f : features_)
    for (std::size_t c = 0; c < cameras_; ++c, r += 2) {
      const vpImagePoint* p = views[c].find(f);
      if (p == nullptr || !std::isfinite(p->get_u()) || !std::isfinite(p->get_v())) return false;
      s[r] = p->get_u();
      s[r + 1] = p->get_v();
    }
  return true;
}

void FeatureBroyden::on_step(const StepSummary& st) {
  last_ = UpdateStatus::SkippedInvalidInput;
  if (!initialised() || st.q == nullptr || st.views == nullptr ||
      st.q->size() != jacobian().getCols() || !read(*st.views, s_)) {
    has_prev_ = false;
    return;
  }
  const vpColVector& q = *st.q;
  if (has_prev_) {
    dq_.resize(q.size(), false);
    detail::map(dq_) = detail::map(q) - detail::map(q_prev_);
    detail::map(ds_) = detail::map(s_) - detail::map(s_prev_);
    last_ = estimator_.update(dq_, ds_);
    // After a step too small to update from, the secant keeps its start (the loop's rule).
    if (last_ == UpdateStatus::SkippedSmallStep) return;
  }
  q_prev_ = q;
  s_prev_ = s_;
  has_prev_ = true;
}

}  // namespace vistask::vs
