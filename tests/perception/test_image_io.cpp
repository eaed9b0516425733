#include <vistask/perception/image_io.hpp>

#include <cstdio>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <visp3/core/vpXmlParserCamera.h>
#include <visp3/io/vpImageIo.h>

#include <vistask/core/error.hpp>

#include "test_helpers.hpp"

using vistask::perception::testing::error_of;
using vistask::perception::testing::scratch;
using vistask::perception::testing::write_file;
using namespace vistask::perception;
using ::testing::HasSubstr;

namespace {}  // namespace

TEST(ReadGreyImage, RoundTripsAWrittenImage) {
  vpImage<unsigned char> I(3, 4);
  for (unsigned k = 0; k < I.getSize(); ++k) I.bitmap[k] = static_cast<unsigned char>(20 * k);
  const std::string path = scratch("image.pgm");
  vpImageIo::write(I, path);
  const vpImage<unsigned char> J = read_grey_image(path);
  ASSERT_EQ(J.getSize(), I.getSize());
  for (unsigned k = 0; k < I.getSize(); ++k) EXPECT_EQ(J.bitmap[k], I.bitmap[k]);
  std::remove(path.c_str());
}

TEST(ReadGreyImage, MissingFileNamesThePath) {
  const std::string path = scratch("missing.pgm");
  EXPECT_THAT(error_of([&] { read_grey_image(path); }), HasSubstr(path));
}

TEST(ReadGreyImage, MalformedFileNamesThePath) {
  for (const std::string name : {"garbage.pgm", "garbage.png", "garbage.jpg"}) {
    const std::string path = write_file(scratch(name), "this is not an image\n\x01\x02\x03");
    EXPECT_THAT(error_of([&] { read_grey_image(path); }), HasSubstr(path)) << name;
    std::remove(path.c_str());
  }
}

TEST(ReadCameraXml, RoundTripsAFileSavedByViSP) {
  const std::string path = scratch("camera.xml");
  std::remove(path.c_str());  // save() adds to an existing file
  const vpCameraParameters cam(615.25, 612.5, 311.75, 243.125);
  vpXmlParserCamera writer;
  ASSERT_EQ(writer.save(cam, path, "left", 640, 480), vpXmlParserCamera::SEQUENCE_OK);
  const vpCameraParameters read = read_camera_xml(path, "left", 640, 480);
  EXPECT_DOUBLE_EQ(read.get_px(), cam.get_px());
  EXPECT_DOUBLE_EQ(read.get_py(), cam.get_py());
  EXPECT_DOUBLE_EQ(read.get_u0(), cam.get_u0());
  EXPECT_DOUBLE_EQ(read.get_v0(), cam.get_v0());
  EXPECT_EQ(read.get_projModel(), vpCameraParameters::perspectiveProjWithoutDistortion);
  // A camera that is not in the file, or not at that size, names the file and the camera.
  const std::string other = error_of([&] { read_camera_xml(path, "right", 640, 480); });
  EXPECT_THAT(other, HasSubstr(path));
  EXPECT_THAT(other, HasSubstr("'right'"));
  EXPECT_THAT(error_of([&] { read_camera_xml(path, "left", 320, 240); }), HasSubstr("320x240"));
  std::remove(path.c_str());
}

TEST(ReadCameraXml, MissingFileNamesThePathAndCamera) {
  const std::string path = scratch("missing.xml");
  const std::string message = error_of([&] { read_camera_xml(path, "left", 640, 480); });
  EXPECT_THAT(message, HasSubstr(path));
  EXPECT_THAT(message, HasSubstr("'left'"));
}

TEST(ReadCameraXml, MalformedFileNamesThePathAndCamera) {
  for (const std::string content : {"garbage \x01\x02 not xml", "<root><camera><name>left",
                                    "<?xml version=\"1.0\"?><root><camera><name>left</name>"
                                    "<image_width>640</image_width></camera></root>"}) {
    const std::string path = write_file(scratch("malformed.xml"), content);
    const std::string message = error_of([&] { read_camera_xml(path, "left", 640, 480); });
    EXPECT_THAT(message, HasSubstr(path)) << content;
    EXPECT_THAT(message, HasSubstr("'left'")) << content;
    std::remove(path.c_str());
  }
}
