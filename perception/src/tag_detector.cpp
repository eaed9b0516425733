#include <vistask/perception/tag_detector.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include <visp3/core/vpConfig.h>
#include <visp3/core/vpException.h>
#include <visp3/core/vpPoint.h>
#include <visp3/core/vpThetaUVector.h>
#include <visp3/vision/vpPose.h>

#include <vistask/core/error.hpp>

namespace vistask::perception {

namespace {

bool is_known(TagFamily family) {
  switch (family) {
    case TagFamily::Tag36h11:
    case TagFamily::Tag25h9:
    case TagFamily::Tag16h5:
    case TagFamily::TagCircle21h7:
    case TagFamily::TagCircle49h12:
    case TagFamily::TagCustom48h12:
    case TagFamily::TagStandard41h12:
    case TagFamily::TagStandard52h13:
      return true;
  }
  return false;
}

bool is_known(TagPoseMethod method) {
  switch (method) {
    case TagPoseMethod::Homography:
    case TagPoseMethod::HomographyVirtualVs:
    case TagPoseMethod::DementhonVirtualVs:
    case TagPoseMethod::LagrangeVirtualVs:
    case TagPoseMethod::BestResidualVirtualVs:
    case TagPoseMethod::HomographyOrthogonalIteration:
    case TagPoseMethod::PlanarGaussNewton:
      return true;
  }
  return false;
}

bool is_valid(const vpCameraParameters& cam) {
  return cam.get_px() > 0.0 && cam.get_py() > 0.0 && std::isfinite(cam.get_px()) &&
         std::isfinite(cam.get_py()) && std::isfinite(cam.get_u0()) && std::isfinite(cam.get_v0());
}

}  // namespace

bool is_available(TagFamily family) {
  switch (family) {
    case TagFamily::Tag36h11:
    case TagFamily::Tag25h9:
    case TagFamily::Tag16h5:
    case TagFamily::TagCircle21h7:
      return true;
    case TagFamily::TagCircle49h12:
    case TagFamily::TagCustom48h12:
    case TagFamily::TagStandard41h12:
    case TagFamily::TagStandard52h13:
#if defined(VISP_HAVE_APRILTAG_BIG_FAMILY)
      return true;
#else
      return false;
#endif
  }
  return false;
}

vpDetectorAprilTag::vpAprilTagFamily to_visp(TagFamily family) {
  switch (family) {
    case TagFamily::Tag36h11:
      return vpDetectorAprilTag::TAG_36h11;
    case TagFamily::Tag25h9:
      return vpDetectorAprilTag::TAG_25h9;
    case TagFamily::Tag16h5:
      return vpDetectorAprilTag::TAG_16h5;
    case TagFamily::TagCircle21h7:
      return vpDetectorAprilTag::TAG_CIRCLE21h7;
    case TagFamily::TagCircle49h12:
      return vpDetectorAprilTag::TAG_CIRCLE49h12;
    case TagFamily::TagCustom48h12:
      return vpDetectorAprilTag::TAG_CUSTOM48h12;
    case TagFamily::TagStandard41h12:
      return vpDetectorAprilTag::TAG_STANDARD41h12;
    case TagFamily::TagStandard52h13:
      return vpDetectorAprilTag::TAG_STANDARD52h13;
  }
  return vpDetectorAprilTag::TAG_36h11;
}

vpDetectorAprilTag::vpPoseEstimationMethod to_visp(TagPoseMethod method) {
  switch (method) {
    case TagPoseMethod::Homography:
      return vpDetectorAprilTag::HOMOGRAPHY;
    case TagPoseMethod::HomographyVirtualVs:
      return vpDetectorAprilTag::HOMOGRAPHY_VIRTUAL_VS;
    case TagPoseMethod::DementhonVirtualVs:
      return vpDetectorAprilTag::DEMENTHON_VIRTUAL_VS;
    case TagPoseMethod::LagrangeVirtualVs:
      return vpDetectorAprilTag::LAGRANGE_VIRTUAL_VS;
    case TagPoseMethod::BestResidualVirtualVs:
      return vpDetectorAprilTag::BEST_RESIDUAL_VIRTUAL_VS;
    case TagPoseMethod::HomographyOrthogonalIteration:
      return vpDetectorAprilTag::HOMOGRAPHY_ORTHOGONAL_ITERATION;
    case TagPoseMethod::PlanarGaussNewton:
      return vpDetectorAprilTag::HOMOGRAPHY_VIRTUAL_VS;
  }
  return vpDetectorAprilTag::HOMOGRAPHY_VIRTUAL_VS;
}

void TagDetectorParams::validate() const {
  if (!is_known(family)) {
    throw Error("TagDetectorParams: family = " + std::to_string(static_cast<int>(family)) +
                " is not a TagFamily");
  }
  if (!is_available(family)) {
    throw Error("TagDetectorParams: family = " + to_string(family) +
                " is not built into this ViSP (VISP_HAVE_APRILTAG_BIG_FAMILY is off)");
  }
  if (!is_known(pose_method)) {
    throw Error("TagDetectorParams: pose_method = " +
                std::to_string(static_cast<int>(pose_method)) + " is not a TagPoseMethod");
  }
  if (!(tag_size > 0.0) || !std::isfinite(tag_size)) {
    throw Error("TagDetectorParams: tag_size = " + format_value(tag_size) +
                " m is not a positive length");
  }
  if (!(decimation >= 1.0) || !(decimation <= kMaxTagDecimation)) {
    throw Error("TagDetectorParams: decimation = " + format_value(decimation) +
                " is not a number in 1.." + format_value(kMaxTagDecimation));
  }
  if (threads < 1 || threads > kMaxTagThreads) {
    throw Error("TagDetectorParams: threads = " + std::to_string(threads) + " is not in 1.." +
                std::to_string(kMaxTagThreads));
  }
  if (!(flip_ratio >= 1.0) || !std::isfinite(flip_ratio)) {
    throw Error("TagDetectorParams: flip_ratio = " + format_value(flip_ratio) +
                " is not a number >= 1");
  }
  if (!(roi_margin >= 0.0) || !std::isfinite(roi_margin)) {
    throw Error("TagDetectorParams: roi_margin = " + format_value(roi_margin) +
                " is not a number >= 0");
  }
  if (!(roi_margin_px >= 0.0) || !std::isfinite(roi_margin_px)) {
    throw Error("TagDetectorParams: roi_margin_px = " + format_value(roi_margin_px) +
                " px is not a number >= 0");
  }
  if (full_frame_period < 0) {
    throw Error("TagDetectorParams: full_frame_period = " + std::to_string(full_frame_period) +
                " is negative");
  }
  refinement.validate();
}

namespace {
TagDetectorParams validated(const TagDetectorParams& params) {
  params.validate();
  return params;
}
}  // namespace

TagDetector::TagDetector(const TagDetectorParams& params)
    : params_(validated(params)), detector_(to_visp(params.family), to_visp(params.pose_method)) {
  current_decimation_ = static_cast<float>(params_.decimation);
  detector_.setAprilTagQuadDecimate(current_decimation_);
  detector_.setAprilTagNbThreads(params_.threads);
  detector_.setAprilTagPoseEstimationMethod(to_visp(params_.pose_method));
}

const char* to_string(DetectStatus status) {
  switch (status) {
    case DetectStatus::Ok:
      return "Ok";
    case DetectStatus::NoTag:
      return "NoTag";
    case DetectStatus::EmptyImage:
      return "EmptyImage";
    case DetectStatus::InvalidCamera:
      return "InvalidCamera";
    case DetectStatus::ImageTooSmall:
      return "ImageTooSmall";
    case DetectStatus::ImageTooLarge:
      return "ImageTooLarge";
  }
  return "unknown DetectStatus";
}

TagResult TagDetector::detect(const vpImage<unsigned char>& I, const vpCameraParameters& cam) {
  TagResult result;
  detect(I, cam, result);
  return result;
}

namespace {

// The id in a vpDetectorAprilTag message ("36h11 id: 7"), -1 when there is none; reads the
// string in place (std::stoi on a substring would allocate).
int id_of(const std::string& message) {
  const std::size_t at = message.rfind("id: ");
  if (at == std::string::npos) return -1;
  char* end = nullptr;
  const long id = std::strtol(message.c_str() + at + 4, &end, 10);
  if (end == message.c_str() + at + 4 || id < 0 || id > std::numeric_limits<int>::max()) return -1;
  return static_cast<int>(id);
}

void set_alternative(std::optional<PoseCandidate>& alternative, const PoseCandidate& other) {
  if (alternative) {
    alternative->cMt = other.cMt;  // same size: copies in place
    alternative->residual = other.residual;
  } else {
    alternative = other;
  }
}

}  // namespace

const vpImage<unsigned char>& TagDetector::crop(const vpImage<unsigned char>& I, unsigned& i0,
                                                unsigned& j0) {
  // The region rounded out to a 16 px grid of sizes and an 8 px grid of origins: the
  // sizes (and so the views' row tables) repeat from frame to frame, and the origin keeps
  // libapriltag's 4 px threshold tiles on the same pixels at decimation 1 and 2.
  const unsigned H = I.getHeight(), W = I.getWidth();
  auto span = [](double lo, double hi, unsigned n, unsigned& start) {
    const unsigned a = static_cast<unsigned>(std::clamp(std::floor(lo), 0.0, double(n))) / 8 * 8;
    const unsigned b = static_cast<unsigned>(std::clamp(std::ceil(hi), 0.0, double(n)));
    unsigned size = (std::max(b, a + 1) - a + 15) / 16 * 16;
    size = std::min(size, n);
    start = std::min(a, n - size);
    return size;
  };
  const unsigned h = span(roi_i0_, roi_i1_, H, i0), w = span(roi_j0_, roi_j1_, W, j0);
  if (crop_.size() < static_cast<std::size_t>(W) * H) crop_.resize(static_cast<std::size_t>(W) * H);
  for (unsigned i = 0; i < h; ++i)
    std::copy_n(I[i0 + i] + j0, w, crop_.data() + static_cast<std::size_t>(i) * w);
  vpImage<unsigned char>& view = crop_views_[h];
  view.init(crop_.data(), h, w, false);
  return view;
}

std::size_t TagDetector::detect_in(const vpImage<unsigned char>& I, const vpImage<unsigned char>& J,
                                   unsigned i0, unsigned j0, const vpCameraParameters& cam,
                                   TagResult& result, double decimation) {
  std::size_t n = 0;
  if (static_cast<float>(decimation) != current_decimation_) {
    current_decimation_ = static_cast<float>(decimation);
    detector_.setAprilTagQuadDecimate(current_decimation_);
  }
  if (!detector_.detect(J)) return n;
  const std::vector<std::vector<vpImagePoint>>& polygons = detector_.getPolygon();
  const std::vector<std::string>& messages = detector_.getMessage();
  const bool planar = params_.pose_method == TagPoseMethod::PlanarGaussNewton;
  // libapriltag puts the centre of pixel (0, 0) at (0.5, 0.5) and vpDetectorAprilTag
  // passes its corners on unchanged; vistask (and vpCameraParameters) put it at (0, 0).
  // The corners are moved by -0.5 px (and by the crop's origin); ViSP's pose is computed
  // with the principal point moved by +0.5 px (less the origin), which is the same
  // correction seen from the camera model.
  const double du = static_cast<double>(j0) - 0.5, dv = static_cast<double>(i0) - 0.5;
  for (std::size_t k = 0; k < polygons.size() && k < messages.size(); ++k) {
    if (polygons[k].size() != 4) continue;
    if (n == result.tags.size()) result.tags.emplace_back();
    TagDetection& tag = result.tags[n];
    tag.id = id_of(messages[k]);
    for (size_t c = 0; c < 4; ++c) {
      tag.corners_px[c].set_ij(polygons[k][c].get_i() + dv, polygons[k][c].get_j() + du);
    }
    tag.refinement.reset();
    if (params_.refine_corners) {
      tag.refinement = refine_quad_corners(I, tag.corners_px, params_.refinement, workspace_);
    }
    const auto prev = previous_.find(tag.id);
    const vpHomogeneousMatrix* previous = prev == previous_.end() ? nullptr : &prev->second;
    int solutions = 0;
    if (planar) {
      solutions = planar_tag_poses(tag.corners_px, cam, params_.tag_size, first_, second_);
      if (solutions == 0) continue;
    } else {
      // ViSP leaves cMt2 untouched when it finds no second solution: a NaN translation
      // marks that case (right-multiplying by the frame flip keeps the translation).
      second_.cMt.eye();
      second_.cMt[0][3] = std::numeric_limits<double>::quiet_NaN();
      first_.residual = second_.residual = std::numeric_limits<double>::quiet_NaN();
      const vpCameraParameters cam_apriltag(cam.get_px(), cam.get_py(), cam.get_u0() - du,
                                            cam.get_v0() - dv);
      if (!detector_.getPose(k, params_.tag_size, cam_apriltag, first_.cMt, &second_.cMt,
                             &first_.residual, &second_.residual)) {
        continue;
      }
      if (tag.refinement && *tag.refinement == QuadRefinement::Refined) {
        // (Not a comma expression: vpHomogeneousMatrix overloads operator, to fill itself.)
        if (const auto p =
                tag_pose_from_corners(tag.corners_px, cam, params_.tag_size, first_.cMt)) {
          first_ = *p;
        }
        if (std::isfinite(second_.cMt[0][3])) {
          if (const auto p =
                  tag_pose_from_corners(tag.corners_px, cam, params_.tag_size, second_.cMt)) {
            second_ = *p;
          }
        }
      }
      solutions = std::isfinite(second_.cMt[0][3]) ? 2 : 1;
    }
    bool take_second = false, ambiguous = false;
    choose_tag_pose_in_place(first_, solutions == 2 ? &second_ : nullptr, previous,
                             params_.flip_ratio, take_second, ambiguous);
    const PoseCandidate& chosen = take_second ? second_ : first_;
    const PoseCandidate& other = take_second ? first_ : second_;
    tag.cMt = chosen.cMt;
    tag.residual = chosen.residual;
    tag.ambiguous = ambiguous;
    if (solutions == 2 && rotation_angle(first_.cMt, second_.cMt) >= same_solution_angle)
      set_alternative(tag.alternative, other);
    else
      tag.alternative.reset();
    ++n;
  }
  return n;
}

DetectStatus TagDetector::detect(const vpImage<unsigned char>& I, const vpCameraParameters& cam,
                                 TagResult& result) {
  std::size_t n = 0;
  auto finish = [&](DetectStatus status) {
    result.tags.resize(n);
    result.status = status;
    return status;
  };
  if (I.getSize() == 0 || I.bitmap == nullptr) return finish(DetectStatus::EmptyImage);
  // libapriltag crashes on images below 3 px of height as it sees them (after decimation)
  // and asserts above 32767 px of width or height: what it cannot survive is checked here.
  if (I.getWidth() > kMaxTagImageSidePx || I.getHeight() > kMaxTagImageSidePx)
    return finish(DetectStatus::ImageTooLarge);
  if (std::floor(I.getWidth() / params_.decimation) < kMinTagImageSidePx ||
      std::floor(I.getHeight() / params_.decimation) < kMinTagImageSidePx) {
    return finish(DetectStatus::ImageTooSmall);
  }
  if (!is_valid(cam)) return finish(DetectStatus::InvalidCamera);

  const std::size_t tracked = have_roi_ ? tracked_count_ : 0;
  try {
    bool whole = true;
    if (params_.roi_tracking && have_roi_ &&
        (params_.full_frame_period == 0 || calls_since_full_ + 1 < params_.full_frame_period)) {
      unsigned i0 = 0, j0 = 0;
      const vpImage<unsigned char>& J = crop(I, i0, j0);
      const double d =
          params_.full_resolution_retry && tracked_min_side_ < 16.0 * params_.decimation
              ? 1.0
              : params_.decimation;
      if (std::floor(J.getWidth() / d) >= kMinTagImageSidePx &&
          std::floor(J.getHeight() / d) >= kMinTagImageSidePx) {
        n = detect_in(I, J, i0, j0, cam, result, d);
        whole = n < tracked || n == 0;
      }
    }
    if (whole) {
      n = detect_in(I, I, 0, 0, cam, result, params_.decimation);
      if (n == 0 && params_.full_resolution_retry && params_.decimation > 1.0)
        n = detect_in(I, I, 0, 0, cam, result, 1.0);
      calls_since_full_ = 0;
    } else {
      ++calls_since_full_;
    }
  } catch (...) {
    // vpDetectorAprilTag throws only on misuse (getPose without detections), which the
    // checks above exclude, and std::bad_alloc; a per-cycle call reports instead of throwing.
    n = 0;
    have_roi_ = false;
    return finish(DetectStatus::NoTag);
  }
  have_roi_ = n > 0;
  tracked_count_ = n;
  tracked_min_side_ = INFINITY;
  if (n > 0) {
    double i_lo = INFINITY, i_hi = -INFINITY, j_lo = INFINITY, j_hi = -INFINITY, side = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      const TagDetection& tag = result.tags[k];
      for (int c = 0; c < 4; ++c) {
        i_lo = std::min(i_lo, tag.corners_px[c].get_i());
        i_hi = std::max(i_hi, tag.corners_px[c].get_i());
        j_lo = std::min(j_lo, tag.corners_px[c].get_j());
        j_hi = std::max(j_hi, tag.corners_px[c].get_j());
        side =
            std::max(side, vpImagePoint::distance(tag.corners_px[c], tag.corners_px[(c + 1) % 4]));
      }
      auto it = previous_.find(tag.id);
      if (it == previous_.end())
        previous_.emplace(tag.id, tag.cMt);
      else
        it->second = tag.cMt;
    }
    const double m = params_.roi_margin * side + params_.roi_margin_px;
    roi_i0_ = i_lo - m;
    roi_i1_ = i_hi + m + 1;
    roi_j0_ = j_lo - m;
    roi_j1_ = j_hi + m + 1;
    have_roi_ = std::isfinite(roi_i0_ + roi_i1_ + roi_j0_ + roi_j1_);
  }
  return finish(n > 0 ? DetectStatus::Ok : DetectStatus::NoTag);
}

std::optional<PoseCandidate> tag_pose_from_corners(const std::array<vpImagePoint, 4>& corners_px,
                                                   const vpCameraParameters& cam, double tag_size,
                                                   const vpHomogeneousMatrix& cMt_guess) {
  const double h = tag_size / 2, xy[4][2] = {{-h, -h}, {h, -h}, {h, h}, {-h, h}};
  vpPose pose;
  for (int i = 0; i < 4; ++i) {
    vpPoint P(xy[i][0], xy[i][1], 0.0);
    P.set_x((corners_px[i].get_u() - cam.get_u0()) / cam.get_px());
    P.set_y((corners_px[i].get_v() - cam.get_v0()) / cam.get_py());
    pose.addPoint(P);
  }
  vpHomogeneousMatrix cMt = cMt_guess;
  try {
    if (!pose.computePose(vpPose::VIRTUAL_VS, cMt)) return std::nullopt;
  } catch (const vpException&) {
    return std::nullopt;
  }
  for (unsigned i = 0; i < 3; ++i)
    for (unsigned j = 0; j < 4; ++j)
      if (!std::isfinite(cMt[i][j])) return std::nullopt;
  // VVS composes exponential maps and leaves rotations orthonormal to about 1e-5 only;
  // the theta-u round trip gives the nearby rotation.
  cMt.buildFrom(cMt.getTranslationVector(), vpThetaUVector(cMt.getRotationMatrix()));
  return PoseCandidate{cMt, pose.computeResidual(cMt)};
}

void TagDetector::set_previous_pose(int id, const vpHomogeneousMatrix& cMt) {
  previous_[id] = cMt;
}

std::optional<vpHomogeneousMatrix> TagDetector::previous_pose(int id) const {
  const auto it = previous_.find(id);
  if (it == previous_.end()) return std::nullopt;
  return it->second;
}

void TagDetector::reset() {
  previous_.clear();
  have_roi_ = false;
}

}  // namespace vistask::perception
