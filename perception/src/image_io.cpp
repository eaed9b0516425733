#include <vistask/perception/image_io.hpp>

#include <exception>
#include <fstream>

#include <visp3/core/vpXmlParserCamera.h>
#include <visp3/io/vpImageIo.h>

#include <vistask/core/error.hpp>

namespace vistask::perception {

namespace {
// vpImageIo and vpXmlParserCamera report a missing file in several ways (exception,
// error code, a message on stderr); checking first gives one clear message.
bool is_readable(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  return file.good();
}
}  // namespace

vpImage<unsigned char> read_grey_image(const std::string& path) {
  if (!is_readable(path)) throw Error("read_grey_image: cannot open '" + path + "'");
  vpImage<unsigned char> I;
  try {
    vpImageIo::read(I, path);
  } catch (const std::exception& e) {
    throw Error("read_grey_image: cannot read '" + path + "' as an image: " + e.what());
  }
  if (I.getSize() == 0) throw Error("read_grey_image: '" + path + "' holds an empty image");
  return I;
}

vpCameraParameters read_camera_xml(const std::string& path, const std::string& camera_name,
                                   unsigned width, unsigned height) {
  const std::string what = "read_camera_xml: camera '" + camera_name + "' in '" + path + "'";
  if (!is_readable(path)) throw Error(what + ": cannot open the file");
  vpCameraParameters cam;
  int status = vpXmlParserCamera::SEQUENCE_ERROR;
  try {
    vpXmlParserCamera parser;
    status = parser.parse(cam, path, camera_name,
                          vpCameraParameters::perspectiveProjWithoutDistortion, width, height);
  } catch (const std::exception& e) {
    throw Error(what + ": malformed XML: " + e.what());
  }
  if (status != vpXmlParserCamera::SEQUENCE_OK) {
    throw Error(what + " (" + std::to_string(width) + "x" + std::to_string(height) +
                "): not found or malformed");
  }
  if (!(cam.get_px() > 0.0) || !(cam.get_py() > 0.0)) {
    throw Error(what + ": focal lengths px = " + std::to_string(cam.get_px()) +
                ", py = " + std::to_string(cam.get_py()) + " are not positive");
  }
  return cam;
}

}  // namespace vistask::perception
