#pragma once
//! \file hexagon_trial.hpp
//! One trial of the hexagon grasp (thesis Fig. 3.7B) from a given start configuration, by
//! Broyden UVS or by a calibrated image-based law using a camera model (the true one or a
//! wrong one). Shared by the Monte-Carlo test and the Monte-Carlo benchmark.

#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

#include <visp3/core/vpHomogeneousMatrix.h>

#include <vistask/core/random.hpp>
#include <vistask/robots/arms/joint_drive.hpp>
#include <vistask/robots/cameras/camera_rig.hpp>
#include <vistask/robots/scenes/hexagon_scene.hpp>
#include <vistask/vs/servo_loop.hpp>

namespace vistask::trials {

//! A camera model given to the calibrated law: the cameras it believes in.
struct CameraModel {
  robots::CameraRig rig;
};

//! The true rig with camera i's focal lengths scaled by focal_scales[i] and every camera
//! pose moved by `offset` (wMc_model = wMc * offset).
CameraModel perturbed_model(const robots::CameraRig& rig, const std::vector<double>& focal_scales,
                            const vpHomogeneousMatrix& offset);

//! A start configuration with each joint within +-spread of q_pregrasp, inside the joint
//! limits, with every marker visible in every camera (drawn again until it is).
vpColVector random_start(const robots::HexagonScene& scene, Rng& rng, double spread = 0.3);

struct TrialResult {
  vs::ServoStatus status{vs::ServoStatus::Running};
  //! Servo iterations over both stages.
  std::size_t iterations{0};
  //! rms(e) at the end [px].
  double rms_px{0.0};
  //! Largest distance of a gripper marker from its 3D goal at the end [m].
  double error_3d_m{0.0};
  //! True when the loop never drove a joint into its limit (the simulator never clamped)
  //! and every q stayed within the limits.
  bool limits_respected{true};
  bool converged() const { return status == vs::ServoStatus::Converged; }
};

//! Runs approach (to 2 px) then grasp (to grasp_tolerance_px) from q0 with `noise_px`
//! pixel noise (seeded), at most `budget` servo iterations in all. Uncalibrated with the
//! given estimator when `model` is empty, else the calibrated law with the model's
//! Jacobian recomputed at every step. With a `drive`, the arm's joints follow the commands
//! through it (robots::SimulatedArm::set_joint_drive), e.g. a dynamic arm.
TrialResult run_trial(const robots::HexagonScene& scene, const vpColVector& q0, double noise_px,
                      unsigned seed, std::size_t budget = 300,
                      const std::optional<CameraModel>& model = std::nullopt,
                      double grasp_tolerance_px = 0.5,
                      vs::JacobianSource estimator = vs::JacobianSource::Broyden,
                      std::shared_ptr<robots::JointDrive> drive = nullptr);

//! Approach to 2 px, then grasp to grasp_tolerance_px (thesis eq. 3.8), 300 iterations each.
vs::Sequence hexagon_sequence(const robots::HexagonScene& scene, double grasp_tolerance_px);

//! The calibrated eye-to-hand model of the scene's gripper markers (vs::eye_to_hand_model)
//! as seen by the cameras of `model` (the true rig, or a wrong one), at the pose wMe and
//! with the arm Jacobian eJe the callables give.
vs::ModelJacobian calibrated_model(const robots::HexagonScene& scene, const CameraModel& model,
                                   std::function<vpHomogeneousMatrix()> wMe, vs::ArmJacobian eJe);

//! The servo parameters of the trials (01_hexagon_grasp uses the same).
vs::ServoParams trial_params(const robots::HexagonScene& scene);

}  // namespace vistask::trials
