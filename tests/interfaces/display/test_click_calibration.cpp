// Calibration by clicks on the simulated WAM and RGB-D sensor: the arm takes a marker card
// to the 6 points, a simulated user clicks its marked centre with seeded pixel noise, each
// click is lifted through the sensor's registered depth, and the registration gives wMk.
// With 1 px of click noise (and a Kinect's depth noise, about 1.1 m away) wMk is within
// 1.5 deg of the truth and misplaces no point of the workspace by more than 12 mm; one
// click 40 px off has the largest residual, and a ratio over 5 times the next, and is
// flagged to be taken again; bad input gets a status or an error naming it.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include <vistask/core/error.hpp>
#include <vistask/core/look_at.hpp>
#include <vistask/core/random.hpp>
#include <vistask/core/rotation.hpp>
#include <vistask/interfaces/display/click_calibration.hpp>
#include <vistask/perception/cloud.hpp>
#include <vistask/robots/arms/arm_models.hpp>
#include <vistask/robots/rgbd/rgbd_sensor.hpp>

namespace {

using namespace vistask::interfaces::display;
using vistask::robots::RgbdScene;
using vistask::robots::SceneSolid;
using vistask::robots::Shape;

// The sensor on the wheelchair, beside and above the arm's base, looking at the workspace.
const vpHomogeneousMatrix kWMk_true = vistask::look_at({0.0, 0.5, 0.7}, {0.7, 0.0, 0.0});

// The WAM reaches forward and down, z_e 45 deg below x_w; the marker is the centre of a
// 20 cm card lying flat (facing up, its axes those of w) 5 cm above the tool plate.
const double kS = std::sqrt(0.5);
const vpRotationMatrix kWRe = vistask::rotation_from_axes({kS, 0, kS}, {0, -1, 0}, {kS, 0, -kS});
const vpHomogeneousMatrix kEMm(kWRe.t() * vpTranslationVector(0.0, 0.0, 0.05), kWRe.t());

// The simulated arm takes the marker to each point through its inverse kinematics (from
// where it is, else from seeded postures); where the marker is comes from its forward
// kinematics.
struct Arm {
  vistask::robots::DhKinematics wam{vistask::robots::barrett_wam()};
  vpColVector q{0.0, 0.6, 0.0, 1.6, 0.0, 0.6, 0.0};
  vistask::Rng seeds{21};

  vpHomogeneousMatrix go_to(const vpTranslationVector& marker_w) {
    const vpHomogeneousMatrix wMe =
        vpHomogeneousMatrix(marker_w, vpRotationMatrix()) * kEMm.inverse();
    auto solution = vistask::robots::solve_ik(wam, wMe, q);
    for (int i = 0; i < 100 && !solution; ++i) {
      vpColVector q0(wam.dof());
      for (unsigned j = 0; j < q0.size(); ++j)
        q0[j] = seeds.uniform(wam.q_min()[j], wam.q_max()[j]);
      solution = vistask::robots::solve_ik(wam, wMe, q0);
    }
    EXPECT_TRUE(solution.has_value()) << "marker " << marker_w.t();
    if (solution) q = *solution;
    const vpHomogeneousMatrix wMm = wam.fMe(q) * kEMm;
    // Re-orthonormalised: the product of the chain's transforms drifts by rounding.
    return vpHomogeneousMatrix(wMm.getTranslationVector(), vpThetaUVector(wMm.getRotationMatrix()));
  }
};

struct Sim {
  Arm arm;
  vistask::robots::RgbdSensor sensor;
  vistask::Rng clicks;

  explicit Sim(std::uint64_t seed) : sensor(params(seed)), clicks(seed) {}

  static vistask::robots::RgbdSensorParams params(std::uint64_t seed) {
    vistask::robots::RgbdSensorParams p;
    p.seed = seed;
    return p;
  }

  // Runs the calibration; the click at `wrong_step` is `wrong_px` off to the right.
  CalibrationResult run(ClickCalibration& calib, double noise_px, std::size_t wrong_step = 99,
                        double wrong_px = 0.0) {
    while (const auto target = calib.target_w()) {
      const std::size_t step = calib.step();
      const vpHomogeneousMatrix wMm = arm.go_to(*target);
      RgbdScene scene;
      scene.solids.push_back(
          SceneSolid{1,
                     Shape::Plane,
                     vpHomogeneousMatrix(vpTranslationVector(0, 0, -0.5), vpRotationMatrix()),
                     {12.0, 12.0, 0.0},
                     {90, 90, 90, 255}});
      scene.solids.push_back(
          SceneSolid{2, Shape::Plane, wMm, {0.2, 0.2, 0.0}, {240, 240, 60, 255}});
      const auto frame = sensor.render(scene, kWMk_true);
      const auto cloud =
          vistask::perception::cloud_from_depth(frame.depth, frame.colour, frame.intrinsics);
      const auto px =
          vistask::robots::pixel_of(frame, kWMk_true.inverse() * wMm.getTranslationVector());
      EXPECT_TRUE(px.has_value());
      double u = (*px)[0] + clicks.normal(0.0, noise_px);
      const double v = (*px)[1] + clicks.normal(0.0, noise_px);
      if (step == wrong_step) u += wrong_px;
      EXPECT_EQ(calib.add_click(cloud, vpImagePoint(v, u), wMm.getTranslationVector()),
                CalibrationClickStatus::Recorded);
    }
    return calib.solve();
  }
};

double angle_deg(const vpHomogeneousMatrix& a, const vpHomogeneousMatrix& b) {
  return vpMath::deg(vpThetaUVector((a.inverse() * b).getRotationMatrix()).getTheta());
}

// How far the estimate misplaces the workspace: the largest |wMk_est kMw p − p| over the
// corners of a 40 cm cube about the calibration's centre [m].
double workspace_error_m(const vpHomogeneousMatrix& wMk_est) {
  double worst = 0.0;
  for (double x : {0.5, 0.9})
    for (double y : {-0.2, 0.2})
      for (double z : {-0.2, 0.2}) {
        const vpTranslationVector p(x, y, z);
        worst = std::max(worst, (wMk_est * (kWMk_true.inverse() * p) - p).frobeniusNorm());
      }
  return worst;
}

TEST(ClickCalibration, WithOnePixelOfClickNoiseIsWithinStatedBoundsOfTheTruth) {
  // 10 seeded calibrations, each 6 clicks with 1 px (one sigma) of noise per axis, on a
  // sensor with the Kinect's depth noise, about 1.05 m from the points.
  double worst_rot = 0.0, worst_ws = 0.0, worst_rms = 0.0, worst_ratio = 0.0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    Sim sim(seed);
    ClickCalibration calib;
    const auto result = sim.run(calib, 1.0);
    ASSERT_TRUE(result.ok()) << result.message;
    EXPECT_EQ(result.residuals_m.size(), 6u);
    EXPECT_EQ(result.loo_residuals_m.size(), 6u);
    EXPECT_TRUE(result.suspect_steps.empty()) << "seed " << seed;
    worst_ratio = std::max(worst_ratio, result.worst_ratio);
    worst_rot = std::max(worst_rot, angle_deg(result.wMk, kWMk_true));
    worst_ws = std::max(worst_ws, workspace_error_m(result.wMk));
    worst_rms = std::max(worst_rms, result.rms_m);
  }
  std::cout << "calibration by 6 clicks, 1 px noise, 10 seeds: worst rotation error " << worst_rot
            << " deg, worst workspace error " << 1000.0 * worst_ws << " mm, worst rms residual "
            << 1000.0 * worst_rms << " mm, largest ratio " << worst_ratio << "\n";
  EXPECT_LT(worst_rot, 1.5);
  EXPECT_LT(worst_ws, 0.012);
  EXPECT_LT(worst_rms, 0.007);
}

TEST(ClickCalibration, AClickFortyPixelsOffStandsOutAndCanBeTakenAgain) {
  for (std::size_t wrong = 0; wrong < 6; ++wrong) {
    SCOPED_TRACE("wrong click at step " + std::to_string(wrong));
    Sim sim(100 + wrong);
    ClickCalibration calib;
    const auto result = sim.run(calib, 1.0, wrong, 40.0);
    ASSERT_TRUE(result.ok());
    // The largest residual, in the full fit and left out; and by a clear factor over the
    // others' ratios.
    const auto top = [](const std::vector<double>& v) {
      return static_cast<std::size_t>(std::max_element(v.begin(), v.end()) - v.begin());
    };
    EXPECT_EQ(top(result.residuals_m), wrong);
    EXPECT_EQ(top(result.loo_residuals_m), wrong);
    EXPECT_EQ(result.worst_step, wrong);
    std::vector<double> ratios = result.ratios;
    std::sort(ratios.begin(), ratios.end());
    EXPECT_EQ(result.worst_ratio, ratios[5]);
    EXPECT_GT(ratios[5], 5.0 * ratios[4]);
    EXPECT_GT(ratios[5], 20.0);
    ASSERT_EQ(result.suspect_steps.size(), 1u);
    EXPECT_EQ(result.suspect_steps[0], wrong);
    std::cout << "40 px click at step " << wrong << ": residual "
              << 1000.0 * result.residuals_m[wrong] << " mm, left out "
              << 1000.0 * result.loo_residuals_m[wrong] << " mm, ratio " << ratios[5]
              << " against the next " << ratios[4] << "\n";
    // Taken again with an ordinary click, the calibration is good.
    calib.retake(wrong);
    EXPECT_EQ(calib.step(), wrong);
    const auto again = sim.run(calib, 1.0);
    ASSERT_TRUE(again.ok());
    EXPECT_TRUE(again.suspect_steps.empty()) << "largest ratio " << again.worst_ratio;
    std::cout << "  taken again: largest ratio " << again.worst_ratio << "\n";
    EXPECT_LT(workspace_error_m(again.wMk), 0.012);
  }
}

vistask::perception::OrganisedCloud wall(float depth) {
  vpImage<float> d(48, 64, depth);
  vpImage<vpRGBa> c(48, 64, vpRGBa(100, 100, 100, 255));
  return vistask::perception::cloud_from_depth(d, c, vpCameraParameters(60, 60, 31.5, 23.5));
}

TEST(ClickCalibration, BadClicksAreNotStoredAndTooFewPairsGiveAStatus) {
  ClickCalibration calib;
  EXPECT_EQ(calib.step(), 0u);
  EXPECT_EQ(calib.solve().status, CalibrationStatus::NotEnoughPairs);
  const auto cloud = wall(1.0f);
  EXPECT_EQ(calib.add_click(cloud, vpImagePoint(-4, 10), {0.6, 0, 0}),
            CalibrationClickStatus::OutsideImage);
  auto holed = cloud;
  for (auto& p : holed.points) p.z = std::nanf("");
  EXPECT_EQ(calib.add_click(holed, vpImagePoint(20, 20), {0.6, 0, 0}),
            CalibrationClickStatus::NoDepth);
  EXPECT_EQ(calib.add_click(cloud, vpImagePoint(20, 20), {std::nan(""), 0, 0}),
            CalibrationClickStatus::BadMarker);
  EXPECT_EQ(calib.step(), 0u);  // nothing stored: the same point is clicked again
  EXPECT_EQ(calib.add_click(cloud, vpImagePoint(20, 20), {0.6, 0, 0}),
            CalibrationClickStatus::Recorded);
  EXPECT_EQ(calib.add_click(cloud, vpImagePoint(20, 30), {0.6, 0.1, 0}),
            CalibrationClickStatus::Recorded);
  EXPECT_EQ(calib.step(), 2u);
  const auto two = calib.solve();
  EXPECT_EQ(two.status, CalibrationStatus::NotEnoughPairs);
  EXPECT_NE(two.message.find("got 2"), std::string::npos);
  for (int i = 0; i < 4; ++i)
    EXPECT_EQ(calib.add_click(cloud, vpImagePoint(10 + 5 * i, 10), {0.5, 0.1 * i, 0.0}),
              CalibrationClickStatus::Recorded);
  EXPECT_TRUE(calib.done());
  EXPECT_FALSE(calib.target_w().has_value());
  EXPECT_EQ(calib.add_click(cloud, vpImagePoint(20, 20), {0.6, 0, 0}),
            CalibrationClickStatus::AllTaken);
  EXPECT_STREQ(to_string(CalibrationClickStatus::NoDepth), "no depth");
  try {
    calib.retake(6);
    FAIL();
  } catch (const vistask::Error& e) {
    EXPECT_NE(std::string(e.what()).find("step 6"), std::string::npos);
  }
}

TEST(ClickCalibration, DegeneratePointsAreNamed) {
  // Marker points on one line: the rotation about it is free.
  std::vector<vpTranslationVector> w, k;
  for (int i = 0; i < 6; ++i) {
    w.emplace_back(0.5 + 0.05 * i, 0.0, 0.0);
    k.emplace_back(0.1, -0.05 * i, 1.0);
  }
  const auto line = calibrate_from_pairs(w, k);
  EXPECT_EQ(line.status, CalibrationStatus::Degenerate);
  EXPECT_NE(line.message.find("collinear"), std::string::npos);
  EXPECT_STREQ(to_string(CalibrationStatus::Degenerate), "degenerate");
  // A pair that is not finite, or lists of different sizes, are errors naming them.
  k[3][1] = std::nan("");
  try {
    calibrate_from_pairs(w, k);
    FAIL();
  } catch (const vistask::Error& e) {
    EXPECT_NE(std::string(e.what()).find("pair 3"), std::string::npos);
  }
  k.pop_back();
  EXPECT_THROW(calibrate_from_pairs(w, k), vistask::Error);
  // Exact pairs give the transform back, with zero residuals and nothing suspect.
  const vpHomogeneousMatrix wMk = kWMk_true;
  const auto pts = octahedron_points({0.7, 0.0, 0.0}, 0.15);
  std::vector<vpTranslationVector> pk;
  for (const auto& p : pts) pk.push_back(wMk.inverse() * p);
  const auto exact = calibrate_from_pairs(pts, pk);
  ASSERT_TRUE(exact.ok());
  EXPECT_LT(angle_deg(exact.wMk, wMk), 1e-6);
  EXPECT_LT(exact.max_m, 1e-9);
  EXPECT_TRUE(exact.suspect_steps.empty());
}

TEST(ClickCalibration, BadParamsAreNamed) {
  ClickCalibrationParams p;
  p.points_w.resize(2);
  try {
    ClickCalibration c(p);
    FAIL();
  } catch (const vistask::Error& e) {
    EXPECT_NE(std::string(e.what()).find("points_w"), std::string::npos);
  }
  p = ClickCalibrationParams{};
  p.points_w[4][2] = std::nan("");
  try {
    p.validate();
    FAIL();
  } catch (const vistask::Error& e) {
    EXPECT_NE(std::string(e.what()).find("points_w[4]"), std::string::npos);
  }
  p = ClickCalibrationParams{};
  p.suspect_factor = 0.0;
  EXPECT_THROW(p.validate(), vistask::Error);
  EXPECT_THROW(octahedron_points({0, 0, 0}, -0.1), vistask::Error);
  const auto pts = octahedron_points({0.7, 0.0, 0.0}, 0.15);
  ASSERT_EQ(pts.size(), 6u);
  for (const auto& q : pts)
    EXPECT_NEAR((q - vpTranslationVector(0.7, 0, 0)).frobeniusNorm(), 0.15, 1e-15);
}

}  // namespace
