#pragma once
//! \file tag_detector.hpp
//! AprilTag detection and tag pose through ViSP's vpDetectorAprilTag, with the choice
//! between the two pose solutions of a nearly fronto-parallel tag made from the previous
//! pose of the same tag.
//!
//! Tag frame `t` (ViSP 3.5's default, vpDetectorAprilTag::setZAlignedWithCameraAxis(false);
//! pinned by tests/perception/test_tag_detector.cpp on rendered tags of known pose):
//! - origin at the centre of the tag's black square, the square lies in the plane z = 0;
//! - looking at the tag the way it is printed (the bitmap of apriltag_to_image() with its
//!   row 0 at the top), x points right, y points up, and z points out of the tag, towards
//!   the viewer. A tag squarely facing the camera and upright in the image therefore has
//!   cRt = diag(1, -1, -1), a rotation of pi about x, not the identity;
//! - with s = TagDetectorParams::tag_size, the corners are, in this order, the images of
//!   corners_px[0] = (-s/2, -s/2, 0) bottom-left, [1] = (s/2, -s/2, 0) bottom-right,
//!   [2] = (s/2, s/2, 0) top-right, [3] = (-s/2, s/2, 0) top-left: counter-clockwise as
//!   seen in the image (u right, v down), starting at the printed tag's bottom-left.
//!
//! Pixel convention of the corners: libapriltag puts pixel centres at +0.5 and ViSP passes
//! its corners on unchanged, so they sit +0.5 px in u and v against vistask's convention
//! (docs/frames.md: the top-left pixel centre is (0, 0); measured on rendered tags:
//! (0.500, 0.498) px on average). TagDetector corrects this: corners_px are in vistask's
//! convention, and cMt is estimated with the principal point moved by the same half pixel.
//! (Corners read directly from vpDetectorAprilTag, as in ViSP's own ground-truth files,
//! are the uncorrected ones.)

#include <array>
#include <map>
#include <optional>
#include <vector>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpImagePoint.h>
#include <visp3/detection/vpDetectorAprilTag.h>

#include <vistask/core/tag_family.hpp>
#include <vistask/perception/quad_refinement.hpp>
#include <vistask/perception/tag_pose_choice.hpp>

namespace vistask::perception {

//! Tag pose estimation methods (vpDetectorAprilTag::vpPoseEstimationMethod).
enum class TagPoseMethod {
  Homography,                     //!< HOMOGRAPHY: pose from the homography
  HomographyVirtualVs,            //!< HOMOGRAPHY_VIRTUAL_VS: homography, refined by VVS
  DementhonVirtualVs,             //!< DEMENTHON_VIRTUAL_VS: Dementhon, refined by VVS
  LagrangeVirtualVs,              //!< LAGRANGE_VIRTUAL_VS: Lagrange, refined by VVS
  BestResidualVirtualVs,          //!< BEST_RESIDUAL_VIRTUAL_VS: the best of the above, by VVS
  HomographyOrthogonalIteration,  //!< HOMOGRAPHY_ORTHOGONAL_ITERATION: homography, then OI
  //! vistask's planar_tag_poses() (tag_pose_choice.hpp) on the final corners: the
  //! homography's pose and its mirrored solution, each refined by Levenberg-Marquardt on
  //! the corners' reprojection error (the minimum VIRTUAL_VS reaches), without ViSP's
  //! getPose() and without allocating. The default.
  PlanarGaussNewton,
};

//! Whether a family is available in the ViSP this was built against.
bool is_available(TagFamily family);

//! The vpDetectorAprilTag value of a family.
vpDetectorAprilTag::vpAprilTagFamily to_visp(TagFamily family);
//! The vpDetectorAprilTag value of a pose method (PlanarGaussNewton, which ViSP does not
//! run: HOMOGRAPHY_VIRTUAL_VS, the ViSP method reaching the same minimum).
vpDetectorAprilTag::vpPoseEstimationMethod to_visp(TagPoseMethod method);

//! Configuration of a TagDetector.
struct TagDetectorParams {
  //! Tag family.
  TagFamily family{TagFamily::Tag36h11};
  //! Side of the tag's black square [m] (without the white border).
  double tag_size{0.1};
  //! Pose estimation method.
  TagPoseMethod pose_method{TagPoseMethod::PlanarGaussNewton};
  //! Quad decimation of the detector (1 to kMaxTagDecimation; 1 is full resolution,
  //! faster above). An image is detected only when it keeps at least kMinTagImageSidePx
  //! in width and height once divided by it (TagDetector::detect). The default 2 finds
  //! quads on the half-resolution image and fits their edges on the full one
  //! (libapriltag's refine_edges); with refine_corners the corners are as accurate as at
  //! 1, and the range it loses is in docs/performance.md ("Tag detection").
  double decimation{2.0};
  //! When a whole-image pass at a decimation above 1 finds no tag, retry the image at
  //! decimation 1 in the same call: the range of decimation 1 (a small far tag) at the
  //! cost of two passes on images without a tag. With tracking, a region whose smallest
  //! tag side is below 16 decimation px is searched at decimation 1 as well.
  bool full_resolution_retry{true};
  //! Number of detector threads (1 to kMaxTagThreads).
  int threads{1};
  //! Tracking: once tags were found, the next detect() looks only in the bounding box of
  //! their corners grown by roi_margin times the largest tag side plus roi_margin_px on
  //! each side, and falls back to the whole image (the same call) when it finds fewer
  //! tags than the previous call did. A tag appearing outside that box is found at the
  //! next whole-image pass: every full_frame_period-th call (0: only on fallback).
  bool roi_tracking{true};
  double roi_margin{0.25};
  double roi_margin_px{16.0};
  int full_frame_period{30};
  //! Two pose solutions are ambiguous when the larger residual is at most flip_ratio times
  //! the smaller one (>= 1).
  double flip_ratio{10.0};
  //! Refine the detector's corners from the black square's edges (quad_refinement.hpp)
  //! and re-estimate both pose solutions from the refined corners by ViSP's virtual
  //! visual servoing (vpPose::VIRTUAL_VS), each started from the detector's solution.
  bool refine_corners{true};
  QuadRefinementParams refinement;

  //! Throws vistask::Error naming the bad value (family not available, tag_size not
  //! positive, decimation not in 1..kMaxTagDecimation, threads not in 1..kMaxTagThreads,
  //! flip_ratio below 1, roi_margin or roi_margin_px negative, full_frame_period
  //! negative, non-finite values).
  void validate() const;
};

//! Smallest width and height [px] of the image that libapriltag sees (after decimation):
//! it crashes below 3 px of height; the smallest tag with its white border, 16h5 at one
//! pixel per cell, is 8 px wide.
constexpr unsigned kMinTagImageSidePx = 8;
//! Largest width and height [px] of an image given to libapriltag (it asserts below 32768).
constexpr unsigned kMaxTagImageSidePx = 32767;
//! Largest quad decimation: 4096 leaves no image of at most kMaxTagImageSidePx wide
//! enough, so anything above it is a mistake.
constexpr double kMaxTagDecimation = 4096.0;
//! Largest number of detector threads.
constexpr int kMaxTagThreads = 256;

//! One detected tag.
struct TagDetection {
  //! Tag id in its family.
  int id{-1};
  //! Corners in the image [px], in the order of the tag frame convention above.
  std::array<vpImagePoint, 4> corners_px;
  //! Pose of the tag in the camera frame.
  vpHomogeneousMatrix cMt;
  //! Reprojection residual of cMt (vpPose::computeResidual: sum over the 4 corners of the
  //! squared error in normalised image coordinates).
  double residual{0.0};
  //! True when both pose solutions reproject within flip_ratio of each other (the
  //! fronto-parallel flip); cMt is then the one closest in rotation to this tag's previous
  //! pose, if any, else the one with the lower residual.
  bool ambiguous{false};
  //! The other pose solution, when ViSP gives a distinct one.
  std::optional<PoseCandidate> alternative;
  //! What corner refinement did (TooSmall and the like: the detector's corners are kept).
  std::optional<QuadRefinement> refinement;
};

//! Outcome of a detection.
enum class DetectStatus {
  Ok,             //!< at least one tag
  NoTag,          //!< no tag in the image
  EmptyImage,     //!< the image has no pixel
  InvalidCamera,  //!< focal lengths not positive or intrinsics not finite
  ImageTooSmall,  //!< below kMinTagImageSidePx in width or height once decimated
  ImageTooLarge,  //!< above kMaxTagImageSidePx in width or height
};

//! The name of a status ("Ok", "ImageTooSmall", ...).
const char* to_string(DetectStatus status);

//! Result of TagDetector::detect.
struct TagResult {
  //! Outcome.
  DetectStatus status{DetectStatus::NoTag};
  //! Detected tags, in the detector's order; empty unless status is Ok.
  std::vector<TagDetection> tags;
};

//! The pose of a tag of side tag_size [m] from its corners (vistask's pixel convention,
//! the tag frame's corner order above) by ViSP's virtual visual servoing
//! (vpPose::VIRTUAL_VS) started from cMt_guess, with vpPose's residual; nullopt when VVS
//! fails. Never throws.
std::optional<PoseCandidate> tag_pose_from_corners(const std::array<vpImagePoint, 4>& corners_px,
                                                   const vpCameraParameters& cam, double tag_size,
                                                   const vpHomogeneousMatrix& cMt_guess);

//! AprilTag detector that remembers the last pose of each tag id to resolve pose
//! ambiguities. The state is that memory only; the configuration is fixed.
class TagDetector {
 public:
  //! Validates the parameters (throws vistask::Error).
  explicit TagDetector(const TagDetectorParams& params);

  //! Detects the tags in a grey image seen by a camera with intrinsics `cam` (used
  //! without distortion) and estimates their poses; remembers each tag's chosen pose.
  //! Never throws. An image is detected when width / decimation and height / decimation
  //! are both at least kMinTagImageSidePx and width and height at most
  //! kMaxTagImageSidePx; otherwise the status says which bound it misses.
  TagResult detect(const vpImage<unsigned char>& I, const vpCameraParameters& cam);
  //! The same into `result` (its status is also returned), reusing its storage: with
  //! PlanarGaussNewton, once a sequence has been seen for a few frames (the same number of
  //! tags, each region-of-interest height seen once) vistask allocates nothing here;
  //! vpDetectorAprilTag still does (a polygon per tag) and libapriltag mallocs its
  //! working images (docs/performance.md, "Tag detection").
  DetectStatus detect(const vpImage<unsigned char>& I, const vpCameraParameters& cam,
                      TagResult& result);
  //! Forgets the tracked region: the next detect() searches the whole image.
  void reset_tracking() { have_roi_ = false; }

  //! Sets the previous pose of tag `id` (for instance predicted from the robot's motion).
  void set_previous_pose(int id, const vpHomogeneousMatrix& cMt);
  //! The remembered pose of tag `id`, if it has been seen or set.
  std::optional<vpHomogeneousMatrix> previous_pose(int id) const;
  //! Forgets all previous poses and the tracked region.
  void reset();
  //! The parameters.
  const TagDetectorParams& params() const { return params_; }

 private:
  // Runs the detector on J, whose pixel (0, 0) is pixel (i0, j0) of I, and appends the
  // tags to result from index 0 at `decimation`; returns their count.
  std::size_t detect_in(const vpImage<unsigned char>& I, const vpImage<unsigned char>& J,
                        unsigned i0, unsigned j0, const vpCameraParameters& cam, TagResult& result,
                        double decimation);
  // The crop of I to the tracked region, in a view of crop_ (one per height seen).
  const vpImage<unsigned char>& crop(const vpImage<unsigned char>& I, unsigned& i0, unsigned& j0);

  TagDetectorParams params_;
  vpDetectorAprilTag detector_;
  std::map<int, vpHomogeneousMatrix> previous_;
  QuadRefinementWorkspace workspace_;
  PoseCandidate first_, second_;  // planar_tag_poses() output
  // Tracked region [i0, i1) x [j0, j1) of the last image with tags.
  bool have_roi_{false};
  double roi_i0_{0}, roi_i1_{0}, roi_j0_{0}, roi_j1_{0};
  int calls_since_full_{0};
  std::size_t tracked_count_{0};  // tags found by the last call
  double tracked_min_side_{0};    // smallest tag side [px] found by the last call
  float current_decimation_{0};   // the decimation the detector is set to
  std::vector<unsigned char> crop_;
  std::map<unsigned, vpImage<unsigned char>> crop_views_;
};

}  // namespace vistask::perception
