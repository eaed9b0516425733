#include <vistask/robots/cameras/camera_rig.hpp>

#include <cmath>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vistask/core/error.hpp>
#include <vistask/core/look_at.hpp>

using namespace vistask::robots;
using ::testing::HasSubstr;
using vistask::look_at;

namespace {

Camera camera_at(const std::string& name, const vpHomogeneousMatrix& wMc) {
  Camera c;
  c.name = name;
  c.intrinsics = vpCameraParameters(800.0, 780.0, 330.0, 250.0);
  c.width = 640;
  c.height = 480;
  c.pose = wMc;
  return c;
}

vpTranslationVector in_camera(const vpHomogeneousMatrix& wMc, const vpTranslationVector& p_w) {
  const vpHomogeneousMatrix cMw = wMc.inverse();
  return cMw.getRotationMatrix() * p_w + cMw.getTranslationVector();
}

}  // namespace

TEST(CameraRig, ProjectsWithThePinholeFormula) {
  const vpHomogeneousMatrix wMc(0.1, -0.2, 1.5, 3.0, 0.1, -0.2);
  const CameraRig rig({camera_at("c", wMc)});
  const vpCameraParameters& K = rig.camera(0).intrinsics;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> xy(-0.3, 0.3), z(0.5, 2.0);
  int seen = 0;
  for (int k = 0; k < 100; ++k) {
    // A point in front of the camera, expressed back in the world.
    const vpTranslationVector p_c(xy(rng), xy(rng), z(rng));
    const vpTranslationVector p_w = wMc.getRotationMatrix() * p_c + wMc.getTranslationVector();
    const Marker m{"m", Attachment::World, p_w};
    const auto views = rig.project(vpHomogeneousMatrix(), {m});
    const double u = K.get_u0() + K.get_px() * p_c[0] / p_c[2];
    const double v = K.get_v0() + K.get_py() * p_c[1] / p_c[2];
    const vpImagePoint* p = views[0].find("m");
    const bool inside = u >= 0 && u < 640 && v >= 0 && v < 480;
    ASSERT_EQ(p != nullptr, inside);
    if (p) {
      ++seen;
      EXPECT_NEAR(p->get_u(), u, 1e-9);
      EXPECT_NEAR(p->get_v(), v, 1e-9);
    }
  }
  EXPECT_GT(seen, 50);
}

TEST(CameraRig, PointsBehindTooCloseOrOutsideAreMissing) {
  const vpHomogeneousMatrix wMc;  // camera at the world origin, looking along +z
  const CameraRig rig({camera_at("c", wMc)}, 0.01);
  const std::vector<Marker> markers{
      {"front", Attachment::World, vpTranslationVector(0, 0, 1)},
      {"behind", Attachment::World, vpTranslationVector(0, 0, -1)},
      {"too_close", Attachment::World, vpTranslationVector(0, 0, 0.005)},
      {"right_of_image", Attachment::World, vpTranslationVector(1, 0, 1)},  // u = 1130
      {"above_image", Attachment::World, vpTranslationVector(0, -0.5, 1)},  // v < 0
  };
  const auto views = rig.project(vpHomogeneousMatrix(), markers);
  EXPECT_EQ(views.camera_count(), 1u);
  EXPECT_TRUE(views[0].contains("front"));
  EXPECT_EQ(views[0].size(), 1u);
}

TEST(CameraRig, EyeInHandFollowsTheArm) {
  Camera hand = camera_at("hand", vpHomogeneousMatrix(0, 0.05, 0.1, 0, 0, 0.3));
  hand.mount = Mount::EyeInHand;
  const CameraRig rig({hand});
  // A marker on the end-effector, 0.4 m ahead on the optical axis: always at (u0, v0).
  const vpHomogeneousMatrix eMp = hand.pose * vpHomogeneousMatrix(0, 0, 0.4, 0, 0, 0);
  const Marker m{"ahead", Attachment::EndEffector, eMp.getTranslationVector()};
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> a(-2.0, 2.0);
  for (int k = 0; k < 10; ++k) {
    const vpHomogeneousMatrix wMe(a(rng), a(rng), a(rng), a(rng), a(rng), a(rng));
    const auto views = rig.project(wMe, {m});
    const vpImagePoint* p = views[0].find("ahead");
    ASSERT_NE(p, nullptr);
    EXPECT_NEAR(p->get_u(), 330.0, 1e-9);
    EXPECT_NEAR(p->get_v(), 250.0, 1e-9);
  }
}

TEST(CameraRig, StereoViewsAreIndexedLikeTheCameras) {
  const vpTranslationVector target(0, 0, 0.2);
  const CameraRig rig({camera_at("left", look_at(vpTranslationVector(1.0, 0.3, 1.0), target)),
                       camera_at("right", look_at(vpTranslationVector(1.0, -0.3, 1.0), target))});
  const auto views = rig.project(vpHomogeneousMatrix(), {{"t", Attachment::World, target}});
  ASSERT_EQ(views.camera_count(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    // look_at puts the target at the principal point.
    ASSERT_TRUE(views[k].contains("t"));
    EXPECT_NEAR(views[k].find("t")->get_u(), 330.0, 1e-9);
    EXPECT_NEAR(views[k].find("t")->get_v(), 250.0, 1e-9);
  }
  const vpTranslationVector t_c = in_camera(rig.camera(0).pose, target);
  EXPECT_GT(t_c[2], 0.0);
}

TEST(CameraRig, NoiseIsSeededAndAppliedToVisiblePoints) {
  const CameraRig rig({camera_at("c", vpHomogeneousMatrix())});
  const std::vector<Marker> markers{{"a", Attachment::World, vpTranslationVector(0.01, 0.02, 1)},
                                    {"b", Attachment::World, vpTranslationVector(-0.05, 0, 2)}};
  NoiseSource n1(PixelNoise{0.5, 123}), n2(PixelNoise{0.5, 123});
  const auto clean = rig.project(vpHomogeneousMatrix(), markers);
  const auto v1 = rig.project(vpHomogeneousMatrix(), markers, &n1);
  const auto v2 = rig.project(vpHomogeneousMatrix(), markers, &n2);
  for (const char* name : {"a", "b"}) {
    EXPECT_EQ(*v1[0].find(name), *v2[0].find(name));
    EXPECT_NE(*v1[0].find(name), *clean[0].find(name));
    EXPECT_LT(vpImagePoint::distance(*v1[0].find(name), *clean[0].find(name)), 5 * 0.5);
  }
}

TEST(CameraRig, NoisyPointsNearTheBorderMayLeaveTheImage) {
  const CameraRig rig({camera_at("c", vpHomogeneousMatrix())});
  // Exactly on the left border (u = 0): about half of the noisy draws fall outside.
  const double x = -330.0 / 800.0;
  const std::vector<Marker> markers{{"edge", Attachment::World, vpTranslationVector(x, 0, 1)}};
  NoiseSource noise(PixelNoise{1.0, 5});
  int visible = 0;
  for (int k = 0; k < 1000; ++k)
    visible += rig.project(vpHomogeneousMatrix(), markers, &noise)[0].size();
  EXPECT_GT(visible, 400);
  EXPECT_LT(visible, 600);
}

TEST(CameraRig, RejectsBadConfiguration) {
  const Camera c = camera_at("same", vpHomogeneousMatrix());
  try {
    CameraRig rig({c, c});
    FAIL() << "no throw";
  } catch (const vistask::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("duplicate camera name \"same\""));
  }
  EXPECT_THROW(CameraRig({c}, 0.0), vistask::Error);
  Camera bad = c;
  bad.height = 0;
  EXPECT_THROW(CameraRig({bad}), vistask::Error);
}
