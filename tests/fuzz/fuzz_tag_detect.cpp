// Fuzz target: an image of fuzzed size and contents -> TagDetector::detect, a per-cycle
// call that never throws. Input layout: bytes 0-1 width, 2-3 height (little-endian, 0 to
// 65535 px; images above 2^20 pixels, 1024 x 1024, are skipped, which still leaves
// 40000 x 3 and the like), byte 4 picks one of the detectors below, and the rest fills the
// pixels row by row, repeated as often as needed (zeros if there is none). The detectors
// are constructed once, in LLVMFuzzerInitialize (building the 36h11 decode table takes
// seconds under the sanitizers, which libFuzzer would otherwise count against the first
// input's 5 s); each is reset before an input, so that an input gives the same run
// whatever came before it.
//
// The pixel bound keeps each input within libFuzzer's 5 s limit under the sanitizers: the
// detector's time grows with the pixels and the texture, and a 11521 x 256 image (2^21.5
// px) of a 4-byte repeated pattern took 5.5 s of CPU under ASan (docs/limits.md,
// "Fuzzing").

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>

#include <vistask/perception/tag_detector.hpp>

namespace {

using vistask::perception::DetectStatus;
using vistask::perception::TagDetector;
using vistask::perception::TagDetectorParams;

TagDetector& detector(std::uint8_t which) {
  static const std::unique_ptr<TagDetector> detectors[] = {
      [] {
        TagDetectorParams p;  // the defaults: decimation 1, corner refinement
        return std::make_unique<TagDetector>(p);
      }(),
      [] {
        TagDetectorParams p;
        p.decimation = 2.0;
        p.refine_corners = false;
        return std::make_unique<TagDetector>(p);
      }(),
      [] {
        TagDetectorParams p;
        p.decimation = 1000.0;
        return std::make_unique<TagDetector>(p);
      }(),
  };
  return *detectors[which % 3];
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  for (std::uint8_t which = 0; which < 3; ++which) detector(which);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 5) return 0;
  const unsigned width = data[0] | (unsigned{data[1]} << 8);
  const unsigned height = data[2] | (unsigned{data[3]} << 8);
  if (std::uint64_t{width} * height > (std::uint64_t{1} << 20)) return 0;
  TagDetector& d = detector(data[4]);
  const std::uint8_t* pixels = data + 5;
  const std::size_t n = size - 5;

  vpImage<unsigned char> I(height, width, 0);
  const std::size_t total = std::size_t{width} * height;
  if (n > 0) {
    for (std::size_t k = 0; k < total; k += n) {
      std::memcpy(I.bitmap + k, pixels, total - k < n ? total - k : n);
    }
  }
  const vpCameraParameters cam(600.0, 600.0, 0.5 * width, 0.5 * height);
  d.reset();
  const vistask::perception::TagResult r = d.detect(I, cam);
  // What detect promises of its result.
  if ((r.status == DetectStatus::Ok) == r.tags.empty()) __builtin_trap();
  return 0;
}
