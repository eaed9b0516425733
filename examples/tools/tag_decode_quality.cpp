#include "tag_decode_quality.hpp"

#include <cmath>
#include <cstdint>

#include <apriltag/apriltag.h>
#include <apriltag/tag16h5.h>
#include <apriltag/tag25h9.h>
#include <apriltag/tag36h11.h>
#include <apriltag/tagCircle21h7.h>
#include <apriltag/tagCircle49h12.h>
#include <apriltag/tagCustom48h12.h>
#include <apriltag/tagStandard41h12.h>
#include <apriltag/tagStandard52h13.h>

namespace vistask::tools {

namespace {

struct Family {
  apriltag_family_t* (*create)();
  void (*destroy)(apriltag_family_t*);
};

std::optional<Family> family_of(TagFamily f) {
  switch (f) {
    case TagFamily::Tag36h11:
      return Family{tag36h11_create, tag36h11_destroy};
    case TagFamily::Tag25h9:
      return Family{tag25h9_create, tag25h9_destroy};
    case TagFamily::Tag16h5:
      return Family{tag16h5_create, tag16h5_destroy};
    case TagFamily::TagCircle21h7:
      return Family{tagCircle21h7_create, tagCircle21h7_destroy};
    case TagFamily::TagCircle49h12:
      return Family{tagCircle49h12_create, tagCircle49h12_destroy};
    case TagFamily::TagCustom48h12:
      return Family{tagCustom48h12_create, tagCustom48h12_destroy};
    case TagFamily::TagStandard41h12:
      return Family{tagStandard41h12_create, tagStandard41h12_destroy};
    case TagFamily::TagStandard52h13:
      return Family{tagStandard52h13_create, tagStandard52h13_destroy};
  }
  return std::nullopt;
}

}  // namespace

std::vector<DecodeQuality> decode_quality(const vpImage<unsigned char>& I, TagFamily family,
                                          double decimation, int threads) {
  std::vector<DecodeQuality> out;
  const std::optional<Family> f = family_of(family);
  if (!f || I.getSize() == 0) return out;
  apriltag_family_t* tf = f->create();
  apriltag_detector_t* td = apriltag_detector_create();
  apriltag_detector_add_family(td, tf);  // 2 bits corrected, as vpDetectorAprilTag
  td->quad_decimate = static_cast<float>(decimation);
  td->nthreads = threads;
  const auto w = static_cast<int32_t>(I.getWidth()), h = static_cast<int32_t>(I.getHeight());
  image_u8_t im{w, h, w, I.bitmap};
  zarray_t* detections = apriltag_detector_detect(td, &im);
  for (int k = 0; k < zarray_size(detections); ++k) {
    apriltag_detection_t* d = nullptr;
    zarray_get(detections, k, &d);
    // libapriltag puts the centre of pixel (0, 0) at (0.5, 0.5); vistask at (0, 0).
    out.push_back(
        {d->id, d->hamming, d->decision_margin, vpImagePoint(d->c[1] - 0.5, d->c[0] - 0.5)});
  }
  apriltag_detections_destroy(detections);
  apriltag_detector_destroy(td);
  f->destroy(tf);
  return out;
}

std::optional<DecodeQuality> match_quality(const std::vector<DecodeQuality>& qualities, int id,
                                           const std::array<vpImagePoint, 4>& corners_px,
                                           double max_distance_px) {
  vpImagePoint centre;
  for (const vpImagePoint& c : corners_px) centre += c * 0.25;
  std::optional<DecodeQuality> best;
  double best_d = max_distance_px;
  for (const DecodeQuality& q : qualities) {
    const double d = vpImagePoint::distance(q.centre_px, centre);
    if (q.id == id && d <= best_d) {
      best = q;
      best_d = d;
    }
  }
  return best;
}

}  // namespace vistask::tools
