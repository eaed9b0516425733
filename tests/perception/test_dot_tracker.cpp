#include <vistask/perception/dot_tracker.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vistask/core/error.hpp>
#include <vistask/robots/arms/arm_models.hpp>
#include <vistask/robots/arms/simulated_arm.hpp>
#include <vistask/robots/cameras/camera.hpp>
#include <vistask/robots/cameras/image_renderer.hpp>
#include <vistask/robots/scenes/hexagon_scene.hpp>
#include <vistask/tasks/primitives.hpp>
#include <vistask/vs/servo_loop.hpp>

#include "common/dot_views.hpp"

using namespace vistask;
using perception::DotTracker;
using perception::DotTrackerParams;
using perception::TrackResult;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

namespace {

//! A 640x480 eye-to-hand camera at the world origin looking along +z of the world.
robots::Camera camera_at_origin() {
  robots::Camera c;
  c.name = "cam";
  return c;
}

const vpHomogeneousMatrix kNoArm;

//! A fronto-parallel dark disc at depth z whose centre images at (u, v): for such a disc
//! the imaged ellipse is a circle centred on the projected centre.
robots::DotMarker dot_at(const std::string& name, double u, double v, double z = 0.5,
                         double radius = 0.01) {
  const vpCameraParameters K = camera_at_origin().intrinsics;
  robots::DotMarker d;
  d.name = name;
  d.center =
      vpTranslationVector((u - K.get_u0()) / K.get_px() * z, (v - K.get_v0()) / K.get_py() * z, z);
  d.radius_m = radius;
  return d;
}

vpImagePoint pixel(double u, double v) {
  return vpImagePoint(v, u);
}

vpImagePoint truth(const robots::DotMarker& d) {
  const vpCameraParameters K = camera_at_origin().intrinsics;
  return pixel(K.get_u0() + K.get_px() * d.center[0] / d.center[2],
               K.get_v0() + K.get_py() * d.center[1] / d.center[2]);
}

std::vector<std::pair<std::string, vpImagePoint>> seeds_of(
    const std::vector<robots::DotMarker>& dots) {
  std::vector<std::pair<std::string, vpImagePoint>> s;
  for (const auto& d : dots) {
    const vpImagePoint t = truth(d);
    s.emplace_back(d.name, vpImagePoint(std::round(t.get_i()), std::round(t.get_j())));
  }
  return s;
}

vpImage<unsigned char> render(robots::ImageRenderer& r,
                              const std::vector<robots::DotMarker>& dots) {
  vpImage<unsigned char> I;
  r.render(camera_at_origin(), kNoArm, dots, {}, std::nullopt, I);
  return I;
}

std::vector<robots::DotMarker> grid_of_dots() {
  // Sub-pixel centres, radii from 6 to 15 px.
  return {dot_at("a", 150.3, 120.7, 0.5, 0.01), dot_at("b", 320.55, 240.25, 0.6, 0.015),
          dot_at("c", 480.9, 350.4, 0.4, 0.005), dot_at("d", 200.15, 380.6, 0.5, 0.0125)};
}

double worst_error(const DotTracker& tracker, const std::vector<robots::DotMarker>& dots) {
  double worst = 0.0;
  for (const auto& d : dots) {
    const auto c = tracker.cog(d.name);
    if (!c) return 1e9;
    worst = std::max(worst, vpImagePoint::distance(*c, truth(d)));
  }
  return worst;
}

}  // namespace

TEST(DotTrackerParams, DefaultsAreValid) {
  EXPECT_NO_THROW(DotTrackerParams{}.validate());
}

TEST(DotTrackerParams, BadValuesThrowNamingThem) {
  auto expect_throw = [](DotTrackerParams p, const std::string& what) {
    try {
      p.validate();
      ADD_FAILURE() << "no throw for " << what;
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr(what));
    }
    EXPECT_THROW(DotTracker{p}, Error);
  };
  DotTrackerParams p;
  p.grey_level_precision = 0.0;
  expect_throw(p, "grey_level_precision = 0");
  p = {};
  p.size_precision = 1.5;
  expect_throw(p, "size_precision = 1.5");
  p = {};
  p.ellipsoid_shape_precision = -0.1;
  expect_throw(p, "ellipsoid_shape_precision = -0.1");
  p = {};
  p.ellipsoid_bad_points_percentage = NAN;
  expect_throw(p, "ellipsoid_bad_points_percentage");
  p = {};
  p.max_size_search_distance_precision = 0.0;
  expect_throw(p, "max_size_search_distance_precision = 0");
  p = {};
  p.max_jump_px = 0;
  expect_throw(p, "max_jump_px = 0");
  p = {};
  p.min_separation_px = -1.0;
  expect_throw(p, "min_separation_px = -1");
}

TEST(DotTracker, InitRejectsEmptyAndRepeatedNames) {
  robots::ImageRenderer r;
  const auto I = render(r, grid_of_dots());
  DotTracker t;
  try {
    t.init(I, {{"a", pixel(150, 121)}, {"a", pixel(320, 240)}});
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("'a' repeated"));
  }
  EXPECT_THROW(t.init(I, {{"", pixel(150, 121)}}), Error);
}

TEST(DotTracker, CogsWithinATenthOfAPixelWithoutNoise) {
  const auto dots = grid_of_dots();
  robots::ImageRenderer r;
  DotTracker t;
  const TrackResult init = t.init(render(r, dots), seeds_of(dots));
  ASSERT_TRUE(init.ok());
  EXPECT_EQ(init.tracked.size(), 4u);
  const double at_init = worst_error(t, dots);
  const TrackResult tr = t.track(render(r, dots));
  ASSERT_TRUE(tr.ok());
  const double at_track = worst_error(t, dots);
  std::printf("dot cog error without noise: %.4f px at init, %.4f px when tracking\n", at_init,
              at_track);
  EXPECT_LT(at_init, 0.1);
  EXPECT_LT(at_track, 0.1);
}

TEST(DotTracker, CogsWithinTwoTenthsWithTwoGreyLevelsOfNoise) {
  const auto dots = grid_of_dots();
  robots::RenderParams rp;
  rp.noise_sigma = 2.0;
  rp.seed = 7;
  robots::ImageRenderer r(rp);
  DotTracker t;
  ASSERT_TRUE(t.init(render(r, dots), seeds_of(dots)).ok());
  double worst = 0.0, sum2 = 0.0;
  int n = 0;
  for (int k = 0; k < 20; ++k) {
    ASSERT_TRUE(t.track(render(r, dots)).ok());
    for (const auto& d : dots) {
      const double e = vpImagePoint::distance(*t.cog(d.name), truth(d));
      worst = std::max(worst, e);
      sum2 += e * e;
      ++n;
    }
  }
  std::printf(
      "dot cog error with 2 grey levels of noise: rms %.4f px, worst %.4f px (20 frames x 4 "
      "dots)\n",
      std::sqrt(sum2 / n), worst);
  EXPECT_LT(worst, 0.2);
}

TEST(DotTracker, KeepsIdentitiesOverMovingFrames) {
  // Two dots 40 px apart crossing the image at 3 px per frame, a third one orbiting.
  robots::RenderParams rp;
  rp.noise_sigma = 2.0;
  robots::ImageRenderer r(rp);
  auto scene = [](int k) {
    return std::vector<robots::DotMarker>{
        dot_at("left", 100.0 + 3.0 * k, 200.0 + 1.0 * k),
        dot_at("right", 140.0 + 3.0 * k, 200.0 + 1.0 * k),
        dot_at("orbit", 420.0 + 60.0 * std::cos(0.08 * k), 330.0 + 60.0 * std::sin(0.08 * k))};
  };
  DotTracker t;
  ASSERT_TRUE(t.init(render(r, scene(0)), seeds_of(scene(0))).ok());
  double worst = 0.0;
  TrackResult tr;
  for (int k = 1; k <= 60; ++k) {
    const auto dots = scene(k);
    tr = t.track(render(r, dots));
    ASSERT_TRUE(tr.ok()) << "frame " << k;
    worst = std::max(worst, worst_error(t, dots));
  }
  EXPECT_LT(worst, 0.3);
  // The named points, in name order, are the tracker's cogs.
  ASSERT_EQ(tr.tracked.size(), 3u);
  EXPECT_EQ(tr.tracked[0].first, "left");
  EXPECT_EQ(tr.tracked[1].first, "orbit");
  EXPECT_EQ(tr.tracked[2].first, "right");
  for (const auto& [name, p] : tr.tracked) EXPECT_EQ(p, *t.cog(name)) << name;
  tasks::CameraView view;
  examples::fill_view(tr, view);
  EXPECT_EQ(view.size(), 3u);
  EXPECT_NEAR(view.find("right")->get_u(), 140.0 + 180.0, 0.3);
}

TEST(DotTracker, ADotLeavingTheImageIsLostAndTheOthersContinue) {
  robots::ImageRenderer r;
  auto scene = [](int k) {
    return std::vector<robots::DotMarker>{dot_at("leaving", 600.0 + 4.0 * k, 240.0),
                                          dot_at("stay", 300.0, 240.0)};
  };
  DotTracker t;
  ASSERT_TRUE(t.init(render(r, scene(0)), seeds_of(scene(0))).ok());
  TrackResult tr;
  int k = 1;
  for (; k < 30; ++k) {
    tr = t.track(render(r, scene(k)));
    if (!tr.ok()) break;
  }
  ASSERT_FALSE(tr.ok());
  EXPECT_THAT(tr.lost, ElementsAre("leaving"));
  EXPECT_EQ(tr.tracked.size(), 1u);
  // Lost for good until re-init, even when the dot comes back; the other one continues.
  tr = t.track(render(r, scene(0)));
  EXPECT_THAT(tr.lost, ElementsAre("leaving"));
  EXPECT_LT(vpImagePoint::distance(*t.cog("stay"), pixel(300.0, 240.0)), 0.1);
  tasks::CameraView view;
  view.set("leaving", pixel(1, 1));  // a stale value is erased
  examples::fill_view(tr, view);
  EXPECT_FALSE(view.contains("leaving"));
  EXPECT_TRUE(view.contains("stay"));
}

TEST(DotTracker, AnOccludedDotIsLostAndNotSwappedForItsNeighbour) {
  robots::ImageRenderer r;
  std::vector<robots::DotMarker> dots{dot_at("a", 300.0, 240.0), dot_at("b", 335.0, 240.0),
                                      dot_at("c", 300.0, 275.0)};
  DotTracker t;
  ASSERT_TRUE(t.init(render(r, dots), seeds_of(dots)).ok());
  ASSERT_TRUE(t.track(render(r, dots)).ok());
  dots.erase(dots.begin());  // "a" occluded
  const TrackResult tr = t.track(render(r, dots));
  EXPECT_THAT(tr.lost, ElementsAre("a"));
  EXPECT_EQ(tr.tracked.size(), 2u);
  EXPECT_LT(worst_error(t, dots), 0.1);
}

TEST(DotTracker, NeverThrowsOnEmptyImagesOrBadSeeds) {
  robots::ImageRenderer r;
  const auto dots = grid_of_dots();
  DotTracker t;
  // Seeds off the image or on the background: lost, not thrown.
  TrackResult tr = t.init(render(r, dots),
                          {{"off", pixel(-5, 10)}, {"bg", pixel(20, 20)}, {"a", pixel(150, 121)}});
  EXPECT_THAT(tr.lost, ElementsAre("bg", "off"));
  EXPECT_EQ(tr.tracked.size(), 1u);
  tr = t.track(vpImage<unsigned char>());
  EXPECT_EQ(tr.tracked.size(), 0u);
  EXPECT_EQ(tr.lost.size(), 3u);
}

// ---- The eye-in-hand servo loop on tracked dots (a short version of example 05) ----

namespace {

struct EyeInHandDots {
  std::shared_ptr<const robots::ArmKinematics> model = robots::viper850();
  vpColVector q_goal = robots::make_hexagon_scene("viper850").q_goal;
  robots::Camera cam;
  std::vector<robots::DotMarker> dots;
  vpHomogeneousMatrix wMc_goal;

  EyeInHandDots() {
    cam.name = "wrist";
    cam.mount = robots::Mount::EyeInHand;
    cam.pose = vpHomogeneousMatrix(0.0, 0.0, 0.05, 0.0, 0.0, 0.0);
    wMc_goal = cam.wMc(model->fMe(q_goal));
    const vpHomogeneousMatrix wMp =
        wMc_goal * vpHomogeneousMatrix(0, 0, 0.5, vpMath::rad(15), vpMath::rad(-10), 0);
    const double h = 0.05, xy[4][2] = {{-h, -h}, {h, -h}, {h, h}, {-h, h}};
    for (int k = 0; k < 4; ++k) {
      robots::DotMarker d;
      d.name = "d" + std::to_string(k);
      d.center = wMp * vpTranslationVector(xy[k][0], xy[k][1], 0);
      d.normal = wMp.getRotationMatrix() * vpTranslationVector(0, 0, 1);
      dots.push_back(d);
    }
  }
  std::vector<std::pair<std::string, vpImagePoint>> seeds(const vpHomogeneousMatrix& wMe) const {
    std::vector<std::pair<std::string, vpImagePoint>> s;
    const vpHomogeneousMatrix cMw = cam.wMc(wMe).inverse();
    for (const auto& d : dots) {
      const vpTranslationVector p = cMw * d.center;
      const vpCameraParameters& K = cam.intrinsics;
      s.emplace_back(d.name, vpImagePoint(std::round(K.get_v0() + K.get_py() * p[1] / p[2]),
                                          std::round(K.get_u0() + K.get_px() * p[0] / p[2])));
    }
    return s;
  }
};

struct ServoOutcome {
  vs::StageResult result;
  vpColVector last_qdot;
  double pose_error_mm{0.0};
};

//! Runs the dots servo from q_goal + `offset`; `occlude_after` > 0 removes d2 from the
//! rendered scene after that many observations.
ServoOutcome run_dots_servo(const vpColVector& offset, int occlude_after,
                            std::size_t max_iterations) {
  EyeInHandDots s;
  robots::RenderParams rp;
  rp.noise_sigma = 2.0;
  rp.blur_sigma_px = 0.5;
  rp.seed = 3;
  robots::ImageRenderer renderer(rp);
  vpImage<unsigned char> I;
  DotTrackerParams tp;
  tp.max_jump_px = 20;
  DotTracker tracker(tp);
  renderer.render(s.cam, s.model->fMe(s.q_goal), s.dots, {}, std::nullopt, I);
  EXPECT_TRUE(tracker.init(I, s.seeds(s.model->fMe(s.q_goal))).ok());
  std::map<std::string, tasks::Target> desired;
  for (const auto& d : s.dots) desired.emplace(d.name, tasks::Target::fixed(*tracker.cog(d.name)));

  const double dt = 0.04;
  robots::SimulatedArm arm(s.model, vpHomogeneousMatrix(), dt);
  arm.setPosition(vpRobot::JOINT_STATE, s.q_goal + offset);
  renderer.render(s.cam, arm.wMe(), s.dots, {}, std::nullopt, I);
  EXPECT_TRUE(tracker.init(I, s.seeds(arm.wMe())).ok());

  vs::ServoParams params;
  params.dt = dt;
  params.law.lambda = 1.0;
  params.qdot_max = vpColVector(s.model->dof(), 0.25);
  params.broyden.alpha = 0.25;
  params.broyden.min_step = 0.02;
  params.exploration.step = 0.008;
  params.exploration.samples = 4;
  params.stall_steps = 15;
  int observations = 0;
  std::vector<robots::DotMarker> scene = s.dots;
  vs::ServoLoop loop(
      arm,
      [&](tasks::Views& views) {
        if (occlude_after > 0 && ++observations == occlude_after) scene.erase(scene.begin() + 2);
        renderer.render(s.cam, arm.wMe(), scene, {}, std::nullopt, I);
        const TrackResult tracked = tracker.track(I);
        views = tasks::Views(1);
        examples::fill_view(tracked, views[0]);
        return true;
      },
      params);
  vs::Stage stage;
  stage.name = "dots";
  for (const auto& [name, target] : desired)
    stage.task = stage.task && tasks::point_to_target(name, target);
  stage.tolerance_px = 0.2;
  stage.max_iterations = max_iterations;
  ServoOutcome out;
  out.result = loop.run(stage);
  out.last_qdot = arm.qdot();
  out.pose_error_mm =
      1e3 * (s.wMc_goal.inverse() * s.cam.wMc(arm.wMe())).getTranslationVector().frobeniusNorm();
  return out;
}

vpColVector start_offset() {
  vpColVector dq(6);
  const double v[6] = {0.06, -0.05, 0.05, 0.08, -0.06, 0.07};
  for (unsigned i = 0; i < 6; ++i) dq[i] = v[i];
  return dq;
}

}  // namespace

TEST(DotServo, ConvergesBelowHalfAPixel) {
  const ServoOutcome o = run_dots_servo(start_offset(), 0, 400);
  std::printf("dots servo: %s after %zu iterations, rms %.3f px, camera %.2f mm from its goal\n",
              vs::to_string(o.result.status).c_str(), o.result.iterations, o.result.rms_px,
              o.pose_error_mm);
  EXPECT_EQ(o.result.status, vs::ServoStatus::Converged);
  EXPECT_LT(o.result.rms_px, 0.5);
}

TEST(DotServo, AnOccludedDotStopsTheArmWithFeaturesLost) {
  // Exploration takes 6 joints x 4 moves x 4 samples + 4 observations; occlude mid-servo.
  const ServoOutcome o = run_dots_servo(start_offset(), 140, 400);
  EXPECT_EQ(o.result.status, vs::ServoStatus::FeaturesLost);
  EXPECT_GT(o.result.iterations, 5u);
  ASSERT_EQ(o.last_qdot.size(), 6u);
  for (unsigned i = 0; i < o.last_qdot.size(); ++i) EXPECT_EQ(o.last_qdot[i], 0.0) << "joint " << i;
}
