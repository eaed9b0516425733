#include "tag_render.hpp"

#include <vistask/robots/cameras/camera.hpp>
#include <vistask/robots/cameras/image_renderer.hpp>
#include <vistask/robots/cameras/render_scene.hpp>

namespace vistask::perception::testing {

vpImage<unsigned char> render_tag36h11(int id, double tag_size, const vpHomogeneousMatrix& cMt,
                                       const vpCameraParameters& cam, unsigned width,
                                       unsigned height, unsigned char background,
                                       unsigned /*cell_px*/, unsigned supersampling) {
  // The camera is the world frame; the renderer's tag frame is the document frame, whose
  // pose is cMt with ViSP's tag axes turned back (cMt = cMt_doc * visp_tag_frame()).
  robots::Camera camera;
  camera.name = "test";
  camera.intrinsics = cam;
  camera.width = width;
  camera.height = height;
  camera.mount = robots::Mount::EyeToHand;
  robots::TagMarker tag;
  tag.id = id;
  tag.family = TagFamily::Tag36h11;
  tag.size_m = tag_size;
  tag.attachment = robots::Attachment::World;
  tag.pose = cMt * robots::visp_tag_frame().inverse();
  robots::RenderParams params;
  params.background_grey = background;
  params.supersampling = supersampling;
  robots::ImageRenderer renderer(params);
  vpImage<unsigned char> I;
  renderer.render(camera, vpHomogeneousMatrix(), {}, {tag}, std::nullopt, I);
  return I;
}

}  // namespace vistask::perception::testing
