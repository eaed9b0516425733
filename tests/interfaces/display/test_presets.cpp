// Presets with image icons: a stored pose keeps a thumbnail of the scene image at save
// time; the recall mode scrolls the icons (next, previous, select) and gives the inset the
// view model draws; presets survive a save and a load exactly, and a malformed file is an
// error naming it.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <sstream>
#include <string>

#include <visp3/io/vpImageIo.h>

#include <vistask/core/error.hpp>
#include <vistask/interfaces/display/presets.hpp>
#include <vistask/robots/rgbd/rgbd_sensor.hpp>
#include <vistask/robots/scenes/tabletop_scene.hpp>

namespace {

using namespace vistask::interfaces::display;
namespace fs = std::filesystem;

// A 640 x 480 image of four coloured quadrants.
vpImage<vpRGBa> quadrants(unsigned char shade = 0) {
  vpImage<vpRGBa> im(480, 640);
  for (unsigned i = 0; i < 480; ++i)
    for (unsigned j = 0; j < 640; ++j) {
      const bool right = j >= 320, bottom = i >= 240;
      im[i][j] = !right && !bottom  ? vpRGBa(200, shade, 0, 255)
                 : right && !bottom ? vpRGBa(0, 200, shade, 255)
                 : !right           ? vpRGBa(shade, 0, 200, 255)
                                    : vpRGBa(250, 250, 250, 255);
    }
  return im;
}

std::string rgb(const vpRGBa& c) {
  return std::to_string(c.R) + " " + std::to_string(c.G) + " " + std::to_string(c.B);
}

bool same(const vpImage<vpRGBa>& a, const vpImage<vpRGBa>& b) {
  if (a.getWidth() != b.getWidth() || a.getHeight() != b.getHeight()) return false;
  for (unsigned k = 0; k < a.getSize(); ++k)
    if (a.bitmap[k].R != b.bitmap[k].R || a.bitmap[k].G != b.bitmap[k].G ||
        a.bitmap[k].B != b.bitmap[k].B || a.bitmap[k].A != b.bitmap[k].A)
      return false;
  return true;
}

vpColVector q7(double base) {
  vpColVector q(7);
  for (unsigned i = 0; i < 7; ++i) q[i] = base + 0.1 * i;
  return q;
}

const vpHomogeneousMatrix kWMe(vpTranslationVector(0.5, -0.2, 0.3), vpThetaUVector(0.3, -1.1, 0.7));

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(testing::TempDir()) / ("vistask_presets_" + name);
  fs::remove_all(dir);
  return dir;
}

TEST(Thumbnail, IsTheSceneDownscaledToTheStatedWidthKeepingItsAspect) {
  const auto thumb = make_thumbnail(quadrants(), 160);
  EXPECT_EQ(thumb.getWidth(), 160u);
  EXPECT_EQ(thumb.getHeight(), 120u);
  // Each quadrant keeps its colour (area averaging inside a uniform region).
  EXPECT_EQ(rgb(thumb[30][40]), "200 0 0");
  EXPECT_EQ(rgb(thumb[30][120]), "0 200 0");
  EXPECT_EQ(rgb(thumb[90][40]), "0 0 200");
  EXPECT_EQ(rgb(thumb[90][120]), "250 250 250");
  EXPECT_EQ(thumb[0][0].A, 255);
  // A wide image gives a flat thumbnail.
  EXPECT_EQ(make_thumbnail(vpImage<vpRGBa>(100, 800, vpRGBa(1, 2, 3, 255)), 160).getHeight(), 20u);
  EXPECT_THROW(make_thumbnail(vpImage<vpRGBa>(), 160), vistask::Error);
  EXPECT_THROW(make_thumbnail(quadrants(), 641), vistask::Error);
}

TEST(Thumbnail, OfARenderedTabletopIsItsMeanColourPerBlock) {
  // The simulated sensor's colour image of a random tabletop, downscaled 4 times: each
  // thumbnail pixel is close to the mean of its 4 x 4 block.
  const auto scene = vistask::robots::random_tabletop(3);
  vistask::robots::RgbdSensor sensor;
  const auto frame = sensor.render(scene.scene, scene.wMk);
  const auto thumb = make_thumbnail(frame.colour, 160);
  ASSERT_EQ(thumb.getHeight(), 120u);
  double worst = 0.0;
  for (unsigned i = 0; i < 120; ++i)
    for (unsigned j = 0; j < 160; ++j) {
      double r = 0;
      for (unsigned y = 4 * i; y < 4 * i + 4; ++y)
        for (unsigned x = 4 * j; x < 4 * j + 4; ++x) r += frame.colour[y][x].R;
      worst = std::max(worst, std::abs(r / 16.0 - thumb[i][j].R));
    }
  EXPECT_LE(worst, 1.0);
}

TEST(PresetStore, KeepsThePoseAndTheThumbnailAtSaveTime) {
  PresetStore store;
  auto scene = quadrants();
  ASSERT_EQ(store.save("near the face", q7(0.0), kWMe, scene), PresetSaveStatus::Saved);
  // The scene changes after the save: the stored icon does not.
  scene = quadrants(120);
  ASSERT_EQ(store.save("cup", q7(1.0), vpHomogeneousMatrix(), scene), PresetSaveStatus::Saved);
  ASSERT_EQ(store.size(), 2u);
  EXPECT_EQ(store.presets()[0].name, "near the face");
  EXPECT_EQ(store.presets()[0].q, q7(0.0));
  EXPECT_EQ(store.presets()[0].wMe, kWMe);
  EXPECT_TRUE(same(store.presets()[0].thumbnail, make_thumbnail(quadrants(), 160)));
  EXPECT_TRUE(same(store.presets()[1].thumbnail, make_thumbnail(quadrants(120), 160)));
  EXPECT_FALSE(same(store.presets()[0].thumbnail, store.presets()[1].thumbnail));

  EXPECT_EQ(store.save("", q7(0), kWMe, scene), PresetSaveStatus::BadName);
  EXPECT_EQ(store.save("two\nlines", q7(0), kWMe, scene), PresetSaveStatus::BadName);
  EXPECT_EQ(store.save(std::string(65, 'x'), q7(0), kWMe, scene), PresetSaveStatus::BadName);
  vpColVector bad_q = q7(0);
  bad_q[2] = std::nan("");
  EXPECT_EQ(store.save("x", bad_q, kWMe, scene), PresetSaveStatus::BadPose);
  EXPECT_EQ(store.save("x", vpColVector(), kWMe, scene), PresetSaveStatus::BadPose);
  vpHomogeneousMatrix skew = kWMe;
  skew[0][0] += 0.1;
  EXPECT_EQ(store.save("x", q7(0), skew, scene), PresetSaveStatus::BadPose);
  EXPECT_EQ(store.save("x", q7(0), kWMe, vpImage<vpRGBa>(60, 80)), PresetSaveStatus::BadImage);
  EXPECT_EQ(store.size(), 2u);

  PresetParams small;
  small.max_presets = 2;
  PresetStore two(small);
  EXPECT_EQ(two.save("a", q7(0), kWMe, scene), PresetSaveStatus::Saved);
  EXPECT_EQ(two.save("b", q7(0), kWMe, scene), PresetSaveStatus::Saved);
  EXPECT_EQ(two.save("c", q7(0), kWMe, scene), PresetSaveStatus::Full);
  EXPECT_STREQ(to_string(PresetSaveStatus::Full), "full");
  EXPECT_TRUE(two.remove(0));
  EXPECT_FALSE(two.remove(5));
  EXPECT_EQ(two.presets()[0].name, "b");
}

TEST(PresetRecall, ScrollsTheIconsFromTheLastSavedAndSelects) {
  PresetStore store;
  PresetRecall recall;
  EXPECT_EQ(recall.enter(store), RecallStatus::NoPresets);
  EXPECT_FALSE(recall.active());
  EXPECT_EQ(recall.next(store), RecallStatus::NotActive);
  EXPECT_FALSE(recall.inset(store, 640, 480).has_value());
  for (const char* name : {"near the face", "cup", "teddy bear"})
    ASSERT_EQ(store.save(name, q7(0), kWMe, quadrants()), PresetSaveStatus::Saved);

  ASSERT_EQ(recall.enter(store), RecallStatus::Ok);
  EXPECT_EQ(recall.index(), 2u);  // the last saved: "last position"
  auto inset = recall.inset(store, 640, 480);
  ASSERT_TRUE(inset.has_value());
  EXPECT_EQ(inset->label, "3/3 teddy bear");
  EXPECT_TRUE(same(inset->thumbnail, store.presets()[2].thumbnail));
  // Bottom-left, 10 px from the edges, inside the image.
  EXPECT_DOUBLE_EQ(inset->top_left.get_u(), 10.0);
  EXPECT_DOUBLE_EQ(inset->top_left.get_v(), 480.0 - 10.0 - 120.0);
  EXPECT_EQ(recall.next(store), RecallStatus::Ok);
  EXPECT_EQ(recall.index(), 0u);  // wraps around
  EXPECT_EQ(recall.inset(store, 640, 480)->label, "1/3 near the face");
  EXPECT_EQ(recall.previous(store), RecallStatus::Ok);
  EXPECT_EQ(recall.previous(store), RecallStatus::Ok);
  EXPECT_EQ(recall.index(), 1u);
  const auto chosen = recall.select(store);
  ASSERT_TRUE(chosen.has_value());
  EXPECT_EQ(*chosen, 1u);
  EXPECT_FALSE(recall.active());
  EXPECT_FALSE(recall.select(store).has_value());

  // Cancel chooses nothing; a store emptied under the mode leaves it.
  recall.enter(store);
  recall.cancel();
  EXPECT_FALSE(recall.select(store).has_value());
  recall.enter(store);
  store.remove(2);
  EXPECT_EQ(recall.inset(store, 640, 480)->index, 1u);  // clamped
  store.remove(1);
  store.remove(0);
  EXPECT_EQ(recall.next(store), RecallStatus::NoPresets);
  EXPECT_FALSE(recall.active());
  EXPECT_STREQ(to_string(RecallStatus::NoPresets), "no presets");
}

TEST(PresetFiles, ASavedDirectoryLoadsBackExactly) {
  PresetStore store;
  ASSERT_EQ(store.save("near the face", q7(0.123456789012345), kWMe, quadrants()),
            PresetSaveStatus::Saved);
  ASSERT_EQ(store.save("cup", q7(-1.0 / 3.0), vpHomogeneousMatrix(), quadrants(77)),
            PresetSaveStatus::Saved);
  const fs::path dir = fresh_dir("roundtrip");
  store.save_to(dir.string());
  EXPECT_TRUE(fs::exists(dir / "preset_00.txt"));
  EXPECT_TRUE(fs::exists(dir / "preset_01.png"));
  const PresetStore back = PresetStore::load_from(dir.string());
  ASSERT_EQ(back.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(back.presets()[i].name, store.presets()[i].name);
    EXPECT_EQ(back.presets()[i].q, store.presets()[i].q);
    EXPECT_EQ(back.presets()[i].wMe, store.presets()[i].wMe);
    EXPECT_TRUE(same(back.presets()[i].thumbnail, store.presets()[i].thumbnail));
  }
  // A second save with fewer presets leaves none of the first behind.
  PresetStore one;
  ASSERT_EQ(one.save("home", q7(0), kWMe, quadrants()), PresetSaveStatus::Saved);
  one.save_to(dir.string());
  EXPECT_EQ(PresetStore::load_from(dir.string()).size(), 1u);
  // An empty directory holds no presets.
  const fs::path empty = fresh_dir("empty");
  fs::create_directories(empty);
  EXPECT_TRUE(PresetStore::load_from(empty.string()).empty());
}

// Writes a good two-preset directory, lets `spoil` change it, and expects the load to fail
// naming `file` and containing `what`.
void expect_load_error(const std::string& name, const std::string& file, const std::string& what,
                       const std::function<void(const fs::path&)>& spoil) {
  SCOPED_TRACE(name);
  PresetStore store;
  ASSERT_EQ(store.save("near the face", q7(0), kWMe, quadrants()), PresetSaveStatus::Saved);
  ASSERT_EQ(store.save("cup", q7(1), kWMe, quadrants(50)), PresetSaveStatus::Saved);
  const fs::path dir = fresh_dir(name);
  store.save_to(dir.string());
  spoil(dir);
  try {
    PresetStore::load_from(dir.string());
    FAIL() << "no error";
  } catch (const vistask::Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find((dir / file).string()), std::string::npos) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
}

void write(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void replace_line(const fs::path& path, int line, const std::string& with) {
  std::istringstream in(read(path));
  std::string out, l;
  for (int i = 1; std::getline(in, l); ++i) out += (i == line ? with : l) + "\n";
  write(path, out);
}

TEST(PresetFiles, AMalformedFileIsAnErrorNamingIt) {
  expect_load_error("header", "preset_01.txt", "not a preset file",
                    [](const fs::path& d) { replace_line(d / "preset_01.txt", 1, "hello 1"); });
  expect_load_error("missing_q", "preset_00.txt", "line 3",
                    [](const fs::path& d) { replace_line(d / "preset_00.txt", 3, "wMe 1 2"); });
  expect_load_error("q_count", "preset_00.txt", "joint count",
                    [](const fs::path& d) { replace_line(d / "preset_00.txt", 3, "q 7 0.1 0.2"); });
  expect_load_error("not_a_number", "preset_01.txt", "\"abc\" is not a finite number",
                    [](const fs::path& d) { replace_line(d / "preset_01.txt", 3, "q 2 0.1 abc"); });
  expect_load_error("nan", "preset_01.txt", "not a finite number",
                    [](const fs::path& d) { replace_line(d / "preset_01.txt", 3, "q 1 nan"); });
  expect_load_error("rotation", "preset_00.txt", "not a rigid transform", [](const fs::path& d) {
    replace_line(d / "preset_00.txt", 4, "wMe 2 0 0 0 0 1 0 0 0 0 1 0");
  });
  expect_load_error("wMe_count", "preset_00.txt", "12 values",
                    [](const fs::path& d) { replace_line(d / "preset_00.txt", 4, "wMe 1 0 0"); });
  expect_load_error("name", "preset_00.txt", "name",
                    [](const fs::path& d) { replace_line(d / "preset_00.txt", 2, "name "); });
  expect_load_error("extra", "preset_00.txt", "unexpected", [](const fs::path& d) {
    write(d / "preset_00.txt", read(d / "preset_00.txt") + "more\n");
  });
  expect_load_error(
      "thumbnail_path", "preset_00.txt", "file name in the presets' directory",
      [](const fs::path& d) { replace_line(d / "preset_00.txt", 5, "thumbnail ../x.png"); });
  expect_load_error("thumbnail_missing", "preset_01.png", "missing",
                    [](const fs::path& d) { fs::remove(d / "preset_01.png"); });
  expect_load_error("thumbnail_not_png", "preset_00.png", "not a PNG",
                    [](const fs::path& d) { write(d / "preset_00.png", "P6\n160 120\n255\n"); });
  expect_load_error("thumbnail_width", "preset_00.png", "160 px wide", [](const fs::path& d) {
    vpImageIo::write(vpImage<vpRGBa>(30, 40, vpRGBa(1, 2, 3, 255)), (d / "preset_00.png").string());
  });
  expect_load_error("thumbnail_truncated", "preset_01.png", "preset_01.png", [](const fs::path& d) {
    const std::string png = read(d / "preset_01.png");
    write(d / "preset_01.png", png.substr(0, png.size() / 2));
  });
  expect_load_error("too_big", "preset_00.txt", "bytes", [](const fs::path& d) {
    write(d / "preset_00.txt", std::string(100000, 'x'));
  });
  PresetParams one;
  one.max_presets = 1;
  PresetStore store;
  store.save("a", q7(0), kWMe, quadrants());
  store.save("b", q7(0), kWMe, quadrants());
  const fs::path dir = fresh_dir("too_many");
  store.save_to(dir.string());
  EXPECT_THROW(PresetStore::load_from(dir.string(), one), vistask::Error);
  EXPECT_THROW(PresetStore::load_from((dir / "nowhere").string()), vistask::Error);
}

TEST(PresetParams, BadValuesAreNamed) {
  PresetParams p;
  p.thumbnail_width = 4;
  try {
    PresetStore s(p);
    FAIL();
  } catch (const vistask::Error& e) {
    EXPECT_NE(std::string(e.what()).find("thumbnail_width"), std::string::npos);
  }
  p = PresetParams{};
  p.max_presets = 0;
  EXPECT_THROW(p.validate(), vistask::Error);
}

}  // namespace
