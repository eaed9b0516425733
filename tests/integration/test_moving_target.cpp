// Moving targets (issue 9, acceptance 2): a free-flying camera (ViSP's vpSimulatorCamera,
// commanded by its twist v_c) servos four point features onto targets that move across the
// image at a constant 20 px/s, under 0.1 px of pixel noise, by Broyden UVS. Three variants:
//   static:   Broyden's secant blames the joints for the target's motion, no feed-forward;
//   dynamic:  the dynamic Broyden update Δe − (∂e/∂t)Δt ≈ Ĵ Δq (Piepmeier, Lipkin &
//             McMurray 2004), no feed-forward;
//   dynamic + feed-forward: the command also carries −Ĵ⁺ ∂e/∂t.
// Geometry: the square of 02_ibvs_four_points (0.2 m side, z_o = 0); the desired view is
// the one from cdMo = (0, 0, 0.75 m); each target is that view's corner shifted by
// (−100 + 20 t, 0) px. The camera starts at cdMo, 100 px off the moving targets. The
// tracking error is measured on the noise-free projections of each observation, against
// the targets at the observation's time, over t in [6 s, 10 s]. A proportional law alone
// lags a target moving at v by v / λ (20 px on the u rows at λ = 1).

#include <cmath>
#include <cstdio>
#include <memory>

#include <gtest/gtest.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpPoint.h>
#include <visp3/robot/vpSimulatorCamera.h>

#include <vistask/robots/cameras/pixel_noise.hpp>
#include <vistask/vs/servo_loop.hpp>

using namespace vistask;

namespace {

const vpCameraParameters kCamera(800.0, 800.0, 320.0, 240.0);
constexpr double kSpeed = 20.0;  // px/s along u
constexpr double kDt = 0.04;

struct Tracking {
  double rms_true_px{0.0};      // steady state, noise-free features against the targets
  double rms_observed_px{0.0};  // steady state, as the loop saw it (with noise)
  vs::ServoStatus status{vs::ServoStatus::Running};
};

vpImagePoint pixel(const vpPoint& p) {
  vpImagePoint ip;
  vpMeterPixelConversion::convertPoint(kCamera, p.get_x(), p.get_y(), ip);
  return ip;
}

// Accumulates the tracking error of the steady-state window.
class TrackingWatch final : public vs::Observer {
 public:
  TrackingWatch(std::function<double(double)> true_rms, Tracking& out)
      : true_rms_(std::move(true_rms)), out_(out) {}
  void on_step(const vs::StepSummary& s) override {
    if (s.time < 6.0 || !s.evaluated) return;
    const double t = true_rms_(s.time);
    sum_true_ += t * t;
    sum_observed_ += s.rms_px * s.rms_px;
    ++n_;
    out_.rms_true_px = std::sqrt(sum_true_ / n_);
    out_.rms_observed_px = std::sqrt(sum_observed_ / n_);
  }

 private:
  std::function<double(double)> true_rms_;
  Tracking& out_;
  double sum_true_{0.0}, sum_observed_{0.0};
  std::size_t n_{0};
};

Tracking track(bool dynamic_update, bool feed_forward, unsigned seed = 5) {
  std::vector<vpPoint> points = {vpPoint(-0.1, -0.1, 0), vpPoint(0.1, -0.1, 0),
                                 vpPoint(0.1, 0.1, 0), vpPoint(-0.1, 0.1, 0)};
  const vpHomogeneousMatrix cdMo(0, 0, 0.75, 0, 0, 0);
  vpSimulatorCamera robot;
  robot.setSamplingTime(kDt);
  const vpHomogeneousMatrix wMo = robot.getPosition() * cdMo;

  // Targets: the desired view's corners, moving at 20 px/s (velocity declared).
  tasks::Task task;
  std::vector<vpImagePoint> desired;
  for (std::size_t i = 0; i < points.size(); ++i) {
    points[i].track(cdMo);
    const vpImagePoint p0 = pixel(points[i]);
    desired.push_back(p0);
    const tasks::Target target = tasks::Target::moving(
        [p0](std::size_t, double t) {
          return std::optional<tasks::TargetSample>(
              {vpImagePoint(p0.get_v(), p0.get_u() - 100.0 + kSpeed * t),
               tasks::ImageVelocity{kSpeed, 0.0}});
        },
        "corner" + std::to_string(i) + " + (-100 + 20 t, 0)");
    task = task && tasks::point_to_target("p" + std::to_string(i), target);
  }

  // Each observation: the noisy features for the loop, the noise-free ones kept aside.
  robots::NoiseSource noise({0.1, seed});
  tasks::Views truth;
  auto observe = [&](tasks::Views& views) {
    const vpHomogeneousMatrix cMo = robot.getPosition().inverse() * wMo;
    views = tasks::Views(1);
    truth = tasks::Views(1);
    for (std::size_t i = 0; i < points.size(); ++i) {
      points[i].track(cMo);
      const vpImagePoint p = pixel(points[i]);
      truth[0].set("p" + std::to_string(i), p);
      views[0].set("p" + std::to_string(i), noise.perturb(p));
    }
    return true;
  };

  vs::ServoParams params;
  params.dt = kDt;
  params.mode = vs::CommandMode::CameraTwist;
  params.law.lambda = 1.0;
  params.exploration.step = 0.005;
  params.exploration.samples = 4;
  params.broyden.alpha = 0.25;
  params.broyden.min_step = 0.005;
  params.dynamic_update = dynamic_update;
  params.feed_forward = feed_forward;
  params.qdot_max = vpColVector(6, 0.5);
  params.stall_steps = 0;  // a tracking error settles: no re-exploration
  vs::ServoLoop loop(robot, observe, params);

  // The true error of a step: its noise-free observation against the targets at its time.
  Tracking out;
  auto true_rms = [&](double t) {
    vpColVector e;
    task.evaluate(truth, t, vpColVector(), e);
    return tasks::rms(e);
  };
  loop.add_observer(std::make_shared<TrackingWatch>(true_rms, out));
  vs::Stage stage("track", task, 1e-9, 100000);  // tracking never converges: it runs for 10 s
  stage.max_time = 10.0;
  const vs::StageResult r = loop.run(stage);
  out.status = r.status;
  return out;
}

}  // namespace

TEST(MovingTarget, DynamicBroydenWithFeedForwardTracksWithinHalfAPixel) {
  const Tracking stat = track(false, false);
  const Tracking dyn = track(true, false);
  const Tracking ff = track(true, true);
  std::printf(
      "moving target at 20 px/s, 0.1 px noise, steady-state rms (true / observed):\n"
      "  static Broyden                 %.3f / %.3f px\n"
      "  dynamic Broyden                %.3f / %.3f px\n"
      "  dynamic Broyden + feed-forward %.3f / %.3f px\n",
      stat.rms_true_px, stat.rms_observed_px, dyn.rms_true_px, dyn.rms_observed_px, ff.rms_true_px,
      ff.rms_observed_px);
  RecordProperty("static_rms_px", std::to_string(stat.rms_true_px));
  RecordProperty("dynamic_rms_px", std::to_string(dyn.rms_true_px));
  RecordProperty("feed_forward_rms_px", std::to_string(ff.rms_true_px));
  for (const Tracking* t : {&stat, &dyn, &ff}) EXPECT_EQ(t->status, vs::ServoStatus::TimeLimit);
  EXPECT_LT(ff.rms_true_px, 0.5);
  EXPECT_LT(5.0 * ff.rms_true_px, stat.rms_true_px);
  EXPECT_LT(ff.rms_true_px, dyn.rms_true_px);
}
