#pragma once
//! \file primitive.hpp
//! The interface every task primitive implements. Primitives form an open set: a user adds
//! one by deriving from Primitive; nothing in the library switches over primitive kinds.
//!
//! A primitive lives in one of three spaces. An Image term is evaluated in every camera of
//! the rig and gives rows() rows per camera, stacked camera after camera (thesis eqs 3.6,
//! 3.7). A Cartesian term (a frame's position or pose error) and a Joint term (posture)
//! give rows() rows once. Each term declares its unit, and how many degrees of freedom of
//! motion it constrains, from which a task derives its rank.

#include <cstddef>
#include <string>
#include <vector>

#include <vistask/tasks/context.hpp>
#include <vistask/tasks/decidability.hpp>
#include <vistask/tasks/unit.hpp>

namespace vistask::tasks {

//! Outcome of evaluating a primitive or a task on one set of observations.
enum class EvalStatus {
  Ok,              //!< every row was written
  FeatureMissing,  //!< a feature the primitive needs is not visible in a camera
  Degenerate,      //!< features are visible but their configuration makes the error
                   //!< undefined (e.g. the two points of a line coincide in the image)
  TargetMissing,   //!< the target is not defined in that camera now
  TargetInvalid,   //!< the target's callable threw or gave a non-finite value
  PoseMissing,     //!< a pose the term needs is not in the views
  JointsMissing,   //!< the term needs a joint readout of another size
  NotAvailable,    //!< the term has no Jacobian of the kind asked for (see Primitive)
  CallableThrew,   //!< code the term calls threw: a target's callable, a user primitive's
                   //!< evaluate(); EvalResult::detail holds the exception's message
};

std::string to_string(EvalStatus s);

//! What went wrong, if anything, and where.
struct EvalResult {
  EvalStatus status{EvalStatus::Ok};
  //! The missing or degenerate feature, target, pose or term, when status != Ok.
  std::string feature;
  //! The camera where it happened (image terms), when status != Ok.
  std::size_t camera{0};
  //! The term's description, filled by Task when status != Ok.
  std::string term;
  //! What the exception said (CallableThrew), empty otherwise.
  std::string detail;
  bool ok() const { return status == EvalStatus::Ok; }
  static EvalResult missing(std::string f) {
    return {EvalStatus::FeatureMissing, std::move(f), 0, {}, {}};
  }
  static EvalResult degenerate(std::string f) {
    return {EvalStatus::Degenerate, std::move(f), 0, {}, {}};
  }
  static EvalResult with(EvalStatus s, std::string f) { return {s, std::move(f), 0, {}, {}}; }
  //! CallableThrew: `what` names the callable, `message` is the exception's.
  static EvalResult threw(std::string what, std::string message) {
    return {EvalStatus::CallableThrew, std::move(what), 0, {}, std::move(message)};
  }
  //! "feature missing: 'p1' in camera 1 (point_to_point(p1, p5))"; for CallableThrew the
  //! exception's message follows: "callable threw: 'moving' in camera 0 (...): <message>".
  std::string message() const;
};

//! The space a primitive's rows live in; it says which Jacobian a calibrated law asks for.
enum class Space {
  Image,      //!< rows per camera; error_gradient() gives d rows / d (u, v) of each feature
  Cartesian,  //!< rows once; twist_jacobian() gives d rows / d v of a named frame's twist
  Joint,      //!< rows once; joint_jacobian() gives d rows / d q
};

class Primitive {
 public:
  virtual ~Primitive() = default;
  //! Human-readable description, e.g. "point_to_point(p1, p5)".
  virtual std::string name() const = 0;
  //! Image (the default), Cartesian or Joint.
  virtual Space space() const { return Space::Image; }
  //! The unit of the rows (pixels by default).
  virtual Unit unit() const { return Unit::Pixel; }
  //! Error rows: per camera for an Image term, once otherwise; at least 1.
  virtual std::size_t rows() const = 0;
  //! The name of row k of the term (per camera for an Image term), for labelled reports:
  //! "u", "v" for a point's rows, "x", "y", "z" for a position. The default is the index
  //! ("0", "1", ...).
  virtual std::string component_name(std::size_t k) const;
  //! The names of the image features the primitive reads (none for other spaces).
  virtual std::vector<std::string> features() const { return {}; }
  //! The calibration needed for two-view satisfaction to imply 3D satisfaction.
  virtual Decidability decidability() const { return Decidability::Projective; }
  //! The degrees of freedom of motion the term fixes when it holds, seen by `camera_count`
  //! cameras (a point on a point: 2 in one view, 3 in two; a joint posture: one per joint).
  //! The default, rows() per camera, is an upper bound.
  virtual std::size_t constrained_dof(std::size_t camera_count) const;

  //! Writes rows() error rows into e[0..], for ctx.camera when this is an Image term.
  //! Must not throw; returns a status (and leaves the rows unspecified) when the
  //! observations do not allow an evaluation.
  virtual EvalResult evaluate(const EvalContext& ctx, double* e) const = 0;

  //! Image terms: d(rows)/d(u, v) of the feature's pixel in ctx.camera, row-major into d
  //! (rows() x 2); zero for a feature the primitive does not read. This is what a
  //! calibrated law chains with each feature's interaction matrix. The default
  //! differentiates evaluate() by central differences (step 1e-3 px, exact for errors
  //! linear in the pixels); primitives override it with the analytic form.
  virtual EvalResult error_gradient(const EvalContext& ctx, const std::string& feature,
                                    double* d) const;
  //! Cartesian terms: d(rows)/d v, row-major into J (rows() x 6), with v = (v, ω) the twist
  //! of the frame twist_frame() expressed in that frame. NotAvailable by default.
  virtual EvalResult twist_jacobian(const EvalContext& ctx, double* J) const;
  //! Cartesian terms: the frame whose twist twist_jacobian() is taken against ("c", "e").
  virtual std::string twist_frame() const { return {}; }
  //! Joint terms: d(rows)/d q, row-major into J (rows() x ctx.q.size()). NotAvailable by
  //! default.
  virtual EvalResult joint_jacobian(const EvalContext& ctx, double* J) const;

  //! True when the error changes with time at fixed features and joints (a moving target).
  virtual bool time_varying() const { return false; }
  //! ∂e/∂t at fixed features and joints, into de_dt[0..rows()). The default writes zeros.
  virtual EvalResult error_rate(const EvalContext& ctx, double* de_dt) const;

  //! Structural equality: the same kind of primitive on the same features, targets and
  //! parameters. A task rebuilt every cycle from equal primitives is then the same task,
  //! and keeps its estimated Jacobian and its Broyden history. The default is identity
  //! (the same object); the library's primitives compare by value.
  virtual bool same_as(const Primitive& other) const { return this == &other; }
};

}  // namespace vistask::tasks
