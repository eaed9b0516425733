#include <vistask/interfaces/display/fine_reach.hpp>

#include <cmath>
#include <memory>
#include <string>

#include <visp3/core/vpHomogeneousMatrix.h>

#include <vistask/core/error.hpp>
#include <vistask/tasks/cartesian.hpp>
#include <vistask/tasks/target.hpp>
#include <vistask/tasks/task.hpp>

namespace vistask::interfaces::display {

namespace {

bool finite(const vpTranslationVector& p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}

void check_finite(const vpTranslationVector& p, const char* name) {
  if (!finite(p))
    throw Error(std::string("fine reach: ") + name + " is not finite: (" + format_value(p[0]) +
                ", " + format_value(p[1]) + ", " + format_value(p[2]) + ")");
}

double dot(const vpTranslationVector& a, const vpTranslationVector& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// The frame a pose name ends with: "wMg" -> "g".
std::string moving_frame(const std::string& pose) {
  const std::size_t m = pose.find('M');
  return m == std::string::npos ? std::string() : pose.substr(m + 1);
}

// The pose, when it is in the views and finite.
tasks::EvalResult read_pose(const tasks::EvalContext& ctx, const std::string& name,
                            const vpHomogeneousMatrix*& M) {
  M = ctx.views.pose(name);
  if (M == nullptr) return tasks::EvalResult::with(tasks::EvalStatus::PoseMissing, name);
  for (unsigned i = 0; i < 3; ++i)
    for (unsigned j = 0; j < 4; ++j)
      if (!std::isfinite((*M)[i][j])) return tasks::EvalResult::degenerate(name);
  return {};
}

}  // namespace

ApproachDistance::ApproachDistance(std::string pose, std::string frame,
                                   const vpTranslationVector& goal_a,
                                   const vpTranslationVector& direction_a)
    : pose_(std::move(pose)), frame_(std::move(frame)), goal_(goal_a) {
  if (pose_.empty() || frame_.empty())
    throw Error("approach_distance: the pose and the frame must be named");
  if (pose_.size() <= frame_.size() + 1 ||
      pose_.compare(pose_.size() - frame_.size() - 1, frame_.size() + 1, "M" + frame_) != 0)
    throw Error("approach_distance: the pose '" + pose_ + "' does not end with 'M" + frame_ + "'");
  check_finite(goal_a, "the goal");
  check_finite(direction_a, "the direction");
  const double n = direction_a.frobeniusNorm();
  if (!(n > 1e-9)) throw Error("approach_distance(" + pose_ + "): the direction is zero");
  direction_ = direction_a / n;
}

std::string ApproachDistance::name() const {
  return "approach_distance(" + pose_ + ", (" + format_value(goal_[0]) + ", " +
         format_value(goal_[1]) + ", " + format_value(goal_[2]) + ") m along (" +
         format_value(direction_[0]) + ", " + format_value(direction_[1]) + ", " +
         format_value(direction_[2]) + "))";
}

tasks::EvalResult ApproachDistance::evaluate(const tasks::EvalContext& ctx, double* e) const {
  const vpHomogeneousMatrix* aMb = nullptr;
  if (tasks::EvalResult r = read_pose(ctx, pose_, aMb); !r.ok()) return r;
  e[0] = dot(aMb->getTranslationVector() - goal_, direction_);
  return {};
}

tasks::EvalResult ApproachDistance::twist_jacobian(const tasks::EvalContext& ctx, double* J) const {
  const vpHomogeneousMatrix* aMb = nullptr;
  if (tasks::EvalResult r = read_pose(ctx, pose_, aMb); !r.ok()) return r;
  // d e / d v_b = d_aᵀ aRb for the translation, nothing for the rotation.
  for (unsigned c = 0; c < 3; ++c) {
    double v = 0.0;
    for (unsigned r = 0; r < 3; ++r) v += direction_[r] * (*aMb)[r][c];
    J[c] = v;
    J[3 + c] = 0.0;
  }
  return {};
}

bool ApproachDistance::same_as(const tasks::Primitive& other) const {
  const auto* o = dynamic_cast<const ApproachDistance*>(&other);
  if (o == nullptr || o->pose_ != pose_ || o->frame_ != frame_) return false;
  for (unsigned i = 0; i < 3; ++i)
    if (o->goal_[i] != goal_[i] || o->direction_[i] != direction_[i]) return false;
  return true;
}

void FineReachParams::validate() const {
  const auto positive = [](double x, const char* name) {
    if (!std::isfinite(x) || x <= 0.0)
      throw Error(std::string("FineReachParams: ") + name + " must be finite and > 0, got " +
                  format_value(x));
  };
  if (target_feature.empty()) throw Error("FineReachParams: target_feature must not be empty");
  if (moving_frame(hand_pose).empty())
    throw Error("FineReachParams: hand_pose '" + hand_pose + "' is not a pose name aMb");
  if (moving_frame(grasp_pose).empty())
    throw Error("FineReachParams: grasp_pose '" + grasp_pose + "' is not a pose name aMb");
  if (grasp_pixel && (!std::isfinite(grasp_pixel->get_u()) || !std::isfinite(grasp_pixel->get_v())))
    throw Error("FineReachParams: grasp_pixel must be finite");
  if (!std::isfinite(stop_short_m))
    throw Error("FineReachParams: stop_short_m must be finite, got " + format_value(stop_short_m));
  positive(tolerance_px, "tolerance_px");
  positive(tolerance_rad, "tolerance_rad");
  positive(tolerance_m, "tolerance_m");
  positive(max_time, "max_time");
  if (max_iterations == 0) throw Error("FineReachParams: max_iterations must be > 0");
}

FineGoal fine_goal(const vpTranslationVector& p_w, const vpTranslationVector& direction_w,
                   const vpTranslationVector& face_w, const vpCameraParameters& hand_camera,
                   const FineReachParams& params) {
  params.validate();
  check_finite(p_w, "the pre-grasp");
  check_finite(direction_w, "the approach direction");
  check_finite(face_w, "the object's face");
  const double n = direction_w.frobeniusNorm();
  if (!(n > 1e-9)) throw Error("fine reach: the approach direction is zero");
  FineGoal g;
  g.direction_w = direction_w / n;
  const double along = dot(face_w - p_w, g.direction_w);
  g.goal_w = p_w + g.direction_w * (along - params.stop_short_m);
  g.axis_weight = hand_camera.get_px();
  if (!std::isfinite(g.axis_weight) || g.axis_weight <= 0.0)
    throw Error("fine reach: the hand camera's focal length must be finite and > 0, got " +
                format_value(g.axis_weight));
  g.grasp_pixel = params.grasp_pixel ? *params.grasp_pixel
                                     : vpImagePoint(hand_camera.get_v0(), hand_camera.get_u0());
  return g;
}

vs::Stage fine_reach_stage(const FineGoal& goal, const FineReachParams& params) {
  params.validate();
  check_finite(goal.goal_w, "the goal");
  check_finite(goal.direction_w, "the approach direction");
  if (!std::isfinite(goal.grasp_pixel.get_u()) || !std::isfinite(goal.grasp_pixel.get_v()))
    throw Error("fine reach: the grasp pixel is not finite");
  const double n = goal.direction_w.frobeniusNorm();
  if (!(n > 1e-9)) throw Error("fine reach: the approach direction is zero");
  const vpTranslationVector d = goal.direction_w / n;

  const tasks::Task centring =
      tasks::point_to_target(params.target_feature, tasks::Target::fixed(goal.grasp_pixel));
  vpColVector z_e(3, 0.0), d_w(3);
  z_e[2] = 1.0;
  for (unsigned i = 0; i < 3; ++i) d_w[i] = d[i];
  if (!std::isfinite(goal.axis_weight) || goal.axis_weight <= 0.0)
    throw Error("fine reach: axis_weight must be finite and > 0, got " +
                format_value(goal.axis_weight));
  const tasks::Task axis(std::make_shared<tasks::AxisAlignment>(
                             params.hand_pose, moving_frame(params.hand_pose), z_e, d_w),
                         goal.axis_weight);
  const tasks::Task approach(std::make_shared<ApproachDistance>(
      params.grasp_pose, moving_frame(params.grasp_pose), goal.goal_w, d));

  vs::Stage s("fine", (centring && axis) >> approach, params.tolerance_px, params.max_iterations);
  s.tolerance_rad = params.tolerance_rad * goal.axis_weight;
  s.tolerance_m = params.tolerance_m;
  s.hold = true;
  s.max_time = params.max_time;
  const std::string grasp_pose = params.grasp_pose;
  const vpTranslationVector goal_w = goal.goal_w;
  const double tol_m = params.tolerance_m, tol_px = s.tolerance_px, tol_rad = *s.tolerance_rad;
  // A holding stage never reports Converged: the guard judges level 0 by its tolerances.
  s.guards.push_back(
      {"done", [grasp_pose, goal_w, d, tol_m, tol_px, tol_rad](const vs::StepSummary& sum) {
         if (!sum.evaluated || sum.views == nullptr || !(sum.rms[tasks::Unit::Pixel] < tol_px) ||
             !(sum.rms[tasks::Unit::Radian] < tol_rad))
           return false;
         const vpHomogeneousMatrix* wMg = sum.views->pose(grasp_pose);
         if (wMg == nullptr) return false;
         const double along = dot(goal_w - wMg->getTranslationVector(), d);
         return std::abs(along) < tol_m;
       }});
  s.exit_events.push_back("cancel");
  s.validate();
  return s;
}

}  // namespace vistask::interfaces::display
