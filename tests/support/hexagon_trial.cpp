#include "hexagon_trial.hpp"

#include <algorithm>
#include <map>

#include <vistask/robots/arms/simulated_arm.hpp>
#include <vistask/vs/interaction.hpp>

namespace vistask::trials {

namespace {

// Clears `respected` once the simulator has clamped a joint or q has left the limits.
class LimitWatch final : public vs::Observer {
 public:
  LimitWatch(const robots::SimulatedArm& arm, const robots::HexagonScene& scene, bool& respected)
      : arm_(arm), lo_(scene.arm->q_min()), hi_(scene.arm->q_max()), respected_(respected) {}
  void on_step(const vs::StepSummary&) override {
    respected_ = respected_ && !arm_.joint_limit_reached();
    for (unsigned i = 0; i < arm_.q().size(); ++i)
      respected_ = respected_ && arm_.q()[i] >= lo_[i] && arm_.q()[i] <= hi_[i];
  }

 private:
  const robots::SimulatedArm& arm_;
  vpColVector lo_, hi_;
  bool& respected_;
};

}  // namespace

vs::Sequence hexagon_sequence(const robots::HexagonScene& scene, double grasp_tolerance_px) {
  vs::Sequence s;
  s.then({"approach", scene.approach_task(), 2.0, 300})
      .then({"grasp", scene.grasp_task(), grasp_tolerance_px, 300});
  s.validate(scene.feature_names());
  return s;
}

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

vs::ModelJacobian calibrated_model(const robots::HexagonScene& scene, const CameraModel& model,
                                   std::function<vpHomogeneousMatrix()> wMe, vs::ArmJacobian eJe) {
  std::vector<vpCameraParameters> cams;
  std::vector<vpHomogeneousMatrix> wMc;
  for (const auto& c : model.rig.cameras()) {
    cams.push_back(c.intrinsics);
    wMc.push_back(c.pose);
  }
  std::map<std::string, vpTranslationVector> points_e;
  for (const robots::Marker& m : scene.markers)
    if (m.attachment == robots::Attachment::EndEffector) points_e[m.name] = m.position;
  return vs::eye_to_hand_model(cams, wMc, points_e, std::move(wMe), std::move(eJe));
}

vs::ServoParams trial_params(const robots::HexagonScene& scene) {
  vs::ServoParams p;
  p.dt = 0.04;
  p.law.lambda = 3.0;
  p.qdot_max = scene.arm->qdot_max();
  p.q_min = scene.arm->q_min();
  p.q_max = scene.arm->q_max();
  // Against pixel noise: secants over at least 0.02 rad of joint motion, a moderate
  // forgetting factor, exploratory columns averaged over 4 frames, and a fresh exploration
  // when the error stops falling.
  p.broyden.alpha = 0.25;
  p.broyden.min_step = 0.02;
  p.windowed.min_step = 0.02;
  p.exploration.samples = 4;
  p.exploration.steps.resize(scene.arm->dof());
  for (unsigned i = 0; i < scene.arm->dof(); ++i)
    p.exploration.steps[i] = std::min(0.03, 0.9 * scene.arm->qdot_max()[i] * p.dt);
  p.stall_steps = 15;
  return p;
}

TrialResult run_trial(const robots::HexagonScene& scene, const vpColVector& q0, double noise_px,
                      unsigned seed, std::size_t budget, const std::optional<CameraModel>& model,
                      double grasp_tolerance_px, vs::JacobianSource estimator,
                      std::shared_ptr<robots::JointDrive> drive) {
  vs::ServoParams params = trial_params(scene);
  robots::SimulatedArm arm(scene.arm, vpHomogeneousMatrix(), params.dt);
  if (drive) arm.set_joint_drive(std::move(drive));
  if (model) {
    // Calibrated IBVS (ViSP's EYETOHAND_L_cVe_eJe) through the model's cameras.
    params.source = vs::JacobianSource::Model;
    params.model = calibrated_model(
        scene, *model, [&arm] { return arm.wMe(); },
        [&arm](vpMatrix& eJe) {
          arm.get_eJe(eJe);
          return true;
        });
  } else {
    params.source = estimator;
  }
  arm.setPosition(vpRobot::JOINT_STATE, q0);
  robots::NoiseSource noise({noise_px, seed});
  vs::ServoLoop loop(
      arm,
      [&](tasks::Views& v) {
        v = scene.rig.project(arm.wMe(), scene.markers, &noise);
        return true;
      },
      params);

  // The simulator clamps at the limits; the loop must never have needed it.
  TrialResult result;
  loop.add_observer(std::make_shared<LimitWatch>(arm, scene, result.limits_respected));
  const vs::Sequence sequence = hexagon_sequence(scene, grasp_tolerance_px);
  for (std::size_t s = 0; s < sequence.size(); ++s) {
    if (result.iterations >= budget) {
      result.status = vs::ServoStatus::IterationLimit;
      break;
    }
    // One budget of commanded steps for both stages.
    vs::Stage stage = sequence[s];
    stage.max_iterations = budget - result.iterations;
    const vs::StageResult r = loop.run(stage);
    result.iterations += r.commands;
    result.rms_px = r.rms_px;
    result.status = r.status;
    if (r.status != vs::ServoStatus::Converged) break;
  }
  result.error_3d_m = scene.gripper_error_m(arm.wMe());
  return result;
}

}  // namespace vistask::trials
