#pragma once
// The decode quality of the tags in an image (hamming distance and decision margin), which
// vpDetectorAprilTag (ViSP 3.5) does not pass on: libapriltag is run once more on the
// image, with the same family, decimation and threads, and its detections are matched to
// the tool's by id and position.

#include <array>
#include <optional>
#include <vector>

#include <visp3/core/vpImage.h>
#include <visp3/core/vpImagePoint.h>

#include <vistask/core/tag_family.hpp>

namespace vistask::tools {

//! How well one tag was decoded (libapriltag's apriltag_detection_t).
struct DecodeQuality {
  int id{-1};
  //! Bits corrected to decode it (0 = an exact code word; at most 2 are accepted).
  int hamming{0};
  //! Mean difference between the data cells' intensity and the black/white threshold
  //! [grey levels]: higher is a surer decoding.
  double decision_margin{0.0};
  //! Centre of the tag in the image [px], vistask's pixel convention (docs/frames.md).
  vpImagePoint centre_px;
};

//! libapriltag's detections of the image. Never throws; empty when the family is not
//! one libapriltag has here.
std::vector<DecodeQuality> decode_quality(const vpImage<unsigned char>& I, TagFamily family,
                                          double decimation, int threads);

//! The detection of `qualities` with the same id whose centre is nearest the centre of
//! `corners_px`, within max_distance_px.
std::optional<DecodeQuality> match_quality(const std::vector<DecodeQuality>& qualities, int id,
                                           const std::array<vpImagePoint, 4>& corners_px,
                                           double max_distance_px);

}  // namespace vistask::tools
