// Tests of perception/hand_eye.cpp and calibration_poses.cpp: exact synthetic data,
// degenerate data, and collection. Rendered views of a tag board on a simulated arm are in
// tests/integration/test_hand_eye_rendered.cpp.

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iterator>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <fcntl.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpPoint.h>
#include <visp3/vision/vpPose.h>

#include <vistask/core/error.hpp>
#include <vistask/core/look_at.hpp>
#include <vistask/perception/calibration_poses.hpp>
#include <vistask/perception/hand_eye.hpp>
#include <vistask/robots/cameras/render_scene.hpp>

#include "test_helpers.hpp"

using vistask::perception::testing::error_of;
using namespace vistask;

namespace {

// Ground truth of the synthetic set-ups.
const vpHomogeneousMatrix eMc_true(0.04, -0.03, 0.07, vpMath::rad(4.0), vpMath::rad(-6.0),
                                   vpMath::rad(92.0));
const vpTranslationVector eye_w(0.95, 0.08, 0.29);
const vpTranslationVector target_w(0.55, 0.0, 0.40);
const vpHomogeneousMatrix eMt_doc_true =
    vpHomogeneousMatrix(0.02, 0.01, 0.05, 0.0, 0.0, vpMath::rad(30.0)) *
    vpHomogeneousMatrix(0, 0, 0, M_PI, 0, 0);

// Translation and rotation distance between two poses.
struct Errors {
  double translation_m{0.0};
  double rotation_rad{0.0};
};

Errors compare(const vpHomogeneousMatrix& estimate, const vpHomogeneousMatrix& truth) {
  Errors e;
  e.translation_m =
      (estimate.getTranslationVector() - truth.getTranslationVector()).frobeniusNorm();
  const vpThetaUVector tu(truth.getRotationMatrix().t() * estimate.getRotationMatrix());
  e.rotation_rad = std::sqrt(tu.sumSquare());
  return e;
}

// Synthetic poses: end-effector poses spread by calibration_poses around a point.
std::vector<vpHomogeneousMatrix> synthetic_wMe(unsigned count) {
  perception::CalibrationPoseParams p;
  p.count = count;
  p.seed = 3;
  return perception::calibration_poses(vpHomogeneousMatrix(0.5, 0.0, 0.0, 0.0, 0.0, 0.0), p);
}

void expect_near(const vpHomogeneousMatrix& a, const vpHomogeneousMatrix& b, double tol) {
  const Errors e = compare(a, b);
  EXPECT_LT(e.translation_m, tol);
  EXPECT_LT(e.rotation_rad, tol);
}

// A 5 x 5 grid of target points (10 cm square) seen at cMt, with N(0, sigma^2) noise on
// the normalised coordinates.
std::vector<perception::TargetObservation> observe(const vpHomogeneousMatrix& cMt, double sigma,
                                                   std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, sigma);
  std::vector<perception::TargetObservation> out;
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) {
      const double X = 0.025 * (i - 2), Y = 0.025 * (j - 2);
      vpColVector p(4);
      p[0] = X, p[1] = Y, p[2] = 0.0, p[3] = 1.0;
      const vpColVector c = cMt * p;
      out.push_back({X, Y, 0.0, c[0] / c[2] + n(rng), c[1] / c[2] + n(rng)});
    }
  }
  return out;
}

// Eye-in-hand samples: the camera looks at a target 0.4 m below poses spread around it.
std::vector<perception::HandEyeSample> eye_in_hand_views(const vpHomogeneousMatrix& wMt,
                                                         double sigma, unsigned seed) {
  perception::CalibrationPoseParams p;
  p.count = 12;
  p.seed = seed;
  p.radius = 0.4;
  p.max_tilt_rad = vpMath::rad(35.0);
  p.max_roll_rad = vpMath::rad(40.0);
  std::mt19937 rng(seed);
  std::vector<perception::HandEyeSample> samples;
  for (const auto& wMc : perception::calibration_poses(wMt, p)) {
    const vpHomogeneousMatrix wMe = wMc * eMc_true.inverse();
    const vpHomogeneousMatrix cMt = wMc.inverse() * wMt;
    samples.push_back({wMe, cMt, observe(cMt, sigma, rng)});
  }
  return samples;
}

}  // namespace

TEST(HandEye, ExactEyeInHandRecoversEMc) {
  const vpHomogeneousMatrix wMt(0.6, 0.1, 0.0, 0.1, 3.0, 0.2);
  std::vector<perception::HandEyeSample> samples;
  for (const auto& wMe : synthetic_wMe(10))
    samples.push_back({wMe, (wMe * eMc_true).inverse() * wMt});
  const vpHomogeneousMatrix eMc = perception::calibrate_eye_in_hand(samples);
  expect_near(eMc, eMc_true, 1e-6);
  const auto report = perception::eye_in_hand_residuals(samples, eMc);
  EXPECT_LT(report.rms_translation_m, 1e-6);
  EXPECT_LT(report.rms_rotation_rad, 1e-6);
}

// ViSP 3.5's vpHandEyeCalibration prints "Rotation and translation after VVS" and its
// residuals by printf; a program's own output (04's tables) must not have them mixed in.
// stdout goes to a file around the call: nothing lands in it, and stdout works after.
TEST(HandEye, EyeInHandCalibrationPrintsNothing) {
  const vpHomogeneousMatrix wMt(0.6, 0.1, 0.0, 0.1, 3.0, 0.2);
  std::vector<perception::HandEyeSample> samples;
  for (const auto& wMe : synthetic_wMe(10))
    samples.push_back({wMe, (wMe * eMc_true).inverse() * wMt});
  const std::string path = ::testing::TempDir() + "vistask_hand_eye_stdout.txt";
  std::fflush(stdout);
  const int saved = ::dup(STDOUT_FILENO);
  ASSERT_GE(saved, 0);
  const int file = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  ASSERT_GE(file, 0);
  ::dup2(file, STDOUT_FILENO);
  ::close(file);
  perception::calibrate_eye_in_hand(samples);
  std::printf("after\n");
  std::fflush(stdout);
  ::dup2(saved, STDOUT_FILENO);
  ::close(saved);
  std::ifstream in(path);
  const std::string written((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(written, "after\n");
  std::remove(path.c_str());
}

TEST(HandEye, ExactEyeToHandRecoversWMcAndEMt) {
  const vpHomogeneousMatrix wMc = look_at(eye_w, target_w);
  const vpHomogeneousMatrix eMt = eMt_doc_true;
  std::vector<perception::HandEyeSample> samples;
  for (const auto& wMe : synthetic_wMe(10)) samples.push_back({wMe, wMc.inverse() * wMe * eMt});
  const perception::EyeToHandResult r = perception::calibrate_eye_to_hand(samples);
  expect_near(r.wMc, wMc, 1e-6);
  expect_near(r.eMt, eMt, 1e-6);
  const auto report = perception::eye_to_hand_residuals(samples, r);
  EXPECT_LT(report.rms_translation_m, 1e-6);
  EXPECT_LT(report.rms_rotation_rad, 1e-6);
}

TEST(HandEye, RefusesTwoPoses) {
  std::vector<perception::HandEyeSample> samples;
  for (const auto& wMe : synthetic_wMe(2)) samples.push_back({wMe, vpHomogeneousMatrix()});
  EXPECT_NE(error_of([&] {
              perception::calibrate_eye_in_hand(samples);
            }).find("needs at least 3 poses, got 2"),
            std::string::npos);
  EXPECT_THROW(perception::calibrate_eye_to_hand(samples), vistask::Error);
}

TEST(HandEye, RefusesRotationsAboutOneAxis) {
  std::vector<perception::HandEyeSample> samples;
  for (int k = 0; k < 6; ++k) {
    const vpHomogeneousMatrix wMe = vpHomogeneousMatrix(0.5, 0.0, 0.3, 0.0, 0.0, 0.0) *
                                    vpHomogeneousMatrix(0.01 * k, 0.0, 0.0, 0.0, 0.0, 0.3 * k);
    samples.push_back({wMe, vpHomogeneousMatrix(0.0, 0.0, 0.5, 0.0, 0.0, 0.0)});
  }
  const std::string m = error_of([&] { perception::calibrate_eye_in_hand(samples); });
  EXPECT_NE(m.find("rotations about one axis only"), std::string::npos) << m;
}

TEST(HandEye, RefusesPureTranslations) {
  std::vector<perception::HandEyeSample> samples;
  for (int k = 0; k < 6; ++k)
    samples.push_back(
        {vpHomogeneousMatrix(0.5 + 0.02 * k, 0.01 * k, 0.3, 0.0, 0.0, 0.0), vpHomogeneousMatrix()});
  const std::string m = error_of([&] { perception::calibrate_eye_to_hand(samples); });
  EXPECT_NE(m.find("rotations too small"), std::string::npos) << m;
  EXPECT_NE(m.find("pure translations"), std::string::npos) << m;
}

TEST(HandEye, CheckParamsValidate) {
  perception::HandEyeDataCheck c;
  c.min_samples = 2;
  EXPECT_NE(error_of([&] { c.validate(); }).find("min_samples"), std::string::npos);
}

TEST(CalibrationPoses, DeterministicAndLookingAtTarget) {
  perception::CalibrationPoseParams p;
  p.count = 15;
  const vpHomogeneousMatrix wMo(0.5, 0.1, 0.0, 0.0, 0.0, 0.0);
  const auto a = perception::calibration_poses(wMo, p);
  const auto b = perception::calibration_poses(wMo, p);
  ASSERT_EQ(a.size(), 15u);
  for (std::size_t k = 0; k < a.size(); ++k) {
    expect_near(a[k], b[k], 1e-15);
    // The target's origin lies on the viewpoint's optical axis, in front of it.
    const vpHomogeneousMatrix vMo = a[k].inverse() * wMo;
    EXPECT_NEAR(vMo[0][3], 0.0, 1e-12);
    EXPECT_NEAR(vMo[1][3], 0.0, 1e-12);
    EXPECT_GT(vMo[2][3], 0.5 * 0.89);
  }
  // Well spread: accepted by the degeneracy check.
  std::vector<perception::HandEyeSample> samples;
  for (const auto& wMv : a) samples.push_back({wMv, vpHomogeneousMatrix()});
  EXPECT_NO_THROW(perception::check_hand_eye_data(samples));
  p.max_tilt_rad = 2.0;
  EXPECT_NE(error_of([&] { perception::calibration_poses(wMo, p); }).find("max_tilt_rad"),
            std::string::npos);
}

TEST(CollectHandEyeSamples, SkipsUndetectedAndUnreachable) {
  const auto targets = synthetic_wMe(6);
  std::size_t index = 0;
  vpHomogeneousMatrix current;
  const auto data = perception::collect_hand_eye_samples(
      targets,
      [&](const vpHomogeneousMatrix& T) {
        ++index;
        current = T;
        return index != 2;  // the second move fails
      },
      [&]() -> std::optional<vpHomogeneousMatrix> { return current; },
      [&]() -> std::optional<vpHomogeneousMatrix> {
        if (index == 4 || index == 5) return std::nullopt;  // tag not seen
        return vpHomogeneousMatrix(0.0, 0.0, 0.5, 0.0, 0.0, 0.0);
      });
  EXPECT_EQ(data.attempted, 6u);
  EXPECT_EQ(data.move_failures, 1u);
  EXPECT_EQ(data.not_detected, 2u);
  ASSERT_EQ(data.samples.size(), 3u);
  expect_near(data.samples[0].wMe, targets[0], 1e-15);
  expect_near(data.samples[1].wMe, targets[2], 1e-15);
  expect_near(data.samples[2].wMe, targets[5], 1e-15);
  EXPECT_THROW(perception::collect_hand_eye_samples(
                   targets, {}, {}, std::function<std::optional<vpHomogeneousMatrix>()>{}),
               vistask::Error);
  EXPECT_THROW(perception::collect_hand_eye_samples(
                   targets, [](const vpHomogeneousMatrix&) { return true; },
                   [] { return std::optional<vpHomogeneousMatrix>(); },
                   std::function<std::optional<perception::TargetView>()>{}),
               vistask::Error);
}

// ---- reprojection refinement ----------------------------------------------------------

TEST(HandEyeRefinement, ExactDataAndAPerturbedStartGiveTheTruth) {
  const vpHomogeneousMatrix wMt(0.6, 0.1, 0.0, M_PI, 0.0, 0.3);
  const auto samples = eye_in_hand_views(wMt, 0.0, 4);
  const vpHomogeneousMatrix start =
      eMc_true * vpHomogeneousMatrix(0.004, -0.003, 0.005, 0.01, -0.02, 0.015);
  const perception::EyeInHandRefined r = perception::refine_eye_in_hand(samples, start);
  expect_near(r.eMc, eMc_true, 1e-7);
  expect_near(r.wMt, wMt, 1e-7);
  EXPECT_GT(r.report.rms_before, 1e-3);
  EXPECT_LT(r.report.rms_after, 1e-9);
  EXPECT_EQ(r.report.observations, samples.size() * 25);
}

TEST(HandEyeRefinement, BeatsTheClosedFormOnNoisyImages) {
  // 0.3 px at f = 800 px: the refinement uses every point, the closed form the poses.
  const vpHomogeneousMatrix wMt(0.6, 0.1, 0.0, M_PI, 0.0, 0.3);
  const double sigma = 0.3 / 800.0;
  double closed_t = 0, closed_r = 0, fine_t = 0, fine_r = 0;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    auto samples = eye_in_hand_views(wMt, sigma, seed);
    // The measured poses come from the noisy points (as a detector's would).
    for (auto& s : samples) {
      vpPose pose;
      for (const auto& o : s.points) {
        vpPoint P(o.X, o.Y, o.Z);
        P.set_x(o.x);
        P.set_y(o.y);
        pose.addPoint(P);
      }
      pose.computePose(vpPose::VIRTUAL_VS, s.cMt);
    }
    const vpHomogeneousMatrix eMc0 = perception::calibrate_eye_in_hand(samples);
    const perception::EyeInHandRefined r = perception::refine_eye_in_hand(samples, eMc0);
    const Errors e0 = compare(eMc0, eMc_true), e1 = compare(r.eMc, eMc_true);
    closed_t += e0.translation_m / 5, closed_r += e0.rotation_rad / 5;
    fine_t += e1.translation_m / 5, fine_r += e1.rotation_rad / 5;
    // The residual is the image noise: rms of the normalised error ~ sigma.
    EXPECT_NEAR(r.report.rms_after, sigma, 0.2 * sigma) << "seed " << seed;
    EXPECT_LE(r.report.rms_after, r.report.rms_before);
  }
  std::printf(
      "eye-in-hand, 12 poses, 0.3 px: closed form %.3f mm %.4f deg, refined %.3f mm %.4f deg\n",
      1e3 * closed_t, vpMath::deg(closed_r), 1e3 * fine_t, vpMath::deg(fine_r));
  EXPECT_LT(fine_t, closed_t);
  EXPECT_LT(fine_r, closed_r);
  EXPECT_LT(fine_t, 1e-3);
  EXPECT_LT(fine_r, vpMath::rad(0.1));
}

TEST(HandEyeRefinement, EyeToHandRecoversWMcAndEMt) {
  const vpHomogeneousMatrix wMc = look_at(eye_w, target_w);
  const vpHomogeneousMatrix eMt = eMt_doc_true * robots::visp_tag_frame();
  std::mt19937 rng(9);
  std::vector<perception::HandEyeSample> samples;
  perception::CalibrationPoseParams p;
  p.count = 10;
  p.seed = 5;
  p.radius = 0.5;
  p.max_tilt_rad = vpMath::rad(30.0);
  // Tag orientations facing the camera, spread around the direction towards it.
  const vpHomogeneousMatrix wMo = look_at(target_w, eye_w);
  for (const auto& wMv : perception::calibration_poses(wMo, p)) {
    const vpHomogeneousMatrix wMt(target_w, wMv.getRotationMatrix());
    const vpHomogeneousMatrix wMe = wMt * eMt.inverse();
    const vpHomogeneousMatrix cMt = wMc.inverse() * wMt;
    samples.push_back({wMe, cMt, observe(cMt, 0.0, rng)});
  }
  perception::EyeToHandResult start{
      wMc * vpHomogeneousMatrix(0.005, 0.002, -0.004, 0.01, 0.01, -0.02),
      eMt * vpHomogeneousMatrix(-0.003, 0.001, 0.002, -0.02, 0.01, 0.0)};
  const perception::EyeToHandRefined r = perception::refine_eye_to_hand(samples, start);
  expect_near(r.calibration.wMc, wMc, 1e-7);
  expect_near(r.calibration.eMt, eMt, 1e-7);
  EXPECT_LT(r.report.rms_after, 1e-9);
}

TEST(HandEyeRefinement, RefusesSamplesWithoutPointsAndNonRigidStarts) {
  const vpHomogeneousMatrix wMt(0.6, 0.1, 0.0, M_PI, 0.0, 0.3);
  auto samples = eye_in_hand_views(wMt, 0.0, 4);
  auto without = samples;
  without[3].points.resize(2);
  EXPECT_NE(error_of([&] {
              perception::refine_eye_in_hand(without, eMc_true);
            }).find("sample 3 has 2 target points"),
            std::string::npos);
  vpHomogeneousMatrix bad = eMc_true;
  bad[0][0] = 2.0;
  EXPECT_NE(
      error_of([&] { perception::refine_eye_in_hand(samples, bad); }).find("not a rigid transform"),
      std::string::npos);
  auto nan = samples;
  nan[0].points[0].x = std::nan("");
  EXPECT_NE(error_of([&] { perception::refine_eye_in_hand(nan, eMc_true); }).find("non-finite"),
            std::string::npos);
  // Degenerate poses are refused as by the closed form.
  samples.resize(2);
  EXPECT_NE(
      error_of([&] { perception::refine_eye_in_hand(samples, eMc_true); }).find("at least 3 poses"),
      std::string::npos);
}
