#include <vistask/perception/image_io.hpp>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <jpeglib.h>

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

// ---- hostile and malformed images: each refused with a message naming the problem ------

namespace {

std::string pgm(unsigned width, unsigned height, const std::string& raster,
                const std::string& magic = "P5", unsigned maxval = 255) {
  return magic + "\n" + std::to_string(width) + " " + std::to_string(height) + "\n" +
         std::to_string(maxval) + "\n" + raster;
}

// The message of decode_grey_image on `bytes`, which must name the buffer.
std::string decode_error(const std::string& bytes) {
  const std::string message = error_of([&] { decode_grey_image(bytes, "buffer"); });
  EXPECT_THAT(message, HasSubstr("'buffer'"));
  return message;
}

vpImage<unsigned char> seeded_image(unsigned width, unsigned height, unsigned seed) {
  vpImage<unsigned char> I(height, width);
  std::mt19937 rng(seed);
  for (unsigned k = 0; k < I.getSize(); ++k) I.bitmap[k] = static_cast<unsigned char>(rng());
  return I;
}

vpImage<vpRGBa> seeded_colour_image(unsigned width, unsigned height, unsigned seed) {
  vpImage<vpRGBa> C(height, width);
  std::mt19937 rng(seed);
  for (unsigned k = 0; k < C.getSize(); ++k)
    C.bitmap[k] = vpRGBa(static_cast<unsigned char>(rng()), static_cast<unsigned char>(rng()),
                         static_cast<unsigned char>(rng()), 255);
  return C;
}

void expect_same_pixels(const vpImage<unsigned char>& a, const vpImage<unsigned char>& b,
                        const std::string& what) {
  ASSERT_EQ(a.getWidth(), b.getWidth()) << what;
  ASSERT_EQ(a.getHeight(), b.getHeight()) << what;
  unsigned differ = 0;
  for (unsigned k = 0; k < a.getSize(); ++k) differ += a.bitmap[k] != b.bitmap[k];
  EXPECT_EQ(differ, 0u) << what;
}

}  // namespace

TEST(ReadGreyImage, MatchesViSPsReaderOnValidFiles) {
  // ViSP's readers stay the reference on the files they read correctly: same size, same
  // pixels, for grey and colour files of odd sizes (JPEG is decoded to grey by libjpeg in
  // both).
  const std::vector<std::pair<std::string, bool>> kinds{{".pgm", false}, {".ppm", true},
                                                        {".png", false}, {".png", true},
                                                        {".jpg", false}, {".jpg", true}};
  for (const auto& [w, h] : {std::pair<unsigned, unsigned>{1, 1}, {37, 53}, {640, 480}}) {
    for (const auto& [ext, colour] : kinds) {
      const std::string path =
          scratch(std::to_string(w) + "x" + std::to_string(h) + (colour ? "_rgb" : "_grey") + ext);
      if (colour)
        vpImageIo::write(seeded_colour_image(w, h, w * h), path);
      else
        vpImageIo::write(seeded_image(w, h, w + h), path);
      vpImage<unsigned char> reference;
      vpImageIo::read(reference, path);
      expect_same_pixels(read_grey_image(path), reference, path);
      std::remove(path.c_str());
    }
  }
}

namespace {

// A progressive grey JPEG of I, by libjpeg (ViSP writes baseline JPEG only).
std::string progressive_jpeg(const vpImage<unsigned char>& I) {
  jpeg_compress_struct cinfo{};
  jpeg_error_mgr errors{};
  cinfo.err = jpeg_std_error(&errors);
  jpeg_create_compress(&cinfo);
  unsigned char* buffer = nullptr;
  unsigned long size = 0;
  jpeg_mem_dest(&cinfo, &buffer, &size);
  cinfo.image_width = I.getWidth();
  cinfo.image_height = I.getHeight();
  cinfo.input_components = 1;
  cinfo.in_color_space = JCS_GRAYSCALE;
  jpeg_set_defaults(&cinfo);
  jpeg_set_quality(&cinfo, 90, TRUE);
  jpeg_simple_progression(&cinfo);
  jpeg_start_compress(&cinfo, TRUE);
  while (cinfo.next_scanline < cinfo.image_height) {
    JSAMPROW row = const_cast<unsigned char*>(I[cinfo.next_scanline]);
    jpeg_write_scanlines(&cinfo, &row, 1);
  }
  jpeg_finish_compress(&cinfo);
  jpeg_destroy_compress(&cinfo);
  std::string bytes(reinterpret_cast<const char*>(buffer), size);
  std::free(buffer);
  return bytes;
}

}  // namespace

TEST(ReadGreyImage, ReadsProgressiveJpegAsViSPDoes) {
  const std::string path =
      write_file(scratch("progressive.jpg"), progressive_jpeg(seeded_image(64, 48, 5)));
  vpImage<unsigned char> reference;
  vpImageIo::read(reference, path);
  expect_same_pixels(read_grey_image(path), reference, path);
  std::remove(path.c_str());
}

TEST(ReadGreyImage, ReadsTheSampleTagImagesOfTheRepository) {
  for (const std::string name : {"tag36h11_0_100x100.pgm", "tag36h11_0_100x100.png"}) {
    const std::string path = std::string(VISTASK_TEST_DATA_DIR) + "/" + name;
    vpImage<unsigned char> reference;
    vpImageIo::read(reference, path);
    expect_same_pixels(read_grey_image(path), reference, name);
  }
}

TEST(ReadGreyImage, PgmHeadersWithCommentsMaxvalsAndSixteenBits) {
  // Comments anywhere in the header; maxval 15 scaled to 0..255; 16-bit samples, big-endian.
  const vpImage<unsigned char> I =
      decode_grey_image("P5 # a comment\n2 # another\n1\n15\n\x0f\x05", "comments");
  ASSERT_EQ(I.getWidth(), 2u);
  ASSERT_EQ(I.getHeight(), 1u);
  EXPECT_EQ(I[0][0], 255);
  EXPECT_EQ(I[0][1], 85);
  const vpImage<unsigned char> J =
      decode_grey_image(pgm(2, 1, std::string("\xff\xff\x80\x00", 4), "P5", 65535), "sixteen bits");
  EXPECT_EQ(J[0][0], 255);
  EXPECT_EQ(J[0][1], 128);
  // Bytes after the raster (a second image of the Netpbm stream) are not read.
  EXPECT_EQ(decode_grey_image(pgm(1, 1, "\x07 trailing"), "trailing")[0][0], 7);
}

TEST(ReadGreyImage, PgmWithOneExtraHeaderTokenIsTruncatedNotAHang) {
  // 13 bytes on which ViSP's reader hangs: width 4, height 4, maxval 4, and "255\n" as the
  // raster, 4 of the 16 bytes it needs.
  const std::string message = decode_error("P5\n4 4\n4 255\n");
  EXPECT_THAT(message, HasSubstr("raster is truncated"));
  EXPECT_THAT(message, HasSubstr("needs 16"));
}

TEST(ReadGreyImage, PgmDeclaringMoreThanItHoldsIsRefusedBeforeAllocation) {
  // 65536 x 65537 holding 65536 bytes: ViSP returns an image larger than its buffer.
  EXPECT_THAT(decode_error(pgm(65536, 65537, std::string(65536, '\0'))),
              HasSubstr("65536 x 65537 px, a side above the limit of 32767 px"));
  // Within the side limit, above the pixel count: refused without reading the raster.
  EXPECT_THAT(decode_error(pgm(32767, 32767, "")), HasSubstr("above the limit of 67108864 pixels"));
  // Within the limits, but the raster is short.
  EXPECT_THAT(decode_error(pgm(1000, 1000, std::string(999999, '\0'))),
              HasSubstr("999999 bytes after the header"));
  EXPECT_THAT(decode_error(pgm(40000, 3, std::string(120000, '\0'))),
              HasSubstr("40000 x 3 px, a side above the limit"));
  EXPECT_THAT(decode_error(pgm(3, 40000, std::string(120000, '\0'))),
              HasSubstr("3 x 40000 px, a side above the limit"));
}

TEST(ReadGreyImage, TruncatedAndInconsistentPgmHeaders) {
  // Each header cut or broken where ViSP's reader segfaults or misreads.
  const std::vector<std::pair<std::string, std::string>> cases{
      {"P5", "the header ends before the width"},
      {"P5\n", "the header ends before the width"},
      {"P5\n100", "the header ends after the width"},
      {"P5\n100 ", "the header ends before the height"},
      {"P5\n100 100", "the header ends after the height"},
      {"P5\n100 100\n", "the header ends before the maxval"},
      {"P5\n100 100\n255", "the header ends after the maxval"},
      {"P5100 100\n255\n", "no whitespace before the width"},
      {"P5\n-4 4\n255\n", "the width is not a number: '-'"},
      {"P5\n4x4\n255\n", "the width is followed by 'x'"},
      {"P5\n4 4\n255#\n", "the maxval is not followed by one whitespace byte"},
      {"P5\n4 abc\n255\n", "the height is not a number: 'a'"},
      {"P5\n0 4\n255\n", "0 x 4 px, it has no pixel"},
      {"P5\n4 0\n255\n", "4 x 0 px, it has no pixel"},
      {"P5\n1 1\n0\nx", "maxval 0 is not in 1..65535"},
      {"P5\n1 1\n65536\nxx", "maxval 65536 is not in 1..65535"},
      {"P5\n99999999999999999999 1\n255\n", "the width has too many digits"},
      {"P5\n4294967297 1\n255\n", "a side above the limit"},
      {"P5\n2 1\n4\n\x01\x05", "sample 5 of pixel (1, 0) is above maxval 4"},
      {"P6\n2 2\n255\n\x01\x02\x03", "PPM (P6): the raster is truncated"},
      {"P2\n1 1\n255\n7", "P2 is not supported"},
      {"\x89PNG", "not a PGM, PPM, PNG or JPEG image"},
      {"GIF89a", "starts with bytes 47 49 46 38"},
      {"", "the file is empty"},
  };
  for (const auto& [bytes, problem] : cases)
    EXPECT_THAT(decode_error(bytes), HasSubstr(problem)) << bytes;
}

TEST(ReadGreyImage, PngDimensionsAreCheckedBeforeDecoding) {
  const std::string path = scratch("small.png");
  vpImageIo::write(seeded_image(37, 53, 3), path);
  std::string png;
  {
    std::ifstream file(path, std::ios::binary);
    png.assign(std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>());
  }
  std::remove(path.c_str());
  ASSERT_EQ(decode_grey_image(png, "png").getWidth(), 37u);
  // IHDR width and height are bytes 16..23, big-endian: 40000 x 53, then 30000 x 30000.
  std::string wide = png;
  wide[16] = 0, wide[17] = 0, wide[18] = static_cast<char>(0x9c), wide[19] = 0x40;
  EXPECT_THAT(decode_error(wide), HasSubstr("PNG: the image is 40000 x 53 px, a side above"));
  std::string large = wide;
  large[18] = 0x75, large[19] = 0x30;
  large[20] = 0, large[21] = 0, large[22] = 0x75, large[23] = 0x30;
  EXPECT_THAT(decode_error(large), HasSubstr("30000 x 30000 px = 900000000 pixels, above"));
  // Within the limits but inconsistent: libpng's own message (here, the IHDR checksum).
  std::string other = png;
  other[19] = 38;
  EXPECT_THAT(decode_error(other), HasSubstr("PNG: IHDR: CRC error"));
  EXPECT_THAT(decode_error(png.substr(0, 30)), HasSubstr("ends inside the IHDR chunk"));
  EXPECT_THAT(decode_error(png.substr(0, png.size() / 2)), HasSubstr("PNG: the file is truncated"));
  std::string not_ihdr = png;
  not_ihdr[12] = 'X';
  EXPECT_THAT(decode_error(not_ihdr), HasSubstr("the first chunk is not a 13-byte IHDR"));
}

TEST(ReadGreyImage, JpegErrorsNameTheProblem) {
  const std::string path = scratch("small.jpg");
  vpImageIo::write(seeded_image(64, 48, 4), path);
  std::string jpg;
  {
    std::ifstream file(path, std::ios::binary);
    jpg.assign(std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>());
  }
  std::remove(path.c_str());
  ASSERT_EQ(decode_grey_image(jpg, "jpg").getWidth(), 64u);
  // A premature end: libjpeg would invent the missing pixels; refused.
  EXPECT_THAT(decode_error(jpg.substr(0, jpg.size() / 2)), HasSubstr("JPEG: "));
  // SOF0 declares height then width (2 bytes each) after FF C0, length, precision.
  const std::size_t sof = jpg.find("\xff\xc0");
  ASSERT_NE(sof, std::string::npos);
  std::string wide = jpg;
  wide[sof + 7] = static_cast<char>(0x9c), wide[sof + 8] = 0x40;  // width 40000
  EXPECT_THAT(decode_error(wide), HasSubstr("JPEG: the image is 40000 x 48 px, a side above"));
}

TEST(ReadGreyImage, NotARegularFileOrAboveTheBudget) {
  EXPECT_THAT(error_of([] { read_grey_image(::testing::TempDir()); }),
              HasSubstr("is a directory, not a file"));
  EXPECT_THAT(error_of([] { read_grey_image("/dev/zero"); }),
              HasSubstr("'/dev/zero': is not a regular file"));
  const std::string path = write_file(scratch("budget.pgm"), pgm(10, 10, std::string(100, 'x')));
  ImageLimits limits;
  limits.max_file_bytes = 100;
  EXPECT_THAT(error_of([&] { read_grey_image(path, limits); }),
              HasSubstr("the file holds 113 bytes, above the limit of 100 bytes"));
  limits.max_file_bytes = 113;
  EXPECT_EQ(read_grey_image(path, limits).getSize(), 100u);
  limits.max_side_px = 9;
  EXPECT_THAT(error_of([&] { read_grey_image(path, limits); }),
              HasSubstr("a side above the limit of 9 px"));
  limits.max_side_px = 10;
  limits.max_pixels = 99;
  EXPECT_THAT(error_of([&] { read_grey_image(path, limits); }),
              HasSubstr("100 pixels, above the limit of 99 pixels"));
  std::remove(path.c_str());
}

TEST(ImageLimits, ValidateNamesTheBadValue) {
  ImageLimits limits;
  limits.max_pixels = 0;
  EXPECT_THAT(error_of([&] { limits.validate(); }), HasSubstr("max_pixels = 0"));
  limits = ImageLimits{};
  limits.max_side_px = 70000;
  EXPECT_THAT(error_of([&] { decode_grey_image("P5", "x", limits); }),
              HasSubstr("max_side_px = 70000"));
  limits = ImageLimits{};
  limits.max_file_bytes = 0;
  EXPECT_THAT(error_of([&] { limits.validate(); }), HasSubstr("max_file_bytes = 0"));
}

TEST(ReadCameraXml, NotARegularFileOrTooLarge) {
  EXPECT_THAT(error_of([] { read_camera_xml("/dev/zero", "left", 0, 0); }),
              HasSubstr("is not a regular file"));
  EXPECT_THAT(error_of([] { read_camera_xml(::testing::TempDir(), "left", 0, 0); }),
              HasSubstr("is a directory"));
  const std::string path =
      write_file(scratch("huge.xml"), std::string(kMaxCameraXmlBytes + 1, ' '));
  EXPECT_THAT(error_of([&] { read_camera_xml(path, "left", 0, 0); }),
              HasSubstr("above the limit of 1048576 bytes"));
  std::remove(path.c_str());
}

TEST(ImageIoHostile, APngTooShortForItsDeclaredSizeIsRefusedBeforeItIsAllocated) {
  // Found by fuzz_decode_grey_image (a 5 s timeout): 34 bytes whose IHDR declares
  // 3172 x 20545 px, within the pixel limit; the image was allocated, then libpng failed.
  const unsigned char file[] = {0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00,
                                0x00, 0x00, 0x0d, 0x49, 0x48, 0x44, 0x52, 0x00, 0x00,
                                0x0c, 0x64, 0x00, 0x00, 0x50, 0x41, 0x54, 0x4f, 0xd1,
                                0xcd, 0x7d, 0xf7, 0xa9, 0x0a, 0x35, 0x0a};
  const std::string bytes(reinterpret_cast<const char*>(file), sizeof file);
  const std::string message = error_of([&] { decode_grey_image(bytes, "short.png"); });
  EXPECT_THAT(message, HasSubstr("'short.png': PNG: the image is 3172 x 20545 px, at least "
                                 "8176910 bytes once inflated, more than 1032 times the "
                                 "file's 34 bytes"));
}
