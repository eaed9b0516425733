#include <vistask/tasks/joint.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

#include <vistask/core/error.hpp>

namespace vistask::tasks {

namespace {

std::string values(const vpColVector& q) {
  std::ostringstream s;
  s << "(";
  for (unsigned i = 0; i < q.size(); ++i) s << (i ? ", " : "") << q[i];
  s << ")";
  return s.str();
}

std::string indices(const std::vector<unsigned>& j) {
  std::string s = "{";
  for (std::size_t i = 0; i < j.size(); ++i) s += (i ? ", " : "") + std::to_string(j[i]);
  return s + "}";
}

void require_configuration(const std::string& term, const std::string& what, const vpColVector& q) {
  if (q.size() == 0) throw Error(term + ": " + what + " is empty");
  for (unsigned i = 0; i < q.size(); ++i)
    if (!std::isfinite(q[i])) {
      std::ostringstream msg;
      msg << term << ": " << what << "[" << i << "] = " << q[i] << " is not finite";
      throw Error(msg.str());
    }
}

// The selected joints, all in order when `joints` is empty; throws on a bad index.
std::vector<unsigned> selection(const std::string& term, std::vector<unsigned> joints,
                                unsigned dof) {
  if (joints.empty()) {
    joints.resize(dof);
    for (unsigned i = 0; i < dof; ++i) joints[i] = i;
    return joints;
  }
  for (std::size_t i = 0; i < joints.size(); ++i) {
    if (joints[i] >= dof)
      throw Error(term + ": joint index " + std::to_string(joints[i]) + " is out of range for " +
                  std::to_string(dof) + " joints");
    if (std::find(joints.begin(), joints.begin() + static_cast<std::ptrdiff_t>(i), joints[i]) !=
        joints.begin() + static_cast<std::ptrdiff_t>(i))
      throw Error(term + ": joint index " + std::to_string(joints[i]) + " is selected twice");
  }
  return joints;
}

// JointsMissing unless q has `dof` entries, Degenerate for a non-finite selected entry.
EvalResult check_readout(const vpColVector& q, unsigned dof, const std::vector<unsigned>& joints) {
  if (q.size() != dof)
    return EvalResult::with(
        EvalStatus::JointsMissing,
        "q (size " + std::to_string(q.size()) + ", expected " + std::to_string(dof) + ")");
  for (unsigned j : joints)
    if (!std::isfinite(q[j])) return EvalResult::degenerate("q[" + std::to_string(j) + "]");
  return {};
}

bool same_values(const vpColVector& a, const vpColVector& b) {
  if (a.size() != b.size()) return false;
  for (unsigned i = 0; i < a.size(); ++i)
    if (a[i] != b[i]) return false;
  return true;
}

}  // namespace

// ---- posture -------------------------------------------------------------------------------

Posture::Posture(vpColVector q_desired, std::vector<unsigned> joints, std::vector<double> weights)
    : q_desired_(std::move(q_desired)) {
  require_configuration("posture", "q_desired", q_desired_);
  joints_ = selection("posture", std::move(joints), q_desired_.size());
  if (weights.empty()) weights.assign(joints_.size(), 1.0);
  if (weights.size() != joints_.size())
    throw Error("posture: " + std::to_string(weights.size()) + " weights for " +
                std::to_string(joints_.size()) + " selected joints");
  for (std::size_t i = 0; i < weights.size(); ++i)
    if (!std::isfinite(weights[i]) || !(weights[i] > 0.0)) {
      std::ostringstream msg;
      msg << "posture: the weight " << weights[i] << " of joint " << joints_[i]
          << " must be finite and positive";
      throw Error(msg.str());
    }
  weights_ = std::move(weights);
}

std::string Posture::name() const {
  std::string s = "posture(" + values(q_desired_);
  if (joints_.size() != q_desired_.size()) s += ", joints " + indices(joints_);
  return s + ")";
}

EvalResult Posture::evaluate(const EvalContext& ctx, double* e) const {
  if (EvalResult r = check_readout(ctx.q, q_desired_.size(), joints_); !r.ok()) return r;
  for (std::size_t i = 0; i < joints_.size(); ++i)
    e[i] = weights_[i] * (ctx.q[joints_[i]] - q_desired_[joints_[i]]);
  return {};
}

EvalResult Posture::joint_jacobian(const EvalContext& ctx, double* J) const {
  if (EvalResult r = check_readout(ctx.q, q_desired_.size(), joints_); !r.ok()) return r;
  const std::size_t dof = q_desired_.size();
  std::fill(J, J + joints_.size() * dof, 0.0);
  for (std::size_t i = 0; i < joints_.size(); ++i) J[i * dof + joints_[i]] = weights_[i];
  return {};
}

bool Posture::same_as(const Primitive& other) const {
  const auto* o = dynamic_cast<const Posture*>(&other);
  return o != nullptr && same_values(o->q_desired_, q_desired_) && o->joints_ == joints_ &&
         o->weights_ == weights_;
}

// ---- joint centring ------------------------------------------------------------------------

JointCentring::JointCentring(vpColVector q_min, vpColVector q_max, std::vector<unsigned> joints)
    : q_min_(std::move(q_min)), q_max_(std::move(q_max)) {
  require_configuration("joint_centring", "q_min", q_min_);
  require_configuration("joint_centring", "q_max", q_max_);
  if (q_min_.size() != q_max_.size())
    throw Error("joint_centring: q_min has " + std::to_string(q_min_.size()) +
                " joints but q_max has " + std::to_string(q_max_.size()));
  for (unsigned i = 0; i < q_min_.size(); ++i)
    if (!(q_max_[i] > q_min_[i])) {
      std::ostringstream msg;
      msg << "joint_centring: joint " << i << " has q_max = " << q_max_[i]
          << " not above q_min = " << q_min_[i];
      throw Error(msg.str());
    }
  joints_ = selection("joint_centring", std::move(joints), q_min_.size());
}

std::string JointCentring::name() const {
  std::string s = "joint_centring(" + values(q_min_) + " .. " + values(q_max_);
  if (joints_.size() != q_min_.size()) s += ", joints " + indices(joints_);
  return s + ")";
}

EvalResult JointCentring::evaluate(const EvalContext& ctx, double* e) const {
  if (EvalResult r = check_readout(ctx.q, q_min_.size(), joints_); !r.ok()) return r;
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    const unsigned j = joints_[i];
    const double centre = 0.5 * (q_min_[j] + q_max_[j]), half = 0.5 * (q_max_[j] - q_min_[j]);
    e[i] = (ctx.q[j] - centre) / half;
  }
  return {};
}

EvalResult JointCentring::joint_jacobian(const EvalContext& ctx, double* J) const {
  if (EvalResult r = check_readout(ctx.q, q_min_.size(), joints_); !r.ok()) return r;
  const std::size_t dof = q_min_.size();
  std::fill(J, J + joints_.size() * dof, 0.0);
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    const unsigned j = joints_[i];
    J[i * dof + j] = 1.0 / (0.5 * (q_max_[j] - q_min_[j]));
  }
  return {};
}

bool JointCentring::same_as(const Primitive& other) const {
  const auto* o = dynamic_cast<const JointCentring*>(&other);
  return o != nullptr && same_values(o->q_min_, q_min_) && same_values(o->q_max_, q_max_) &&
         o->joints_ == joints_;
}

// ---- builders ------------------------------------------------------------------------------

Task posture(const vpColVector& q_desired, std::vector<unsigned> joints,
             std::vector<double> weights) {
  return Task(std::make_shared<Posture>(q_desired, std::move(joints), std::move(weights)));
}

Task joint_centring(const vpColVector& q_min, const vpColVector& q_max,
                    std::vector<unsigned> joints) {
  return Task(std::make_shared<JointCentring>(q_min, q_max, std::move(joints)));
}

}  // namespace vistask::tasks
