#pragma once
//! \file cameras/render_scene.hpp
//! What an ImageRenderer draws: circular dot markers, AprilTags as textured squares and a
//! textured background plane, each a value fixed in the world or on the end-effector.

#include <array>
#include <optional>
#include <string>

#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpImagePoint.h>
#include <visp3/core/vpTranslationVector.h>

#include <vistask/core/tag_family.hpp>
#include <vistask/robots/cameras/camera.hpp>
#include <vistask/robots/cameras/marker.hpp>

namespace vistask::robots {

//! A flat circular dot (a disc), seen from both sides.
struct DotMarker {
  //! Feature name, e.g. "gripper_tip".
  std::string name;
  //! Frame of `center` and `normal`.
  Attachment attachment{Attachment::World};
  //! Disc centre in e (EndEffector) or w (World) [m].
  vpTranslationVector center;
  //! Disc normal in the attachment frame; any non-zero length.
  vpTranslationVector normal{0.0, 0.0, 1.0};
  //! Disc radius [m].
  double radius_m{0.01};
  //! Grey level of the disc (a dark dot on a light background by default).
  unsigned char grey{0};

  //! Throws vistask::Error naming the dot and the bad value (empty name, non-finite
  //! centre, zero or non-finite normal, non-positive radius).
  void validate() const;
};

//! Layout of a family's bitmap, in cells.
struct TagLayout {
  //! Cells across the whole bitmap, white border included (10 for 36h11).
  int total_cells{0};
  //! Cells across the black square (8 for 36h11); TagMarker::size_m measures this.
  int black_cells{0};
  //! Number of ids in the family.
  int ids{0};
};

//! The bitmap layout of a family the renderer draws (tag36h11, tag25h9, tag16h5: square
//! tags whose black square is inside a one-cell white border); all zero for the others.
TagLayout tag_layout(TagFamily family);

//! A printed AprilTag. Its frame t has "document" axes: origin at the centre of the tag,
//! x along the bitmap's columns (right), y along its rows (down), z = x × y into the
//! paper, so the printed face looks along -z. This is vpDetectorAprilTag's frame with
//! setZAlignedWithCameraAxis(true); its default frame is t * visp_tag_frame().
struct TagMarker {
  //! Tag id in the family.
  int id{0};
  //! Tag family.
  TagFamily family{TagFamily::Tag36h11};
  //! Side of the black square [m] (what tag detectors call the tag size).
  double size_m{0.05};
  //! Frame of `pose`.
  Attachment attachment{Attachment::World};
  //! xMt: the tag frame in the attachment frame (wMt or eMt).
  vpHomogeneousMatrix pose;

  //! Throws vistask::Error naming the bad value (id outside the family, non-positive
  //! size, non-rigid pose).
  void validate() const;
  //! wMt given the end-effector pose wMe.
  vpHomogeneousMatrix wMt(const vpHomogeneousMatrix& wMe) const;
};

//! Pose of vpDetectorAprilTag's default tag frame (x right, y up, z out of the printed
//! face) in the document frame t of TagMarker: a rotation of π about x. A detector pose
//! cMo estimates cMt * visp_tag_frame().
vpHomogeneousMatrix visp_tag_frame();

//! The four corners of the black square in the tag frame t [m], in the order
//! vpDetectorAprilTag reports them: bottom-left, bottom-right, top-right, top-left of the
//! upright bitmap, i.e. (-s/2, s/2), (s/2, s/2), (s/2, -s/2), (-s/2, -s/2) for s = size_m.
std::array<vpTranslationVector, 4> tag_corners_t(const TagMarker& tag);

//! The four corners of the black square in pixels, in the order of tag_corners_t (and of
//! vpDetectorAprilTag::getPolygon), by the pinhole model of `camera` (integer pixel
//! coordinates are pixel centres). Empty when a corner lies within 1 mm of the camera
//! plane or behind it. Never throws.
//! Note: vpDetectorAprilTag (ViSP 3.5) reports libapriltag's corners unchanged, and
//! libapriltag centres pixel (0, 0) at (0.5, 0.5): its corners read these + (0.5, 0.5) px
//! (perception::TagDetector removes that half pixel).
//! Subtract the half pixel from detected corners, or give the detector intrinsics with
//! u0 + 0.5, v0 + 0.5, for a pose consistent with the camera model.
std::optional<std::array<vpImagePoint, 4>> project_tag_corners(const Camera& camera,
                                                               const vpHomogeneousMatrix& wMe,
                                                               const TagMarker& tag);

//! The tag's bitmap from libapriltag, white border included (total_cells squared, one
//! pixel per cell, 0 or 255). Throws vistask::Error when the renderer does not draw the
//! family (tag_layout) or the id is outside it.
vpImage<unsigned char> tag_bitmap(TagFamily family, int id);

//! How a background plane is textured.
enum class BackgroundTexture {
  Checkerboard,  //!< squares of side `cell_m`, dark at the (-width/2, -height/2) corner
  Noise,         //!< seeded uniform grey levels on a grid of pitch `cell_m`, bilinear
};

//! A textured rectangle in the world, drawn before every marker. Its frame p has the
//! rectangle in its z = 0 plane, centred on the origin, width along x, height along y.
struct BackgroundPlane {
  //! Pose of the plane frame in the world.
  vpHomogeneousMatrix wMp;
  //! Extent along x of p [m].
  double width{1.0};
  //! Extent along y of p [m].
  double height{1.0};
  //! Texture kind.
  BackgroundTexture texture{BackgroundTexture::Checkerboard};
  //! Checkerboard square side or noise grid pitch [m].
  double cell_m{0.05};
  //! Darkest grey level of the texture.
  unsigned char dark_grey{70};
  //! Lightest grey level of the texture.
  unsigned char light_grey{180};
  //! Seed of the noise texture (the texture is a function of the seed only).
  unsigned seed{1};

  //! Throws vistask::Error naming the bad value (non-positive extent or cell, more than
  //! 4096 cells along a side, dark_grey above light_grey, non-rigid pose).
  void validate() const;
};

}  // namespace vistask::robots
