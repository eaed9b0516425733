#include <vistask/perception/image_io.hpp>

#include <cerrno>
#include <cmath>
#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <jpeglib.h>
#include <png.h>

#include <visp3/core/vpImageConvert.h>
#include <visp3/core/vpXmlParserCamera.h>

#include <vistask/core/error.hpp>

namespace vistask::perception {

namespace {

// ---- files ------------------------------------------------------------------------------

class FileDescriptor {
 public:
  explicit FileDescriptor(int fd) : fd_(fd) {}
  FileDescriptor(FileDescriptor&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  FileDescriptor& operator=(FileDescriptor&&) = delete;
  ~FileDescriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  int get() const { return fd_; }

 private:
  int fd_;
};

// Opens `path` and checks that it is a regular file of at most max_bytes. O_NONBLOCK keeps
// open() from waiting on a FIFO; fstat() on the open descriptor checks the file that will
// be read, not one swapped in after the check.
FileDescriptor open_regular_file(const std::string& path, std::size_t max_bytes,
                                 const std::string& what, off_t* size) {
  FileDescriptor fd(::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC));
  if (fd.get() < 0) throw Error(what + ": cannot open the file: " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) throw Error(what + ": cannot stat the file");
  if (S_ISDIR(st.st_mode)) throw Error(what + ": is a directory, not a file");
  if (!S_ISREG(st.st_mode))
    throw Error(what + ": is not a regular file (a device, FIFO or socket)");
  if (st.st_size < 0 || static_cast<std::uint64_t>(st.st_size) > max_bytes) {
    throw Error(what + ": the file holds " + std::to_string(st.st_size) +
                " bytes, above the limit of " + std::to_string(max_bytes) + " bytes");
  }
  *size = st.st_size;
  return fd;
}

// The whole file, at most max_bytes (a file that grows while it is read is cut there and
// refused).
std::string read_whole_file(const std::string& path, std::size_t max_bytes,
                            const std::string& what) {
  off_t size = 0;
  const FileDescriptor fd = open_regular_file(path, max_bytes, what, &size);
  std::string bytes(static_cast<std::size_t>(size), '\0');
  std::size_t done = 0;
  for (;;) {
    if (done == bytes.size()) {
      if (bytes.size() > max_bytes) {
        throw Error(what + ": the file grew above the limit of " + std::to_string(max_bytes) +
                    " bytes while it was read");
      }
      bytes.resize(bytes.size() + 1);  // one more byte tells whether the file grew
    }
    const ssize_t n = ::read(fd.get(), &bytes[done], bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw Error(what + ": read error: " + std::strerror(errno));
    }
    if (n == 0) break;
    done += static_cast<std::size_t>(n);
  }
  bytes.resize(done);
  return bytes;
}

// ---- messages ---------------------------------------------------------------------------

std::string byte_text(unsigned char c) {
  char buf[16];
  if (c >= 0x21 && c < 0x7f && c != '\'')
    std::snprintf(buf, sizeof buf, "'%c'", c);
  else
    std::snprintf(buf, sizeof buf, "byte 0x%02x", c);
  return buf;
}

std::string size_text(std::uint64_t w, std::uint64_t h) {
  return std::to_string(w) + " x " + std::to_string(h);
}

// Refuses a declared size beyond the limits, before anything is allocated for it.
void check_size(std::uint64_t width, std::uint64_t height, const ImageLimits& limits,
                const std::string& what) {
  if (width == 0 || height == 0)
    throw Error(what + ": the image is " + size_text(width, height) + " px, it has no pixel");
  if (width > limits.max_side_px || height > limits.max_side_px) {
    throw Error(what + ": the image is " + size_text(width, height) +
                " px, a side above the limit of " + std::to_string(limits.max_side_px) + " px");
  }
  if (width * height > limits.max_pixels) {
    throw Error(what + ": the image is " + size_text(width, height) +
                " px = " + std::to_string(width * height) + " pixels, above the limit of " +
                std::to_string(limits.max_pixels) + " pixels");
  }
}

// ---- PGM (P5) and PPM (P6) --------------------------------------------------------------

bool is_netpbm_space(unsigned char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\v' || c == '\f' || c == '\r';
}

class NetpbmHeader {
 public:
  NetpbmHeader(std::string_view bytes, std::string what) : bytes_(bytes), what_(std::move(what)) {}

  // The next number of the header: whitespace and comments, then decimal digits ended by
  // whitespace or a comment. `name` names the field in errors.
  std::uint64_t number(const char* name) {
    const std::size_t before = pos_;
    skip_space_and_comments();
    if (pos_ == bytes_.size()) throw error(std::string("the header ends before the ") + name);
    if (pos_ == before) {
      throw error(std::string("no whitespace before the ") + name + " (offset " +
                  std::to_string(pos_) + ")");
    }
    const auto c = static_cast<unsigned char>(bytes_[pos_]);
    if (c < '0' || c > '9') {
      throw error(std::string("the ") + name + " is not a number: " + byte_text(c) + " at offset " +
                  std::to_string(pos_));
    }
    std::uint64_t value = 0;
    bool overflow = false;
    while (pos_ < bytes_.size() && bytes_[pos_] >= '0' && bytes_[pos_] <= '9') {
      value = value * 10 + static_cast<std::uint64_t>(bytes_[pos_] - '0');
      if (value > (std::uint64_t{1} << 40)) {
        overflow = true;
        value = std::uint64_t{1} << 40;
      }
      ++pos_;
    }
    if (overflow) throw error(std::string("the ") + name + " has too many digits");
    if (pos_ == bytes_.size()) throw error(std::string("the header ends after the ") + name);
    const auto next = static_cast<unsigned char>(bytes_[pos_]);
    if (!is_netpbm_space(next) && next != '#') {
      throw error(std::string("the ") + name + " is followed by " + byte_text(next) +
                  " at offset " + std::to_string(pos_));
    }
    return value;
  }

  // After the last field: exactly one whitespace byte, then the raster.
  std::size_t raster_offset(const char* last_field) {
    if (pos_ >= bytes_.size() || !is_netpbm_space(static_cast<unsigned char>(bytes_[pos_])))
      throw error(std::string("the ") + last_field + " is not followed by one whitespace byte");
    return pos_ + 1;
  }

  Error error(const std::string& problem) const { return Error(what_ + ": " + problem); }
  void set_position(std::size_t pos) { pos_ = pos; }

 private:
  void skip_space_and_comments() {
    while (pos_ < bytes_.size()) {
      const auto c = static_cast<unsigned char>(bytes_[pos_]);
      if (is_netpbm_space(c)) {
        ++pos_;
      } else if (c == '#') {
        while (pos_ < bytes_.size() && bytes_[pos_] != '\n' && bytes_[pos_] != '\r') ++pos_;
      } else {
        break;
      }
    }
  }

  std::string_view bytes_;
  std::string what_;
  std::size_t pos_{0};
};

vpImage<unsigned char> decode_netpbm(std::string_view bytes, const ImageLimits& limits,
                                     const std::string& what) {
  const bool colour = bytes[1] == '6';
  const std::string format = colour ? "PPM (P6)" : "PGM (P5)";
  const std::string where = what + ": " + format;
  NetpbmHeader header(bytes, where + " header");
  header.set_position(2);
  const std::uint64_t width = header.number("width");
  const std::uint64_t height = header.number("height");
  const std::uint64_t maxval = header.number("maxval");
  const std::size_t raster = header.raster_offset("maxval");
  if (maxval == 0 || maxval > 65535)
    throw header.error("maxval " + std::to_string(maxval) + " is not in 1..65535");
  check_size(width, height, limits, where);

  const unsigned channels = colour ? 3 : 1;
  const unsigned sample_bytes = maxval > 255 ? 2 : 1;
  const std::uint64_t needed = width * height * channels * sample_bytes;
  const std::uint64_t present = bytes.size() - raster;
  if (present < needed) {
    throw Error(where + ": the raster is truncated: " + std::to_string(present) +
                " bytes after the header, " + size_text(width, height) + " px at maxval " +
                std::to_string(maxval) + " needs " + std::to_string(needed));
  }

  const auto w = static_cast<unsigned>(width), h = static_cast<unsigned>(height);
  vpImage<unsigned char> I(h, w);
  const auto* in = reinterpret_cast<const unsigned char*>(bytes.data()) + raster;
  if (!colour && maxval == 255) {
    std::memcpy(I.bitmap, in, static_cast<std::size_t>(needed));
    return I;
  }
  // Samples scaled to 0..255 as round(255 v / maxval); above maxval, the file is corrupt.
  std::vector<unsigned char> rgb(colour ? 3 * static_cast<std::size_t>(w) : 0);
  for (unsigned r = 0; r < h; ++r) {
    unsigned char* out = colour ? rgb.data() : I[r];
    for (unsigned k = 0; k < w * channels; ++k) {
      unsigned v = *in++;
      if (sample_bytes == 2) v = (v << 8) | *in++;
      if (v > maxval) {
        throw Error(where + ": sample " + std::to_string(v) + " of pixel (" +
                    std::to_string(k / channels) + ", " + std::to_string(r) + ") is above maxval " +
                    std::to_string(maxval));
      }
      out[k] = static_cast<unsigned char>((v * 255 + maxval / 2) / maxval);
    }
    if (colour) vpImageConvert::RGBToGrey(rgb.data(), I[r], w);
  }
  return I;
}

// ---- PNG (libpng) -----------------------------------------------------------------------

struct PngSource {
  std::string_view bytes;
  std::size_t pos{0};
  std::string message;
};

void png_on_error(png_structp png, png_const_charp message) {
  auto* source = static_cast<PngSource*>(png_get_error_ptr(png));
  source->message = message != nullptr ? message : "unknown libpng error";
  png_longjmp(png, 1);
}

// Warnings (unknown ancillary chunks, an sRGB profile libpng does not like) do not change
// the pixels; they are not printed.
void png_on_warning(png_structp, png_const_charp) {}

void png_on_read(png_structp png, png_bytep out, png_size_t length) {
  auto* source = static_cast<PngSource*>(png_get_io_ptr(png));
  if (length > source->bytes.size() - source->pos) png_error(png, "the file is truncated");
  std::memcpy(out, source->bytes.data() + source->pos, length);
  source->pos += length;
}

std::uint32_t big_endian_32(const unsigned char* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         std::uint32_t{p[3]};
}

class PngReadStruct {
 public:
  explicit PngReadStruct(PngSource* source)
      : png_(png_create_read_struct(PNG_LIBPNG_VER_STRING, source, png_on_error, png_on_warning)) {
    if (png_ != nullptr) info_ = png_create_info_struct(png_);
  }
  PngReadStruct(const PngReadStruct&) = delete;
  PngReadStruct& operator=(const PngReadStruct&) = delete;
  ~PngReadStruct() { png_destroy_read_struct(&png_, info_ != nullptr ? &info_ : nullptr, nullptr); }
  png_structp png() const { return png_; }
  png_infop info() const { return info_; }

 private:
  png_structp png_;
  png_infop info_{nullptr};
};

// Deflate's largest compression ratio (a run of one byte value: 258 bytes per 2-bit code,
// about 1032:1).
constexpr std::uint64_t kMaxDeflateRatio = 1032;

// The libpng calls, between setjmp and the end of decoding. Every object with a destructor
// lives in the caller, so the longjmp of an error skips none.
bool png_decode_rows(PngReadStruct& reader, vpImage<unsigned char>& I,
                     std::vector<unsigned char>& rgb, const ImageLimits& limits) {
  png_structp png = reader.png();
  png_infop info = reader.info();
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_user_limits(png, limits.max_side_px, limits.max_side_px);
  png_set_chunk_malloc_max(png, 8u << 20);  // ancillary chunks (text, profiles) up to 8 MiB
  png_read_info(png, info);
  const png_uint_32 width = png_get_image_width(png, info);
  const png_uint_32 height = png_get_image_height(png, info);
  const int colour_type = png_get_color_type(png, info);
  const int bit_depth = png_get_bit_depth(png, info);
  if (width != I.getWidth() || height != I.getHeight())
    png_error(png, "IHDR read twice with different sizes");
  if (colour_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (colour_type == PNG_COLOR_TYPE_GRAY && bit_depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (bit_depth == 16) png_set_strip_16(png);
  if ((colour_type & PNG_COLOR_MASK_ALPHA) != 0) png_set_strip_alpha(png);
  const int passes = png_set_interlace_handling(png);
  png_read_update_info(png, info);
  const unsigned channels = png_get_channels(png, info);
  if ((channels != 1 && channels != 3) || png_get_rowbytes(png, info) != channels * width)
    png_error(png, "unexpected pixel layout after the transformations");
  if (channels == 1) {
    // Interlaced passes fill the same rows in turn.
    for (int pass = 0; pass < passes; ++pass)
      for (png_uint_32 r = 0; r < height; ++r) png_read_row(png, I[r], nullptr);
    return true;
  }
  if (passes == 1) {
    rgb.resize(3 * static_cast<std::size_t>(width));
    for (png_uint_32 r = 0; r < height; ++r) {
      png_read_row(png, rgb.data(), nullptr);
      vpImageConvert::RGBToGrey(rgb.data(), I[r], width);
    }
    return true;
  }
  rgb.resize(3 * static_cast<std::size_t>(width) * height);
  for (int pass = 0; pass < passes; ++pass)
    for (png_uint_32 r = 0; r < height; ++r)
      png_read_row(png, rgb.data() + 3 * static_cast<std::size_t>(width) * r, nullptr);
  vpImageConvert::RGBToGrey(rgb.data(), I.bitmap, width * height);
  return true;
}

vpImage<unsigned char> decode_png(std::string_view bytes, const ImageLimits& limits,
                                  const std::string& what) {
  const std::string where = what + ": PNG";
  // The signature (8 bytes), then the IHDR chunk: length 13, "IHDR", width, height, ...
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
  if (bytes.size() < 8 + 8 + 13 + 4) throw Error(where + ": the file ends inside the IHDR chunk");
  if (big_endian_32(p + 8) != 13 || std::memcmp(p + 12, "IHDR", 4) != 0)
    throw Error(where + ": the first chunk is not a 13-byte IHDR");
  const std::uint32_t width = big_endian_32(p + 16), height = big_endian_32(p + 20);
  check_size(width, height, limits, where);
  // Deflate shrinks data by at most 1032:1, and a PNG row holds at least its filter byte and
  // width / 8 bytes (1-bit grey): a file too short for its declared size is refused before
  // the image is allocated, so that a few bytes cannot claim 64 MiB.
  const std::uint64_t raw_min = std::uint64_t{height} * (1 + (std::uint64_t{width} + 7) / 8);
  if (raw_min > kMaxDeflateRatio * bytes.size())
    throw Error(where + ": the image is " + size_text(width, height) + " px, at least " +
                std::to_string(raw_min) + " bytes once inflated, more than " +
                std::to_string(kMaxDeflateRatio) + " times the file's " +
                std::to_string(bytes.size()) + " bytes (deflate's largest ratio)");

  vpImage<unsigned char> I(height, width);
  std::vector<unsigned char> rgb;
  PngSource source{bytes, 0, {}};
  PngReadStruct reader(&source);
  if (reader.png() == nullptr || reader.info() == nullptr)
    throw Error(where + ": libpng could not start");
  png_set_read_fn(reader.png(), &source, png_on_read);
  if (!png_decode_rows(reader, I, rgb, limits)) throw Error(where + ": " + source.message);
  return I;
}

// ---- JPEG (libjpeg) ---------------------------------------------------------------------

// Beyond this many scans a progressive JPEG is refused: each scan passes over the whole
// coefficient buffer, so a small file of many scans takes minutes to decode.
constexpr int kMaxJpegScans = 256;

struct JpegErrors {
  jpeg_error_mgr manager{};
  std::jmp_buf jump{};
  char message[JMSG_LENGTH_MAX]{};
};

[[noreturn]] void jpeg_on_error(j_common_ptr cinfo) {
  auto* errors = reinterpret_cast<JpegErrors*>(cinfo->err);
  (*cinfo->err->format_message)(cinfo, errors->message);
  std::longjmp(errors->jump, 1);
}

// A warning (corrupt data, a premature end) means libjpeg would fill in invented pixels:
// the file is refused instead. Trace messages (level >= 0) are ignored.
void jpeg_on_message(j_common_ptr cinfo, int level) {
  if (level < 0) jpeg_on_error(cinfo);
}

void jpeg_on_progress(j_common_ptr cinfo) {
  if (cinfo->is_decompressor &&
      reinterpret_cast<j_decompress_ptr>(cinfo)->input_scan_number > kMaxJpegScans) {
    auto* errors = reinterpret_cast<JpegErrors*>(cinfo->err);
    std::snprintf(errors->message, sizeof errors->message, "more than %d scans", kMaxJpegScans);
    std::longjmp(errors->jump, 1);
  }
}

// The libjpeg calls, between setjmp and the end of decoding; as for PNG, the objects with
// destructors live in the caller. `size_error` is set when the header declares a size
// beyond the limits.
bool jpeg_decode_rows(jpeg_decompress_struct& cinfo, JpegErrors& errors,
                      jpeg_progress_mgr& progress, std::string_view bytes,
                      const ImageLimits& limits, vpImage<unsigned char>& I,
                      std::uint64_t declared[2]) {
  if (setjmp(errors.jump)) return false;
  jpeg_create_decompress(&cinfo);  // clears every field but err
  cinfo.progress = &progress;
  // Progressive files keep all coefficients (2 bytes per sample); beyond this budget
  // libjpeg would need a backing store, which this build of libjpeg refuses.
  cinfo.mem->max_memory_to_use = static_cast<long>(8 * limits.max_pixels + (16 << 20));
  jpeg_mem_src(&cinfo, reinterpret_cast<const unsigned char*>(bytes.data()),
               static_cast<unsigned long>(bytes.size()));
  jpeg_read_header(&cinfo, TRUE);
  declared[0] = cinfo.image_width;
  declared[1] = cinfo.image_height;
  if (cinfo.image_width == 0 || cinfo.image_height == 0 || cinfo.image_width > limits.max_side_px ||
      cinfo.image_height > limits.max_side_px ||
      std::uint64_t{cinfo.image_width} * cinfo.image_height > limits.max_pixels) {
    return false;
  }
  cinfo.out_color_space = JCS_GRAYSCALE;
  jpeg_start_decompress(&cinfo);
  if (cinfo.output_width != cinfo.image_width || cinfo.output_height != cinfo.image_height ||
      cinfo.output_components != 1) {
    std::snprintf(errors.message, sizeof errors.message, "unexpected output layout");
    return false;
  }
  I.resize(cinfo.output_height, cinfo.output_width);
  while (cinfo.output_scanline < cinfo.output_height) {
    JSAMPROW row = I[cinfo.output_scanline];
    jpeg_read_scanlines(&cinfo, &row, 1);
  }
  return true;
}

vpImage<unsigned char> decode_jpeg(std::string_view bytes, const ImageLimits& limits,
                                   const std::string& what) {
  const std::string where = what + ": JPEG";
  jpeg_decompress_struct cinfo{};
  JpegErrors errors;
  cinfo.err = jpeg_std_error(&errors.manager);
  errors.manager.error_exit = jpeg_on_error;
  errors.manager.emit_message = jpeg_on_message;
  jpeg_progress_mgr progress{};
  progress.progress_monitor = jpeg_on_progress;
  vpImage<unsigned char> I;
  std::uint64_t declared[2] = {0, 0};
  const bool ok = jpeg_decode_rows(cinfo, errors, progress, bytes, limits, I, declared);
  jpeg_destroy_decompress(&cinfo);
  if (ok) return I;
  if (errors.message[0] == '\0') check_size(declared[0], declared[1], limits, where);
  throw Error(where + ": " + errors.message);
}

vpImage<unsigned char> decode(std::string_view bytes, const ImageLimits& limits,
                              const std::string& what) {
  limits.validate();
  if (bytes.empty()) throw Error(what + ": the file is empty");
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
  if (bytes.size() >= 2 && p[0] == 'P' && (p[1] == '5' || p[1] == '6'))
    return decode_netpbm(bytes, limits, what);
  static const unsigned char png_signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (bytes.size() >= 8 && std::memcmp(p, png_signature, 8) == 0)
    return decode_png(bytes, limits, what);
  if (bytes.size() >= 3 && p[0] == 0xff && p[1] == 0xd8 && p[2] == 0xff)
    return decode_jpeg(bytes, limits, what);
  if (bytes.size() >= 2 && p[0] == 'P' && p[1] >= '1' && p[1] <= '7') {
    throw Error(what + ": Netpbm format P" + std::string(1, bytes[1]) +
                " is not supported (only binary PGM, P5, and PPM, P6)");
  }
  std::string first;
  for (std::size_t k = 0; k < 4 && k < bytes.size(); ++k) {
    char buf[4];
    std::snprintf(buf, sizeof buf, k == 0 ? "%02x" : " %02x", p[k]);
    first += buf;
  }
  throw Error(what + ": not a PGM, PPM, PNG or JPEG image (it starts with bytes " + first + ")");
}

}  // namespace

void ImageLimits::validate() const {
  if (max_file_bytes == 0) throw Error("ImageLimits: max_file_bytes = 0 is not positive");
  if (max_side_px == 0 || max_side_px > 65535) {
    throw Error("ImageLimits: max_side_px = " + std::to_string(max_side_px) +
                " is not in 1..65535");
  }
  if (max_pixels == 0 || max_pixels > (std::size_t{1} << 30)) {
    throw Error("ImageLimits: max_pixels = " + std::to_string(max_pixels) + " is not in 1..2^30");
  }
}

vpImage<unsigned char> read_grey_image(const std::string& path, const ImageLimits& limits) {
  limits.validate();
  const std::string what = "read_grey_image: '" + path + "'";
  return decode(read_whole_file(path, limits.max_file_bytes, what), limits, what);
}

vpImage<unsigned char> decode_grey_image(std::string_view bytes, const std::string& name,
                                         const ImageLimits& limits) {
  if (bytes.size() > limits.max_file_bytes) {
    throw Error("decode_grey_image: '" + name + "': " + std::to_string(bytes.size()) +
                " bytes, above the limit of " + std::to_string(limits.max_file_bytes) + " bytes");
  }
  return decode(bytes, limits, "decode_grey_image: '" + name + "'");
}

vpCameraParameters read_camera_xml(const std::string& path, const std::string& camera_name,
                                   unsigned width, unsigned height) {
  const std::string what = "read_camera_xml: camera '" + camera_name + "' in '" + path + "'";
  {
    // vpXmlParserCamera reports a missing file in several ways (exception, error code, a
    // message on stderr) and would read a FIFO or a device; checking first gives one
    // clear message.
    off_t size = 0;
    open_regular_file(path, kMaxCameraXmlBytes, what, &size);
  }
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
  if (!(cam.get_px() > 0.0) || !(cam.get_py() > 0.0) || !std::isfinite(cam.get_px()) ||
      !std::isfinite(cam.get_py())) {
    throw Error(what + ": focal lengths px = " + format_value(cam.get_px()) +
                ", py = " + format_value(cam.get_py()) + " are not positive and finite");
  }
  if (!std::isfinite(cam.get_u0()) || !std::isfinite(cam.get_v0())) {
    throw Error(what + ": principal point u0 = " + format_value(cam.get_u0()) +
                ", v0 = " + format_value(cam.get_v0()) + " is not finite");
  }
  return cam;
}

}  // namespace vistask::perception
