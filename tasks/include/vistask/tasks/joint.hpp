#pragma once
//! \file joint.hpp
//! Joint-space terms: errors of the joint readout q itself (EvalContext::q), with their
//! exact Jacobians. Typical as secondary tasks, in the null-space of an image task
//! (`image_task >> posture(...)`).
//!
//! Both terms work on a selection of the joints (all by default): their rows are the
//! selected joints in the order given, and their joint_jacobian() is the selection matrix,
//! scaled. A readout of another size than the term's configuration gives JointsMissing.

#include <cstddef>
#include <string>
#include <vector>

#include <visp3/core/vpColVector.h>

#include <vistask/tasks/primitive.hpp>
#include <vistask/tasks/task.hpp>

namespace vistask::tasks {

//! Posture: e_i = w_i (q_j - q*_j) for the i-th selected joint j [rad] (the joints' own
//! unit: metres for a prismatic joint); one row per selected joint.
class Posture final : public Primitive {
 public:
  //! `q_desired` is a whole configuration (size dof); `joints` the indices of the joints held
  //! (all, in order, when empty); `weights` one positive weight per selected joint (all 1
  //! when empty). Throws vistask::Error naming an empty or non-finite q_desired, an index
  //! out of range or repeated, or a weight that is not finite and positive or a weight list
  //! of another size.
  explicit Posture(vpColVector q_desired, std::vector<unsigned> joints = {},
                   std::vector<double> weights = {});
  std::string name() const override;
  Space space() const override { return Space::Joint; }
  Unit unit() const override { return Unit::Radian; }
  std::size_t rows() const override { return joints_.size(); }
  std::size_t constrained_dof(std::size_t) const override { return joints_.size(); }
  //! JointsMissing when ctx.q does not have q_desired's size, Degenerate for a non-finite
  //! selected joint value.
  EvalResult evaluate(const EvalContext& ctx, double* e) const override;
  //! J[i][j] = w_i for the i-th selected joint j, 0 elsewhere.
  EvalResult joint_jacobian(const EvalContext& ctx, double* J) const override;
  bool same_as(const Primitive& other) const override;

  const vpColVector& desired() const { return q_desired_; }
  const std::vector<unsigned>& joints() const { return joints_; }

 private:
  vpColVector q_desired_;
  std::vector<unsigned> joints_;
  std::vector<double> weights_;
};

//! Joint centring: e_i = (q_j - m_j) / h_j for the i-th selected joint j, with the range
//! centre m = (q_min + q_max) / 2 and half range h = (q_max - q_min) / 2: -1 at the lower
//! limit, 0 at the centre, +1 at the upper. Normalised by the range so that a joint with a
//! short range counts as much as one with a long range, revolute or prismatic alike: the
//! rows are the gradient direction of Liégeois's joint-limit criterion (IEEE T-SMC 1977).
//! The rows are dimensionless; Unit has no such entry, so they are declared in radians, the
//! unit of joint rows, and a tolerance t on them means "within t half ranges of the centre".
class JointCentring final : public Primitive {
 public:
  //! `q_min` and `q_max` are the joint limits (size dof); `joints` as for Posture. Throws
  //! vistask::Error naming a size mismatch, an empty or non-finite limit, a joint with
  //! q_max <= q_min, or an index out of range or repeated.
  JointCentring(vpColVector q_min, vpColVector q_max, std::vector<unsigned> joints = {});
  std::string name() const override;
  Space space() const override { return Space::Joint; }
  Unit unit() const override { return Unit::Radian; }
  std::size_t rows() const override { return joints_.size(); }
  std::size_t constrained_dof(std::size_t) const override { return joints_.size(); }
  //! JointsMissing when ctx.q does not have the limits' size, Degenerate for a non-finite
  //! selected joint value.
  EvalResult evaluate(const EvalContext& ctx, double* e) const override;
  //! J[i][j] = 1 / h_j for the i-th selected joint j, 0 elsewhere.
  EvalResult joint_jacobian(const EvalContext& ctx, double* J) const override;
  bool same_as(const Primitive& other) const override;

 private:
  vpColVector q_min_, q_max_;
  std::vector<unsigned> joints_;
};

//! Posture as a one-term task.
Task posture(const vpColVector& q_desired, std::vector<unsigned> joints = {},
             std::vector<double> weights = {});
//! Joint centring as a one-term task.
Task joint_centring(const vpColVector& q_min, const vpColVector& q_max,
                    std::vector<unsigned> joints = {});

}  // namespace vistask::tasks
