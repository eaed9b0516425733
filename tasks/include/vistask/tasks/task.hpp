#pragma once
//! \file task.hpp
//! A task is a value: priority levels, each a stack of weighted terms whose error rows are
//! concatenated in order — term after term and, within an image term, camera after camera
//! (the AND operator of thesis eq. 3.8). `a && b` stacks at equal priority; `a >> b` puts
//! b below a, to act only in a's null-space. Rows carry structured metadata (RowInfo);
//! nothing parses labels.

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <visp3/core/vpColVector.h>

#include <vistask/tasks/dof_selection.hpp>
#include <vistask/tasks/primitive.hpp>
#include <vistask/tasks/primitives.hpp>

namespace vistask::tasks {

//! One stacked constraint: a primitive, the weight of its rows and the command degrees of
//! freedom it may use.
struct Term {
  std::shared_ptr<const Primitive> primitive;
  double weight{1.0};
  DofSelection dofs;
  //! Structural equality (Primitive::same_as, equal weight and selection).
  friend bool operator==(const Term& a, const Term& b);
};

//! What one error row is.
struct RowInfo {
  //! Priority level (0 is the highest).
  std::size_t level{0};
  //! Index of the term in its level.
  std::size_t term{0};
  //! The camera of an image row; kNoCamera for Cartesian and joint rows.
  std::size_t camera{0};
  //! Index of the row within the term (and camera).
  std::size_t component{0};
  Unit unit{Unit::Pixel};
  static constexpr std::size_t kNoCamera = static_cast<std::size_t>(-1);
};

class Task {
 public:
  //! The empty task (no rows).
  Task() = default;
  //! A task of one primitive; throws vistask::Error when it is null or declares no rows.
  explicit Task(std::shared_ptr<const Primitive> primitive, double weight = 1.0);

  //! The same task with every row weight multiplied by w (w > 0, finite).
  Task weighted(double w) const;
  //! The same task with every term restricted to the selected degrees of freedom.
  Task only(const DofSelection& dofs) const;

  //! Stacking (AND) level by level: level i of the result holds level i of a, then level i
  //! of b.
  friend Task operator&&(const Task& a, const Task& b);
  //! Priority: the levels of a, then those of b (b acts in a's null-space).
  friend Task operator>>(const Task& a, const Task& b);
  //! Structural equality, level by level and term by term.
  friend bool operator==(const Task& a, const Task& b);
  friend bool operator!=(const Task& a, const Task& b) { return !(a == b); }

  bool empty() const { return levels_.empty(); }
  std::size_t level_count() const { return levels_.size(); }
  const std::vector<Term>& level(std::size_t i) const { return levels_.at(i); }
  //! The terms of level 0 (the whole task when it has one level).
  const std::vector<Term>& terms() const;

  //! Rows of every level for a rig of `camera_count` cameras.
  std::size_t rows(std::size_t camera_count) const;
  //! Rows of one level.
  std::size_t rows(std::size_t level, std::size_t camera_count) const;
  //! What each row is, in the order of evaluate().
  std::vector<RowInfo> row_info(std::size_t camera_count) const;
  //! The rank a level gives its Jacobian on a robot of `dof` degrees of freedom: the motion
  //! its terms constrain (image and Cartesian terms at most the 6 of one rigid body, plus
  //! one per constrained joint), at most rows and dof. Replaces hand-set ranks.
  std::size_t rank(std::size_t level, std::size_t camera_count, std::size_t dof) const;
  //! The units the rows use.
  std::vector<Unit> units() const;
  //! The strongest calibration any part needs (Projective for the empty task).
  Decidability decidability() const;
  //! Every feature the task reads, without repetition, in first-use order.
  std::vector<std::string> features() const;
  //! True when a term's error moves with time (a moving target).
  bool time_varying() const;
  //! True when some term does not use every degree of freedom.
  bool restricts_dofs() const;
  //! Throws vistask::Error naming the first feature that is not in `known`.
  void validate(const std::vector<std::string>& known) const;
  //! Human-readable description: terms joined by " && ", levels by " >> ".
  std::string name() const;
  //! The description of the term a row belongs to.
  std::string term_name(const RowInfo& row) const;
  //! The name of a row within its term (Primitive::component_name), e.g. "u".
  std::string component_name(const RowInfo& row) const;

  //! Evaluates the stacked, weighted error of every level on all cameras of `views`;
  //! resizes e to rows(views.camera_count()). Never throws; on a non-Ok status e is set to
  //! zero and the result names the term (and camera) that failed.
  EvalResult evaluate(const Views& views, double time, const vpColVector& q, vpColVector& e) const;
  //! The same at time 0 without joint readout (image tasks).
  EvalResult evaluate(const Views& views, vpColVector& e) const;
  //! ∂e/∂t at fixed features and joints, weighted like the rows (zero for static terms).
  //! Never throws.
  EvalResult error_rate(const Views& views, double time, const vpColVector& q,
                        vpColVector& de_dt) const;

 private:
  std::vector<std::vector<Term>> levels_;
};

//! Builders of the standard primitives as one-term tasks.
Task point_to_point(const std::string& a, const std::string& b);
Task point_to_target(const std::string& p, const Target& target);
Task point_to_line(const std::string& p, const std::string& a, const std::string& b);
Task line_through_target(const std::string& a, const std::string& b, const Target& target);
Task line_to_line(const std::string& a1, const std::string& a2, const std::string& b1,
                  const std::string& b2);
Task parallel_lines(const std::string& a1, const std::string& a2, const std::string& b1,
                    const std::string& b2);

//! RMS of the rows of e; 0 for an empty vector.
double rms(const vpColVector& e);
//! RMS of the rows of each unit (0 for a unit without rows), by the rows' metadata, over
//! the rows of the levels below `level_limit` (all by default).
PerUnit<double> rms_per_unit(const vpColVector& e, const std::vector<RowInfo>& rows,
                             std::size_t level_limit = static_cast<std::size_t>(-1));

}  // namespace vistask::tasks
