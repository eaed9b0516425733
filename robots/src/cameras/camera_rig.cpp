#include <vistask/robots/cameras/camera_rig.hpp>

#include <cmath>
#include <set>
#include <string>
#include <utility>

#include <visp3/core/vpMeterPixelConversion.h>

#include <vistask/core/error.hpp>

namespace vistask::robots {

CameraRig::CameraRig(std::vector<Camera> cameras, double z_min)
    : cameras_(std::move(cameras)), z_min_(z_min) {
  if (!(z_min_ > 0.0) || !std::isfinite(z_min_)) {
    throw Error("CameraRig: z_min = " + std::to_string(z_min_) + " m is not positive");
  }
  std::set<std::string> names;
  for (const Camera& c : cameras_) {
    c.validate();
    if (!names.insert(c.name).second)
      throw Error("CameraRig: duplicate camera name \"" + c.name + "\"");
  }
}

tasks::Views CameraRig::project(const vpHomogeneousMatrix& wMe, const std::vector<Marker>& markers,
                                NoiseSource* noise) const {
  tasks::Views views(cameras_.size());
  std::vector<vpTranslationVector> points_w;
  points_w.reserve(markers.size());
  for (const Marker& m : markers) points_w.push_back(m.position_w(wMe));

  for (std::size_t k = 0; k < cameras_.size(); ++k) {
    const Camera& cam = cameras_[k];
    const vpHomogeneousMatrix cMw = cam.wMc(wMe).inverse();
    const vpRotationMatrix cRw = cMw.getRotationMatrix();
    const vpTranslationVector ctw = cMw.getTranslationVector();
    for (std::size_t m = 0; m < markers.size(); ++m) {
      const vpTranslationVector p_c = cRw * points_w[m] + ctw;
      if (!(p_c[2] > z_min_)) continue;
      vpImagePoint p_px;
      vpMeterPixelConversion::convertPoint(cam.intrinsics, p_c[0] / p_c[2], p_c[1] / p_c[2], p_px);
      if (noise != nullptr) p_px = noise->perturb(p_px);
      const double u = p_px.get_u(), v = p_px.get_v();
      if (u >= 0.0 && u < cam.width && v >= 0.0 && v < cam.height) {
        views[k].set(markers[m].name, p_px);
      }
    }
  }
  return views;
}

}  // namespace vistask::robots
