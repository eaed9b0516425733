// AprilTag detection time and corner accuracy: one 36h11 tag and 8 dots in a rendered
// 640x480 frame with 1 grey level of noise, through perception::TagDetector, with ViSP's
// defaults (decimation 1, 1 thread, HOMOGRAPHY_VIRTUAL_VS, no refinement) against faster
// configurations, and with vistask's corner refinement.
// Counters: ms per frame (the benchmark's time) and the largest corner error [px] against
// robots::project_tag_corners (TagDetector already removes libapriltag's +0.5 px offset).
//
// Run: build/tests/bench/bench_tag_detection (see docs/performance.md).

#include <algorithm>
#include <vector>

#include <benchmark/benchmark.h>
#include <visp3/core/vpMath.h>

#include <vistask/perception/tag_detector.hpp>
#include <vistask/robots/cameras/image_renderer.hpp>
#include <vistask/robots/cameras/render_scene.hpp>

using namespace vistask;

namespace {

struct Frames {
  robots::Camera camera;
  std::vector<vpImage<unsigned char>> images;
  std::vector<std::array<vpImagePoint, 4>> corners;  // the truth, per image
};

//! Frames of a 6 cm tag at 0.45-0.6 m, tilted and rotated differently in each frame.
const Frames& frames() {
  static const Frames f = [] {
    Frames out;
    robots::RenderParams rp;
    rp.noise_sigma = 1.0;
    rp.seed = 11;
    robots::ImageRenderer renderer(rp);
    const vpHomogeneousMatrix wMe;
    for (int k = 0; k < 8; ++k) {
      robots::TagMarker tag;
      tag.id = 3;
      tag.size_m = 0.06;
      tag.pose = vpHomogeneousMatrix(0.03 * (k % 3 - 1), 0.02 * (k % 2), 0.45 + 0.02 * k,
                                     vpMath::rad(10.0 + 3 * k), vpMath::rad(-15.0 + 4 * k),
                                     vpMath::rad(20.0 * k));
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
      renderer.render(out.camera, wMe, dots, {tag}, std::nullopt, I);
      out.images.push_back(I);
      out.corners.push_back(*robots::project_tag_corners(out.camera, wMe, tag));
    }
    return out;
  }();
  return f;
}

void detect(benchmark::State& state, perception::TagDetectorParams params) {
  const Frames& f = frames();
  params.tag_size = 0.06;
  perception::TagDetector detector(params);
  double worst = 0.0;
  std::size_t misses = 0;
  for (std::size_t k = 0; k < f.images.size(); ++k) {  // accuracy, outside the timing
    const perception::TagResult r = detector.detect(f.images[k], f.camera.intrinsics);
    if (r.tags.size() != 1) {
      ++misses;
      continue;
    }
    for (int c = 0; c < 4; ++c)
      worst = std::max(worst, vpImagePoint::distance(r.tags[0].corners_px[c], f.corners[k][c]));
  }
  std::size_t k = 0;
  for (auto _ : state) {
    perception::TagResult r = detector.detect(f.images[k++ % f.images.size()], f.camera.intrinsics);
    benchmark::DoNotOptimize(r);
  }
  state.counters["max_corner_err_px"] = worst;
  state.counters["missed_frames"] = static_cast<double>(misses);
}

perception::TagDetectorParams config(double decimation, perception::TagPoseMethod method,
                                     bool refine = false) {
  perception::TagDetectorParams p;
  p.decimation = decimation;
  p.pose_method = method;
  p.refine_corners = refine;
  return p;
}

}  // namespace

using perception::TagPoseMethod;
BENCHMARK_CAPTURE(detect, visp_defaults_dec1_vvs, config(1.0, TagPoseMethod::HomographyVirtualVs))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(detect, dec1_homography, config(1.0, TagPoseMethod::Homography))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(detect, dec2_vvs, config(2.0, TagPoseMethod::HomographyVirtualVs))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(detect, dec2_orthogonal_iteration,
                  config(2.0, TagPoseMethod::HomographyOrthogonalIteration))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(detect, dec3_vvs, config(3.0, TagPoseMethod::HomographyVirtualVs))
    ->Unit(benchmark::kMillisecond);

// vistask's default: corners refined from the tag's edges (quad_refinement.hpp) and both
// poses re-estimated from them; decimation 2 is the recommended configuration.
BENCHMARK_CAPTURE(detect, dec1_vvs_refined, config(1.0, TagPoseMethod::HomographyVirtualVs, true))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(detect, dec2_vvs_refined, config(2.0, TagPoseMethod::HomographyVirtualVs, true))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
