// AprilTag detection time and corner accuracy, perception::TagDetector beside ViSP's own
// vpDetectorAprilTag in the same run.
//
// - Rendered: one 36h11 tag (6 cm, 0.45-0.6 m, tilted) and 8 dots in 8 rendered 640x480
//   frames with 1 grey level of noise. Counters: the largest corner error [px] against
//   robots::project_tag_corners, and missed frames.
// - AprilTag.pgm: ViSP's sample photo (12 tags of 36h11, 640x480; package visp-images-data).
// - Textured: the rendered tag in front of a seeded noise-textured wall filling the view.
// - Per tag: refinement + pose of one detection (TagDetector's work after libapriltag's).
// - Tracking: the rendered frames in sequence, region of interest from the previous frame.
// - Range: the farthest distance at which a fronto-parallel 6 cm / 10 cm tag is still
//   detected, per decimation (counters, one iteration).
//
// Run: build/tests/bench/bench_tag_detection (see docs/performance.md, "Tag detection").

#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <visp3/core/vpMath.h>
#include <visp3/detection/vpDetectorAprilTag.h>

#include <vistask/perception/image_io.hpp>
#include <vistask/perception/tag_detector.hpp>
#include <vistask/robots/cameras/image_renderer.hpp>
#include <vistask/robots/cameras/render_scene.hpp>

using namespace vistask;

namespace {

#ifndef VISTASK_VISP_IMAGES_DIR
#define VISTASK_VISP_IMAGES_DIR "/usr/share/visp-images-data/ViSP-images"
#endif

struct Frames {
  robots::Camera camera;
  std::vector<vpImage<unsigned char>> images;
  std::vector<std::array<vpImagePoint, 4>> corners;  // the truth, per image
};

robots::TagMarker bench_tag(int k) {
  robots::TagMarker tag;
  tag.id = 3;
  tag.size_m = 0.06;
  tag.pose = vpHomogeneousMatrix(0.03 * (k % 3 - 1), 0.02 * (k % 2), 0.45 + 0.02 * k,
                                 vpMath::rad(10.0 + 3 * k), vpMath::rad(-15.0 + 4 * k),
                                 vpMath::rad(20.0 * k));
  return tag;
}

//! Frames of a 6 cm tag at 0.45-0.6 m, tilted and rotated differently in each frame; with
//! `textured`, in front of a noise-textured wall at 0.7 m.
Frames make_frames(bool textured) {
  Frames out;
  robots::RenderParams rp;
  rp.noise_sigma = 1.0;
  rp.seed = 11;
  robots::ImageRenderer renderer(rp);
  const vpHomogeneousMatrix wMe;
  std::optional<robots::BackgroundPlane> wall;
  if (textured) {
    robots::BackgroundPlane p;
    p.wMp = vpHomogeneousMatrix(0.0, 0.0, 0.7, 0.0, 0.0, 0.0);
    p.width = 2.0;
    p.height = 2.0;
    p.texture = robots::BackgroundTexture::Noise;
    p.cell_m = 0.004;  // about 3.5 px per cell at 0.7 m
    p.dark_grey = 40;
    p.light_grey = 220;
    wall = p;
  }
  for (int k = 0; k < 8; ++k) {
    const robots::TagMarker tag = bench_tag(k);
    std::vector<robots::DotMarker> dots;
    for (int d = 0; d < 8; ++d) {
      robots::DotMarker dot;
      dot.name = "d" + std::to_string(d);
      const double a = 2 * M_PI * d / 8;
      dot.center = vpTranslationVector(0.2 * std::cos(a), 0.15 * std::sin(a), 0.55);
      dot.radius_m = 0.008;
      dots.push_back(dot);
    }
    vpImage<unsigned char> I;
    renderer.render(out.camera, wMe, dots, {tag}, wall, I);
    out.images.push_back(I);
    out.corners.push_back(*robots::project_tag_corners(out.camera, wMe, tag));
  }
  return out;
}

const Frames& rendered() {
  static const Frames f = make_frames(false);
  return f;
}
const Frames& textured() {
  static const Frames f = make_frames(true);
  return f;
}

// A tracking detector is made to see each frame afresh (as the single-image figures).
perception::TagDetectorParams single_image(perception::TagDetectorParams p) {
  p.roi_tracking = false;
  return p;
}

void detect_frames(benchmark::State& state, const Frames& f, perception::TagDetectorParams params) {
  params.tag_size = 0.06;
  perception::TagDetector detector(params);
  double worst = 0.0;
  std::size_t misses = 0;
  perception::TagResult r;
  for (std::size_t k = 0; k < f.images.size(); ++k) {  // accuracy, outside the timing
    detector.detect(f.images[k], f.camera.intrinsics, r);
    std::size_t found = 0;
    for (const auto& tag : r.tags) {
      if (tag.id != 3) continue;
      ++found;
      for (int c = 0; c < 4; ++c)
        worst = std::max(worst, vpImagePoint::distance(tag.corners_px[c], f.corners[k][c]));
    }
    if (found != 1) ++misses;
  }
  std::size_t k = 0;
  for (auto _ : state) {
    detector.detect(f.images[k++ % f.images.size()], f.camera.intrinsics, r);
    benchmark::DoNotOptimize(r);
  }
  state.counters["max_corner_err_px"] = worst;
  state.counters["missed_frames"] = static_cast<double>(misses);
}

void visp_frames(benchmark::State& state, const Frames& f, float decimation) {
  vpDetectorAprilTag detector(vpDetectorAprilTag::TAG_36h11);
  detector.setAprilTagQuadDecimate(decimation);
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(detector.detect(f.images[k++ % f.images.size()]));
  }
}

perception::TagDetectorParams config(double decimation, perception::TagPoseMethod method,
                                     bool refine, int threads = 1) {
  perception::TagDetectorParams p;
  p.decimation = decimation;
  p.pose_method = method;
  p.refine_corners = refine;
  p.threads = threads;
  return single_image(p);
}

using perception::TagPoseMethod;
const perception::TagDetectorParams kDefaults = single_image(perception::TagDetectorParams{});

void BM_Rendered_TagDetector(benchmark::State& s, perception::TagDetectorParams p) {
  detect_frames(s, rendered(), p);
}
void BM_Textured_TagDetector(benchmark::State& s, perception::TagDetectorParams p) {
  detect_frames(s, textured(), p);
}
void BM_Rendered_vpDetectorAprilTag(benchmark::State& s, float decimation) {
  visp_frames(s, rendered(), decimation);
}
void BM_Textured_vpDetectorAprilTag(benchmark::State& s, float decimation) {
  visp_frames(s, textured(), decimation);
}

// A frame without a tag (the textured wall alone): with the retry, two passes.
void BM_NoTag_TagDetector(benchmark::State& state, perception::TagDetectorParams params) {
  static const Frames f = [] {
    Frames out = make_frames(true);
    robots::RenderParams rp;
    rp.noise_sigma = 1.0;
    robots::ImageRenderer renderer(rp);
    robots::BackgroundPlane p;
    p.wMp = vpHomogeneousMatrix(0.0, 0.0, 0.7, 0.0, 0.0, 0.0);
    p.width = p.height = 2.0;
    p.texture = robots::BackgroundTexture::Noise;
    p.cell_m = 0.004;
    p.dark_grey = 40;
    p.light_grey = 220;
    renderer.render(out.camera, vpHomogeneousMatrix(), {}, {}, p, out.images[0]);
    out.images.resize(1);
    return out;
  }();
  params.tag_size = 0.06;
  perception::TagDetector detector(params);
  perception::TagResult r;
  for (auto _ : state) {
    detector.detect(f.images[0], f.camera.intrinsics, r);
    benchmark::DoNotOptimize(r);
  }
}

// ---- ViSP's sample photo ----------------------------------------------------------------

const vpImage<unsigned char>* sample() {
  static const vpImage<unsigned char> I = [] {
    try {
      return perception::read_grey_image(std::string(VISTASK_VISP_IMAGES_DIR) +
                                         "/AprilTag/AprilTag.pgm");
    } catch (...) {
      return vpImage<unsigned char>();
    }
  }();
  return I.getSize() ? &I : nullptr;
}
// ViSP 3.5 testAprilTag.cpp's intrinsics of the photo.
const vpCameraParameters kSampleCam(615.1674805, 615.1675415, 312.1889954, 243.4373779);

void BM_Sample_TagDetector(benchmark::State& state, perception::TagDetectorParams params) {
  const vpImage<unsigned char>* I = sample();
  if (!I) return state.SkipWithError("no AprilTag.pgm (package visp-images-data)");
  params.tag_size = 0.053;
  perception::TagDetector detector(params);
  perception::TagResult r;
  for (auto _ : state) {
    detector.detect(*I, kSampleCam, r);
    benchmark::DoNotOptimize(r);
  }
  state.counters["tags"] = static_cast<double>(r.tags.size());
}

void BM_Sample_vpDetectorAprilTag(benchmark::State& state, float decimation, bool pose) {
  const vpImage<unsigned char>* I = sample();
  if (!I) return state.SkipWithError("no AprilTag.pgm (package visp-images-data)");
  vpDetectorAprilTag detector(vpDetectorAprilTag::TAG_36h11);
  detector.setAprilTagQuadDecimate(decimation);
  std::vector<vpHomogeneousMatrix> cMo;
  for (auto _ : state) {
    if (pose)
      detector.detect(*I, 0.053, kSampleCam, cMo);
    else
      benchmark::DoNotOptimize(detector.detect(*I));
  }
  state.counters["tags"] = static_cast<double>(detector.getNbObjects());
}

// ---- per tag: what TagDetector does after libapriltag ------------------------------------

void BM_PerTag_RefineAndPose(benchmark::State& state, TagPoseMethod method) {
  const vpImage<unsigned char>* I = sample();
  if (!I) return state.SkipWithError("no AprilTag.pgm (package visp-images-data)");
  vpDetectorAprilTag detector(vpDetectorAprilTag::TAG_36h11);
  detector.detect(*I);
  const auto polygons = detector.getPolygon();
  std::vector<std::array<vpImagePoint, 4>> start;
  for (const auto& p : polygons) {
    std::array<vpImagePoint, 4> c;
    for (int i = 0; i < 4; ++i) c[i].set_ij(p[i].get_i() - 0.5, p[i].get_j() - 0.5);
    start.push_back(c);
  }
  perception::QuadRefinementWorkspace ws;
  perception::QuadRefinementParams rp;
  perception::PoseCandidate a, b;
  std::size_t k = 0;
  for (auto _ : state) {
    std::array<vpImagePoint, 4> c = start[k++ % start.size()];
    perception::refine_quad_corners(*I, c, rp, ws);
    if (method == TagPoseMethod::PlanarGaussNewton) {
      benchmark::DoNotOptimize(perception::planar_tag_poses(c, kSampleCam, 0.053, a, b));
    } else {  // the ViSP path's two VVS re-estimations from the refined corners
      benchmark::DoNotOptimize(perception::tag_pose_from_corners(c, kSampleCam, 0.053, a.cMt));
      benchmark::DoNotOptimize(perception::tag_pose_from_corners(c, kSampleCam, 0.053, b.cMt));
    }
  }
  state.counters["tags"] = static_cast<double>(start.size());
}

// ---- tracking: the rendered frames in sequence, region of interest from the previous -----

void BM_Tracking_TagDetector(benchmark::State& state, bool textured_wall) {
  const Frames& f = textured_wall ? textured() : rendered();
  perception::TagDetectorParams params;  // the defaults, tracking on
  params.tag_size = 0.06;
  perception::TagDetector detector(params);
  perception::TagResult r;
  std::size_t k = 0, found = 0, frames = 0;
  // The frames jump by up to 3 cm and 20 degrees: to time tracking, each is shown 4 times
  // in a row (a 30 Hz camera sees motion of that order in 4 frames at most).
  for (auto _ : state) {
    detector.detect(f.images[(k++ / 4) % f.images.size()], f.camera.intrinsics, r);
    found += r.tags.size();
    ++frames;
  }
  state.counters["tags_per_frame"] = static_cast<double>(found) / std::max<std::size_t>(frames, 1);
}

// ---- range: where a fronto-parallel tag is lost, per decimation --------------------------

void BM_Range(benchmark::State& state, double decimation, bool retry) {
  robots::Camera camera;  // 640 x 480, 600 px
  robots::RenderParams rp;
  rp.noise_sigma = 1.0;
  rp.seed = 5;
  rp.supersampling = 4;
  robots::ImageRenderer renderer(rp);
  for (auto _ : state) {
    for (const double size : {0.06, 0.10}) {
      perception::TagDetectorParams p;
      p.decimation = decimation;
      p.tag_size = size;
      p.roi_tracking = false;
      p.full_resolution_retry = retry;
      perception::TagDetector detector(p);
      double last_seen = 0.0;
      perception::TagResult r;
      // Steps of 1 % outwards from a 40 px square, slightly tilted; the last distance
      // still detected.
      for (double z = 600.0 * size / 40.0; z < 12.0; z *= 1.01) {
        robots::TagMarker tag;
        tag.id = 1;
        tag.size_m = size;
        tag.pose = vpHomogeneousMatrix(0.01, 0.01, z, vpMath::rad(10), vpMath::rad(5), 0.1);
        vpImage<unsigned char> I;
        renderer.render(camera, vpHomogeneousMatrix(), {}, {tag}, std::nullopt, I);
        detector.detect(I, camera.intrinsics, r);
        if (r.status == perception::DetectStatus::Ok && r.tags.size() == 1 && r.tags[0].id == 1)
          last_seen = z;
        else if (z > 1.5 * last_seen + 0.3)
          break;
      }
      state.counters[size < 0.08 ? "range_6cm_m" : "range_10cm_m"] = last_seen;
      state.counters[size < 0.08 ? "px_6cm" : "px_10cm"] = 600.0 * size / last_seen;
    }
  }
}

}  // namespace

// Single images, rendered tag (defaults: decimation 2, refined, PlanarGaussNewton).
BENCHMARK_CAPTURE(BM_Rendered_TagDetector, defaults, kDefaults)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Rendered_TagDetector, dec1_visp_vvs_unrefined,
                  config(1.0, TagPoseMethod::HomographyVirtualVs, false))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Rendered_TagDetector, dec1_visp_vvs_refined,
                  config(1.0, TagPoseMethod::HomographyVirtualVs, true))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Rendered_TagDetector, dec1_refined,
                  config(1.0, TagPoseMethod::PlanarGaussNewton, true))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Rendered_TagDetector, dec2_visp_vvs_refined,
                  config(2.0, TagPoseMethod::HomographyVirtualVs, true))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Rendered_TagDetector, dec2_unrefined,
                  config(2.0, TagPoseMethod::PlanarGaussNewton, false))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Rendered_TagDetector, dec2_refined_2threads,
                  config(2.0, TagPoseMethod::PlanarGaussNewton, true, 2))
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Rendered_TagDetector, dec3_refined,
                  config(3.0, TagPoseMethod::PlanarGaussNewton, true))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Rendered_vpDetectorAprilTag, dec1, 1.0f)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Rendered_vpDetectorAprilTag, dec2, 2.0f)->Unit(benchmark::kMillisecond);

// Single images, the tag on a noise-textured wall.
BENCHMARK_CAPTURE(BM_Textured_TagDetector, defaults, kDefaults)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Textured_TagDetector, dec1_refined,
                  config(1.0, TagPoseMethod::PlanarGaussNewton, true))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Textured_TagDetector, dec1_visp_vvs_refined,
                  config(1.0, TagPoseMethod::HomographyVirtualVs, true))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Textured_vpDetectorAprilTag, dec1, 1.0f)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Textured_vpDetectorAprilTag, dec2, 2.0f)->Unit(benchmark::kMillisecond);

BENCHMARK_CAPTURE(BM_NoTag_TagDetector, defaults, kDefaults)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_NoTag_TagDetector, dec2_no_retry,
                  [] {
                    perception::TagDetectorParams p = kDefaults;
                    p.full_resolution_retry = false;
                    return p;
                  }())
    ->Unit(benchmark::kMillisecond);

// ViSP's photo, 12 tags.
BENCHMARK_CAPTURE(BM_Sample_TagDetector, defaults, kDefaults)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Sample_TagDetector, dec1_refined,
                  config(1.0, TagPoseMethod::PlanarGaussNewton, true))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Sample_TagDetector, dec1_visp_vvs_refined,
                  config(1.0, TagPoseMethod::HomographyVirtualVs, true))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Sample_vpDetectorAprilTag, dec1, 1.0f, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Sample_vpDetectorAprilTag, dec1_with_pose, 1.0f, true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Sample_vpDetectorAprilTag, dec2, 2.0f, false)->Unit(benchmark::kMillisecond);

// Per tag.
BENCHMARK_CAPTURE(BM_PerTag_RefineAndPose, planar, TagPoseMethod::PlanarGaussNewton)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PerTag_RefineAndPose, visp_vvs_twice, TagPoseMethod::HomographyVirtualVs)
    ->Unit(benchmark::kMicrosecond);

// Tracking.
BENCHMARK_CAPTURE(BM_Tracking_TagDetector, rendered, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Tracking_TagDetector, textured, true)->Unit(benchmark::kMillisecond);

// Range.
BENCHMARK_CAPTURE(BM_Range, dec1, 1.0, false)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Range, dec1_5, 1.5, false)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Range, dec2, 2.0, false)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Range, dec3, 3.0, false)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Range, dec2_retry_default, 2.0, true)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
