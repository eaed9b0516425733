#include <vistask/perception/pcd_io.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vistask/core/error.hpp>

#include "test_helpers.hpp"

using vistask::perception::testing::error_of;
using vistask::perception::testing::scratch;
using vistask::perception::testing::write_file;
using namespace vistask::perception;
using ::testing::HasSubstr;

namespace {

// 9x4 organised cloud, some points missing, distinct colours.
OrganisedCloud sample_cloud() {
  OrganisedCloud c;
  c.width = 9;
  c.height = 4;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (unsigned v = 0; v < c.height; ++v)
    for (unsigned u = 0; u < c.width; ++u) {
      const bool missing = (u + 2 * v) % 7 == 3;
      const float z = 0.5f + 0.123456f * u + 0.0271828f * v;
      c.points.push_back(missing ? CloudPoint{nan, nan, nan, 0, 0, 0}
                                 : CloudPoint{0.01f * u - 0.3f, -0.02f * v, z,
                                              static_cast<std::uint8_t>(10 * u),
                                              static_cast<std::uint8_t>(50 * v), 7});
    }
  return c;
}

void expect_same(const OrganisedCloud& a, const OrganisedCloud& b, float tol) {
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.height, b.height);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    const CloudPoint &p = a.points[i], &q = b.points[i];
    ASSERT_EQ(p.valid(), q.valid()) << i;
    if (!p.valid()) continue;
    EXPECT_NEAR(p.x, q.x, tol) << i;
    EXPECT_NEAR(p.y, q.y, tol) << i;
    EXPECT_NEAR(p.z, q.z, tol) << i;
    EXPECT_EQ(p.r, q.r) << i;
    EXPECT_EQ(p.g, q.g) << i;
    EXPECT_EQ(p.b, q.b) << i;
  }
}

}  // namespace

TEST(PcdIo, BinaryRoundTripIsExactAndOrganised) {
  const OrganisedCloud c = sample_cloud();
  for (PcdFormat f : {PcdFormat::Binary, PcdFormat::BinaryCompressed}) {
    const std::string path = scratch("cloud.pcd");
    write_pcd(path, c, f);
    const OrganisedCloud r = read_pcd(path);
    EXPECT_TRUE(r.organised());
    EXPECT_FALSE(r.intrinsics.has_value());
    expect_same(c, r, 0.0f);
    std::remove(path.c_str());
  }
}

TEST(PcdIo, AsciiRoundTripKeepsMissingPoints) {
  const OrganisedCloud c = sample_cloud();
  const std::string path = scratch("cloud.pcd");
  write_pcd(path, c, PcdFormat::Ascii);
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_THAT(text, HasSubstr("DATA ascii"));
  EXPECT_THAT(text, HasSubstr("WIDTH 9"));
  EXPECT_THAT(text, HasSubstr("HEIGHT 4"));
  expect_same(c, read_pcd(path), 1e-6f);
  std::remove(path.c_str());
}

TEST(PcdIo, XyzOnlyFileReadsWithoutColour) {
  const std::string path = write_file(scratch("xyz.pcd"),
                                      "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
                                      "COUNT 1 1 1\nWIDTH 2\nHEIGHT 2\nVIEWPOINT 0 0 0 1 0 0 0\n"
                                      "POINTS 4\nDATA ascii\n0 0 1\n1 0 1\nnan nan nan\n1 1 2\n");
  const OrganisedCloud c = read_pcd(path);
  EXPECT_EQ(c.width, 2u);
  EXPECT_EQ(c.height, 2u);
  EXPECT_EQ(c.valid_count(), 3u);
  EXPECT_FLOAT_EQ(c.at(1, 1).z, 2.0f);
  EXPECT_EQ(c.at(1, 1).r, 0);
  std::remove(path.c_str());
}

TEST(PcdIo, MissingFileNamesIt) {
  const std::string path = scratch("missing.pcd");
  EXPECT_THAT(error_of([&] { read_pcd(path); }), HasSubstr(path));
}

TEST(PcdIo, MalformedFilesNameThem) {
  const std::string header =
      "VERSION .7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\n"
      "WIDTH 4\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 4\n";
  const struct {
    const char* name;
    std::string content;
  } cases[] = {
      {"garbage.pcd", "this is not a point cloud\n\x01\x02\x03"},
      {"empty.pcd", ""},
      {"truncated.pcd", header + "DATA binary\n" + std::string(20, '\0')},
      {"no_z.pcd",
       "VERSION .7\nFIELDS x y\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nWIDTH 1\nHEIGHT 1\n"
       "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA ascii\n1 2\n"},
  };
  for (const auto& c : cases) {
    const std::string path = write_file(scratch(c.name), c.content);
    EXPECT_THAT(error_of([&] { read_pcd(path); }), HasSubstr(path)) << c.name;
    std::remove(path.c_str());
  }
}

TEST(PcdIo, TruncatedWrittenFilesNameThem) {
  for (PcdFormat f : {PcdFormat::Binary, PcdFormat::BinaryCompressed}) {
    const std::string path = scratch("cut.pcd");
    write_pcd(path, sample_cloud(), f);
    std::ifstream in(path, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    write_file(path, bytes.substr(0, bytes.size() - 40));
    EXPECT_THAT(error_of([&] { read_pcd(path); }), HasSubstr(path));
    std::remove(path.c_str());
  }
}

TEST(PcdIo, UnwritablePathAndInconsistentCloudNameTheFile) {
  const std::string path = "/nonexistent/folder/cloud.pcd";
  EXPECT_THAT(error_of([&] { write_pcd(path, sample_cloud()); }), HasSubstr(path));
  OrganisedCloud bad = sample_cloud();
  bad.points.pop_back();
  const std::string other = scratch("bad.pcd");
  EXPECT_THAT(error_of([&] { write_pcd(other, bad); }), HasSubstr(other));
}
