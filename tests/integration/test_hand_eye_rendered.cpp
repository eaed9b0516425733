// Hand-eye calibration from rendered views of a tag board on a simulated Viper850: the
// set-up of examples/04_hand_eye_calibration.cpp (examples/common/hand_eye_bench.hpp).

#include <gtest/gtest.h>
#include <visp3/core/vpMath.h>

#include "common/hand_eye_bench.hpp"

using namespace vistask;
using examples::Bench;
using examples::collect;
using examples::compare;
using examples::Errors;

// Rendered views, 12 poses, 0.3 px corner noise, seed 1: the bar, 1 mm and 0.1 deg,
// for the refined calibrations (the closed forms alone miss it; docs/performance.md).
TEST(HandEyeRendered, EyeInHandTwelvePoses) {
  Bench bench(robots::Mount::EyeInHand, 0.3, 1);
  const auto data = collect(bench, 12, 1);
  ASSERT_GE(data.samples.size(), 9u);
  const vpHomogeneousMatrix eMc0 = perception::calibrate_eye_in_hand(data.samples);
  const perception::EyeInHandRefined r = perception::refine_eye_in_hand(data.samples, eMc0);
  const Errors e0 = compare(eMc0, bench.eMc()), e = compare(r.eMc, bench.eMc());
  EXPECT_LT(e.translation_m, 1e-3);
  EXPECT_LT(e.rotation_rad, vpMath::rad(0.1));
  EXPECT_LT(e.rotation_rad, e0.rotation_rad);
  // The reprojection error left is the corner noise (0.3 px at f = 800 px).
  EXPECT_LT(r.report.rms_after * examples::intrinsics.get_px(), 0.45);
}

TEST(HandEyeRendered, EyeToHandTwelvePoses) {
  Bench bench(robots::Mount::EyeToHand, 0.3, 1);
  const auto data = collect(bench, 12, 1);
  ASSERT_GE(data.samples.size(), 10u);
  const perception::EyeToHandResult r0 = perception::calibrate_eye_to_hand(data.samples);
  const perception::EyeToHandRefined r = perception::refine_eye_to_hand(data.samples, r0);
  const Errors ec = compare(r.calibration.wMc, bench.wMc());
  const Errors et = compare(r.calibration.eMt, bench.eMt());
  EXPECT_LT(ec.translation_m, 1e-3);
  EXPECT_LT(ec.rotation_rad, vpMath::rad(0.1));
  EXPECT_LT(et.translation_m, 1e-3);
  EXPECT_LT(et.rotation_rad, vpMath::rad(0.1));
}
