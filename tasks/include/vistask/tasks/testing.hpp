#pragma once
//! \file testing.hpp
//! A consistency checker for task primitives, the library's own and users' (in the spirit
//! of Ceres's manifold_test_utils.h). check_primitive() evaluates a primitive on views the
//! caller gives, where the primitive is defined, and checks what the rest of the library
//! relies on:
//! - rows() >= 1 and constrained_dof() no more than the rows; every evaluation Ok, finite,
//!   repeatable, and writing no more than rows() values; no call throws;
//! - Image terms, in every camera and for every feature: error_gradient() against central
//!   differences of evaluate() in u and in v; zero for a feature the term does not read;
//!   FeatureMissing (naming the feature) from evaluate() when the feature is erased;
//! - Cartesian terms: twist_jacobian() against central differences of evaluate() under the
//!   twist of twist_frame(), applied to the poses the caller names (CheckOptions::
//!   moving_poses) on the side the caller gives; PoseMissing when one of them is erased;
//! - Joint terms: joint_jacobian() against central differences in each joint; JointsMissing
//!   for a readout one joint longer, and for an empty one;
//! - error_rate() against central differences of evaluate() in time (zero for a term that
//!   does not declare itself time-varying, which catches an undeclared moving target);
//! - same_as(): reflexive, and true (both ways) with a separately built equal primitive and
//!   false with a different one, when the caller gives them.
//!
//! Differences. Each variable x is stepped by h = ε^(1/3) max(1, |x|) (ε the double
//! epsilon; twists and times about 0 take h = ε^(1/3) ≈ 6e-6), the step that balances the
//! O(h²) truncation of central differences against the O(ε/h) rounding (Nocedal & Wright,
//! Numerical Optimization, §8.1). A derivative block (one feature in one camera, the twist
//! Jacobian, the joint Jacobian, the time rate) passes when
//! max |analytic - numeric| <= tolerance * max(unit_scale, max |analytic|, max |numeric|):
//! relative to the block's size, and absolute below unit_scale. The default tolerance,
//! 1e-6 (about 70 √ε), leaves room for curvature over h and flags any wrong term (a wrong
//! sign gives 2, a missing factor gives its size).

#include <cstddef>
#include <string>
#include <vector>

#include <visp3/core/vpColVector.h>

#include <vistask/tasks/primitive.hpp>
#include <vistask/tasks/views.hpp>

namespace vistask::tasks::testing {

//! How the twist of a Cartesian term's twist_frame() moves a pose aMb of the views, over a
//! step h along the twist ξ (expressed in the moving frame).
enum class PoseSide {
  Child,   //!< b is the moving frame, a is fixed: aMb <- aMb exp(h ξ) (e.g. wMe, the twist of e)
  Parent,  //!< a is the moving frame, b is fixed: aMb <- exp(h ξ)⁻¹ aMb (e.g. cMo, the camera's
           //!< twist)
};

//! A pose of the views that the twist moves.
struct MovingPose {
  std::string name;
  PoseSide side{PoseSide::Child};
};

struct CheckOptions {
  //! Time of the evaluation [s].
  double time{0.0};
  //! Cartesian terms: every pose of the views that the twist of twist_frame() moves (all are
  //! moved together). Required for a Cartesian term.
  std::vector<MovingPose> moving_poses;
  //! Largest accepted relative error of a derivative block (see the file comment).
  double tolerance{1e-6};
  //! Below this size a derivative block is compared absolutely.
  double unit_scale{1.0};
  //! A separately built primitive that must be same_as() this one, both ways (optional).
  const Primitive* equal{nullptr};
  //! A primitive that must not be same_as() this one, both ways (optional).
  const Primitive* different{nullptr};
  //! When true, a Cartesian or Joint term must provide its analytic Jacobian (not
  //! NotAvailable): a calibrated law cannot use it otherwise.
  bool require_jacobian{true};
  //! Whether to check the statuses for missing inputs (erased features and poses, a joint
  //! readout of the wrong size).
  bool check_missing_inputs{true};
};

//! What check_primitive() found.
struct CheckReport {
  //! True when no check failed.
  bool ok{true};
  //! The largest relative error over the derivative blocks compared.
  double worst_relative_error{0.0};
  //! Where that error was, e.g. "error_gradient of 'p' in camera 1, row 0, d/du".
  std::string worst;
  //! The number of derivative blocks compared.
  std::size_t blocks{0};
  //! Each failed check, with the row and the feature, axis, joint or twist component.
  std::vector<std::string> failures;
  //! "ok: 6 blocks, worst relative error 3e-10 (...)" or the first failure and how many more.
  std::string message() const;
};

//! Checks `primitive` on `views` (where it must evaluate Ok in every camera for an Image
//! term) and joint readout `q` (its size the robot's dof; required by Joint terms). Never
//! throws: a primitive that throws is a failure in the report.
CheckReport check_primitive(const Primitive& primitive, const Views& views, const vpColVector& q,
                            const CheckOptions& options = {});

}  // namespace vistask::tasks::testing
