#include "hexagon_trial.hpp"

#include <algorithm>

#include <vistask/robots/arms/simulated_arm.hpp>
#include <vistask/vs/interaction.hpp>

namespace vistask::trials {

CameraModel perturbed_model(const robots::CameraRig& rig, const std::vector<double>& focal_scales,
                            const vpHomogeneousMatrix& offset) {
  std::vector<robots::Camera> cams = rig.cameras();
  for (std::size_t i = 0; i < cams.size(); ++i) {
    auto& c = cams[i];
    const double focal_scale = focal_scales.at(i);
    c.intrinsics.initPersProjWithoutDistortion(c.intrinsics.get_px() * focal_scale,
                                               c.intrinsics.get_py() * focal_scale,
                                               c.intrinsics.get_u0(), c.intrinsics.get_v0());
    c.pose = c.pose * offset;
  }
  return {robots::CameraRig(cams, rig.z_min())};
}

vpColVector random_start(const robots::HexagonScene& scene, Rng& rng, double spread) {
  const vpColVector lo = scene.arm->q_min(), hi = scene.arm->q_max();
  for (;;) {
    vpColVector q = scene.q_pregrasp;
    bool inside = true;
    for (unsigned i = 0; i < q.size(); ++i) {
      q[i] += rng.uniform(-spread, spread);
      inside = inside && q[i] > lo[i] && q[i] < hi[i];
    }
    if (!inside) continue;
    const tasks::Views views = scene.rig.project(scene.arm->fMe(q), scene.markers);
    bool visible = true;
    for (std::size_t c = 0; c < views.camera_count(); ++c)
      visible = visible && views[c].size() == scene.markers.size();
    if (visible) return q;
  }
}

vs::ServoParams trial_params(const robots::HexagonScene& scene) {
  vs::ServoParams p;
  p.dt = 0.04;
  p.law.lambda = 3.0;
  // The task fixes the gripper's 6-DOF pose: Ĵ has rank 6 whatever the arm's joint count.
  p.law.rank = 6;
  p.broyden.rank = 6;
  p.law.qdot_max = scene.arm->qdot_max();
  p.q_min = scene.arm->q_min();
  p.q_max = scene.arm->q_max();
  // Against pixel noise: secants over at least 0.02 rad of joint motion, a moderate
  // forgetting factor, exploratory columns averaged over 4 frames, and a fresh exploration
  // when the error stops falling.
  p.broyden.alpha = 0.25;
  p.broyden.min_step = 0.02;
  p.exploration.samples = 4;
  p.exploration.steps.resize(scene.arm->dof());
  for (unsigned i = 0; i < scene.arm->dof(); ++i)
    p.exploration.steps[i] = std::min(0.03, 0.9 * scene.arm->qdot_max()[i] * p.dt);
  p.stall_steps = 15;
  return p;
}

TrialResult run_trial(const robots::HexagonScene& scene, const vpColVector& q0, double noise_px,
                      unsigned seed, std::size_t budget, const std::optional<CameraModel>& model,
                      double grasp_tolerance_px) {
  vs::ServoParams params = trial_params(scene);
  robots::SimulatedArm arm(scene.arm, vpHomogeneousMatrix(), params.dt);
  if (model) {
    // Calibrated IBVS: the model's cameras (intrinsics, wMc) and marker depths, chained
    // with the arm's Jacobian: dE/dq = sum_f (dE/dp_f) (-K L_x cVe) eJe.
    std::vector<vpCameraParameters> cams;
    std::vector<vpHomogeneousMatrix> wMc;
    for (const auto& c : model->rig.cameras()) {
      cams.push_back(c.intrinsics);
      wMc.push_back(c.pose);
    }
    auto depth = [&scene, &arm, wMc](std::size_t c, const std::string& f) -> std::optional<double> {
      for (const robots::Marker& m : scene.markers)
        if (m.name == f && m.attachment == robots::Attachment::EndEffector)
          return (wMc[c].inverse() * arm.wMe() * m.position)[2];
      return std::nullopt;
    };
    const vs::FeatureMotion motion = vs::through_robot(
        vs::eye_to_hand_points(cams, wMc, [&arm] { return arm.wMe(); }, depth),
        [&arm](vpMatrix& eJe) {
          arm.get_eJe(eJe);
          return true;
        });
    params.model = [motion, dof = scene.arm->dof()](const tasks::Task& t, const tasks::Views& v,
                                                    vpMatrix& J) {
      return vs::task_jacobian(t, v, motion, dof, J).ok();
    };
  }
  arm.setPosition(vpRobot::JOINT_STATE, q0);
  robots::NoiseSource noise({noise_px, seed});
  vs::ServoLoop loop(arm, [&](tasks::Views& v) {
    v = scene.rig.project(arm.wMe(), scene.markers, &noise);
    return true;
  }, params);

  const tasks::Sequence sequence = scene.sequence(2.0, grasp_tolerance_px);
  TrialResult result;
  const vpColVector lo = scene.arm->q_min(), hi = scene.arm->q_max();
  for (std::size_t s = 0; s < sequence.size(); ++s) {
    const tasks::Stage& stage = sequence[s];
    loop.set_stage_index(s);
    vs::ServoStatus status = vs::ServoStatus::Running;
    double rms = 0.0;
    while (status == vs::ServoStatus::Running && result.iterations < budget) {
      status = loop.step(stage.task, stage.tolerance_px);
      if (!loop.trace().empty()) rms = loop.trace().rows().back().rms_px;
      if (status == vs::ServoStatus::Running) ++result.iterations;
      // The simulator clamps at the limits; the loop must never have needed it.
      result.limits_respected = result.limits_respected && !arm.joint_limit_reached();
      for (unsigned i = 0; i < arm.q().size(); ++i)
        result.limits_respected = result.limits_respected && arm.q()[i] >= lo[i] && arm.q()[i] <= hi[i];
    }
    result.rms_px = rms;
    result.status = status == vs::ServoStatus::Running ? vs::ServoStatus::IterationLimit : status;
    if (status != vs::ServoStatus::Converged) break;
  }
  result.error_3d_m = scene.gripper_error_m(arm.wMe());
  return result;
}

}  // namespace vistask::trials
