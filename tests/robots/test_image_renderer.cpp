#include <vistask/robots/cameras/image_renderer.hpp>
#include <vistask/robots/cameras/render_scene.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <visp3/core/vpThetaUVector.h>
#include <visp3/detection/vpDetectorAprilTag.h>

#include <vistask/core/error.hpp>
#include <vistask/core/rotation.hpp>
#include <vistask/perception/quad_refinement.hpp>
#include <vistask/perception/tag_detector.hpp>

using namespace vistask::robots;
namespace perception = vistask::perception;
using ::testing::HasSubstr;
using vistask::TagFamily;

namespace {

//! A 640x480 camera at the world origin, looking along +z of the world.
Camera camera_at_origin() {
  Camera c;
  c.name = "cam";
  return c;
}

const vpHomogeneousMatrix kNoArm;  // wMe, unused by World attachments

//! Intensity-weighted centroid (u, v) of a dark dot of grey `dot` on a flat `bg`.
std::array<double, 2> weighted_centroid(const vpImage<unsigned char>& I, double bg, double dot) {
  double s = 0, su = 0, sv = 0;
  for (unsigned i = 0; i < I.getHeight(); ++i) {
    for (unsigned j = 0; j < I.getWidth(); ++j) {
      const double w = (bg - I[i][j]) / (bg - dot);
      s += w;
      su += w * j;
      sv += w * i;
    }
  }
  return {su / s, sv / s};
}

//! Area centroid (u, v) of the image of a disc in camera frame c, by `fine` x `fine`
//! samples per pixel: each sample's ray meets the disc plane, expressed in the disc frame d.
std::array<double, 2> true_centroid(const vpCameraParameters& cam, const vpHomogeneousMatrix& cMd,
                                    double radius, int fine = 24) {
  const vpHomogeneousMatrix dMc = cMd.inverse();
  const vpRotationMatrix R = dMc.getRotationMatrix();
  const vpTranslationVector o = dMc.getTranslationVector();  // camera centre in d
  // Bounding box from the rim.
  double umin = 1e9, umax = -1e9, vmin = 1e9, vmax = -1e9;
  for (int k = 0; k < 360; ++k) {
    const double th = 2 * M_PI * k / 360;
    const vpTranslationVector p =
        cMd.getRotationMatrix() * vpTranslationVector(radius * cos(th), radius * sin(th), 0) +
        cMd.getTranslationVector();
    const double u = cam.get_u0() + cam.get_px() * p[0] / p[2];
    const double v = cam.get_v0() + cam.get_py() * p[1] / p[2];
    umin = std::min(umin, u), umax = std::max(umax, u);
    vmin = std::min(vmin, v), vmax = std::max(vmax, v);
  }
  double n = 0, su = 0, sv = 0;
  const double step = 1.0 / fine;
  for (double v = std::floor(vmin) - 1 + 0.5 * step; v < vmax + 1; v += step) {
    for (double u = std::floor(umin) - 1 + 0.5 * step; u < umax + 1; u += step) {
      const vpTranslationVector ray = R * vpTranslationVector((u - cam.get_u0()) / cam.get_px(),
                                                              (v - cam.get_v0()) / cam.get_py(), 1);
      const double s = -o[2] / ray[2];
      const double x = o[0] + s * ray[0], y = o[1] + s * ray[1];
      if (s > 0 && x * x + y * y <= radius * radius) {
        n += 1;
        su += u;
        sv += v;
      }
    }
  }
  return {su / n, sv / n};
}

//! cMd of a disc with centre c and normal n (both in the camera frame).
vpHomogeneousMatrix disc_frame(const vpTranslationVector& c, vpTranslationVector n) {
  n = n / n.frobeniusNorm();
  vpTranslationVector a(1, 0, 0);
  if (std::abs(n[0]) > 0.9) a = vpTranslationVector(0, 1, 0);
  vpTranslationVector x = vpTranslationVector::cross(a, n);
  x = x / x.frobeniusNorm();
  const vpTranslationVector y = vpTranslationVector::cross(n, x);
  return vpHomogeneousMatrix(c, vistask::rotation_from_axes(x, y, n));
}

vpImage<unsigned char> render_grey(ImageRenderer& renderer, const std::vector<DotMarker>& dots,
                                   const std::vector<TagMarker>& tags = {},
                                   const std::optional<BackgroundPlane>& bg = std::nullopt,
                                   RenderResult* result = nullptr) {
  vpImage<unsigned char> I;
  const RenderResult r = renderer.render(camera_at_origin(), kNoArm, dots, tags, bg, I);
  if (result) *result = r;
  return I;
}

std::vector<DotMarker> some_dots() {
  return {{"a", Attachment::World, {0.05, 0.02, 0.5}, {0.2, 0, -1}, 0.01, 0},
          {"b", Attachment::World, {-0.08, -0.05, 0.7}, {0, 0.5, -1}, 0.015, 30}};
}

BackgroundPlane checker_plane() {
  BackgroundPlane p;
  p.wMp = vpHomogeneousMatrix(0, 0, 1.2, 0.1, -0.2, 0);
  p.width = 1.6;
  p.height = 1.2;
  return p;
}

bool same(const vpImage<unsigned char>& a, const vpImage<unsigned char>& b) {
  return a.getWidth() == b.getWidth() && a.getHeight() == b.getHeight() &&
         std::equal(a.bitmap, a.bitmap + a.getSize(), b.bitmap);
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const vistask::Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ImageRenderer, DotCentroidMatchesTheImagedDiscCentroid) {
  RenderParams params;
  params.background_grey = 255;
  ImageRenderer renderer(params);
  const vpCameraParameters cam = camera_at_origin().intrinsics;
  struct Case {
    vpTranslationVector c, n;
    double r;
  };
  const std::vector<Case> cases = {
      {{0.0, 0.0, 0.5}, {0, 0, -1}, 0.01},           // frontal, centred
      {{0.013, -0.007, 0.45}, {0, 0, 1}, 0.006},     // small, seen from the back
      {{0.12, 0.08, 0.4}, {0.8, 0.3, -1}, 0.02},     // off-axis, tilted ~42°
      {{-0.15, 0.1, 0.35}, {-1.5, 0.4, -1}, 0.02},   // off-axis, tilted ~58°
      {{0.05, -0.07, 0.3}, {0.2, -2.0, -1}, 0.015},  // near, tilted ~64°
      {{-0.3, -0.2, 1.0}, {0.5, 0.5, -1}, 0.03},     // far corner
  };
  double worst = 0, worst_centre_gap = 0;
  for (const Case& k : cases) {
    DotMarker dot{"dot", Attachment::World, k.c, k.n, k.r, 0};
    const vpImage<unsigned char> I = render_grey(renderer, {dot});
    const auto got = weighted_centroid(I, 255, 0);
    const auto truth = true_centroid(cam, disc_frame(k.c, k.n), k.r);
    const double err = std::hypot(got[0] - truth[0], got[1] - truth[1]);
    const double centre_gap = std::hypot(cam.get_u0() + cam.get_px() * k.c[0] / k.c[2] - truth[0],
                                         cam.get_v0() + cam.get_py() * k.c[1] / k.c[2] - truth[1]);
    worst = std::max(worst, err);
    worst_centre_gap = std::max(worst_centre_gap, centre_gap);
    EXPECT_LT(err, 0.05) << "dot at " << k.c.t();
  }
  std::printf("dot centroid: worst error %.4f px; projected centre vs centroid up to %.3f px\n",
              worst, worst_centre_gap);
  // The test tells the centroid from the projected centre.
  EXPECT_GT(worst_centre_gap, 0.1);
}

TEST(ImageRenderer, DotBehindOrOutOfViewLeavesTheImageUnchanged) {
  ImageRenderer renderer;
  const auto bg = std::optional<BackgroundPlane>(checker_plane());
  const vpImage<unsigned char> empty = render_grey(renderer, {}, {}, bg);
  RenderResult r;
  const std::vector<DotMarker> hidden = {
      {"behind", Attachment::World, {0, 0, -0.5}, {0, 0, 1}, 0.05, 0},
      {"straddling", Attachment::World, {0, 0, 0.005}, {1, 0, 0}, 0.05, 0},
      {"right", Attachment::World, {2.0, 0, 1.0}, {0, 0, -1}, 0.05, 0},
      {"above", Attachment::World, {0, -1.5, 1.0}, {0, 0, -1}, 0.05, 0},
  };
  for (const DotMarker& d : hidden) {
    EXPECT_TRUE(same(render_grey(renderer, {d}, {}, bg, &r), empty)) << d.name;
    EXPECT_EQ(r.dots_drawn, 0u) << d.name;
  }
  render_grey(renderer, some_dots(), {}, bg, &r);
  EXPECT_EQ(r.dots_drawn, 2u);
  EXPECT_TRUE(r.background_drawn);
}

TEST(ImageRenderer, InvalidSceneItemsAreSkippedWithoutThrowing) {
  ImageRenderer renderer;
  const vpImage<unsigned char> empty = render_grey(renderer, {});
  DotMarker bad_dot{"bad", Attachment::World, {0, 0, 0.5}, {0, 0, 0}, 0.01, 0};
  TagMarker bad_tag;
  bad_tag.id = 5000;
  bad_tag.pose = vpHomogeneousMatrix(0, 0, 0.5, 0, 0, 0);
  RenderResult r;
  EXPECT_NO_THROW(render_grey(renderer, {bad_dot}, {bad_tag}, std::nullopt, &r));
  EXPECT_TRUE(same(render_grey(renderer, {bad_dot}, {bad_tag}), empty));
  EXPECT_EQ(r.dots_drawn + r.tags_drawn, 0u);
}

TEST(ImageRenderer, PaintersOrderDrawsTheNearestLast) {
  ImageRenderer renderer;
  TagMarker tag;
  tag.size_m = 0.1;
  tag.pose = vpHomogeneousMatrix(0, 0, 0.8, 0, 0, 0);
  // A grey dot in front of the tag's centre, listed before it, and one behind, listed after.
  const std::vector<DotMarker> dots = {
      {"front", Attachment::World, {0, 0, 0.5}, {0, 0, -1}, 0.01, 100},
      {"back", Attachment::World, {0.0, 0.04, 1.0}, {0, 0, -1}, 0.01, 150}};
  const vpImage<unsigned char> I = render_grey(renderer, dots, {tag});
  EXPECT_EQ(I[240][320], 100);
  // The back dot's centre falls inside the tag's black border: hidden.
  const int v_back = static_cast<int>(std::lround(240 + 600 * 0.04 / 1.0));
  EXPECT_NE(I[v_back][320], 150);
}

TEST(ImageRenderer, SameSeedGivesIdenticalFramesAndAnotherSeedDoesNot) {
  RenderParams params;
  params.noise_sigma = 4.0;
  params.blur_sigma_px = 0.8;
  params.seed = 7;
  TagMarker tag;
  tag.id = 3;
  tag.pose = vpHomogeneousMatrix(0.03, 0.02, 0.6, 0.2, 0.1, 0.3);
  BackgroundPlane plane = checker_plane();
  plane.texture = BackgroundTexture::Noise;
  ImageRenderer a(params), b(params);
  params.seed = 8;
  ImageRenderer c(params);
  for (int frame = 0; frame < 3; ++frame) {
    const auto Ia = render_grey(a, some_dots(), {tag}, plane);
    const auto Ib = render_grey(b, some_dots(), {tag}, plane);
    const auto Ic = render_grey(c, some_dots(), {tag}, plane);
    EXPECT_TRUE(same(Ia, Ib)) << "frame " << frame;
    EXPECT_FALSE(same(Ia, Ic)) << "frame " << frame;
  }
}

TEST(ImageRenderer, NoiseHasTheRequestedStandardDeviation) {
  for (double sigma : {2.0, 8.0}) {
    RenderParams params;
    params.noise_sigma = sigma;
    params.background_grey = 128;
    ImageRenderer renderer(params);
    const vpImage<unsigned char> I = render_grey(renderer, {});
    double s = 0, s2 = 0;
    const double n = I.getSize();
    for (unsigned k = 0; k < I.getSize(); ++k) {
      s += I.bitmap[k];
      s2 += double(I.bitmap[k]) * I.bitmap[k];
    }
    const double mean = s / n, sd = std::sqrt(s2 / n - mean * mean);
    EXPECT_NEAR(mean, 128.0, 0.05);
    // Rounding to integers adds 1/12 to the variance.
    EXPECT_NEAR(sd, std::sqrt(sigma * sigma + 1.0 / 12.0), 0.02 * sigma) << "sigma " << sigma;
  }
}

TEST(ImageRenderer, BlurPreservesTheMeanIntensity) {
  TagMarker tag;
  tag.pose = vpHomogeneousMatrix(0, 0, 0.5, 0.1, 0.2, 0);
  ImageRenderer sharp;
  RenderParams params;
  params.blur_sigma_px = 1.5;
  ImageRenderer blurred(params);
  const auto Is = render_grey(sharp, some_dots(), {tag});
  const auto Ib = render_grey(blurred, some_dots(), {tag});
  double ss = 0, sb = 0;
  unsigned changed = 0;
  for (unsigned k = 0; k < Is.getSize(); ++k) {
    ss += Is.bitmap[k];
    sb += Ib.bitmap[k];
    changed += Is.bitmap[k] != Ib.bitmap[k];
  }
  EXPECT_NEAR(sb / Is.getSize(), ss / Is.getSize(), 0.02);
  EXPECT_GT(changed, 1000u);
}

TEST(ImageRenderer, ColourImageIsTheGreyImage) {
  ImageRenderer grey, colour;
  TagMarker tag;
  tag.pose = vpHomogeneousMatrix(0, 0, 0.5, 0, 0, 0);
  vpImage<unsigned char> Ig;
  vpImage<vpRGBa> Ic;
  grey.render(camera_at_origin(), kNoArm, some_dots(), {tag}, checker_plane(), Ig);
  colour.render(camera_at_origin(), kNoArm, some_dots(), {tag}, checker_plane(), Ic);
  ASSERT_EQ(Ic.getSize(), Ig.getSize());
  for (unsigned k = 0; k < Ig.getSize(); ++k) {
    ASSERT_EQ(Ic.bitmap[k].R, Ig.bitmap[k]);
    ASSERT_EQ(Ic.bitmap[k].G, Ig.bitmap[k]);
    ASSERT_EQ(Ic.bitmap[k].B, Ig.bitmap[k]);
  }
}

TEST(ImageRenderer, EndEffectorAttachmentsFollowTheArm) {
  ImageRenderer renderer;
  const vpHomogeneousMatrix wMe(0.05, -0.02, 0.4, 0.1, 0.2, -0.3);
  const vpTranslationVector c_e(0.01, 0.02, 0.1);
  DotMarker on_arm{"tip", Attachment::EndEffector, c_e, {0, 0, 1}, 0.01, 0};
  DotMarker in_world = on_arm;
  in_world.attachment = Attachment::World;
  in_world.center = wMe.getRotationMatrix() * c_e + wMe.getTranslationVector();
  in_world.normal = wMe.getRotationMatrix() * on_arm.normal;
  vpImage<unsigned char> Ia, Iw;
  renderer.render(camera_at_origin(), wMe, {on_arm}, {}, std::nullopt, Ia);
  renderer.render(camera_at_origin(), wMe, {in_world}, {}, std::nullopt, Iw);
  EXPECT_TRUE(same(Ia, Iw));
}

// The tag test: vpDetectorAprilTag on rendered images, without noise. This pins the
// renderer's texture-edge convention (see ImageRenderer::texture) and the corner order and
// tag frame of the detector.
TEST(ImageRenderer, AprilTagIsDetectedAtItsTrueCornersAndPose) {
  ImageRenderer renderer;
  const Camera camera = camera_at_origin();
  const std::vector<vpHomogeneousMatrix> poses = {
      vpHomogeneousMatrix(0.0, 0.0, 0.5, 0, 0, 0),
      vpHomogeneousMatrix(0.02, -0.01, 0.5, vpMath::rad(20), 0, 0),
      vpHomogeneousMatrix(-0.03, 0.02, 0.5, 0, vpMath::rad(-25), vpMath::rad(10)),
      vpHomogeneousMatrix(0.01, 0.03, 0.5, vpMath::rad(15), vpMath::rad(15), vpMath::rad(30)),
      vpHomogeneousMatrix(0.04, 0.0, 0.5, vpMath::rad(-30), vpMath::rad(10), vpMath::rad(-80)),
  };
  double worst_corner = 0, worst_t = 0, worst_r = 0, worst_r_oblique = 0, worst_r_fine = 0;
  for (const auto& family : {std::make_pair(TagFamily::Tag36h11, vpDetectorAprilTag::TAG_36h11),
                             std::make_pair(TagFamily::Tag25h9, vpDetectorAprilTag::TAG_25h9),
                             std::make_pair(TagFamily::Tag16h5, vpDetectorAprilTag::TAG_16h5)}) {
    vpDetectorAprilTag detector(family.second);
    detector.setAprilTagQuadDecimate(1);
    for (std::size_t k = 0; k < poses.size(); ++k) {
      TagMarker tag;
      tag.family = family.first;
      tag.id = static_cast<int>(3 + k);
      tag.size_m = 0.1;     // 120 px at 0.5 m
      tag.pose = poses[k];  // wMt = cMt: the camera sits at the world origin
      vpImage<unsigned char> I;
      renderer.render(camera, kNoArm, {}, {tag}, std::nullopt, I);
      // libapriltag puts pixel (0, 0) on [0, 1]^2 (centre at 0.5), ViSP's camera model on
      // [-0.5, 0.5]^2, and vpDetectorAprilTag 3.5 passes libapriltag's corners through: they
      // read 0.5 px too far right and down. Moving the principal point by the same half
      // pixel makes the detector's pose consistent with the camera model.
      const vpCameraParameters& K = camera.intrinsics;
      const vpCameraParameters K_apriltag(K.get_px(), K.get_py(), K.get_u0() + 0.5,
                                          K.get_v0() + 0.5);
      std::vector<vpHomogeneousMatrix> cMo;
      ASSERT_TRUE(detector.detect(I, tag.size_m, K_apriltag, cMo))
          << to_string(tag.family) << " pose " << k;
      ASSERT_EQ(detector.getNbObjects(), 1u);
      EXPECT_EQ(detector.getTagsId()[0], tag.id);
      const auto truth = project_tag_corners(camera, kNoArm, tag);
      ASSERT_TRUE(truth.has_value());
      const std::vector<vpImagePoint>& found = detector.getPolygon(0);
      ASSERT_EQ(found.size(), 4u);
      std::array<vpImagePoint, 4> refined;
      for (std::size_t c = 0; c < 4; ++c) {
        refined[c] = vpImagePoint(found[c].get_i() - 0.5, found[c].get_j() - 0.5);
        const double e = vpImagePoint::distance(refined[c], (*truth)[c]);
        EXPECT_LT(e, 0.5) << to_string(tag.family) << " pose " << k << " corner " << c;
      }
      // libapriltag's corners carry 0.1-0.25 px of error from its quad fit; the edges of the
      // rendered tag are where the camera model puts them, to the refinement's precision.
      ASSERT_EQ(perception::refine_quad_corners(I, refined), perception::QuadRefinement::Refined);
      for (std::size_t c = 0; c < 4; ++c) {
        const double e = vpImagePoint::distance(refined[c], (*truth)[c]);
        worst_corner = std::max(worst_corner, e);
        EXPECT_LT(e, 0.05) << to_string(tag.family) << " pose " << k << " corner " << c;
      }
      // The detector's default tag frame is visp_tag_frame() in ours.
      ASSERT_EQ(cMo.size(), 1u);
      const vpHomogeneousMatrix expected = tag.pose * visp_tag_frame();
      const vpHomogeneousMatrix delta = expected.inverse() * cMo[0];
      const double dt =
          (cMo[0].getTranslationVector() - expected.getTranslationVector()).frobeniusNorm();
      const double dr = vpThetaUVector(delta.getRotationMatrix()).getTheta();
      worst_t = std::max(worst_t, dt);
      worst_r = std::max(worst_r, dr);
      EXPECT_LT(dt, 1e-3) << to_string(tag.family) << " pose " << k;
      // Rotation is what four corners known to ~0.2 px constrain least: 0.1° of tilt moves
      // the corners of a 120 px tag at 0.5 m by ~0.04 px, and a frontal tag (pose 0) is the
      // ill-conditioned case of planar pose. The detector's own pose pins its frame...
      EXPECT_LT(vpMath::deg(dr), k == 0 ? 2.0 : 0.5) << to_string(tag.family) << " pose " << k;
      // ... and the pose of the refined corners, started from it, is the rendered one.
      const auto fine = perception::tag_pose_from_corners(refined, K, tag.size_m, cMo[0]);
      ASSERT_TRUE(fine.has_value());
      const vpHomogeneousMatrix fine_delta = expected.inverse() * fine->cMt;
      const double fine_dr = vpThetaUVector(fine_delta.getRotationMatrix()).getTheta();
      EXPECT_LT(fine_delta.getTranslationVector().frobeniusNorm(), 2e-4)
          << to_string(tag.family) << " pose " << k;
      EXPECT_LT(vpMath::deg(fine_dr), k == 0 ? 0.5 : 0.1) << to_string(tag.family) << " pose " << k;
      worst_r_fine = std::max(worst_r_fine, fine_dr);
      if (k > 0) worst_r_oblique = std::max(worst_r_oblique, dr);
    }
  }
  std::printf(
      "tags at 0.5 m: worst refined corner %.3f px; detector's pose: position %.3f mm, "
      "rotation %.3f deg (%.3f deg without the frontal pose); refined pose: rotation "
      "%.3f deg\n",
      worst_corner, 1e3 * worst_t, vpMath::deg(worst_r), vpMath::deg(worst_r_oblique),
      vpMath::deg(worst_r_fine));
}

// Independent of any detector: along a row through the top black band of a frontal tag,
// the darkness integrates to the band's projected length and is centred on the tag's
// projected centre (the texture-edge convention: a W-cell bitmap fills exactly W cells).
// Supersampling on an N x N grid places an edge parallel to the pixel grid to within
// 1/(2N) px; over sub-pixel offsets that error averages out, a convention error would not.
// (Tilted edges average it along their length, as dots do around their rim.)
TEST(ImageRenderer, TagEdgesLandWhereTheCameraModelPutsThem) {
  RenderParams params;
  params.background_grey = 255;
  ImageRenderer renderer(params);
  const double N = params.supersampling;
  const vpCameraParameters K = camera_at_origin().intrinsics;
  for (const auto& family : {TagFamily::Tag36h11, TagFamily::Tag16h5}) {
    double mean_centre = 0, mean_width = 0;
    const int steps = 16;
    for (int k = 0; k < steps; ++k) {
      TagMarker tag;
      tag.family = family;
      tag.size_m = 0.08;
      const double z = 0.5, x = (k / double(steps) - 7.3) * z / K.get_px();
      tag.pose = vpHomogeneousMatrix(x, 0.0, z, 0, 0, 0);
      const vpImage<unsigned char> I = render_grey(renderer, {}, {tag});
      const double cell = tag.size_m / tag_layout(family).black_cells;
      const int v = static_cast<int>(
          std::lround(K.get_v0() + K.get_py() * (-0.5 * tag.size_m + 0.5 * cell) / z));
      double dark = 0, moment = 0;
      for (unsigned j = 0; j < I.getWidth(); ++j) {
        const double w = (255.0 - I[v][j]) / 255.0;
        dark += w;
        moment += w * j;
      }
      const double width_err = dark - K.get_px() * tag.size_m / z;
      const double centre_err = moment / dark - (K.get_u0() + K.get_px() * x / z);
      EXPECT_LT(std::abs(width_err), 1 / N + 0.01) << to_string(family) << " step " << k;
      EXPECT_LT(std::abs(centre_err), 0.5 / N + 0.01) << to_string(family) << " step " << k;
      mean_centre += centre_err / steps;
      mean_width += width_err / steps;
    }
    // The per-step error is a sawtooth of period 1/N px; 16 phases leave at most half a step
    // (1/32 px) of it in the mean. A half-pixel or texel-count convention error is 0.5 px.
    EXPECT_LT(std::abs(mean_centre), 0.035) << to_string(family);
    EXPECT_LT(std::abs(mean_width), 0.01) << to_string(family);
  }
}

TEST(ImageRenderer, DetectorFrameAlignedWithTheCameraIsTheTagFrame) {
  ImageRenderer renderer;
  TagMarker tag;
  tag.pose = vpHomogeneousMatrix(0.01, 0.02, 0.5, vpMath::rad(10), vpMath::rad(-20), 0.5);
  vpImage<unsigned char> I;
  renderer.render(camera_at_origin(), kNoArm, {}, {tag}, std::nullopt, I);
  vpDetectorAprilTag detector;
  detector.setZAlignedWithCameraAxis(true);
  std::vector<vpHomogeneousMatrix> cMo;
  ASSERT_TRUE(detector.detect(I, tag.size_m, camera_at_origin().intrinsics, cMo));
  const vpHomogeneousMatrix delta = tag.pose.inverse() * cMo[0];
  EXPECT_LT(vpMath::deg(vpThetaUVector(delta.getRotationMatrix()).getTheta()), 0.2);
}

// The homography raster (default) against vpImageSimulator (the reference): the same
// frames to within a grey level on average (their supersampling patterns differ), and the
// same refined corners.
TEST(ImageRenderer, HomographyTagRasterMatchesTheImageSimulator) {
  RenderParams fast_params, ref_params;
  ref_params.tag_raster = TagRaster::ImageSimulator;
  ASSERT_EQ(fast_params.tag_raster, TagRaster::Homography);  // the default
  ImageRenderer fast(fast_params), ref(ref_params);
  const Camera camera = camera_at_origin();
  const vpCameraParameters& K = camera.intrinsics;
  const vpCameraParameters K_apriltag(K.get_px(), K.get_py(), K.get_u0() + 0.5, K.get_v0() + 0.5);
  struct Case {
    double z, rx, ry, rz;
  };
  const std::vector<Case> cases = {
      {0.35, 0, 0, 0},    {0.5, 0, 0, 0.4},  {0.8, 0, 0, 0},     {0.5, 30, 0, 0},
      {0.5, 0, -40, 0.2}, {0.4, 50, 0, 0.3}, {0.6, 35, 35, 1.0}, {0.8, -20, 50, -0.5},
  };
  vpDetectorAprilTag detector(vpDetectorAprilTag::TAG_36h11);
  detector.setAprilTagQuadDecimate(1);
  double worst_mad = 0, worst_corner = 0;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const Case& c = cases[k];
    TagMarker tag;
    tag.id = static_cast<int>(k);
    tag.size_m = 0.08;
    tag.pose = vpHomogeneousMatrix(0.01, -0.02, c.z, vpMath::rad(c.rx), vpMath::rad(c.ry), c.rz);
    RenderResult rf, rr;
    const vpImage<unsigned char> If = render_grey(fast, {}, {tag}, std::nullopt, &rf);
    const vpImage<unsigned char> Ir = render_grey(ref, {}, {tag}, std::nullopt, &rr);
    ASSERT_EQ(rf.tags_drawn, 1u);
    ASSERT_EQ(rr.tags_drawn, 1u);
    // Bounding box of the whole tag, white border included.
    const TagLayout layout = tag_layout(tag.family);
    const double half = 0.5 * tag.size_m * layout.total_cells / layout.black_cells;
    double umin = 1e9, umax = -1e9, vmin = 1e9, vmax = -1e9;
    for (const double a : {-half, half}) {
      for (const double b : {-half, half}) {
        vpColVector X(4);
        X[0] = a, X[1] = b, X[2] = 0, X[3] = 1;
        const vpColVector p = tag.pose * X;
        const double u = K.get_u0() + K.get_px() * p[0] / p[2];
        const double v = K.get_v0() + K.get_py() * p[1] / p[2];
        umin = std::min(umin, u), umax = std::max(umax, u);
        vmin = std::min(vmin, v), vmax = std::max(vmax, v);
      }
    }
    double sad = 0;
    int n = 0;
    for (int i = static_cast<int>(std::floor(vmin)); i <= static_cast<int>(std::ceil(vmax)); ++i) {
      for (int j = static_cast<int>(std::floor(umin)); j <= static_cast<int>(std::ceil(umax));
           ++j) {
        sad += std::abs(int(If[i][j]) - int(Ir[i][j]));
        ++n;
      }
    }
    const double mad = sad / n;
    worst_mad = std::max(worst_mad, mad);
    EXPECT_LT(mad, 2.0) << "case " << k;

    std::vector<vpHomogeneousMatrix> cMo;
    ASSERT_TRUE(detector.detect(If, tag.size_m, K_apriltag, cMo)) << "case " << k;
    ASSERT_EQ(detector.getNbObjects(), 1u);
    const std::vector<vpImagePoint> found_fast = detector.getPolygon(0);
    ASSERT_TRUE(detector.detect(Ir, tag.size_m, K_apriltag, cMo)) << "case " << k;
    ASSERT_EQ(detector.getNbObjects(), 1u);
    const std::vector<vpImagePoint> found_ref = detector.getPolygon(0);
    ASSERT_EQ(found_fast.size(), 4u);
    ASSERT_EQ(found_ref.size(), 4u);
    // libapriltag's quad fit moves by up to ~0.4 px between two rasters one grey level
    // apart; the refined corners measure the edges themselves. vpImageSimulator's path
    // samples a regular N x N grid per pixel, which draws an axis-aligned edge to 1/N px (up
    // to 1/(2N) px off), so a corner of the reference may be sqrt(2)/(2N) px off.
    std::array<vpImagePoint, 4> fast_c, ref_c;
    for (std::size_t q = 0; q < 4; ++q) {
      EXPECT_LT(vpImagePoint::distance(found_fast[q], found_ref[q]), 0.5) << "case " << k;
      fast_c[q] = found_fast[q];
      ref_c[q] = found_ref[q];
    }
    ASSERT_EQ(perception::refine_quad_corners(If, fast_c), perception::QuadRefinement::Refined);
    ASSERT_EQ(perception::refine_quad_corners(Ir, ref_c), perception::QuadRefinement::Refined);
    for (std::size_t q = 0; q < 4; ++q) {
      const double e = vpImagePoint::distance(fast_c[q], ref_c[q]);
      worst_corner = std::max(worst_corner, e);
      EXPECT_LT(e, std::sqrt(2.0) / (2 * ref_params.supersampling))
          << "case " << k << " corner " << q;
    }
  }
  std::printf(
      "homography vs vpImageSimulator tag raster: worst mean |diff| %.3f grey levels "
      "over the tag box, worst corner %.2e px\n",
      worst_mad, worst_corner);
}

TEST(ImageRenderer, AdaptiveSupersamplingGivesTheSameFrameAsSamplingEveryPixel) {
  // Seeded poses: near and far, fronto-parallel to grazing, partly out of the image and
  // partly behind the camera, several tags overlapping, on a textured wall, with noise;
  // each supersampling. The frames must be the same bytes.
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> lateral(-0.25, 0.25), depth(0.12, 2.5), tilt(-80.0, 80.0),
      spin(-M_PI, M_PI);
  const Camera camera = camera_at_origin();
  BackgroundPlane wall;
  wall.wMp = vpHomogeneousMatrix(0.0, 0.0, 2.6, 0.0, 0.0, 0.0);
  wall.width = 4.0;
  wall.height = 4.0;
  wall.texture = BackgroundTexture::Noise;
  wall.cell_m = 0.02;
  std::size_t differing = 0, frames = 0, drawn = 0;
  for (const int n : {1, 2, 3, 5, 8}) {
    RenderParams adaptive_params, full_params;
    adaptive_params.supersampling = full_params.supersampling = n;
    adaptive_params.noise_sigma = full_params.noise_sigma = 2.0;
    full_params.adaptive_supersampling = false;
    ASSERT_TRUE(adaptive_params.adaptive_supersampling);  // the default
    ImageRenderer adaptive(adaptive_params), full(full_params);
    for (int trial = 0; trial < 12; ++trial) {
      std::vector<TagMarker> tags;
      for (int t = 0; t < 3; ++t) {
        TagMarker tag;
        tag.id = trial * 3 + t;
        tag.size_m = 0.04 + 0.04 * t;
        const double z = trial == 0 && t == 0 ? 0.05 : depth(rng);  // one partly behind
        // The renderer's tag frame: z into the tag, so the identity faces the camera.
        tag.pose = vpHomogeneousMatrix(lateral(rng) * z, lateral(rng) * z, z,
                                       vpMath::rad(tilt(rng)), vpMath::rad(tilt(rng)), spin(rng));
        tags.push_back(tag);
      }
      vpImage<unsigned char> Ia, If;
      const RenderResult ra = adaptive.render(camera, kNoArm, {}, tags, wall, Ia);
      const RenderResult rf = full.render(camera, kNoArm, {}, tags, wall, If);
      EXPECT_EQ(ra.tags_drawn, rf.tags_drawn);
      drawn += ra.tags_drawn;
      ++frames;
      for (unsigned k = 0; k < Ia.getSize(); ++k) differing += Ia.bitmap[k] != If.bitmap[k];
    }
  }
  EXPECT_EQ(frames, 60u);
  EXPECT_GT(drawn, 120u);  // most of the 180 tags are in view
  EXPECT_EQ(differing, 0u);
}

TEST(ImageRenderer, TagBackFaceIsNotDrawnByEitherRaster) {
  for (const TagRaster raster : {TagRaster::Homography, TagRaster::ImageSimulator}) {
    RenderParams p;
    p.tag_raster = raster;
    ImageRenderer renderer(p);
    TagMarker back;
    back.pose = vpHomogeneousMatrix(0, 0, 0.5, vpMath::rad(100), 0, 0);
    RenderResult r;
    render_grey(renderer, {}, {back}, std::nullopt, &r);
    EXPECT_EQ(r.tags_drawn, 0u) << static_cast<int>(raster);
  }
}

TEST(ImageRenderer, TagBehindTheCameraOrSeenFromTheBackIsNotDrawn) {
  ImageRenderer renderer;
  const vpImage<unsigned char> empty = render_grey(renderer, {});
  TagMarker behind;
  behind.pose = vpHomogeneousMatrix(0, 0, -0.5, 0, 0, 0);
  TagMarker back;
  back.pose = vpHomogeneousMatrix(0, 0, 0.5, M_PI, 0, 0);
  RenderResult r;
  EXPECT_TRUE(same(render_grey(renderer, {}, {behind}, std::nullopt, &r), empty));
  EXPECT_EQ(r.tags_drawn, 0u);
  EXPECT_FALSE(project_tag_corners(camera_at_origin(), kNoArm, behind).has_value());
  EXPECT_TRUE(same(render_grey(renderer, {}, {back}, std::nullopt, &r), empty));
  EXPECT_EQ(r.tags_drawn, 0u);
}

TEST(TagBitmap, HasTheFamilyLayout) {
  const vpImage<unsigned char> I = tag_bitmap(TagFamily::Tag36h11, 0);
  ASSERT_EQ(I.getWidth(), 10u);
  ASSERT_EQ(I.getHeight(), 10u);
  for (unsigned k = 0; k < 10; ++k) {
    EXPECT_EQ(I[0][k], 255);  // white border
    EXPECT_EQ(I[k][9], 255);
    if (k >= 1 && k <= 8) {
      EXPECT_EQ(I[1][k], 0);  // black square edge
      EXPECT_EQ(I[k][8], 0);
    }
  }
  EXPECT_EQ(tag_bitmap(TagFamily::Tag16h5, 29).getWidth(), 8u);
  EXPECT_THAT(message_of([] { tag_bitmap(TagFamily::Tag25h9, 35); }), HasSubstr("id = 35"));
  // A family the detector knows but the renderer does not draw.
  EXPECT_EQ(tag_layout(TagFamily::TagCircle21h7).ids, 0);
  EXPECT_THAT(message_of([] { tag_bitmap(TagFamily::TagCircle21h7, 0); }),
              HasSubstr("family tagCircle21h7 is not drawn"));
}

TEST(ImageRenderer, BadParametersThrowNamingTheValue) {
  auto params_message = [](auto edit) {
    RenderParams p;
    edit(p);
    return message_of([&] { ImageRenderer r(p); });
  };
  EXPECT_EQ(params_message([](RenderParams&) {}), "");
  EXPECT_THAT(params_message([](RenderParams& p) { p.noise_sigma = -1; }),
              HasSubstr("noise_sigma = -1"));
  EXPECT_THAT(params_message([](RenderParams& p) { p.blur_sigma_px = NAN; }),
              HasSubstr("blur_sigma_px"));
  EXPECT_THAT(params_message([](RenderParams& p) { p.supersampling = 0; }),
              HasSubstr("supersampling = 0"));
  EXPECT_THAT(params_message([](RenderParams& p) { p.z_min = 0; }), HasSubstr("z_min"));

  DotMarker dot{"tip", Attachment::World, {0, 0, 1}, {0, 0, 1}, -0.01, 0};
  EXPECT_THAT(message_of([&] { dot.validate(); }), HasSubstr("radius_m = -0.01"));
  EXPECT_THAT(message_of([&] { dot.validate(); }), HasSubstr("tip"));
  dot.radius_m = 0.01;
  dot.normal = vpTranslationVector(0, 0, 0);
  EXPECT_THAT(message_of([&] { dot.validate(); }), HasSubstr("normal"));

  TagMarker tag;
  tag.family = TagFamily::Tag16h5;
  tag.id = 30;
  EXPECT_THAT(message_of([&] { tag.validate(); }), HasSubstr("id = 30 is outside [0, 29]"));
  tag.id = 0;
  tag.size_m = 0;
  EXPECT_THAT(message_of([&] { tag.validate(); }), HasSubstr("size_m"));
  tag.size_m = 0.05;
  tag.family = TagFamily::TagStandard41h12;
  EXPECT_THAT(message_of([&] { tag.validate(); }),
              HasSubstr("family tagStandard41h12 is not drawn"));

  BackgroundPlane plane;
  plane.width = 0;
  EXPECT_THAT(message_of([&] { plane.validate(); }), HasSubstr("width = 0"));
  plane.width = 1;
  plane.dark_grey = 200;
  plane.light_grey = 100;
  EXPECT_THAT(message_of([&] { plane.validate(); }), HasSubstr("dark_grey = 200"));
}
