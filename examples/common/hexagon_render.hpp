#pragma once
//! \file hexagon_render.hpp
//! The hexagon scene rendered for the reports (robots::ImageRenderer): each marker a disc
//! facing the camera (the gripper's, black, on the end-effector; the bar's, dark grey, in the
//! world) over a checkerboard table in the plane z_w = 0.

#include <string>

#include <visp3/core/vpImage.h>
#include <visp3/core/vpRGBa.h>

#include <vistask/robots/cameras/image_renderer.hpp>
#include <vistask/robots/scenes/hexagon_scene.hpp>

namespace vistask::examples {

//! The view of camera `c` of the scene's rig with the end-effector at wMe.
inline vpImage<vpRGBa> render_hexagon_view(const robots::HexagonScene& scene, std::size_t c,
                                           const vpHomogeneousMatrix& wMe) {
  const robots::Camera& camera = scene.rig.camera(c);
  const vpTranslationVector centre_w = camera.wMc(wMe).getTranslationVector();
  std::vector<robots::DotMarker> dots;
  for (const robots::Marker& m : scene.markers) {
    robots::DotMarker d;
    d.name = m.name;
    d.attachment = m.attachment;
    d.center = m.position;
    const vpTranslationVector towards_w = centre_w - m.position_w(wMe);
    d.normal = m.attachment == robots::Attachment::EndEffector
                   ? vpTranslationVector(wMe.getRotationMatrix().t() * towards_w)
                   : towards_w;
    d.radius_m = 0.004;
    d.grey = m.attachment == robots::Attachment::EndEffector ? 0 : 70;
    dots.push_back(d);
  }
  robots::BackgroundPlane table;
  table.wMp = vpHomogeneousMatrix(scene.params.grasp_w[0], scene.params.grasp_w[1], 0.0, 0, 0, 0);
  table.width = table.height = 2.0;
  table.cell_m = 0.05;
  table.dark_grey = 180;
  table.light_grey = 220;
  robots::ImageRenderer renderer;
  vpImage<vpRGBa> I;
  renderer.render(camera, wMe, dots, {}, table, I);
  return I;
}

}  // namespace vistask::examples
