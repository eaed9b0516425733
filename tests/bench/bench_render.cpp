//! \file bench_render.cpp
//! One 640x480 grey frame from ImageRenderer: a checkerboard background plane 1.2 m away
//! filling the view, one 36h11 tag (6 cm) at 0.5 m and 8 dots (1 cm radius) around it,
//! supersampling 4 (and 8 once), without and with pixel noise (sigma 3) and blur (sigma 1 px); each
//! with the default homography tag raster and with vpImageSimulator (*_ImageSimulator), the
//! library reference, side by side. Goal: <= 5 ms per frame. Run:
//!   ./bench_render --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <cmath>
#include <vector>

#include <benchmark/benchmark.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMath.h>

#include <vistask/robots/cameras/image_renderer.hpp>

namespace {

using namespace vistask::robots;

struct Scene {
  Camera camera;
  std::vector<DotMarker> dots;
  std::vector<TagMarker> tags;
  BackgroundPlane plane;
};

Scene make_scene() {
  Scene s;
  s.camera.name = "cam";
  for (int k = 0; k < 8; ++k) {
    const double a = 2.0 * M_PI * k / 8.0;
    s.dots.push_back({"dot" + std::to_string(k), Attachment::World,
                      vpTranslationVector(0.12 * std::cos(a), 0.09 * std::sin(a), 0.55),
                      vpTranslationVector(0.2 * std::cos(a), 0.1, -1.0), 0.01, 0});
  }
  TagMarker tag;
  tag.id = 7;
  tag.size_m = 0.06;
  tag.pose = vpHomogeneousMatrix(0.01, -0.01, 0.5, vpMath::rad(15), vpMath::rad(-20), 0.3);
  s.tags.push_back(tag);
  s.plane.wMp = vpHomogeneousMatrix(0, 0, 1.2, 0.1, -0.1, 0);
  s.plane.width = 2.0;
  s.plane.height = 1.6;
  return s;
}

void render_frames(benchmark::State& state, const RenderParams& params) {
  const Scene s = make_scene();
  ImageRenderer renderer(params);
  vpImage<unsigned char> I;
  for (auto _ : state) {
    renderer.render(s.camera, vpHomogeneousMatrix(), s.dots, s.tags, s.plane, I);
    benchmark::DoNotOptimize(I.bitmap);
    benchmark::ClobberMemory();
  }
}

void BM_RenderGrey(benchmark::State& state) {
  render_frames(state, RenderParams{});
}

void BM_RenderGreyNoise(benchmark::State& state) {
  RenderParams p;
  p.noise_sigma = 3.0;
  render_frames(state, p);
}

void BM_RenderGreyNoiseBlur(benchmark::State& state) {
  RenderParams p;
  p.noise_sigma = 3.0;
  p.blur_sigma_px = 1.0;
  render_frames(state, p);
}

// Supersampling 8 (edges drawn to 1/64 px, as in 03_eye_in_hand_tag_servo), with noise.
void BM_RenderGreyNoise_Supersampling8(benchmark::State& state) {
  RenderParams p;
  p.noise_sigma = 3.0;
  p.supersampling = 8;
  render_frames(state, p);
}

// The same two, every tag pixel supersampled (RenderParams::adaptive_supersampling off:
// the reference of the adaptive raster, the same bytes).
void BM_RenderGreyNoise_EveryPixelSampled(benchmark::State& state) {
  RenderParams p;
  p.noise_sigma = 3.0;
  p.adaptive_supersampling = false;
  render_frames(state, p);
}
void BM_RenderGreyNoise_Supersampling8_EveryPixelSampled(benchmark::State& state) {
  RenderParams p;
  p.noise_sigma = 3.0;
  p.supersampling = 8;
  p.adaptive_supersampling = false;
  render_frames(state, p);
}

// The same frames with the tag drawn by vpImageSimulator (the reference raster).
void BM_RenderGrey_ImageSimulator(benchmark::State& state) {
  RenderParams p;
  p.tag_raster = TagRaster::ImageSimulator;
  render_frames(state, p);
}

void BM_RenderGreyNoise_ImageSimulator(benchmark::State& state) {
  RenderParams p;
  p.noise_sigma = 3.0;
  p.tag_raster = TagRaster::ImageSimulator;
  render_frames(state, p);
}

void BM_RenderGreyNoiseBlur_ImageSimulator(benchmark::State& state) {
  RenderParams p;
  p.noise_sigma = 3.0;
  p.blur_sigma_px = 1.0;
  p.tag_raster = TagRaster::ImageSimulator;
  render_frames(state, p);
}

}  // namespace

BENCHMARK(BM_RenderGrey)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderGreyNoise)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderGreyNoiseBlur)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderGreyNoise_Supersampling8)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderGreyNoise_EveryPixelSampled)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderGreyNoise_Supersampling8_EveryPixelSampled)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderGrey_ImageSimulator)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderGreyNoise_ImageSimulator)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderGreyNoiseBlur_ImageSimulator)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
