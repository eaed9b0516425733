#include <vistask/perception/tag_detector.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <visp3/core/vpMath.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpPoseVector.h>
#include <visp3/io/vpImageIo.h>

#include <vistask/core/error.hpp>

#include "tag_render.hpp"

using namespace vistask::perception;
using ::testing::HasSubstr;
using vistask::TagFamily;
using vistask::perception::testing::render_tag36h11;

namespace {

const std::string kAprilTagDir = std::string(VISTASK_VISP_IMAGES_DIR) + "/AprilTag";

// Intrinsics and tag size of ViSP's AprilTag.pgm (ViSP 3.5 testAprilTag.cpp; the dataset's
// ground_truth_pose.txt was computed with them).
const vpCameraParameters kSampleCam(615.1674805, 615.1675415, 312.1889954, 243.4373779);
constexpr double kSampleTagSize = 0.053;

const vpCameraParameters kCam(600.0, 600.0, 320.0, 240.0);

bool exists(const std::string& path) {
  return std::ifstream(path).good();
}

// ground_truth_detection.txt: per tag a line "36h11_id:_<id>" then 4 lines "v u" (row,
// column) of the corners in the detector's order.
std::map<int, std::array<vpImagePoint, 4>> read_ground_truth_corners(const std::string& path) {
  std::map<int, std::array<vpImagePoint, 4>> out;
  std::ifstream file(path);
  std::string label;
  while (file >> label) {
    const int id = std::stoi(label.substr(label.rfind('_') + 1));
    std::array<vpImagePoint, 4> corners;
    for (vpImagePoint& p : corners) {
      double v = 0, u = 0;
      file >> v >> u;
      p.set_ij(v, u);
    }
    out[id] = corners;
  }
  return out;
}

// ground_truth_pose.txt: per tag a line "36h11_id:_<id>" then "tx ty tz tux tuy tuz" of cMt.
std::map<int, vpHomogeneousMatrix> read_ground_truth_poses(const std::string& path) {
  std::map<int, vpHomogeneousMatrix> out;
  std::ifstream file(path);
  std::string label;
  while (file >> label) {
    const int id = std::stoi(label.substr(label.rfind('_') + 1));
    double p[6];
    for (double& x : p) file >> x;
    out[id] = vpHomogeneousMatrix(vpPoseVector(p[0], p[1], p[2], p[3], p[4], p[5]));
  }
  return out;
}

double distance_px(const vpImagePoint& a, const vpImagePoint& b) {
  return std::hypot(a.get_u() - b.get_u(), a.get_v() - b.get_v());
}

double translation_error(const vpHomogeneousMatrix& a, const vpHomogeneousMatrix& b) {
  return (a.getTranslationVector() - b.getTranslationVector()).frobeniusNorm();
}

vpImagePoint project(const vpCameraParameters& cam, const vpHomogeneousMatrix& cMt, double x,
                     double y) {
  const vpColVector p_c = cMt * vpColVector({x, y, 0.0, 1.0});
  vpImagePoint ip;
  vpMeterPixelConversion::convertPoint(cam, p_c[0] / p_c[2], p_c[1] / p_c[2], ip);
  return ip;
}

std::string message_of(const TagDetectorParams& p) {
  try {
    p.validate();
  } catch (const vistask::Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// ---- the real photo ---------------------------------------------------------------------

TEST(TagDetector, RealImageMatchesTheGroundTruth) {
  const std::string image = kAprilTagDir + "/AprilTag.pgm";
  const std::string truth = kAprilTagDir + "/ground_truth_detection.txt";
  if (!exists(image) || !exists(truth)) GTEST_SKIP() << "no ViSP dataset at " << kAprilTagDir;
  vpImage<unsigned char> I;
  vpImageIo::read(I, image);
  const auto corners_gt = read_ground_truth_corners(truth);
  ASSERT_GE(corners_gt.size(), 1u);

  TagDetectorParams params;
  params.tag_size = kSampleTagSize;
  TagDetector detector(params);
  const TagResult result = detector.detect(I, kSampleCam);
  ASSERT_EQ(result.status, DetectStatus::Ok);

  std::set<int> found, expected;
  for (const auto& kv : corners_gt) expected.insert(kv.first);
  double worst_px = 0.0;
  for (const TagDetection& tag : result.tags) {
    EXPECT_TRUE(found.insert(tag.id).second) << "tag " << tag.id << " found twice";
    const auto it = corners_gt.find(tag.id);
    if (it == corners_gt.end()) continue;
    for (size_t k = 0; k < 4; ++k) {
      const double d = distance_px(tag.corners_px[k], it->second[k]);
      worst_px = std::max(worst_px, d);
      EXPECT_LT(d, 1.0) << "tag " << tag.id << " corner " << k;
    }
  }
  EXPECT_EQ(found, expected);
  std::printf("AprilTag.pgm: %zu tags, largest corner error %.3g px\n", result.tags.size(),
              worst_px);

  const std::string poses = kAprilTagDir + "/ground_truth_pose.txt";
  if (!exists(poses)) return;
  const auto poses_gt = read_ground_truth_poses(poses);
  double worst_m = 0.0, worst_rad = 0.0;
  for (const TagDetection& tag : result.tags) {
    const auto it = poses_gt.find(tag.id);
    ASSERT_NE(it, poses_gt.end()) << "tag " << tag.id;
    const double dt = translation_error(tag.cMt, it->second);
    const double dr = rotation_angle(tag.cMt, it->second);
    worst_m = std::max(worst_m, dt);
    worst_rad = std::max(worst_rad, dr);
    EXPECT_LT(dt, 0.005) << "tag " << tag.id;
    EXPECT_LT(dr, vpMath::rad(1.0)) << "tag " << tag.id;
  }
  std::printf("AprilTag.pgm: largest pose error %.3g mm, %.3g deg\n", 1e3 * worst_m,
              vpMath::deg(worst_rad));
}

// ViSP's rendered benchmark (AprilTag/benchmark/640x480): five 36h11 tags, ids 0-2 of 25 cm
// and 3-4 of 12.5 cm with their white border (black squares of 20 and 10 cm), 1.6 to 3 m
// from a 700 px camera, their true poses in cMo_<id>.txt. The library's default detector
// (decimation 2, its planar pose, refined corners) against the configuration it replaced
// (decimation 1, ViSP's HOMOGRAPHY_VIRTUAL_VS on the refined corners) and against
// vpDetectorAprilTag's defaults (no refinement), on the same image.
TEST(TagDetector, ViSPsBenchmarkRenderIsNoWorseThanBeforeTheFasterDefaults) {
  const std::string dir = kAprilTagDir + "/benchmark/640x480";
  const std::string image = dir + "/tag36_11_640x480.png";
  if (!exists(image)) GTEST_SKIP() << "no ViSP dataset at " << dir;
  vpImage<unsigned char> I;
  vpImageIo::read(I, image);
  const vpCameraParameters cam(700.0, 700.0, 320.0, 240.0);
  const double size = 0.2;
  std::map<int, vpHomogeneousMatrix> truth;
  for (int id = 0; id < 5; ++id) {
    std::ifstream f(dir + "/cMo_" + std::to_string(id) + ".txt");
    ASSERT_TRUE(f.good()) << "cMo_" << id;
    truth[id].load(f);
  }
  // Every detector is given 20 cm: the poses of the small tags come out at twice their
  // distance, with their rotation unchanged.
  const auto scaled = [](int id, const vpHomogeneousMatrix& cMo) {
    vpHomogeneousMatrix M = cMo;
    if (id >= 3)
      for (unsigned i = 0; i < 3; ++i) M[i][3] *= 0.5;
    return M;
  };
  struct Errors {
    std::map<int, std::pair<double, double>> by_id;  // [m], [rad]
    double mean_m{0.0}, mean_rad{0.0};
    void add(int id, const vpHomogeneousMatrix& cMt, const vpHomogeneousMatrix& truth) {
      by_id[id] = {translation_error(cMt, truth), rotation_angle(cMt, truth)};
      mean_m = mean_rad = 0.0;
      for (const auto& kv : by_id) {
        mean_m += kv.second.first / double(by_id.size());
        mean_rad += kv.second.second / double(by_id.size());
      }
    }
  };
  const auto run = [&](const TagDetectorParams& params) {
    TagDetector detector(params);
    const TagResult r = detector.detect(I, cam);
    Errors e;
    for (const TagDetection& tag : r.tags)
      if (truth.count(tag.id)) e.add(tag.id, scaled(tag.id, tag.cMt), truth[tag.id]);
    return e;
  };
  TagDetectorParams defaults;
  defaults.tag_size = size;
  TagDetectorParams before = defaults;
  before.decimation = 1.0;
  before.pose_method = TagPoseMethod::HomographyVirtualVs;
  before.roi_tracking = false;
  const Errors ours = run(defaults), replaced = run(before);

  vpDetectorAprilTag visp(vpDetectorAprilTag::TAG_36h11);
  std::vector<vpHomogeneousMatrix> visp_poses;
  ASSERT_TRUE(visp.detect(I, size, cam, visp_poses));
  Errors raw;
  for (std::size_t i = 0; i < visp_poses.size(); ++i) {
    const std::string msg = visp.getMessage(i);  // "36h11 id: N"
    const int id = std::stoi(msg.substr(msg.rfind(' ') + 1));
    if (truth.count(id)) raw.add(id, scaled(id, visp_poses[i]), truth[id]);
  }

  ASSERT_EQ(ours.by_id.size(), 5u);
  ASSERT_EQ(replaced.by_id.size(), 5u);
  ASSERT_EQ(raw.by_id.size(), 5u);
  // ViSP's own bounds for this image (its testAprilTag), per tag.
  const double bound_m[5] = {0.025, 0.09, 0.05, 0.13, 0.09};
  const double bound_rad[5] = {0.04, 0.075, 0.07, 0.18, 0.13};
  for (const auto& [id, e] : ours.by_id) {
    const auto& b = replaced.by_id.at(id);
    const auto& v = raw.by_id.at(id);
    std::printf(
        "benchmark tag %d: %.2f mm %.3f deg (before: %.2f mm %.3f deg; "
        "vpDetectorAprilTag: %.2f mm %.3f deg)\n",
        id, 1e3 * e.first, vpMath::deg(e.second), 1e3 * b.first, vpMath::deg(b.second),
        1e3 * v.first, vpMath::deg(v.second));
    EXPECT_LT(e.first, bound_m[id]) << "tag " << id;
    EXPECT_LT(e.second, bound_rad[id]) << "tag " << id;
  }
  std::printf(
      "benchmark means: %.2f mm %.3f deg (before %.2f mm %.3f deg; "
      "vpDetectorAprilTag %.2f mm %.3f deg)\n",
      1e3 * ours.mean_m, vpMath::deg(ours.mean_rad), 1e3 * replaced.mean_m,
      vpMath::deg(replaced.mean_rad), 1e3 * raw.mean_m, vpMath::deg(raw.mean_rad));
  // No worse than before, over the five tags, within 5 %.
  EXPECT_LE(ours.mean_m, 1.05 * replaced.mean_m);
  EXPECT_LE(ours.mean_rad, 1.05 * replaced.mean_rad);
}

// ---- no tag, empty image, bad camera ----------------------------------------------------

TEST(TagDetector, NoTagInUniformOrNoiseImages) {
  TagDetector detector(TagDetectorParams{});
  const vpImage<unsigned char> grey(480, 640, 128);
  TagResult r = detector.detect(grey, kCam);
  EXPECT_EQ(r.status, DetectStatus::NoTag);
  EXPECT_TRUE(r.tags.empty());

  vpImage<unsigned char> noise(480, 640);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> level(0, 255);
  for (unsigned k = 0; k < noise.getSize(); ++k)
    noise.bitmap[k] = static_cast<unsigned char>(level(rng));
  r = detector.detect(noise, kCam);
  EXPECT_EQ(r.status, DetectStatus::NoTag);
  EXPECT_TRUE(r.tags.empty());
}

TEST(TagDetector, EmptyImageAndInvalidCameraAreStatuses) {
  TagDetector detector(TagDetectorParams{});
  const TagResult r = detector.detect(vpImage<unsigned char>(), kCam);
  EXPECT_EQ(r.status, DetectStatus::EmptyImage);
  EXPECT_TRUE(r.tags.empty());
  const vpImage<unsigned char> I =
      render_tag36h11(3, 0.1, vpHomogeneousMatrix(0, 0, 0.6, M_PI, 0, 0), kCam);
  EXPECT_EQ(detector.detect(I, vpCameraParameters(std::nan(""), 600.0, 320.0, 240.0)).status,
            DetectStatus::InvalidCamera);
  EXPECT_EQ(detector.detect(I, kCam).status, DetectStatus::Ok);
}

// ---- images libapriltag cannot survive: statuses, never a crash ------------------------

TEST(TagDetector, ImagesTooSmallOrTooLargeForLibapriltagAreStatuses) {
  // Each of these crashed or aborted inside libapriltag before it was checked (at
  // decimation 1, where the bound is the image's own size).
  TagDetectorParams params;
  params.decimation = 1.0;
  TagDetector detector(params);
  const std::vector<std::tuple<unsigned, unsigned, DetectStatus>> cases{
      {1, 1, DetectStatus::ImageTooSmall},
      {640, 2, DetectStatus::ImageTooSmall},
      {2, 480, DetectStatus::ImageTooSmall},
      {7, 480, DetectStatus::ImageTooSmall},
      {640, 7, DetectStatus::ImageTooSmall},
      {40000, 3, DetectStatus::ImageTooLarge},
      {3, 40000, DetectStatus::ImageTooLarge},
      {32768, 8, DetectStatus::ImageTooLarge},
      {8, 8, DetectStatus::NoTag},
      {32767, 8, DetectStatus::NoTag},
  };
  for (const auto& [w, h, status] : cases) {
    const vpImage<unsigned char> I(h, w, 0);
    const TagResult r = detector.detect(I, kCam);
    EXPECT_EQ(r.status, status) << w << "x" << h << ": " << to_string(r.status);
    EXPECT_TRUE(r.tags.empty());
  }
}

TEST(TagDetector, DecimationIsCheckedAgainstTheImageSize) {
  // The rule: floor(width / decimation) and floor(height / decimation) at least
  // kMinTagImageSidePx. Decimation 1000 on 640 x 480 crashed libapriltag.
  const vpImage<unsigned char> I =
      render_tag36h11(3, 0.1, vpHomogeneousMatrix(0, 0, 0.6, M_PI, 0, 0), kCam);
  for (const double decimation : {1000.0, 60.5, 4096.0}) {
    TagDetectorParams p;
    p.decimation = decimation;
    TagDetector detector(p);
    EXPECT_EQ(detector.detect(I, kCam).status, DetectStatus::ImageTooSmall) << decimation;
  }
  TagDetectorParams p;
  p.decimation = 60.0;  // 480 / 60 = 8 rows: run, and (too coarse for the tag) no tag
  p.full_resolution_retry = false;
  TagDetector coarse(p);
  EXPECT_EQ(coarse.detect(I, kCam).status, DetectStatus::NoTag);
  p.decimation = 2.0;
  TagDetector fine(p);
  EXPECT_EQ(fine.detect(I, kCam).status, DetectStatus::Ok);
}

TEST(TagDetector, SmallImagesOfAnyContentAndDecimationNeverCrash) {
  // Seeded sizes at and just above the bound, noise, stripes and sparse dots, one or two
  // threads: the detector runs on each and returns a status (a crash fails the test).
  // Detectors are built once per setting: building one takes about 0.2 s.
  std::mt19937 rng(11);
  std::map<std::pair<double, int>, TagDetector> detectors;
  const double decimations[] = {1.0, 1.5, 2.0, 3.0, 7.9};
  for (int trial = 0; trial < 150; ++trial) {
    TagDetectorParams p;
    p.decimation = decimations[rng() % 5];
    p.threads = 1 + static_cast<int>(rng() % 2);
    TagDetector& detector = detectors.try_emplace({p.decimation, p.threads}, p).first->second;
    const unsigned side = static_cast<unsigned>(std::ceil(kMinTagImageSidePx * p.decimation));
    const unsigned w = side + rng() % 24, h = side + rng() % 24;
    vpImage<unsigned char> I(h, w);
    const unsigned mode = rng() % 3;
    for (unsigned k = 0; k < I.getSize(); ++k)
      I.bitmap[k] = mode == 0   ? static_cast<unsigned char>(rng())
                    : mode == 1 ? static_cast<unsigned char>(((k / 3) % 2) * 255)
                                : static_cast<unsigned char>(rng() % 5 ? 255 : 0);
    const TagResult r = detector.detect(I, kCam);
    EXPECT_TRUE(r.status == DetectStatus::NoTag || r.status == DetectStatus::Ok)
        << w << "x" << h << " decimation " << p.decimation << ": " << to_string(r.status);
  }
}

TEST(TagDetector, StatusesHaveNames) {
  EXPECT_STREQ(to_string(DetectStatus::Ok), "Ok");
  EXPECT_STREQ(to_string(DetectStatus::ImageTooSmall), "ImageTooSmall");
  EXPECT_STREQ(to_string(DetectStatus::ImageTooLarge), "ImageTooLarge");
  EXPECT_STREQ(to_string(DetectStatus::InvalidCamera), "InvalidCamera");
}

// ---- parameters -------------------------------------------------------------------------

TEST(TagDetectorParams, ValidateNamesTheBadValue) {
  TagDetectorParams p;
  EXPECT_EQ(message_of(p), "");
  TagDetectorParams q = p;
  q.tag_size = -0.05;
  EXPECT_THAT(message_of(q), HasSubstr("tag_size = -0.05"));
  q = p;
  q.tag_size = std::nan("");
  EXPECT_THAT(message_of(q), HasSubstr("tag_size"));
  q = p;
  q.tag_size = 0.0;
  EXPECT_THAT(message_of(q), HasSubstr("tag_size = 0 m"));
  q = p;
  q.decimation = 0.5;
  EXPECT_THAT(message_of(q), HasSubstr("decimation = 0.5"));
  q = p;
  q.decimation = 0.0;
  EXPECT_THAT(message_of(q), HasSubstr("decimation = 0 is not a number in 1..4096"));
  q = p;
  q.decimation = 1e39;  // beyond float, which libapriltag takes
  EXPECT_THAT(message_of(q), HasSubstr("decimation = 1e+39"));
  q = p;
  q.threads = 0;
  EXPECT_THAT(message_of(q), HasSubstr("threads = 0"));
  q = p;
  q.threads = 100000;
  EXPECT_THAT(message_of(q), HasSubstr("threads = 100000 is not in 1..256"));
  q = p;
  q.flip_ratio = 0.9;
  EXPECT_THAT(message_of(q), HasSubstr("flip_ratio = 0.9"));
  q = p;
  q.family = static_cast<TagFamily>(42);
  EXPECT_THAT(message_of(q), HasSubstr("family = 42"));
  q = p;
  q.pose_method = static_cast<TagPoseMethod>(-1);
  EXPECT_THAT(message_of(q), HasSubstr("pose_method = -1"));
  if (!is_available(TagFamily::TagStandard41h12)) {
    q = p;
    q.family = TagFamily::TagStandard41h12;
    EXPECT_THAT(message_of(q), HasSubstr("tagStandard41h12"));
  }
  EXPECT_THROW(TagDetector{q}, vistask::Error);
  // At construction, the error names the value.
  q = p;
  q.decimation = 0.0;
  try {
    TagDetector detector(q);
    ADD_FAILURE() << "decimation 0 accepted";
  } catch (const vistask::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("decimation = 0"));
  }
  q = p;
  q.tag_size = 0.0;
  EXPECT_THROW(TagDetector{q}, vistask::Error);
}

TEST(TagDetectorParams, MapsToViSP) {
  EXPECT_EQ(to_visp(TagFamily::Tag36h11), vpDetectorAprilTag::TAG_36h11);
  EXPECT_EQ(to_visp(TagFamily::Tag25h9), vpDetectorAprilTag::TAG_25h9);
  EXPECT_EQ(to_visp(TagFamily::Tag16h5), vpDetectorAprilTag::TAG_16h5);
  EXPECT_EQ(to_visp(TagFamily::TagCircle21h7), vpDetectorAprilTag::TAG_CIRCLE21h7);
  EXPECT_EQ(to_visp(TagPoseMethod::Homography), vpDetectorAprilTag::HOMOGRAPHY);
  EXPECT_EQ(to_visp(TagPoseMethod::BestResidualVirtualVs),
            vpDetectorAprilTag::BEST_RESIDUAL_VIRTUAL_VS);
  EXPECT_EQ(to_visp(TagPoseMethod::HomographyOrthogonalIteration),
            vpDetectorAprilTag::HOMOGRAPHY_ORTHOGONAL_ITERATION);
}

// ---- rendered tags of known pose: the frame convention ----------------------------------

TEST(TagDetector, FrontoParallelUprightTagHasRotationPiAboutX) {
  // Rendered with the texture upright in the image (row 0 of the bitmap at the top).
  const vpHomogeneousMatrix cMt(0.0, 0.0, 0.5, M_PI, 0.0, 0.0);
  const vpImage<unsigned char> I = render_tag36h11(0, 0.1, cMt, kCam);
  TagDetectorParams params;
  params.tag_size = 0.1;
  TagDetector detector(params);
  const TagResult r = detector.detect(I, kCam);
  ASSERT_EQ(r.status, DetectStatus::Ok);
  ASSERT_EQ(r.tags.size(), 1u);
  const TagDetection& tag = r.tags[0];
  EXPECT_EQ(tag.id, 0);
  // cRt = diag(1, -1, -1): x right, y up, z towards the camera.
  const vpRotationMatrix R = tag.cMt.getRotationMatrix();
  EXPECT_NEAR(R[0][0], 1.0, 0.01);
  EXPECT_NEAR(R[1][1], -1.0, 0.01);
  EXPECT_NEAR(R[2][2], -1.0, 0.01);
  // Corner 0 is the bottom-left of the upright tag, then counter-clockwise in the image.
  const auto& c = tag.corners_px;
  EXPECT_LT(c[0].get_u(), 320.0);
  EXPECT_GT(c[0].get_v(), 240.0);
  EXPECT_GT(c[1].get_u(), 320.0);
  EXPECT_GT(c[1].get_v(), 240.0);
  EXPECT_GT(c[2].get_u(), 320.0);
  EXPECT_LT(c[2].get_v(), 240.0);
  EXPECT_LT(c[3].get_u(), 320.0);
  EXPECT_LT(c[3].get_v(), 240.0);
  std::printf("fronto-parallel at 0.5 m: t error %.3g mm, R error %.3g deg\n",
              1e3 * translation_error(tag.cMt, cMt), vpMath::deg(rotation_angle(tag.cMt, cMt)));
}

TEST(TagDetector, RecoversThePoseOfRenderedTags) {
  const double s = 0.08;
  TagDetectorParams params;
  params.tag_size = s;
  // Seeded poses: 0.35 to 0.8 m away, tilted up to 40 degrees, any roll.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int detected = 0;
  double worst_m = 0, worst_rad = 0, worst_px = 0, du_sum = 0, dv_sum = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const double z = 0.575 + 0.225 * unit(rng);
    const vpHomogeneousMatrix tilt(0, 0, 0, vpMath::rad(40) * unit(rng),
                                   vpMath::rad(40) * unit(rng), 0);
    const vpHomogeneousMatrix roll(0, 0, 0, 0, 0, M_PI * unit(rng));
    const vpHomogeneousMatrix cMt =
        vpHomogeneousMatrix(0.05 * unit(rng), 0.05 * unit(rng), z, 0, 0, 0) * tilt *
        vpHomogeneousMatrix(0, 0, 0, M_PI, 0, 0) * roll;
    const int id = trial * 17 % 587;
    TagDetector detector(params);
    const TagResult r = detector.detect(render_tag36h11(id, s, cMt, kCam), kCam);
    ASSERT_EQ(r.status, DetectStatus::Ok) << "trial " << trial;
    ASSERT_EQ(r.tags.size(), 1u);
    const TagDetection& tag = r.tags[0];
    EXPECT_EQ(tag.id, id);
    ++detected;
    const double dt = translation_error(tag.cMt, cMt), dr = rotation_angle(tag.cMt, cMt);
    ASSERT_TRUE(tag.refinement.has_value());
    EXPECT_EQ(*tag.refinement, QuadRefinement::Refined) << "trial " << trial;
    // Refined corners (libapriltag's alone: up to 1.25 px, 2 mm and 1 deg here).
    EXPECT_LT(dt, 0.001) << "trial " << trial;
    EXPECT_LT(dr, vpMath::rad(0.4)) << "trial " << trial;
    const double corners_t[4][2] = {
        {-s / 2, -s / 2}, {s / 2, -s / 2}, {s / 2, s / 2}, {-s / 2, s / 2}};
    for (int k = 0; k < 4; ++k) {
      const double d =
          distance_px(tag.corners_px[k], project(kCam, cMt, corners_t[k][0], corners_t[k][1]));
      worst_px = std::max(worst_px, d);
      const vpImagePoint q = project(kCam, cMt, corners_t[k][0], corners_t[k][1]);
      du_sum += tag.corners_px[k].get_u() - q.get_u();
      dv_sum += tag.corners_px[k].get_v() - q.get_v();
      EXPECT_LT(d, 0.1) << "trial " << trial << " corner " << k;
    }
    worst_m = std::max(worst_m, dt);
    worst_rad = std::max(worst_rad, dr);
  }
  // libapriltag's pixel centres sit at +0.5; the detector corrects for it, so the corners
  // carry no mean offset against the projections under vistask's (ViSP's) convention.
  EXPECT_NEAR(du_sum / 80, 0.0, 0.02);
  EXPECT_NEAR(dv_sum / 80, 0.0, 0.02);
  std::printf("mean corner offset (%.3f, %.3f) px\n", du_sum / 80, dv_sum / 80);
  std::printf("rendered tags: %d/20, largest errors %.3g mm, %.3g deg, corners %.3g px\n", detected,
              1e3 * worst_m, vpMath::deg(worst_rad), worst_px);
}

// ---- the fronto-parallel flip -----------------------------------------------------------

TEST(TagDetector, FarSmallTagIsAmbiguousAndFollowsThePreviousPose) {
  // A 5 cm tag 1.5 m away, tilted 20 degrees: ~20 px wide, the two solutions mirror the tilt.
  const double s = 0.05;
  const vpHomogeneousMatrix cMt = vpHomogeneousMatrix(0.02, -0.01, 1.5, 0, 0, 0) *
                                  vpHomogeneousMatrix(0, 0, 0, 0, vpMath::rad(20), 0) *
                                  vpHomogeneousMatrix(0, 0, 0, M_PI, 0, 0);
  const vpImage<unsigned char> I = render_tag36h11(5, s, cMt, kCam);
  TagDetectorParams params;
  params.tag_size = s;
  TagDetector fresh(params);
  const TagResult r = fresh.detect(I, kCam);
  ASSERT_EQ(r.status, DetectStatus::Ok);
  ASSERT_EQ(r.tags.size(), 1u);
  const TagDetection& tag = r.tags[0];
  ASSERT_TRUE(tag.alternative.has_value());
  std::printf("far tag: residuals %.3g and %.3g, ambiguous %d, errors %.3g / %.3g deg\n",
              tag.residual, tag.alternative->residual, tag.ambiguous,
              vpMath::deg(rotation_angle(tag.cMt, cMt)),
              vpMath::deg(rotation_angle(tag.alternative->cMt, cMt)));
  ASSERT_TRUE(tag.ambiguous);
  const vpHomogeneousMatrix wrong = tag.alternative->cMt;
  EXPECT_GT(rotation_angle(tag.cMt, wrong), vpMath::rad(10));
  // The detector remembered the pose it chose.
  ASSERT_TRUE(fresh.previous_pose(5).has_value());
  EXPECT_EQ(*fresh.previous_pose(5), tag.cMt);

  // With the true pose as the previous one, the solution closest to it is chosen; with the
  // mirrored one, the mirrored solution is, whatever the residuals say.
  for (const bool truth : {true, false}) {
    TagDetector detector(params);
    const vpHomogeneousMatrix prior =
        truth ? cMt : (rotation_angle(tag.cMt, cMt) < rotation_angle(wrong, cMt) ? wrong : tag.cMt);
    detector.set_previous_pose(5, prior);
    const TagResult again = detector.detect(I, kCam);
    ASSERT_EQ(again.tags.size(), 1u);
    EXPECT_TRUE(again.tags[0].ambiguous);
    EXPECT_LT(rotation_angle(again.tags[0].cMt, prior),
              rotation_angle(again.tags[0].alternative->cMt, prior));
    if (truth) {
      EXPECT_LT(rotation_angle(again.tags[0].cMt, cMt), vpMath::rad(10));
    }
  }
  // reset() forgets.
  fresh.reset();
  EXPECT_FALSE(fresh.previous_pose(5).has_value());
}

TEST(TagDetector, CloseTiltedTagIsNotAmbiguous) {
  const double s = 0.1;
  const vpHomogeneousMatrix cMt =
      vpHomogeneousMatrix(0.0, 0.0, 0.4, 0, 0, 0) *
      vpHomogeneousMatrix(0, 0, 0, vpMath::rad(35), vpMath::rad(10), 0) *
      vpHomogeneousMatrix(0, 0, 0, M_PI, 0, 0);
  TagDetectorParams params;
  params.tag_size = s;
  TagDetector detector(params);
  const TagResult r = detector.detect(render_tag36h11(9, s, cMt, kCam), kCam);
  ASSERT_EQ(r.tags.size(), 1u);
  EXPECT_FALSE(r.tags[0].ambiguous);
  if (r.tags[0].alternative) {
    std::printf("close tag: residuals %.3g and %.3g\n", r.tags[0].residual,
                r.tags[0].alternative->residual);
    EXPECT_GT(r.tags[0].alternative->residual, params.flip_ratio * r.tags[0].residual);
  }
  EXPECT_LT(rotation_angle(r.tags[0].cMt, cMt), vpMath::rad(1.0));
}

// ---- tracking: the region of interest from the previous frame ---------------------------

TEST(TagDetector, TrackingFindsWhatTheWholeImageFindsAndFallsBack) {
  // A 6 cm tag drifting across the image; one tracking detector and one that searches the
  // whole image each time: the same tag, corners within 0.05 px (the same edges measured).
  const double s = 0.06;
  TagDetectorParams whole_params;
  whole_params.tag_size = s;
  whole_params.roi_tracking = false;
  TagDetectorParams tracking_params = whole_params;
  tracking_params.roi_tracking = true;
  tracking_params.full_frame_period = 0;
  TagDetector whole(whole_params), tracking(tracking_params);
  TagResult a, b;
  double worst = 0.0;
  for (int k = 0; k < 20; ++k) {
    const vpHomogeneousMatrix cMt(-0.08 + 0.008 * k, 0.03 - 0.002 * k, 0.5, M_PI + vpMath::rad(10),
                                  vpMath::rad(5 + k), 0.05 * k);
    const vpImage<unsigned char> I = render_tag36h11(4, s, cMt, kCam);
    ASSERT_EQ(whole.detect(I, kCam, a), DetectStatus::Ok) << k;
    ASSERT_EQ(tracking.detect(I, kCam, b), DetectStatus::Ok) << k;
    ASSERT_EQ(a.tags.size(), 1u);
    ASSERT_EQ(b.tags.size(), 1u);
    EXPECT_EQ(b.tags[0].id, 4);
    for (int c = 0; c < 4; ++c)
      worst = std::max(worst, distance_px(a.tags[0].corners_px[c], b.tags[0].corners_px[c]));
  }
  EXPECT_LT(worst, 0.05);
  // The tag jumps far outside the tracked region: found in the same call, by the fallback.
  const vpImage<unsigned char> far_left =
      render_tag36h11(4, s, vpHomogeneousMatrix(-0.15, -0.1, 0.5, M_PI, 0, 0), kCam);
  ASSERT_EQ(tracking.detect(far_left, kCam, b), DetectStatus::Ok);
  ASSERT_EQ(b.tags.size(), 1u);
  EXPECT_LT(b.tags[0].corners_px[0].get_u(), 200.0);
  // Nothing to track: no tag, and the next image is searched whole again.
  ASSERT_EQ(tracking.detect(vpImage<unsigned char>(480, 640, 128), kCam, b), DetectStatus::NoTag);
  EXPECT_TRUE(b.tags.empty());
  ASSERT_EQ(tracking.detect(far_left, kCam, b), DetectStatus::Ok);
}

TEST(TagDetector, TrackingSeesANewTagAtTheWholeImagePass) {
  // One tag tracked; a second appears far from it. With full_frame_period 3 it is found
  // within 3 calls; the tracked region alone would never find it.
  const double s = 0.06;
  TagDetectorParams params;
  params.tag_size = s;
  params.full_frame_period = 3;
  TagDetector detector(params);
  const vpHomogeneousMatrix left(-0.12, 0.0, 0.5, M_PI, 0, 0), right(0.12, 0.0, 0.5, M_PI, 0, 0);
  const vpImage<unsigned char> one = render_tag36h11(1, s, left, kCam);
  TagResult r;
  ASSERT_EQ(detector.detect(one, kCam, r), DetectStatus::Ok);
  ASSERT_EQ(r.tags.size(), 1u);
  // Both tags: the second drawn into the first image.
  vpImage<unsigned char> two = one;
  const vpImage<unsigned char> second = render_tag36h11(2, s, right, kCam);
  for (unsigned i = 0; i < two.getHeight(); ++i)
    for (unsigned j = 320; j < two.getWidth(); ++j) two[i][j] = second[i][j];
  std::size_t most = 0;
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(detector.detect(two, kCam, r), DetectStatus::Ok);
    most = std::max(most, r.tags.size());
  }
  EXPECT_EQ(most, 2u);
}

TEST(TagDetectorParams, TrackingValuesAreValidated) {
  TagDetectorParams p;
  p.roi_margin = -0.1;
  EXPECT_THAT(message_of(p), HasSubstr("roi_margin = -0.1"));
  p = TagDetectorParams{};
  p.roi_margin_px = std::nan("");
  EXPECT_THAT(message_of(p), HasSubstr("roi_margin_px = nan"));
  p = TagDetectorParams{};
  p.full_frame_period = -1;
  EXPECT_THAT(message_of(p), HasSubstr("full_frame_period = -1"));
}

TEST(TagDetector, FullResolutionRetryKeepsTheRangeOfDecimationOne) {
  // A 6 cm tag at 3.2 m (an 11 px black square): beyond decimation 2's reach
  // (docs/performance.md, "Tag detection"), within decimation 1's.
  const double s = 0.06;
  const vpImage<unsigned char> I =
      render_tag36h11(6, s, vpHomogeneousMatrix(0.05, 0.02, 3.2, M_PI + 0.1, 0.05, 0.3), kCam);
  TagDetectorParams params;
  params.tag_size = s;
  ASSERT_EQ(params.decimation, 2.0);
  ASSERT_TRUE(params.full_resolution_retry);
  params.full_resolution_retry = false;
  TagDetector coarse(params);
  EXPECT_EQ(coarse.detect(I, kCam).status, DetectStatus::NoTag);
  params.full_resolution_retry = true;
  TagDetector retry(params);
  TagResult r;
  for (int k = 0; k < 3; ++k) {  // found, then tracked at decimation 1 in its region
    ASSERT_EQ(retry.detect(I, kCam, r), DetectStatus::Ok) << k;
    ASSERT_EQ(r.tags.size(), 1u);
    EXPECT_EQ(r.tags[0].id, 6);
  }
}
