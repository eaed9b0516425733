// TagDetector::detect in steady state: what it allocates, counted through the global
// operator new (this binary replaces it), beside what vpDetectorAprilTag::detect alone
// allocates on the same frames. libapriltag's own mallocs (C) are not counted here.
#include <cstdio>
#include <cstdlib>
#include <vector>

#include <gtest/gtest.h>

#include <visp3/core/vpMath.h>
#include <visp3/detection/vpDetectorAprilTag.h>

#include <vistask/perception/tag_detector.hpp>

#include "tag_render.hpp"

#include "../support/count_allocations.hpp"

using namespace vistask::perception;

namespace {

const vpCameraParameters kCam(600.0, 600.0, 320.0, 240.0);

//! Two 6 cm tags moving a little from frame to frame.
std::vector<vpImage<unsigned char>> sequence(int frames) {
  std::vector<vpImage<unsigned char>> out;
  for (int k = 0; k < frames; ++k) {
    const double d = 0.002 * (k % 6);
    vpImage<unsigned char> I = vistask::perception::testing::render_tag36h11(
        1, 0.06, vpHomogeneousMatrix(-0.08 + d, 0.0, 0.5, M_PI + vpMath::rad(8), 0.1, 0.2), kCam);
    const vpImage<unsigned char> J = vistask::perception::testing::render_tag36h11(
        2, 0.06, vpHomogeneousMatrix(0.08, 0.02 - d, 0.55, M_PI, vpMath::rad(12), -0.3), kCam);
    for (unsigned i = 0; i < I.getHeight(); ++i)
      for (unsigned j = 320; j < I.getWidth(); ++j) I[i][j] = J[i][j];
    out.push_back(I);
  }
  return out;
}

}  // namespace

TEST(TagDetectorAllocations, SteadyStateAllocatesOnlyWhatViSPsDetectorAllocates) {
  const std::vector<vpImage<unsigned char>> frames = sequence(12);
  for (const bool tracking : {true, false}) {
    TagDetectorParams params;  // the defaults: PlanarGaussNewton, refined, decimation 2
    params.tag_size = 0.06;
    params.roi_tracking = tracking;
    TagDetector detector(params);
    TagResult result;
    // The first pass grows every buffer (each region height, the result's two tags).
    for (const auto& I : frames) ASSERT_EQ(detector.detect(I, kCam, result), DetectStatus::Ok);
    long ours = 0;
    std::size_t tags = 0;
    for (const auto& I : frames) {
      const long before = vistask::test::heap_allocations();
      detector.detect(I, kCam, result);
      ours += vistask::test::heap_allocations() - before;
      tags += result.tags.size();
    }
    EXPECT_EQ(tags, 2 * frames.size());

    // vpDetectorAprilTag::detect alone, the same settings, on the same frames: its own
    // per-detection allocations (a polygon vector per tag) are in both counts.
    vpDetectorAprilTag visp(vpDetectorAprilTag::TAG_36h11);
    visp.setAprilTagQuadDecimate(static_cast<float>(params.decimation));
    for (const auto& I : frames) visp.detect(I);
    long theirs = 0;
    for (const auto& I : frames) {
      const long before = vistask::test::heap_allocations();
      visp.detect(I);
      theirs += vistask::test::heap_allocations() - before;
    }
    std::printf(
        "tracking %d: %ld allocations over %zu frames in TagDetector::detect, %ld in "
        "vpDetectorAprilTag::detect alone\n",
        tracking, ours, frames.size(), theirs);
    EXPECT_EQ(ours, theirs) << "tracking " << tracking;
  }
}
