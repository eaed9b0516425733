#pragma once
//! \file interaction.hpp
//! Calibrated task Jacobians: the rows of a task differentiated with respect to the
//! velocity that is controlled (a camera twist, an end-effector twist, joint rates), from
//! each feature's image motion. With them the same composed task runs calibrated (IBVS,
//! Chaumette & Hutchinson 2006) or uncalibrated (Broyden UVS).

#include <cstddef>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImagePoint.h>
#include <visp3/core/vpMatrix.h>

#include <vistask/tasks/task.hpp>

namespace vistask::vs {

//! The image motion of one feature: fills J (2 x dof) with d(u, v)/d(velocity) at its
//! current pixel p_px in camera `camera`, and returns true; returns false for a feature
//! that does not move with the controlled velocity (a desired position, a scene point
//! seen by a fixed camera).
using FeatureMotion = std::function<bool(std::size_t camera, const std::string& feature,
                                         const vpImagePoint& p_px, vpMatrix& J)>;

//! Depth Z [m] of a feature in a camera's frame; nothing for a feature that does not move.
using FeatureDepth =
    std::function<std::optional<double>(std::size_t camera, const std::string& feature)>;

//! The twist of a named frame per unit of the robot's command: fills J (6 x dof) with the
//! twist of `frame` expressed in `frame` (e.g. cVe eJe for an eye-in-hand camera "c");
//! false when it cannot be read.
using FrameJacobian = std::function<bool(const std::string& frame, vpMatrix& J)>;

//! A calibrated model of how the task's rows move with the command: the image motion of
//! features (image terms) and the twist of frames (Cartesian terms). Joint terms need no
//! model: their Jacobian is exact.
struct ModelJacobian {
  FeatureMotion features;
  FrameJacobian frames;
  //! True when neither part is set.
  bool empty() const { return !features && !frames; }
};

//! The twist Jacobian of the commanded frame itself: the identity for `frame` (the loop
//! commands that frame's twist: a free camera's in CameraTwist mode, the tool's in
//! Admittance), false for any other frame.
FrameJacobian commanded_frame_jacobian(std::string frame);

//! Which rows task_jacobian() fills.
enum class RowsToFill {
  All,    //!< every row; a term without a model gives its status
  Known,  //!< only joint rows and, when model.frames is set, Cartesian rows (the rest is
          //!< left as it is: an estimator's)
};

//! The task's calibrated Jacobian L (task.rows(cameras) x dof), rows in the order of
//! tasks::Task::evaluate: for image rows the sum over the features f of each term of
//! (d rows / d p_f) J_f, for Cartesian rows (d rows / d v_frame) J_frame, for joint rows
//! d rows / d q; weighted like the rows and zero in the command columns a term does not
//! select. Never throws; a feature missing from a view, or a row without a model, gives
//! its status. With RowsToFill::Known, L must already have the right size.
tasks::EvalResult task_jacobian(const tasks::Task& task, const tasks::Views& views, double time,
                                const vpColVector& q, const ModelJacobian& model, std::size_t dof,
                                vpMatrix& L, RowsToFill fill = RowsToFill::All);
//! The image part alone, at time 0 without joint readout.
tasks::EvalResult task_jacobian(const tasks::Task& task, const tasks::Views& views,
                                const FeatureMotion& motion, std::size_t dof, vpMatrix& L);

//! Eye-in-hand point features under a camera twist v_c (translation, rotation in c):
//! J_f = diag(p_x, p_y) L_x(x, y, Z), with L_x the interaction matrix of a point from
//! ViSP's vpFeaturePoint and (x, y) the feature's normalised coordinates. Features whose
//! depth is unknown (no value, or Z <= 0) are treated as fixed in the image.
FeatureMotion eye_in_hand_points(std::vector<vpCameraParameters> cameras, FeatureDepth depth);

//! Points carried by the end-effector and seen by fixed cameras, under the end-effector
//! twist v_e (expressed in e): J_f = -diag(p_x, p_y) L_x(x, y, Z) cVe, ViSP's
//! EYETOHAND_L_cVe_eJe form, with cMe = wMc^-1 wMe at the current wMe. Features whose depth
//! is unknown do not move (scene points). Chain with through_robot(..., eJe) for joints.
FeatureMotion eye_to_hand_points(std::vector<vpCameraParameters> cameras,
                                 std::vector<vpHomogeneousMatrix> wMc,
                                 std::function<vpHomogeneousMatrix()> wMe, FeatureDepth depth);

//! The velocity-to-twist Jacobian of the controlled robot: fills J (6 x dof) with the
//! camera twist v_c per unit of the robot's velocity (for an arm with an eye-in-hand
//! camera, cVe eJe); false when it cannot be read.
using TwistJacobian = std::function<bool(vpMatrix& J)>;

//! A camera-twist feature motion carried into the robot's velocity space:
//! J_f(q̇) = J_f(v_c) cJq (ViSP's EYEINHAND_L_cVe_eJe form for an arm).
FeatureMotion through_robot(FeatureMotion camera_motion, TwistJacobian cJq);

//! Reads the robot's end-effector Jacobian eJe (6 x dof, twist of e in e per joint rate);
//! false when it cannot. For a vpRobot: [&robot](vpMatrix& J) { robot.get_eJe(J); return true; }.
using ArmJacobian = std::function<bool(vpMatrix& eJe)>;

//! Calibrated eye-to-hand IBVS in joint space (ViSP's EYETOHAND_L_cVe_eJe): the named
//! features are points on the end-effector at known positions p_e [m] (in e), seen by
//! fixed cameras of known intrinsics and poses wMc; their depths come from the same model
//! at the current wMe. Other features (scene points) do not move. The model is what the
//! caller believes, not the simulator's truth.
ModelJacobian eye_to_hand_model(std::vector<vpCameraParameters> cameras,
                                std::vector<vpHomogeneousMatrix> wMc,
                                std::map<std::string, vpTranslationVector> points_e,
                                std::function<vpHomogeneousMatrix()> wMe, ArmJacobian eJe);

//! Calibrated eye-in-hand IBVS in joint space (ViSP's EYEINHAND_L_cVe_eJe): a camera at eMc
//! on the end-effector, features at the depths `depth` gives (scene points), chained with
//! cVe eJe. The frame part gives the twist of "c" (cVe eJe) and of "e" (eJe), for Cartesian
//! terms such as a PBVS pose error.
ModelJacobian eye_in_hand_model(std::vector<vpCameraParameters> cameras, FeatureDepth depth,
                                const vpHomogeneousMatrix& eMc, ArmJacobian eJe);

}  // namespace vistask::vs
