// What the renderers see of a dynamic world (robots/dynamics/scene_view.hpp): a drawer
// pulled open shows in the RGB-D depth by its opening and its tag moves in the camera image
// by the projected amount (found by the tag detector); a jar lid turned past its breakaway
// torque turns its rim dot in the image; a box grasped by the gripper and lifted is seen
// where the world holds it. Bad bindings are named.
#include <vistask/robots/dynamics/scene_view.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../support/error_of.hpp"

#include "gripper_rig.hpp"

#include <vistask/core/error.hpp>
#include <vistask/core/look_at.hpp>
#include <vistask/perception/tag_detector.hpp>
#include <vistask/robots/arms/arm_models.hpp>
#include <vistask/robots/arms/simulated_arm.hpp>
#include <vistask/robots/cameras/image_renderer.hpp>
#include <vistask/robots/dynamics/arm_dynamics_model.hpp>
#include <vistask/robots/dynamics/dynamic_joint_drive.hpp>
#include <vistask/robots/rgbd/rgbd_sensor.hpp>

using namespace vistask;
using namespace vistask::robots;
using ::testing::HasSubstr;

namespace {

using vistask::test::error_of;

using robots::test::run;

// An RGB-D sensor with exact depth (no noise, no quantisation, no missing data).
RgbdSensor exact_sensor() {
  RgbdSensorParams p;
  p.noise.enabled = false;
  return RgbdSensor(p);
}

// The rotation whose columns are a, b, c.
vpRotationMatrix columns(const vpTranslationVector& a, const vpTranslationVector& b,
                         const vpTranslationVector& c) {
  vpRotationMatrix R;
  for (unsigned r = 0; r < 3; ++r) {
    R[r][0] = a[r];
    R[r][1] = b[r];
    R[r][2] = c[r];
  }
  return R;
}

// Ray-plane depth: the depth along z_k at pixel (u, v) of the plane n . p = c (in w).
double plane_depth(const RgbdFrame& f, double u, double v, const vpTranslationVector& n_w,
                   double c) {
  const vpTranslationVector ray_k((u - f.intrinsics.get_u0()) / f.intrinsics.get_px(),
                                  (v - f.intrinsics.get_v0()) / f.intrinsics.get_py(), 1.0);
  const vpTranslationVector ray_w = f.wMk.getRotationMatrix() * ray_k;
  const vpTranslationVector o = f.wMk.getTranslationVector();
  const auto dot = [](const vpTranslationVector& a, const vpTranslationVector& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  };
  return (c - dot(n_w, o)) / dot(n_w, ray_w);
}

// The grey-weighted centroid of the dark pixels (below 100) in a window around (u, v).
std::optional<vpImagePoint> dark_centroid(const vpImage<unsigned char>& I, const vpImagePoint& p,
                                          int half) {
  double su = 0, sv = 0, sw = 0;
  for (int v = static_cast<int>(p.get_v()) - half; v <= static_cast<int>(p.get_v()) + half; ++v)
    for (int u = static_cast<int>(p.get_u()) - half; u <= static_cast<int>(p.get_u()) + half; ++u) {
      if (u < 0 || v < 0 || u >= static_cast<int>(I.getWidth()) ||
          v >= static_cast<int>(I.getHeight()))
        continue;
      const double w = 200.0 - I[v][u];
      if (I[v][u] >= 100) continue;
      su += w * u;
      sv += w * v;
      sw += w;
    }
  if (sw <= 0.0) return std::nullopt;
  return vpImagePoint(sv / sw, su / sw);
}

vpImagePoint project(const Camera& camera, const vpTranslationVector& X_w) {
  const vpTranslationVector X_c = camera.pose.inverse() * X_w;
  const vpCameraParameters& K = camera.intrinsics;
  return vpImagePoint(K.get_v0() + K.get_py() * X_c[1] / X_c[2],
                      K.get_u0() + K.get_px() * X_c[0] / X_c[2]);
}

}  // namespace

// The drawer's frame d at (0, 0, 0.5) in f, opening along x_d = x_f, its face at x = 0.15 m.
// The sensor and the camera look at the face from 1.05 m in front and 0.35 m above.
TEST(SceneView, ADrawerPulledOpenShowsInTheDepthByItsOpeningAndItsTagMovesByTheProjection) {
  DynamicWorld world;
  DrawerParams p;  // 0.3 x 0.4 x 0.12 m, 3 N Coulomb friction, travel 0.25 m
  p.fMd = vpHomogeneousMatrix(0, 0, 0.5, 0, 0, 0);
  world.add_drawer("drawer", p);
  SceneView view(world);
  EXPECT_EQ(view.add_body("drawer", 10, vpRGBa(150, 100, 60, 255)), 12);  // the box, the handle
  // A tag on the face, 0.12 m to the side of the handle, printed face towards +x_d: the
  // document frame's x along +y_d, y along -z_d (down), z into the drawer.
  TagBinding tag{"drawer", {}};
  tag.tag.id = 7;
  tag.tag.size_m = 0.06;
  const vpHomogeneousMatrix dMt(vpTranslationVector(0.5 * p.size[0] + 1e-4, -0.12, 0.0),
                                columns(vpTranslationVector(0, 1, 0), vpTranslationVector(0, 0, -1),
                                        vpTranslationVector(-1, 0, 0)));
  tag.tag.pose = dMt;
  view.add(tag);

  const vpHomogeneousMatrix wMk =
      look_at(vpTranslationVector(1.2, 0.0, 0.85), vpTranslationVector(0.15, 0.0, 0.5));
  Camera camera;
  camera.pose = wMk;
  RgbdSensor sensor = exact_sensor();
  ImageRenderer renderer;
  perception::TagDetectorParams dp;
  dp.tag_size = tag.tag.size_m;
  perception::TagDetector detector(dp);

  // The face's pixel: the image of the face point 0.12 m on the other side of the handle.
  RgbdScene scene;
  CameraScene markers;
  view.update(scene, markers);
  ASSERT_EQ(scene.solids.size(), 2u);
  ASSERT_EQ(markers.tags.size(), 1u);
  const RgbdFrame closed = sensor.render(scene, wMk);
  const vpTranslationVector face_point_w = p.fMd * vpTranslationVector(0.15, 0.12, 0.0);
  const auto px = pixel_of(closed, wMk.inverse() * face_point_w);
  ASSERT_TRUE(px);
  const int u = static_cast<int>(std::lround((*px)[0])),
            v = static_cast<int>(std::lround((*px)[1]));
  ASSERT_EQ(closed.label[v][u], 10);
  // The handle's solid is there too, in front of the face's centre.
  const auto handle_px =
      pixel_of(closed, wMk.inverse() * (p.fMd * vpTranslationVector(0.2, 0.0, 0.0)));
  ASSERT_TRUE(handle_px);
  EXPECT_EQ(closed.label[static_cast<unsigned>(std::lround((*handle_px)[1]))]
                        [static_cast<unsigned>(std::lround((*handle_px)[0]))],
            11);
  vpImage<unsigned char> I;
  renderer.render(camera, vpHomogeneousMatrix(), markers.dots, markers.tags, std::nullopt, I);
  const perception::TagResult before = detector.detect(I, camera.intrinsics);
  ASSERT_EQ(before.tags.size(), 1u);
  EXPECT_EQ(before.tags[0].id, 7);

  // Pulled at 5 N for 0.6 s, then let go: friction stops it part-way.
  run(world, 0.6, [&] { world.apply_wrench("drawer", {5.0, 0, 0}, {0, 0, 0}); });
  run(world, 0.5, [] {});
  const double q = world.joint_position("drawer");
  std::printf("drawer opened by %.4f m\n", q);
  ASSERT_GT(q, 0.05);
  ASSERT_LT(q, p.travel - 0.01);
  EXPECT_LT(std::abs(world.joint_velocity("drawer")), 1e-6);
  view.update(scene, markers);
  ASSERT_EQ(scene.solids.size(), 2u);
  const RgbdFrame open = sensor.render(scene, wMk);

  // The depth at the pixel is the face plane x_f = 0.15 + q's along that pixel's ray, and
  // so changed by the opening divided by the cosine between the ray and the face normal.
  ASSERT_EQ(open.label[v][u], 10);
  const vpTranslationVector n(1, 0, 0);
  const double expected_closed = plane_depth(closed, u, v, n, 0.15);
  const double expected_open = plane_depth(open, u, v, n, 0.15 + q);
  std::printf("depth at (%d, %d): %.5f m closed, %.5f m open (expected %.5f, %.5f)\n", u, v,
              closed.depth[v][u], open.depth[v][u], expected_closed, expected_open);
  EXPECT_NEAR(closed.depth[v][u], expected_closed, 1e-5);
  EXPECT_NEAR(open.depth[v][u], expected_open, 1e-5);
  EXPECT_GT(closed.depth[v][u] - open.depth[v][u], 0.8 * q);

  // The tag: found by the detector where the drawer's geometry puts it, moved in the image
  // by the projection of its motion.
  renderer.render(camera, vpHomogeneousMatrix(), markers.dots, markers.tags, std::nullopt, I);
  const perception::TagResult after = detector.detect(I, camera.intrinsics);
  ASSERT_EQ(after.tags.size(), 1u);
  TagMarker expected = tag.tag;
  expected.pose = p.fMd * vpHomogeneousMatrix(q, 0, 0, 0, 0, 0) * dMt;
  const auto corners = project_tag_corners(camera, vpHomogeneousMatrix(), expected);
  expected.pose = p.fMd * dMt;
  const auto corners_closed = project_tag_corners(camera, vpHomogeneousMatrix(), expected);
  ASSERT_TRUE(corners && corners_closed);
  double worst = 0.0, moved = 0.0;
  for (int i = 0; i < 4; ++i) {
    const vpImagePoint d = after.tags[0].corners_px[i] - (*corners)[i];
    const vpImagePoint d0 = before.tags[0].corners_px[i] - (*corners_closed)[i];
    worst = std::max({worst, std::hypot(d.get_u(), d.get_v()), std::hypot(d0.get_u(), d0.get_v())});
    const vpImagePoint m = after.tags[0].corners_px[i] - before.tags[0].corners_px[i];
    moved = std::max(moved, std::hypot(m.get_u(), m.get_v()));
  }
  std::printf("tag corners moved by up to %.2f px; detected within %.3f px of the projection\n",
              moved, worst);
  EXPECT_GT(moved, 10.0);
  EXPECT_LT(worst, 0.5);
}

// The lid's frame l at (0, 0, 0.3), a dot of 6 mm radius on the rim of its top face; the
// camera looks straight down at it from 0.5 m.
TEST(SceneView, AJarLidTurnedPastItsBreakawayTurnsItsRenderedDot) {
  DynamicWorld world;
  JarLidParams p;  // 0.08 x 0.08 x 0.02 m, breakaway 1.2 N m
  p.fMl = vpHomogeneousMatrix(0, 0, 0.3, 0, 0, 0);
  world.add_jar_lid("lid", p);
  SceneView view(world);
  DotBinding dot{"lid", {}};
  dot.dot.name = "lid_rim";
  dot.dot.radius_m = 0.006;
  const vpTranslationVector rim_l(0.03, 0.0, 0.5 * p.size[2] + 1e-4);
  dot.dot.center = rim_l;
  view.add(dot);
  Camera camera;
  camera.pose = look_at(vpTranslationVector(0, 0, 0.8), vpTranslationVector(0, 0, 0.3),
                        vpTranslationVector(1, 0, 0));
  ImageRenderer renderer;
  CameraScene markers;
  vpImage<unsigned char> I;
  const auto seen = [&]() {
    view.update(markers);
    renderer.render(camera, vpHomogeneousMatrix(), markers.dots, markers.tags, std::nullopt, I);
    return dark_centroid(I, vpImagePoint(240, 320), 60);
  };
  const auto start = seen();
  ASSERT_TRUE(start);
  // A disc facing the camera images as a disc about its projected centre; 0.1 px: the
  // supersampled edge.
  EXPECT_LT(vpImagePoint::distance(*start, project(camera, p.fMl * rim_l)), 0.1);

  // Below the breakaway torque: the dot stays.
  run(world, 0.5, [&] { world.apply_wrench("lid", {0, 0, 0}, {0, 0, 0.8}); });
  const auto held = seen();
  ASSERT_TRUE(held);
  EXPECT_LT(vpImagePoint::distance(*held, *start), 1e-6);
  // Past it: the lid turns, and the dot turns with it about the axis's image.
  run(world, 0.15, [&] { world.apply_wrench("lid", {0, 0, 0}, {0, 0, 1.5}); });
  run(world, 0.5, [] {});
  const double angle = world.joint_position("lid");
  std::printf("lid turned by %.4f rad\n", angle);
  ASSERT_GT(angle, 0.3);
  ASSERT_FALSE(world.loose("lid"));
  const auto turned = seen();
  ASSERT_TRUE(turned);
  const vpImagePoint centre = project(camera, p.fMl.getTranslationVector());
  const vpImagePoint a = *start - centre, b = *turned - centre;
  // The camera's x is the lid's x, its y is -y: the image turns the other way round.
  const double image_angle = std::remainder(
      std::atan2(a.get_v(), a.get_u()) - std::atan2(b.get_v(), b.get_u()), 2.0 * M_PI);
  const vpImagePoint expected =
      project(camera, p.fMl * vpHomogeneousMatrix(0, 0, 0, 0, 0, angle) * rim_l);
  std::printf("dot turned by %.4f rad in the image, %.3f px from its projection\n", image_angle,
              vpImagePoint::distance(*turned, expected));
  EXPECT_NEAR(image_angle, angle, 2e-3);
  EXPECT_LT(vpImagePoint::distance(*turned, expected), 0.1);
}

namespace {

// The WAM and its gripper over a table, a 0.3 kg box of 5 x 5 x 6 cm between the open
// fingers (gripper_rig.hpp).
struct GraspRig : robots::test::GripperRig {
  GraspRig() { add_table_and_box(); }
};

// The points the sensor sees on the solid `id`, in f.
std::vector<vpTranslationVector> points_on(const RgbdFrame& f, std::uint16_t id) {
  std::vector<vpTranslationVector> out;
  for (unsigned v = 0; v < f.height(); ++v)
    for (unsigned u = 0; u < f.width(); ++u)
      if (f.label[v][u] == id)
        if (const auto p = point_at(f, static_cast<int>(u), static_cast<int>(v)))
          out.push_back(f.wMk * *p);
  return out;
}

// The largest distance of the points from the surface of a box of `size` at fMo.
double off_box(const std::vector<vpTranslationVector>& points, const vpHomogeneousMatrix& fMo,
               const vpTranslationVector& size) {
  double worst = 0.0;
  for (const vpTranslationVector& p : points) {
    const vpTranslationVector l = fMo.inverse() * p;
    double outside = 0.0, inside = 1e9;
    for (unsigned i = 0; i < 3; ++i) {
      outside = std::max(outside, std::abs(l[i]) - 0.5 * size[i]);
      inside = std::min(inside, 0.5 * size[i] - std::abs(l[i]));
    }
    worst = std::max(worst, outside > 0.0 ? outside : inside);
  }
  return worst;
}

}  // namespace

TEST(SceneView, ABoxGraspedByTheGripperAndLiftedIsSeenWhereTheWorldHoldsIt) {
  GraspRig rig;
  SceneView view(rig.world);
  view.add_body("table", 1);
  EXPECT_EQ(view.add_body("box", 2, vpRGBa(200, 60, 50, 255)), 3);
  rig.hold(0.3);  // the box settles on the table
  const vpHomogeneousMatrix fMo0 = rig.world.object_pose("box");
  const vpTranslationVector at = fMo0.getTranslationVector();
  // The sensor 1 m to the side of the box and 0.4 m above it.
  const vpHomogeneousMatrix wMk =
      look_at(at + vpTranslationVector(0.3, 0.95, 0.4), at + vpTranslationVector(0, 0, 0.05));
  RgbdSensor sensor = exact_sensor();
  RgbdScene scene;
  view.update(scene);
  const std::vector<vpTranslationVector> resting = points_on(sensor.render(scene, wMk), 2);
  ASSERT_GT(resting.size(), 300u);
  EXPECT_LT(off_box(resting, fMo0, {0.05, 0.05, 0.06}), 1e-4);

  rig.arm.set_gripper_opening(0.0);
  rig.hold(0.5);
  ASSERT_EQ(rig.arm.grasped(), "box");
  vpColVector qdot(7, 0.0);
  qdot[1] = -0.3;
  rig.hold(0.5, qdot);
  rig.hold(0.2);
  const vpHomogeneousMatrix fMo = rig.world.object_pose("box");
  const double lift = fMo[2][3] - fMo0[2][3];
  std::printf("box lifted by %.4f m in the hand\n", lift);
  ASSERT_EQ(rig.arm.grasped(), "box");
  ASSERT_GT(lift, 0.03);
  view.update(scene);
  ASSERT_EQ(scene.solids.size(), 2u);
  const std::vector<vpTranslationVector> held = points_on(sensor.render(scene, wMk), 2);
  ASSERT_GT(held.size(), 300u);
  const double on_new = off_box(held, fMo, {0.05, 0.05, 0.06});
  const double on_old = off_box(held, fMo0, {0.05, 0.05, 0.06});
  std::printf(
      "%zu points seen on the held box: within %.2e m of its surface (%.3f m from the "
      "resting box's)\n",
      held.size(), on_new, on_old);
  EXPECT_LT(on_new, 1e-4);
  EXPECT_GT(on_old, 0.02);
}

TEST(SceneView, BadBindingsAreNamed) {
  DynamicWorld world;
  world.add_plane("table", {}, 1.0, 1.0);
  world.add_box("box", 0.3, {0.05, 0.05, 0.06}, vpHomogeneousMatrix(0, 0, 0.03, 0, 0, 0));
  SceneView view(world);
  EXPECT_THAT(error_of([&] { collision_solids(world, "shelf", 1); }), HasSubstr("'shelf'"));
  EXPECT_THAT(error_of([&] { collision_solids(world, "box", 0); }), HasSubstr("first_id 0"));
  world.add_drawer("drawer", {});
  EXPECT_THAT(error_of([&] { collision_solids(world, "drawer", 65535); }),
              HasSubstr("pass id 65535"));
  EXPECT_THAT(error_of([&] { view.add_body("shelf", 1); }), HasSubstr("'shelf'"));
  SolidBinding s{"cupboard", {}};
  EXPECT_THAT(error_of([&] { view.add(s); }), HasSubstr("'cupboard'"));
  s.body = "box";
  s.solid.id = 0;
  EXPECT_THAT(error_of([&] { view.add(s); }), HasSubstr("id 0"));
  s.solid.id = 4;
  s.solid.wMo[0][0] = 2.0;  // not a rotation
  const std::string bad_pose = error_of([&] { view.add(s); });
  EXPECT_THAT(bad_pose, HasSubstr("solid 4 on 'box'"));
  EXPECT_THAT(bad_pose, HasSubstr("pose in the body's frame is not a rigid transform"));
  s.solid.wMo = vpHomogeneousMatrix();
  s.solid.size[1] = -0.1;
  EXPECT_THAT(error_of([&] { view.add(s); }), HasSubstr("size[1]"));
  s.solid.size[1] = 0.1;
  view.add(s);
  EXPECT_THAT(error_of([&] { view.add(s); }), HasSubstr("already bound (on 'box')"));
  EXPECT_THAT(error_of([&] { view.add_body("table", 4); }), HasSubstr("id 4 is already bound"));

  TagBinding t{"box", {}};
  t.tag.pose[1][1] = 3.0;
  EXPECT_THAT(error_of([&] { view.add(t); }), HasSubstr("pose is not a rigid transform"));
  t.tag.pose = vpHomogeneousMatrix();
  t.tag.id = 10000;
  EXPECT_THAT(error_of([&] { view.add(t); }), HasSubstr("outside"));
  t.tag.id = 3;
  t.tag.attachment = Attachment::EndEffector;
  EXPECT_THAT(error_of([&] { view.add(t); }), HasSubstr("attachment must be World"));
  t.tag.attachment = Attachment::World;
  t.body = "lid";
  EXPECT_THAT(error_of([&] { view.add(t); }), HasSubstr("tag tag36h11 id 3 on 'lid'"));
  t.body = "box";
  view.add(t);
  EXPECT_THAT(error_of([&] { view.add(t); }), HasSubstr("already bound"));

  DotBinding d{"box", {}};
  d.dot.name = "corner";
  d.dot.normal = vpTranslationVector(0, 0, 0);
  EXPECT_THAT(error_of([&] { view.add(d); }), HasSubstr("normal is zero"));
  d.dot.normal = vpTranslationVector(0, 0, 1);
  d.dot.center[0] = NAN;
  EXPECT_THAT(error_of([&] { view.add(d); }), HasSubstr("dot \"corner\" on 'box'"));
  d.dot.center[0] = 0.0;
  view.add(d);
  EXPECT_THAT(error_of([&] { view.add(d); }), HasSubstr("already bound"));
  EXPECT_EQ(view.solids().size(), 1u);
  EXPECT_EQ(view.tags().size(), 1u);
  EXPECT_EQ(view.dots().size(), 1u);
}
