#include <vistask/interfaces/display/presets.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

#include <visp3/core/vpException.h>
#include <visp3/core/vpImageTools.h>
#include <visp3/io/vpImageIo.h>

#include <vistask/core/error.hpp>

namespace vistask::interfaces::display {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kMaxTextBytes = std::size_t{64} << 10;
constexpr std::size_t kMaxPngBytes = std::size_t{16} << 20;
constexpr unsigned kMaxThumbnailHeight = 4096;

bool name_ok(const std::string& name, std::size_t max_length) {
  if (name.empty() || name.size() > max_length) return false;
  if (name.front() == ' ' || name.back() == ' ') return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return u >= 0x20 && u != 0x7f;  // printable ASCII, or bytes of UTF-8 sequences
  });
}

bool pose_ok(const vpColVector& q, const vpHomogeneousMatrix& wMe) {
  if (q.size() == 0) return false;
  for (unsigned i = 0; i < q.size(); ++i)
    if (!std::isfinite(q[i])) return false;
  for (unsigned r = 0; r < 4; ++r)
    for (unsigned c = 0; c < 4; ++c)
      if (!std::isfinite(wMe[r][c])) return false;
  return wMe.isAnHomogeneousMatrix(1e-6);
}

std::string number(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

std::string file_name(std::size_t i, const char* ext) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "preset_%02zu.%s", i, ext);
  return buf;
}

// The whole file, refused above `limit` bytes.
std::string read_bounded(const fs::path& path, std::size_t limit) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw Error("presets: " + path.string() + " is missing or not a regular file");
  const auto size = fs::file_size(path, ec);
  if (ec) throw Error("presets: cannot read " + path.string() + ": " + ec.message());
  if (size > limit)
    throw Error("presets: " + path.string() + " is " + std::to_string(size) +
                " bytes, more than the " + std::to_string(limit) + " a preset file may hold");
  std::ifstream in(path, std::ios::binary);
  std::string bytes(static_cast<std::size_t>(size), '\0');
  if (!in.read(bytes.data(), static_cast<std::streamsize>(size)))
    throw Error("presets: cannot read " + path.string());
  return bytes;
}

struct Parser {
  std::string file;
  std::vector<std::string> lines;
  std::size_t at{0};

  [[noreturn]] void fail(const std::string& what) const {
    throw Error("presets: " + file + ", line " + std::to_string(at + 1) + ": " + what);
  }

  // The rest of the next line after `key` and one space.
  std::string expect(const std::string& key) {
    if (at >= lines.size()) fail("missing \"" + key + "\"");
    const std::string& line = lines[at];
    if (line.compare(0, key.size() + 1, key + " ") != 0)
      fail("expected \"" + key + " ...\", got \"" + line.substr(0, 40) + "\"");
    return line.substr(key.size() + 1);
  }

  std::vector<double> numbers(const std::string& text) const {
    std::vector<double> out;
    std::istringstream in(text);
    std::string token;
    while (in >> token) {
      errno = 0;
      char* end = nullptr;
      const double x = std::strtod(token.c_str(), &end);
      if (end == token.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(x))
        fail("\"" + token.substr(0, 40) + "\" is not a finite number");
      out.push_back(x);
    }
    return out;
  }
};

std::uint32_t big_endian(const std::string& b, std::size_t at) {
  return (std::uint32_t(static_cast<unsigned char>(b[at])) << 24) |
         (std::uint32_t(static_cast<unsigned char>(b[at + 1])) << 16) |
         (std::uint32_t(static_cast<unsigned char>(b[at + 2])) << 8) |
         std::uint32_t(static_cast<unsigned char>(b[at + 3]));
}

vpImage<vpRGBa> read_thumbnail(const fs::path& path, unsigned width) {
  const std::string bytes = read_bounded(path, kMaxPngBytes);
  // The signature and the IHDR chunk, checked before any decoding.
  static const char kSignature[] = "\x89PNG\r\n\x1a\n";
  if (bytes.size() < 33 || bytes.compare(0, 8, kSignature, 8) != 0 ||
      bytes.compare(12, 4, "IHDR") != 0)
    throw Error("presets: " + path.string() + " is not a PNG file");
  const std::uint32_t w = big_endian(bytes, 16), h = big_endian(bytes, 20);
  if (w != width || h == 0 || h > kMaxThumbnailHeight)
    throw Error("presets: " + path.string() + " is " + std::to_string(w) + " x " +
                std::to_string(h) + " px, a thumbnail is " + std::to_string(width) +
                " px wide and 1 to " + std::to_string(kMaxThumbnailHeight) + " px high");
  vpImage<vpRGBa> image;
  try {
    vpImageIo::read(image, path.string());
  } catch (const vpException& e) {
    throw Error("presets: cannot decode " + path.string() + ": " + e.what());
  }
  if (image.getWidth() != w || image.getHeight() != h)
    throw Error("presets: " + path.string() + " decodes to " + std::to_string(image.getWidth()) +
                " x " + std::to_string(image.getHeight()) + " px, its header says " +
                std::to_string(w) + " x " + std::to_string(h));
  return image;
}

}  // namespace

void PresetParams::validate() const {
  if (thumbnail_width < 8 || thumbnail_width > 1024)
    throw Error("PresetParams: thumbnail_width must be within [8, 1024] px, got " +
                std::to_string(thumbnail_width));
  if (max_presets == 0) throw Error("PresetParams: max_presets must be > 0, got 0");
  if (max_name_length == 0) throw Error("PresetParams: max_name_length must be > 0, got 0");
}

vpImage<vpRGBa> make_thumbnail(const vpImage<vpRGBa>& scene, unsigned width) {
  if (scene.getWidth() == 0 || scene.getHeight() == 0)
    throw Error("make_thumbnail: the scene image is empty");
  if (width == 0 || width > scene.getWidth())
    throw Error("make_thumbnail: width must be within [1, " + std::to_string(scene.getWidth()) +
                "] px (the scene's), got " + std::to_string(width));
  const auto height = static_cast<unsigned>(
      std::max<long>(1, std::lround(double(width) * scene.getHeight() / double(scene.getWidth()))));
  vpImage<vpRGBa> thumb(height, width);
  if (width == scene.getWidth() && height == scene.getHeight()) {
    thumb = scene;
  } else if (width < 2 || height < 2 || scene.getWidth() < 2 || scene.getHeight() < 2) {
    // ViSP's resize refuses images under 2 px a side: the mean of the columns or rows.
    for (unsigned i = 0; i < height; ++i)
      for (unsigned j = 0; j < width; ++j) {
        const unsigned i0 = i * scene.getHeight() / height,
                       i1 = (i + 1) * scene.getHeight() / height;
        const unsigned j0 = j * scene.getWidth() / width, j1 = (j + 1) * scene.getWidth() / width;
        double r = 0, g = 0, b = 0;
        for (unsigned y = i0; y < i1; ++y)
          for (unsigned x = j0; x < j1; ++x) {
            r += scene[y][x].R;
            g += scene[y][x].G;
            b += scene[y][x].B;
          }
        const double n = double(i1 - i0) * (j1 - j0);
        thumb[i][j] = vpRGBa(static_cast<unsigned char>(std::lround(r / n)),
                             static_cast<unsigned char>(std::lround(g / n)),
                             static_cast<unsigned char>(std::lround(b / n)), 255);
      }
  } else {
    vpImageTools::resize(scene, thumb, vpImageTools::INTERPOLATION_AREA, 1);
  }
  for (unsigned k = 0; k < thumb.getSize(); ++k) thumb.bitmap[k].A = 255;
  return thumb;
}

const char* to_string(PresetSaveStatus status) {
  switch (status) {
    case PresetSaveStatus::Saved:
      return "saved";
    case PresetSaveStatus::Full:
      return "full";
    case PresetSaveStatus::BadName:
      return "bad name";
    case PresetSaveStatus::BadPose:
      return "bad pose";
    case PresetSaveStatus::BadImage:
      return "bad image";
  }
  return "unknown";
}

PresetStore::PresetStore(PresetParams params) : params_(std::move(params)) {
  params_.validate();
}

PresetSaveStatus PresetStore::save(const std::string& name, const vpColVector& q,
                                   const vpHomogeneousMatrix& wMe, const vpImage<vpRGBa>& scene) {
  if (presets_.size() >= params_.max_presets) return PresetSaveStatus::Full;
  if (!name_ok(name, params_.max_name_length)) return PresetSaveStatus::BadName;
  if (!pose_ok(q, wMe)) return PresetSaveStatus::BadPose;
  if (scene.getWidth() < params_.thumbnail_width || scene.getHeight() == 0)
    return PresetSaveStatus::BadImage;
  presets_.push_back(Preset{name, q, wMe, make_thumbnail(scene, params_.thumbnail_width)});
  return PresetSaveStatus::Saved;
}

bool PresetStore::remove(std::size_t i) {
  if (i >= presets_.size()) return false;
  presets_.erase(presets_.begin() + static_cast<std::ptrdiff_t>(i));
  return true;
}

void PresetStore::save_to(const std::string& directory) const {
  const fs::path dir(directory);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir, ec))
    throw Error("presets: cannot create the directory " + dir.string());
  // Replace the files of an earlier save, which may have held more presets.
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string n = entry.path().filename().string();
    if (n.rfind("preset_", 0) == 0 &&
        (entry.path().extension() == ".txt" || entry.path().extension() == ".png"))
      fs::remove(entry.path(), ec);
  }
  for (std::size_t i = 0; i < presets_.size(); ++i) {
    const Preset& p = presets_[i];
    const fs::path text = dir / file_name(i, "txt");
    const std::string png = file_name(i, "png");
    try {
      vpImageIo::write(p.thumbnail, (dir / png).string());
    } catch (const vpException& e) {
      throw Error("presets: cannot write " + (dir / png).string() + ": " + e.what());
    }
    std::ofstream out(text);
    out << "vistask-preset 1\n";
    out << "name " << p.name << "\n";
    out << "q " << p.q.size();
    for (unsigned k = 0; k < p.q.size(); ++k) out << " " << number(p.q[k]);
    out << "\nwMe";
    for (unsigned r = 0; r < 3; ++r)
      for (unsigned c = 0; c < 4; ++c) out << " " << number(p.wMe[r][c]);
    out << "\nthumbnail " << png << "\n";
    if (!out.flush()) throw Error("presets: cannot write " + text.string());
  }
}

PresetStore PresetStore::load_from(const std::string& directory, PresetParams params) {
  PresetStore store(std::move(params));
  const fs::path dir(directory);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw Error("presets: " + dir.string() + " is not a directory");
  for (std::size_t i = 0;; ++i) {
    const fs::path text = dir / file_name(i, "txt");
    if (!fs::exists(text, ec)) break;
    if (i >= store.params_.max_presets)
      throw Error("presets: " + text.string() + " is beyond the " +
                  std::to_string(store.params_.max_presets) + " presets allowed");
    Parser p{text.string(), {}, 0};
    {
      std::istringstream in(read_bounded(text, kMaxTextBytes));
      std::string line;
      while (std::getline(in, line)) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        p.lines.push_back(line);
      }
    }
    if (p.lines.empty() || p.lines[0] != "vistask-preset 1")
      p.fail("not a preset file (the first line is not \"vistask-preset 1\")");
    p.at = 1;
    Preset preset;
    preset.name = p.expect("name");
    if (!name_ok(preset.name, store.params_.max_name_length))
      p.fail("the name \"" + preset.name.substr(0, 40) + "\" is empty, too long or not printable");
    ++p.at;
    const std::vector<double> q = p.numbers(p.expect("q"));
    if (q.empty() || q[0] != std::floor(q[0]) || q[0] < 1 || q[0] > 64 ||
        q.size() != static_cast<std::size_t>(q[0]) + 1)
      p.fail("\"q\" needs a joint count from 1 to 64 and that many values");
    preset.q.resize(static_cast<unsigned>(q[0]));
    for (unsigned k = 0; k < preset.q.size(); ++k) preset.q[k] = q[k + 1];
    ++p.at;
    const std::vector<double> m = p.numbers(p.expect("wMe"));
    if (m.size() != 12) p.fail("\"wMe\" needs 12 values, got " + std::to_string(m.size()));
    for (unsigned r = 0; r < 3; ++r)
      for (unsigned c = 0; c < 4; ++c) preset.wMe[r][c] = m[r * 4 + c];
    if (!preset.wMe.isAnHomogeneousMatrix(1e-6)) p.fail("\"wMe\" is not a rigid transform");
    ++p.at;
    const std::string png = p.expect("thumbnail");
    if (png.empty() || png.find('/') != std::string::npos || png == "." || png == "..")
      p.fail("the thumbnail must be a file name in the presets' directory");
    ++p.at;
    for (; p.at < p.lines.size(); ++p.at)
      if (!p.lines[p.at].empty()) p.fail("unexpected \"" + p.lines[p.at].substr(0, 40) + "\"");
    preset.thumbnail = read_thumbnail(dir / png, store.params_.thumbnail_width);
    store.presets_.push_back(std::move(preset));
  }
  return store;
}

const char* to_string(RecallStatus status) {
  switch (status) {
    case RecallStatus::Ok:
      return "ok";
    case RecallStatus::NoPresets:
      return "no presets";
    case RecallStatus::NotActive:
      return "not active";
  }
  return "unknown";
}

bool PresetRecall::sync(const PresetStore& store) {
  if (store.empty()) {
    active_ = false;
    return false;
  }
  index_ = std::min(index_, store.size() - 1);
  return true;
}

RecallStatus PresetRecall::enter(const PresetStore& store) {
  if (store.empty()) {
    active_ = false;
    return RecallStatus::NoPresets;
  }
  active_ = true;
  index_ = store.size() - 1;
  return RecallStatus::Ok;
}

RecallStatus PresetRecall::next(const PresetStore& store) {
  if (!active_) return RecallStatus::NotActive;
  if (!sync(store)) return RecallStatus::NoPresets;
  index_ = (index_ + 1) % store.size();
  return RecallStatus::Ok;
}

RecallStatus PresetRecall::previous(const PresetStore& store) {
  if (!active_) return RecallStatus::NotActive;
  if (!sync(store)) return RecallStatus::NoPresets;
  index_ = (index_ + store.size() - 1) % store.size();
  return RecallStatus::Ok;
}

std::optional<std::size_t> PresetRecall::select(const PresetStore& store) {
  if (!active_ || !sync(store)) return std::nullopt;
  active_ = false;
  return index_;
}

std::optional<PresetInset> PresetRecall::inset(const PresetStore& store, unsigned image_width,
                                               unsigned image_height) const {
  if (!active_ || store.empty()) return std::nullopt;
  const std::size_t i = std::min(index_, store.size() - 1);
  const Preset& p = store.presets()[i];
  PresetInset out;
  out.thumbnail = p.thumbnail;
  const double margin = store.params().inset_margin_px;
  const double h = p.thumbnail.getHeight();
  const double top = std::max(0.0, double(image_height) - margin - h);
  const double left = std::min(margin, std::max(0.0, double(image_width) - p.thumbnail.getWidth()));
  out.top_left = vpImagePoint(top, left);
  out.index = i;
  out.count = store.size();
  out.label = std::to_string(i + 1) + "/" + std::to_string(store.size()) + " " + p.name;
  return out;
}

}  // namespace vistask::interfaces::display
