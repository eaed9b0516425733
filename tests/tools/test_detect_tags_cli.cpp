// vistask_detect_tags, the program, on each bad option and bad file of issue 11: the exit
// status (1 bad input, 2 bad option), one line on stderr naming the problem, no signal.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_detect_tags_child.hpp"

using ::testing::HasSubstr;
using vistask::tools::testing::check_tool_run;
using vistask::tools::testing::ChildResult;
using vistask::tools::testing::run_program;

namespace {

const std::string kTool = VISTASK_DETECT_TAGS_EXE;
const std::string kTagPgm = std::string(VISTASK_TEST_DATA_DIR) + "/tag36h11_0_100x100.pgm";
const std::string kTagPng = std::string(VISTASK_TEST_DATA_DIR) + "/tag36h11_0_100x100.png";

// The deadline of a run: a hang fails the test instead of stalling it. Starting the
// program (ViSP loads about 250 shared libraries) takes up to about a second on a loaded
// machine.
constexpr double kDeadlineS = 20.0;

ChildResult tool(std::vector<std::string> args) {
  args.insert(args.begin(), kTool);
  ChildResult r = run_program(args, kDeadlineS);
  EXPECT_EQ(check_tool_run(r), "");
  return r;
}

std::string scratch_file(const std::string& name, const std::string& content) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string path =
      ::testing::TempDir() + "vistask_" + info->test_suite_name() + "_" + info->name() + "_" + name;
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

std::string pgm_header(unsigned width, unsigned height) {
  return "P5\n" + std::to_string(width) + " " + std::to_string(height) + "\n255\n";
}

// A bad option: status 2 and the option named.
void expect_bad_option(const std::vector<std::string>& args, const std::string& named) {
  const ChildResult r = tool(args);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr(named));
  EXPECT_THAT(r.err, ::testing::Not(HasSubstr("vpException")));
}

// A bad input: status 1 and each of `named` in the message. The command line is otherwise
// complete: the intrinsics and the tag size are required, so the run gets ViSP's sample
// camera (or, with --camera-xml, a tag size).
void expect_bad_input(std::vector<std::string> args, const std::vector<std::string>& named) {
  const bool xml = std::find(args.begin(), args.end(), "--camera-xml") != args.end();
  args.insert(args.end(), {xml ? "--tag-size" : "--sample-camera"});
  if (xml) args.push_back("0.05");
  const ChildResult r = tool(args);
  EXPECT_EQ(r.status, 1) << r.err;
  for (const std::string& n : named) EXPECT_THAT(r.err, HasSubstr(n));
}

}  // namespace

TEST(DetectTagsTool, FindsTheTagOfTheSampleFiles) {
  for (const std::string& path : {kTagPgm, kTagPng}) {
    const ChildResult r = tool({path, "--sample-camera"});
    EXPECT_EQ(r.status, 0);
    EXPECT_THAT(r.out, HasSubstr("(100x100)"));
    EXPECT_THAT(r.out, HasSubstr("\n1 tags, ids: 0\n"));
  }
}

TEST(DetectTagsTool, ZeroFocalLengthIsTheToolsOwnError) {
  // Before: ViSP's vpException. Alone, --fx needs the other intrinsics; with them, the
  // value is named.
  expect_bad_option({kTagPgm, "--fx", "0"}, "--fx");
  expect_bad_option({kTagPgm, "--fx", "0", "--fy", "600", "--cx", "50", "--cy", "50"},
                    "--fx = 0 is not a positive focal length");
}

TEST(DetectTagsTool, BadIntrinsicsNameTheOption) {
  const std::vector<std::string> good{"--fx", "600", "--fy", "600", "--cx", "50", "--cy", "50"};
  const std::vector<std::pair<std::string, std::string>> cases{
      {"--fx", "-600"}, {"--fx", "inf"}, {"--fy", "0"},   {"--fy", "nan"},
      {"--cx", "nan"},  {"--cy", "inf"}, {"--cy", "-inf"}};
  for (const auto& [option, value] : cases) {
    std::vector<std::string> args{kTagPgm};
    for (std::size_t k = 0; k < good.size(); k += 2)
      args.insert(args.end(), {good[k], good[k] == option ? value : good[k + 1]});
    expect_bad_option(args, option + " = ");
  }
}

TEST(DetectTagsTool, BadTagSizeDecimationThreadsAndOptionsAreStatusTwo) {
  expect_bad_option({kTagPgm, "--tag-size", "0"}, "--tag-size = 0 is not a positive length");
  expect_bad_option({kTagPgm, "--tag-size", "-0.05"}, "--tag-size = -0.05");
  expect_bad_option({kTagPgm, "--tag-size", "nan"}, "--tag-size = nan");
  expect_bad_option({kTagPgm, "--tag-size", "inf"}, "--tag-size = inf");
  expect_bad_option({kTagPgm, "--decimation", "0"}, "--decimation = 0 is not in 1..4096");
  expect_bad_option({kTagPgm, "--decimation", "-3"}, "--decimation = -3");
  expect_bad_option({kTagPgm, "--threads", "0"}, "--threads = 0 is not in 1..256");
  expect_bad_option({kTagPgm, "--family", "99h99"}, "--family");
  expect_bad_option({kTagPgm, "--bogus"}, "--bogus");
  expect_bad_option({}, "IMAGE is required");
}

TEST(DetectTagsTool, HelpIsASuccess) {
  const ChildResult r = tool({"--help"});
  EXPECT_EQ(r.status, 0);
  EXPECT_THAT(r.out, HasSubstr("--decimation"));
}

TEST(DetectTagsTool, PathsThatAreNotRegularFiles) {
  expect_bad_input({"/nonexistent/image.pgm"}, {"'/nonexistent/image.pgm'", "cannot open"});
  expect_bad_input({::testing::TempDir()}, {"is a directory, not a file"});
  expect_bad_input({"/dev/zero"}, {"'/dev/zero'", "is not a regular file"});
}

TEST(DetectTagsTool, MalformedPgmHeaders) {
  // The cases of issue 11 that hung, aborted or segfaulted, each named.
  const std::string extra_token = scratch_file("extra.pgm", "P5\n4 4\n4 255\n");
  expect_bad_input({extra_token}, {extra_token, "raster is truncated"});
  const std::string huge =
      scratch_file("huge.pgm", pgm_header(65536, 65537) + std::string(65536, '\0'));
  expect_bad_input({huge}, {huge, "65536 x 65537 px, a side above the limit of 32767 px"});
  const std::string wide = scratch_file("wide.pgm", pgm_header(40000, 3) + std::string(120000, 0));
  expect_bad_input({wide}, {"40000 x 3 px, a side above the limit"});
  const std::string cut = scratch_file("cut.pgm", "P5\n100 10");
  expect_bad_input({cut}, {"the header ends after the height"});
  const std::string short_raster = scratch_file("short.pgm", pgm_header(100, 100) + "xyz");
  expect_bad_input({short_raster}, {"3 bytes after the header", "needs 10000"});
  for (const std::string& path : {extra_token, huge, wide, cut, short_raster})
    std::remove(path.c_str());
}

TEST(DetectTagsTool, ImagesTooSmallForTheDetector) {
  const std::string one = scratch_file("one.pgm", pgm_header(1, 1) + "x");
  expect_bad_input({one}, {"(1x1) is too small for detection at decimation 2"});
  const std::string thin = scratch_file("thin.pgm", pgm_header(640, 2) + std::string(1280, 'x'));
  expect_bad_input({thin}, {"(640x2) is too small"});
  const std::string vga = scratch_file("vga.pgm", pgm_header(640, 480) + std::string(307200, 'x'));
  expect_bad_input({vga, "--decimation", "1000"}, {"(640x480) is too small", "decimation 1000"});
  for (const std::string& path : {one, thin, vga}) std::remove(path.c_str());
}

TEST(DetectTagsTool, PngDeclaringAHugeImage) {
  std::string png;
  {
    std::ifstream file(kTagPng, std::ios::binary);
    png.assign(std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>());
  }
  ASSERT_GT(png.size(), 24u);
  png[16] = 0, png[17] = 0, png[18] = 0x75, png[19] = 0x30;  // width 30000
  png[20] = 0, png[21] = 0, png[22] = 0x75, png[23] = 0x30;  // height 30000
  const std::string path = scratch_file("huge.png", png);
  expect_bad_input({path}, {"PNG: the image is 30000 x 30000 px = 900000000 pixels"});
  std::remove(path.c_str());
}

TEST(DetectTagsTool, BadCameraXml) {
  expect_bad_input({kTagPgm, "--camera-xml", "/nonexistent/camera.xml", "--camera-name", "left"},
                   {"read_camera_xml", "'/nonexistent/camera.xml'"});
  expect_bad_input({kTagPgm, "--camera-xml", "/dev/zero", "--camera-name", "left"},
                   {"is not a regular file"});
  const std::string xml = scratch_file("camera.xml", "<root><camera><name>left");
  expect_bad_input({kTagPgm, "--camera-xml", xml, "--camera-name", "left"}, {xml, "'left'"});
  std::remove(xml.c_str());
}

// Without intrinsics and a tag size the poses would be plausible and wrong: both are
// required, each named, unless --sample-camera stands for ViSP's sample camera and tags.
TEST(DetectTagsTool, IntrinsicsAndTagSizeAreRequired) {
  expect_bad_option({kTagPgm}, "the intrinsics are required: --fx --fy --cx --cy, or --camera-xml");
  expect_bad_option({kTagPgm, "--tag-size", "0.05"}, "the intrinsics are required");
  expect_bad_option({kTagPgm, "--fx", "600", "--fy", "600", "--cx", "50", "--cy", "50"},
                    "--tag-size is required");
  expect_bad_option(
      {kTagPgm, "--sample-camera", "--fx", "600", "--fy", "600", "--cx", "50", "--cy", "50"},
      "--fx excludes --sample-camera");
  const ChildResult given = tool(
      {kTagPgm, "--fx", "600", "--fy", "610", "--cx", "50", "--cy", "50", "--tag-size", "0.05"});
  EXPECT_EQ(given.status, 0) << given.err;
  EXPECT_THAT(given.out, HasSubstr("intrinsics px 600 py 610 u0 50 v0 50, tag size 0.05 m\n"));
  const ChildResult sample = tool({kTagPgm, "--sample-camera"});
  EXPECT_EQ(sample.status, 0) << sample.err;
  EXPECT_THAT(sample.out, HasSubstr("intrinsics px 615.1675 py 615.1675 u0 312.189 v0 243.4374, "
                                    "tag size 0.053 m\n"));
}

// Decision margin and hamming distance of each tag: the sample tag is an exact code word.
TEST(DetectTagsTool, PrintsTheDecodeQuality) {
  const ChildResult r = tool({kTagPgm, "--sample-camera"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto at = r.out.find("  hamming 0, decision margin ");
  ASSERT_NE(at, std::string::npos) << r.out;
  const double margin = std::stod(r.out.substr(at + 29));
  // A clean synthetic tag: the data cells are far from the threshold (at most 255).
  EXPECT_GT(margin, 100.0);
  EXPECT_LE(margin, 255.0);
}

namespace {

// The numbers of the first "  cMt: t = (x, y, z) m" line.
std::vector<double> translation(const std::string& out) {
  const auto at = out.find("cMt: t = (");
  EXPECT_NE(at, std::string::npos) << out;
  std::vector<double> t(3);
  std::sscanf(out.c_str() + at, "cMt: t = (%lf, %lf, %lf)", &t[0], &t[1], &t[2]);
  return t;
}

}  // namespace

// A tag of twice the size seen with the same corners is twice as far, on the same ray.
TEST(DetectTagsTool, TagSizePerId) {
  const ChildResult one = tool({kTagPgm, "--sample-camera", "--tag-size", "0.05"});
  const ChildResult two =
      tool({kTagPgm, "--sample-camera", "--tag-size", "0.05", "--tag-size-id", "0=0.1"});
  const ChildResult other =
      tool({kTagPgm, "--sample-camera", "--tag-size", "0.05", "--tag-size-id", "3=0.1"});
  ASSERT_EQ(one.status, 0);
  ASSERT_EQ(two.status, 0) << two.err;
  EXPECT_THAT(two.out, HasSubstr("tag size 0.05 m, id 0: 0.1 m\n"));
  EXPECT_THAT(two.out, HasSubstr("tag 0 (0.1 m)\n"));
  const std::vector<double> t1 = translation(one.out), t2 = translation(two.out);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(t2[i], 2.0 * t1[i], 2e-4) << i;  // printed to 0.1 mm
  EXPECT_EQ(translation(other.out), t1);  // another id's size changes nothing here
  expect_bad_option({kTagPgm, "--sample-camera", "--tag-size-id", "0:0.1"},
                    "--tag-size-id '0:0.1' is not ID=M");
  expect_bad_option({kTagPgm, "--sample-camera", "--tag-size-id", "-1=0.1"},
                    "--tag-size-id '-1=0.1' is not ID=M");
  expect_bad_option({kTagPgm, "--sample-camera", "--tag-size-id", "2=0"},
                    "--tag-size-id 2 = 0 is not a positive length");
}

// --no-refine keeps libapriltag's corners (moved to vistask's pixel convention); refined,
// the corners of the sample tag land on its cell edges, half-integers here.
TEST(DetectTagsTool, NoRefineKeepsTheDetectorsCorners) {
  const ChildResult refined = tool({kTagPgm, "--sample-camera"});
  const ChildResult raw = tool({kTagPgm, "--sample-camera", "--no-refine"});
  ASSERT_EQ(raw.status, 0) << raw.err;
  EXPECT_THAT(raw.out, HasSubstr(", corners not refined\n"));
  EXPECT_THAT(refined.out, HasSubstr("corners_px (u, v): (25.50, 73.50) (73.50, 73.50)"));
  EXPECT_THAT(raw.out, ::testing::Not(HasSubstr("corners_px (u, v): (25.50, 73.50)")));
  EXPECT_THAT(raw.out, HasSubstr("\n1 tags, ids: 0\n"));
}
