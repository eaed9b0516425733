#pragma once
//! \file cartesian.hpp
//! Cartesian terms: errors of measured poses, read from the views by their ViSP names
//! (Views::pose). Each gives its rows once, and its Jacobian against the twist of one frame,
//! twist_frame(), expressed in that frame: v = (v, ω), the convention of vpRobot's
//! CAMERA_FRAME and END_EFFECTOR_FRAME velocities and of ViSP's interaction matrices. A
//! calibrated law chains it with that frame's twist per unit of command (cVe eJe for the
//! camera "c" of an arm, eJe for its end-effector "e").
//!
//! How the twist moves the pose read (the side of the perturbation, which the checker of
//! testing.hpp needs):
//! - frame_position and axis_alignment read aMb and take the twist of b expressed in b, a
//!   fixed: aMb(t + dt) = aMb(t) exp(v dt).
//! - pose_translation_error and pose_rotation_error read cMo and take the twist of the
//!   camera c expressed in c, the object o fixed: cMo(t + dt) = exp(v dt)⁻¹ cMo(t). With a
//!   fixed camera and the object carried by the arm (eye-to-hand), the same terms hold with
//!   v the camera's twist relative to the object, v = -cVo v_o = -cVe eJe q̇ (ViSP's
//!   EYETOHAND_L_cVe_eJe): cMo exp(v_o dt) = exp(v dt)⁻¹ cMo.
//!
//! Pose names are checked against the frame at construction, so that a Jacobian is never
//! taken against the wrong frame: aMb must end with "M" + b, cMo must start with c + "M".

#include <string>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/core/vpRotationMatrix.h>
#include <visp3/core/vpThetaUVector.h>
#include <visp3/core/vpTranslationVector.h>

#include <vistask/tasks/primitive.hpp>
#include <vistask/tasks/task.hpp>

namespace vistask::tasks {

//! Position of a frame: e = t_ab - t* [m], the position of frame b in frame a, from the pose
//! aMb of the views, minus its desired position t*, both expressed in a; 3 rows.
//! The Jacobian against the twist of b expressed in b is J = [aRb 0₃]: d t_ab / dt = aRb v.
class FramePosition final : public Primitive {
 public:
  //! `pose` is the views' name of aMb ("wMe"), `frame` the moving frame b ("e"), t_desired
  //! the desired t_ab [m]. Throws vistask::Error naming an empty name, a pose name that does
  //! not end with "M" + frame, or a non-finite coordinate.
  FramePosition(std::string pose, std::string frame, const vpTranslationVector& t_desired);
  std::string name() const override;
  Space space() const override { return Space::Cartesian; }
  Unit unit() const override { return Unit::Metre; }
  std::size_t rows() const override { return 3; }
  std::string component_name(std::size_t k) const override { return std::string(1, "xyz"[k % 3]); }
  Decidability decidability() const override { return Decidability::Euclidean; }
  std::size_t constrained_dof(std::size_t) const override { return 3; }
  //! PoseMissing when the pose is not in the views, Degenerate when it is not a finite
  //! homogeneous matrix.
  EvalResult evaluate(const EvalContext& ctx, double* e) const override;
  EvalResult twist_jacobian(const EvalContext& ctx, double* J) const override;
  std::string twist_frame() const override { return frame_; }
  bool same_as(const Primitive& other) const override;

 private:
  std::string pose_, frame_;
  vpTranslationVector t_desired_;
};

//! Alignment of an axis of a moving frame with a direction: e = aRb x_b - d_a, the
//! difference of the frame's axis x (a unit vector fixed in b, seen in a) and the desired
//! direction d (a unit vector of a); 3 rows, fixing 2 degrees of freedom (the rotation about
//! the axis is free). ‖e‖ = 2 sin(θ/2) for the angle θ between them: zero only when aligned
//! (the cross product x × d would also vanish, and attract, when they are opposite), and θ
//! to second order, so the rows are declared in radians.
//! The Jacobian against the twist of b expressed in b is J = [0₃ -aRb [x_b]×].
class AxisAlignment final : public Primitive {
 public:
  //! `pose` is aMb ("wMe"), `frame` is b ("e"), `axis_b` the axis in b, `direction_a` the
  //! desired direction in a; both of any non-zero length, normalised. Throws vistask::Error
  //! naming an empty name, a pose name that does not end with "M" + frame, or a vector that
  //! is zero or not finite.
  AxisAlignment(std::string pose, std::string frame, const vpColVector& axis_b,
                const vpColVector& direction_a);
  std::string name() const override;
  Space space() const override { return Space::Cartesian; }
  Unit unit() const override { return Unit::Radian; }
  std::size_t rows() const override { return 3; }
  Decidability decidability() const override { return Decidability::Euclidean; }
  std::size_t constrained_dof(std::size_t) const override { return 2; }
  EvalResult evaluate(const EvalContext& ctx, double* e) const override;
  EvalResult twist_jacobian(const EvalContext& ctx, double* J) const override;
  std::string twist_frame() const override { return frame_; }
  bool same_as(const Primitive& other) const override;

 private:
  std::string pose_, frame_;
  double axis_[3], direction_[3];
};

//! The translation part of the PBVS error (Chaumette & Hutchinson, "Visual servo control,
//! Part I: basic approaches", IEEE Robot. Autom. Mag. 13(4), 2006, section Position-Based
//! Visual Servo; ViSP's vpFeatureTranslation with type cdMc): e = c*t_c [m],
//! the position of the camera c in the desired camera frame c*, from cdMc = cdMo cMo⁻¹ with
//! cMo measured (in the views) and cdMo desired; 3 rows, zero when cMo = cdMo.
//! The Jacobian against the camera twist in c, the object fixed, is vpFeatureTranslation's
//! interaction matrix L = [c*R_c 0₃].
class PoseTranslationError final : public Primitive {
 public:
  //! `pose` is cMo ("cMo"), `frame` the camera c ("c"), cdMo the desired pose of o in c*.
  //! Throws vistask::Error naming an empty name, a pose name that does not start with
  //! frame + "M", or a desired pose that is not a finite homogeneous matrix.
  PoseTranslationError(std::string pose, std::string frame, const vpHomogeneousMatrix& cdMo);
  std::string name() const override;
  Space space() const override { return Space::Cartesian; }
  Unit unit() const override { return Unit::Metre; }
  std::size_t rows() const override { return 3; }
  std::string component_name(std::size_t k) const override { return std::string(1, "xyz"[k % 3]); }
  Decidability decidability() const override { return Decidability::Euclidean; }
  std::size_t constrained_dof(std::size_t) const override { return 3; }
  EvalResult evaluate(const EvalContext& ctx, double* e) const override;
  EvalResult twist_jacobian(const EvalContext& ctx, double* J) const override;
  std::string twist_frame() const override { return frame_; }
  bool same_as(const Primitive& other) const override;

 private:
  std::string pose_, frame_;
  vpHomogeneousMatrix cdMo_;
};

//! The rotation part of the PBVS error (Chaumette & Hutchinson 2006, as above; ViSP's
//! vpFeatureThetaU with type cdRc): e = θu(c*R_c) [rad], the axis-angle of the camera's
//! orientation in the desired camera frame, from cdMc = cdMo cMo⁻¹; 3 rows.
//! The Jacobian against the camera twist in c, the object fixed, is vpFeatureThetaU's
//! interaction matrix L = [0₃ L_θu], L_θu = I₃ + θ/2 [u]× + (1 - sinc θ / sinc²(θ/2)) [u]×².
class PoseRotationError final : public Primitive {
 public:
  //! As PoseTranslationError.
  PoseRotationError(std::string pose, std::string frame, const vpHomogeneousMatrix& cdMo);
  std::string name() const override;
  Space space() const override { return Space::Cartesian; }
  Unit unit() const override { return Unit::Radian; }
  std::size_t rows() const override { return 3; }
  //! theta-u components "tux", "tuy", "tuz".
  std::string component_name(std::size_t k) const override {
    return std::string("tu") + "xyz"[k % 3];
  }
  Decidability decidability() const override { return Decidability::Euclidean; }
  std::size_t constrained_dof(std::size_t) const override { return 3; }
  EvalResult evaluate(const EvalContext& ctx, double* e) const override;
  EvalResult twist_jacobian(const EvalContext& ctx, double* J) const override;
  std::string twist_frame() const override { return frame_; }
  bool same_as(const Primitive& other) const override;

 private:
  std::string pose_, frame_;
  vpHomogeneousMatrix cdMo_;
};

//! L_θu of vpFeatureThetaU (type cdRc) for the axis-angle vector θu, row-major into L (3x3).
//! Smooth through θ = 0, where it is I₃.
void theta_u_interaction(const vpThetaUVector& tu, double* L);

//! The position of frame `frame` ("e") from pose `pose` ("wMe") to t_desired [m] in the
//! pose's reference frame, as a one-term task.
Task frame_position(const std::string& pose, const std::string& frame,
                    const vpTranslationVector& t_desired);
//! Axis `axis_b` of frame `frame` (in that frame) aligned with `direction_a` (in the
//! reference frame of `pose`), as a one-term task.
Task axis_alignment(const std::string& pose, const std::string& frame, const vpColVector& axis_b,
                    const vpColVector& direction_a);
//! The PBVS translation error c*t_c (Metre), as a one-term task.
Task pose_translation_error(const std::string& pose, const std::string& frame,
                            const vpHomogeneousMatrix& cdMo);
//! The PBVS rotation error θu(c*R_c) (Radian), as a one-term task.
Task pose_rotation_error(const std::string& pose, const std::string& frame,
                         const vpHomogeneousMatrix& cdMo);
//! The full PBVS error as two stacked terms, translation then rotation: 3 rows in metres,
//! then 3 in radians (convergence is judged per unit, so the pose error is not one term).
Task pose_error(const std::string& pose, const std::string& frame, const vpHomogeneousMatrix& cdMo);

}  // namespace vistask::tasks
