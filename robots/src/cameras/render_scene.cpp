#include <vistask/robots/cameras/render_scene.hpp>

#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>

#include <apriltag/apriltag.h>
#include <apriltag/tag16h5.h>
#include <apriltag/tag25h9.h>
#include <apriltag/tag36h11.h>

#include <vistask/core/error.hpp>

namespace vistask::robots {
namespace {

bool finite(const vpTranslationVector& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

//! A libapriltag family, destroyed with its own function.
struct FamilyDeleter {
  TagFamily family;
  void operator()(apriltag_family_t* f) const {
    switch (family) {
      case TagFamily::Tag36h11:
        tag36h11_destroy(f);
        break;
      case TagFamily::Tag25h9:
        tag25h9_destroy(f);
        break;
      case TagFamily::Tag16h5:
        tag16h5_destroy(f);
        break;
      default:
        break;  // never created (make_family)
    }
  }
};

std::unique_ptr<apriltag_family_t, FamilyDeleter> make_family(TagFamily family) {
  apriltag_family_t* f = nullptr;
  switch (family) {
    case TagFamily::Tag36h11:
      f = tag36h11_create();
      break;
    case TagFamily::Tag25h9:
      f = tag25h9_create();
      break;
    case TagFamily::Tag16h5:
      f = tag16h5_create();
      break;
    default:
      break;  // no layout (tag_layout)
  }
  return {f, FamilyDeleter{family}};
}

std::string no_layout(TagFamily family) {
  return "family " + to_string(family) +
         " is not drawn by the renderer (it draws tag36h11, tag25h9 and tag16h5)";
}

}  // namespace

void DotMarker::validate() const {
  const std::string who = "DotMarker \"" + name + "\": ";
  if (name.empty()) throw Error("DotMarker: empty name");
  if (!finite(center)) throw Error(who + "center is not finite");
  if (!finite(normal) || !(normal.frobeniusNorm() > 0.0)) {
    throw Error(who + "normal is zero or not finite");
  }
  if (!(radius_m > 0.0) || !std::isfinite(radius_m)) {
    throw Error(who + "radius_m = " + format_value(radius_m) + " is not a positive number");
  }
}

TagLayout tag_layout(TagFamily family) {
  switch (family) {
    case TagFamily::Tag36h11:
      return {10, 8, 587};
    case TagFamily::Tag25h9:
      return {9, 7, 35};
    case TagFamily::Tag16h5:
      return {8, 6, 30};
    default:
      return {};
  }
}

void TagMarker::validate() const {
  const std::string who = "TagMarker " + to_string(family) + " id " + std::to_string(id) + ": ";
  const TagLayout layout = tag_layout(family);
  if (layout.ids == 0) throw Error(who + no_layout(family));
  if (id < 0 || id >= layout.ids) {
    throw Error(who + "id = " + std::to_string(id) + " is outside [0, " +
                std::to_string(layout.ids - 1) + "]");
  }
  if (!(size_m > 0.0) || !std::isfinite(size_m)) {
    throw Error(who + "size_m = " + format_value(size_m) + " is not a positive number");
  }
  if (!pose.isAnHomogeneousMatrix()) throw Error(who + "pose is not a rigid transform");
}

vpHomogeneousMatrix TagMarker::wMt(const vpHomogeneousMatrix& wMe) const {
  return attachment == Attachment::World ? pose : wMe * pose;
}

vpHomogeneousMatrix visp_tag_frame() {
  return vpHomogeneousMatrix(0, 0, 0, M_PI, 0, 0);
}

std::array<vpTranslationVector, 4> tag_corners_t(const TagMarker& tag) {
  const double h = 0.5 * tag.size_m;
  return {vpTranslationVector(-h, h, 0), vpTranslationVector(h, h, 0),
          vpTranslationVector(h, -h, 0), vpTranslationVector(-h, -h, 0)};
}

std::optional<std::array<vpImagePoint, 4>> project_tag_corners(const Camera& camera,
                                                               const vpHomogeneousMatrix& wMe,
                                                               const TagMarker& tag) {
  const vpHomogeneousMatrix cMt = camera.wMc(wMe).inverse() * tag.wMt(wMe);
  const vpCameraParameters& cam = camera.intrinsics;
  std::array<vpImagePoint, 4> corners;
  const auto corners_t = tag_corners_t(tag);
  for (std::size_t k = 0; k < 4; ++k) {
    const vpTranslationVector p =
        cMt.getRotationMatrix() * corners_t[k] + cMt.getTranslationVector();
    if (!(p[2] > 1e-3)) return std::nullopt;
    corners[k].set_uv(cam.get_u0() + cam.get_px() * p[0] / p[2],
                      cam.get_v0() + cam.get_py() * p[1] / p[2]);
  }
  return corners;
}

vpImage<unsigned char> tag_bitmap(TagFamily family, int id) {
  const TagLayout layout = tag_layout(family);
  if (layout.ids == 0) throw Error("tag_bitmap: " + no_layout(family));
  if (id < 0 || id >= layout.ids) {
    throw Error("tag_bitmap: " + to_string(family) + " id = " + std::to_string(id) +
                " is outside [0, " + std::to_string(layout.ids - 1) + "]");
  }
  const auto fam = make_family(family);
  if (!fam || static_cast<int>(fam->ncodes) != layout.ids ||
      fam->total_width != layout.total_cells || fam->width_at_border != layout.black_cells) {
    throw Error("tag_bitmap: libapriltag's " + to_string(family) +
                " does not have the expected layout");
  }
  image_u8_t* im = apriltag_to_image(fam.get(), id);
  vpImage<unsigned char> I(static_cast<unsigned>(im->height), static_cast<unsigned>(im->width));
  for (int r = 0; r < im->height; ++r) {
    for (int c = 0; c < im->width; ++c) I[r][c] = im->buf[r * im->stride + c];
  }
  // libapriltag 3.3 does not export image_u8_destroy(); it is free() of the buffer and
  // of the struct, both allocated by apriltag_to_image() with calloc().
  free(im->buf);
  free(im);
  return I;
}

void BackgroundPlane::validate() const {
  const std::string who = "BackgroundPlane: ";
  if (!(width > 0.0) || !std::isfinite(width)) {
    throw Error(who + "width = " + format_value(width) + " is not a positive number");
  }
  if (!(height > 0.0) || !std::isfinite(height)) {
    throw Error(who + "height = " + format_value(height) + " is not a positive number");
  }
  if (!(cell_m > 0.0) || !std::isfinite(cell_m)) {
    throw Error(who + "cell_m = " + format_value(cell_m) + " is not a positive number");
  }
  if (width / cell_m > 4096.0 || height / cell_m > 4096.0) {
    throw Error(who + "cell_m = " + format_value(cell_m) +
                " gives more than 4096 cells along a side");
  }
  if (dark_grey > light_grey) {
    throw Error(who + "dark_grey = " + std::to_string(dark_grey) +
                " is above light_grey = " + std::to_string(light_grey));
  }
  if (!wMp.isAnHomogeneousMatrix()) throw Error(who + "wMp is not a rigid transform");
}

}  // namespace vistask::robots
