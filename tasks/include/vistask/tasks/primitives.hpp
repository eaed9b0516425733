#pragma once
//! \file primitives.hpp
//! The standard image-space primitives (thesis §3.1.1.2). All errors are in pixels.

#include <string>

#include <vistask/tasks/primitive.hpp>
#include <vistask/tasks/target.hpp>

namespace vistask::tasks {

//! Point-to-point, thesis eq. 3.6: e = b - a, two rows (u, v) per camera. Drives feature a
//! onto feature b. Projectively decidable.
class PointToPoint final : public Primitive {
 public:
  PointToPoint(std::string a, std::string b);
  std::string name() const override;
  std::vector<std::string> features() const override { return {a_, b_}; }
  std::size_t rows() const override { return 2; }
  std::string component_name(std::size_t k) const override { return k == 0 ? "u" : "v"; }
  std::size_t constrained_dof(std::size_t cameras) const override {
    return cameras > 1 ? 3 : 2 * cameras;
  }
  EvalResult evaluate(const EvalContext& ctx, double* e) const override;
  //! -I for a, +I for b.
  EvalResult error_gradient(const EvalContext& ctx, const std::string& feature,
                            double* d) const override;
  bool same_as(const Primitive& other) const override;

 private:
  std::string a_, b_;
};

//! Point-to-target: e = t - p, two rows (u, v) per camera, with t a Target (constant, moving
//! or projected): the point-to-point of thesis eq. 3.6 onto a desired position rather than
//! onto an observed feature. A moving target gives ∂e/∂t = its image velocity.
class PointToTarget final : public Primitive {
 public:
  PointToTarget(std::string p, Target target);
  std::string name() const override;
  std::vector<std::string> features() const override { return {p_}; }
  std::size_t rows() const override { return 2; }
  std::string component_name(std::size_t k) const override { return k == 0 ? "u" : "v"; }
  std::size_t constrained_dof(std::size_t cameras) const override {
    return cameras > 1 ? 3 : 2 * cameras;
  }
  EvalResult evaluate(const EvalContext& ctx, double* e) const override;
  //! -I for p.
  EvalResult error_gradient(const EvalContext& ctx, const std::string& feature,
                            double* d) const override;
  bool time_varying() const override { return target_.time_varying(); }
  EvalResult error_rate(const EvalContext& ctx, double* de_dt) const override;
  bool same_as(const Primitive& other) const override;
  const Target& target() const { return target_; }

 private:
  std::string p_;
  Target target_;
};

//! Point-to-line, thesis eq. 3.7: e = p . l(a, b), the signed pixel distance of feature p
//! from the image line through features a and b; one row per camera. Projectively
//! decidable.
class PointToLine final : public Primitive {
 public:
  PointToLine(std::string p, std::string a, std::string b);
  std::string name() const override;
  std::vector<std::string> features() const override { return {p_, a_, b_}; }
  std::size_t rows() const override { return 1; }
  //! "distance": the signed distance from the line.
  std::string component_name(std::size_t) const override { return "distance"; }
  std::size_t constrained_dof(std::size_t cameras) const override {
    return cameras > 1 ? 2 : cameras;
  }
  EvalResult evaluate(const EvalContext& ctx, double* e) const override;
  //! The line's unit normal (a, b) for p; numerical for the line's points a and b.
  EvalResult error_gradient(const EvalContext& ctx, const std::string& feature,
                            double* d) const override;
  bool same_as(const Primitive& other) const override;

 private:
  std::string p_, a_, b_;
};

//! Line-through-target: e = t . l(a, b), the signed pixel distance of a Target t from the
//! image line through features a and b; one row per camera. The point-to-line of thesis
//! eq. 3.7 with the point a desired position (a projected 3D point, say) rather than an
//! observed feature: a tool's axis aimed at an object. A moving target gives
//! ∂e/∂t = (l_a, l_b) . its image velocity.
class LineThroughTarget final : public Primitive {
 public:
  LineThroughTarget(std::string a, std::string b, Target target);
  std::string name() const override;
  std::vector<std::string> features() const override { return {a_, b_}; }
  std::size_t rows() const override { return 1; }
  std::size_t constrained_dof(std::size_t cameras) const override {
    return cameras > 1 ? 2 : cameras;
  }
  EvalResult evaluate(const EvalContext& ctx, double* e) const override;
  bool time_varying() const override { return target_.time_varying(); }
  EvalResult error_rate(const EvalContext& ctx, double* de_dt) const override;
  bool same_as(const Primitive& other) const override;
  const Target& target() const { return target_; }

 private:
  std::string a_, b_;
  Target target_;
};

//! Line-to-line (collinearity of two segments): the signed distances of b1 and of b2 from
//! the image line through a1 and a2; two rows per camera. Projectively decidable.
class LineToLine final : public Primitive {
 public:
  LineToLine(std::string a1, std::string a2, std::string b1, std::string b2);
  std::string name() const override;
  std::vector<std::string> features() const override { return {a1_, a2_, b1_, b2_}; }
  std::size_t rows() const override { return 2; }
  std::size_t constrained_dof(std::size_t cameras) const override {
    return cameras > 1 ? 4 : 2 * cameras;
  }
  EvalResult evaluate(const EvalContext& ctx, double* e) const override;
  bool same_as(const Primitive& other) const override;

 private:
  std::string a1_, a2_, b1_, b2_;
};

//! Parallel lines: (b2 - b1) . n_a, the extent of segment b1b2 across the direction of the
//! line a1a2 (|b| sin of the angle between them, in pixels); one row per camera. Image
//! parallelism implies 3D parallelism only under affine calibration.
class ParallelLines final : public Primitive {
 public:
  ParallelLines(std::string a1, std::string a2, std::string b1, std::string b2);
  std::string name() const override;
  std::vector<std::string> features() const override { return {a1_, a2_, b1_, b2_}; }
  std::size_t rows() const override { return 1; }
  std::size_t constrained_dof(std::size_t cameras) const override {
    return cameras > 1 ? 2 : cameras;
  }
  Decidability decidability() const override { return Decidability::Affine; }
  EvalResult evaluate(const EvalContext& ctx, double* e) const override;
  bool same_as(const Primitive& other) const override;

 private:
  std::string a1_, a2_, b1_, b2_;
};

}  // namespace vistask::tasks
