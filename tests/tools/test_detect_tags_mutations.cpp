// vistask_detect_tags fed 1,000 seeded mutations of each valid image of tests/data (bit
// flips, truncation, header-token changes, dimension changes, duplicated blocks): every
// run ends within 5 s, by itself, with status 0, 1 or 2 and at most one line on stderr.
//
// Each run is a child process: a fork of this test that calls the tool's function
// (examples/tools/vistask_detect_tags.hpp) on the mutated file, so that 2,000 runs do not
// each load ViSP's 250 shared libraries (about 0.4 s of CPU per start). A seeded sample of
// the mutations also runs through the installed program (fork and exec), which must end
// the same way: same status, same stderr.
//
// Seven runs in eight use a family of few codes (16h5, 25h9, circle21h7), whose detector
// libapriltag builds in milliseconds; the others use the default 36h11, whose decode table
// takes about 0.3 s to build, and find the tag in the lightly mutated files.
#include <algorithm>
#include <array>
#include <cctype>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_detect_tags_child.hpp"
#include "vistask_detect_tags.hpp"

using vistask::tools::testing::check_tool_run;
using vistask::tools::testing::ChildResult;
using vistask::tools::testing::run_children;
using vistask::tools::testing::run_program;

namespace {

constexpr int kMutations = 1000;
constexpr double kDeadlineS = 5.0;
// Runs also through the program, out of the 1,000.
constexpr int kProgramRuns = 5;

std::string read_file(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

std::size_t pick(std::mt19937& rng, std::size_t n) {
  return n == 0 ? 0 : std::uniform_int_distribution<std::size_t>(0, n - 1)(rng);
}

// A length biased towards the header: half the picks fall in the first `header` bytes.
std::size_t pick_offset(std::mt19937& rng, std::size_t size, std::size_t header) {
  return rng() % 2 ? pick(rng, std::min(size, header)) : pick(rng, size);
}

const std::vector<std::string> kTokens{"",
                                       "0",
                                       "1",
                                       "2",
                                       "3",
                                       "7",
                                       "8",
                                       "99",
                                       "101",
                                       "255",
                                       "256",
                                       "32767",
                                       "32768",
                                       "40000",
                                       "65535",
                                       "65536",
                                       "65537",
                                       "4294967295",
                                       "-1",
                                       "+5",
                                       "1e3",
                                       "abc",
                                       "#",
                                       "P2",
                                       "P5",
                                       "P6",
                                       "P7",
                                       "4294967296",
                                       "18446744073709551616",
                                       "99999999999999999999999999"};

const std::vector<std::uint32_t> kDimensions{
    0,   1,    2,    3,     7,     8,     9,     50,    99,    100,      101,
    200, 1000, 8192, 32767, 32768, 40000, 65535, 65536, 65537, 1u << 31, 0xffffffffu};

// ---- common mutations -------------------------------------------------------------------

void flip_bits(std::string& s, std::mt19937& rng, std::size_t header) {
  const int flips = 1 + static_cast<int>(pick(rng, 16));
  for (int k = 0; k < flips && !s.empty(); ++k)
    s[pick_offset(rng, s.size(), header)] ^= static_cast<char>(1u << pick(rng, 8));
}

void truncate(std::string& s, std::mt19937& rng, std::size_t header) {
  s.resize(pick_offset(rng, s.size(), header));
}

void duplicate_block(std::string& s, std::mt19937& rng, std::size_t header) {
  if (s.empty()) return;
  const std::size_t from = pick_offset(rng, s.size(), header);
  const std::size_t length = 1 + pick(rng, std::min<std::size_t>(s.size() - from, 4096));
  const std::string block = s.substr(from, length);
  const std::size_t to = rng() % 2 ? from + length : pick_offset(rng, s.size() + 1, header);
  const int copies = 1 + static_cast<int>(pick(rng, 3));
  for (int c = 0; c < copies; ++c) s.insert(std::min(to, s.size()), block);
}

// ---- PGM: the header is four tokens, magic, width, height, maxval ------------------------

struct Span {
  std::size_t begin, end;
};

std::vector<Span> pgm_tokens(const std::string& s) {
  std::vector<Span> tokens;
  std::size_t k = 0;
  while (tokens.size() < 4 && k < s.size()) {
    while (k < s.size() && std::isspace(static_cast<unsigned char>(s[k]))) ++k;
    const std::size_t begin = k;
    while (k < s.size() && !std::isspace(static_cast<unsigned char>(s[k]))) ++k;
    if (k > begin) tokens.push_back({begin, k});
  }
  return tokens;
}

void change_pgm_token(std::string& s, std::mt19937& rng) {
  const std::vector<Span> tokens = pgm_tokens(s);
  if (tokens.empty()) return;
  const Span t = tokens[pick(rng, tokens.size())];
  switch (pick(rng, 5)) {
    case 0:  // replace it
      s.replace(t.begin, t.end - t.begin, kTokens[pick(rng, kTokens.size())]);
      break;
    case 1:  // one extra token after it
      s.insert(t.end, " " + kTokens[pick(rng, kTokens.size())]);
      break;
    case 2:  // remove it
      s.erase(t.begin, t.end - t.begin);
      break;
    case 3:  // a comment after it
      s.insert(t.end, rng() % 2 ? " # comment\n" : "#");
      break;
    default:  // the whitespace after it removed or doubled
      if (t.end < s.size()) {
        if (rng() % 2)
          s.erase(t.end, 1);
        else
          s.insert(t.end, 1, s[t.end]);
      }
  }
}

void change_pgm_dimensions(std::string& s, std::mt19937& rng) {
  std::vector<Span> tokens = pgm_tokens(s);
  if (tokens.size() < 3) return;
  const int which = static_cast<int>(pick(rng, 3));  // width, height or both
  for (int k = 2; k >= 1; --k) {  // height first: replacing it keeps the width's offsets
    if (which != 2 && which != k - 1) continue;
    const std::uint32_t v =
        rng() % 4 ? kDimensions[pick(rng, kDimensions.size())] : static_cast<std::uint32_t>(rng());
    s.replace(tokens[k].begin, tokens[k].end - tokens[k].begin, std::to_string(v));
  }
}

std::string mutate_pgm(const std::string& seed, std::mt19937& rng) {
  std::string s = seed;
  const std::size_t header = 16;
  const int rounds = rng() % 4 == 0 ? 2 : 1;
  for (int r = 0; r < rounds; ++r) {
    switch (pick(rng, 5)) {
      case 0:
        flip_bits(s, rng, header);
        break;
      case 1:
        truncate(s, rng, header);
        break;
      case 2:
        change_pgm_token(s, rng);
        break;
      case 3:
        change_pgm_dimensions(s, rng);
        break;
      default:
        duplicate_block(s, rng, header);
    }
  }
  return s;
}

// ---- PNG: chunks of length, type, data and CRC -------------------------------------------

std::uint32_t crc32(const std::string& s, std::size_t begin, std::size_t end) {
  std::uint32_t c = 0xffffffffu;
  for (std::size_t k = begin; k < end; ++k) {
    c ^= static_cast<unsigned char>(s[k]);
    for (int b = 0; b < 8; ++b) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
  }
  return c ^ 0xffffffffu;
}

void put_32(std::string& s, std::size_t at, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) s[at + k] = static_cast<char>(v >> (24 - 8 * k));
}

std::uint32_t get_32(const std::string& s, std::size_t at) {
  std::uint32_t v = 0;
  for (int k = 0; k < 4; ++k) v = (v << 8) | static_cast<unsigned char>(s[at + k]);
  return v;
}

// Offsets of the chunks of an unmutated PNG.
std::vector<std::size_t> png_chunks(const std::string& s) {
  std::vector<std::size_t> chunks;
  for (std::size_t at = 8; at + 12 <= s.size(); at += 12 + get_32(s, at)) chunks.push_back(at);
  return chunks;
}

// IHDR fields changed, with the CRC fixed in half the cases so that libpng reads on.
void change_png_header(std::string& s, std::mt19937& rng, bool dimensions) {
  if (s.size() < 33) return;
  if (dimensions) {
    const int which = static_cast<int>(pick(rng, 3));
    for (int k = 0; k < 2; ++k) {
      if (which != 2 && which != k) continue;
      put_32(s, 16 + 4 * k,
             rng() % 4 ? kDimensions[pick(rng, kDimensions.size())]
                       : static_cast<std::uint32_t>(rng()));
    }
  } else {
    // Bit depth, colour type, compression, filter, interlace.
    const std::array<std::uint8_t, 9> values{0, 1, 2, 3, 4, 6, 8, 16, 255};
    s[24 + pick(rng, 5)] = static_cast<char>(values[pick(rng, values.size())]);
  }
  if (rng() % 2) put_32(s, 29, crc32(s, 12, 29));
}

void change_png_chunk(std::string& s, std::mt19937& rng, const std::vector<std::size_t>& chunks) {
  const std::size_t at = chunks[pick(rng, chunks.size())];
  if (at + 8 > s.size()) return;
  if (rng() % 2) {
    const std::array<std::uint32_t, 6> lengths{0, 1, 13, 0x7fffffffu, 0x80000000u, 0xffffffffu};
    put_32(s, at,
           rng() % 2 ? lengths[pick(rng, lengths.size())] : static_cast<std::uint32_t>(rng()));
  } else {
    const std::array<const char*, 6> types{"IHDR", "IDAT", "IEND", "PLTE", "tRNS", "zzzz"};
    s.replace(at + 4, 4, types[pick(rng, types.size())]);
  }
}

std::string mutate_png(const std::string& seed, std::mt19937& rng) {
  std::string s = seed;
  const std::vector<std::size_t> chunks = png_chunks(seed);
  const std::size_t header = 33;
  const int rounds = rng() % 4 == 0 ? 2 : 1;
  for (int r = 0; r < rounds; ++r) {
    switch (pick(rng, 6)) {
      case 0:
        flip_bits(s, rng, header);
        break;
      case 1:
        truncate(s, rng, header);
        break;
      case 2:
        change_png_chunk(s, rng, chunks);
        break;
      case 3:
        change_png_header(s, rng, true);
        break;
      case 4:
        change_png_header(s, rng, false);
        break;
      default:
        if (rng() % 2 && chunks.size() > 1) {  // a whole chunk repeated
          const std::size_t c = pick(rng, chunks.size());
          const std::size_t end = c + 1 < chunks.size() ? chunks[c + 1] : seed.size();
          s.insert(std::min(end, s.size()), seed.substr(chunks[c], end - chunks[c]));
        } else {
          duplicate_block(s, rng, header);
        }
    }
  }
  return s;
}

// ---- the runs ---------------------------------------------------------------------------

void run_mutations(const std::string& seed_name,
                   std::string (*mutate)(const std::string&, std::mt19937&), unsigned seed) {
  const std::string seed_file = read_file(std::string(VISTASK_TEST_DATA_DIR) + "/" + seed_name);
  ASSERT_GT(seed_file.size(), 100u);
  const std::string dir = ::testing::TempDir() + "vistask_detect_tags_mutations_" + seed_name;
  std::vector<std::string> paths;
  std::vector<std::vector<std::string>> options;
  std::vector<std::function<int()>> bodies;
  std::mt19937 rng(seed);
  const std::string ext = seed_name.substr(seed_name.rfind('.'));
  for (int k = 0; k < kMutations; ++k) {
    paths.push_back(dir + "_" + std::to_string(k) + ext);
    std::ofstream(paths.back(), std::ios::binary) << mutate(seed_file, rng);
    options.emplace_back(std::vector<std::string>{"--sample-camera"});  // intrinsics required
    const std::array<const char*, 3> families{"16h5", "25h9", "circle21h7"};
    if (rng() % 8 != 0)
      options.back().insert(options.back().end(), {"--family", families[pick(rng, 3)]});
    // One run in four with a decimation, so that its check against the image size runs.
    const std::array<const char*, 5> decimations{"1", "1.5", "2", "4", "100"};
    if (rng() % 4 == 0)
      options.back().insert(options.back().end(), {"--decimation", decimations[pick(rng, 5)]});
  }
  for (int k = 0; k < kMutations; ++k) {
    bodies.push_back([&, k] {
      std::vector<std::string> args{"vistask_detect_tags", paths[k]};
      args.insert(args.end(), options[k].begin(), options[k].end());
      std::vector<char*> argv;
      for (std::string& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      return vistask_detect_tags(static_cast<int>(args.size()), argv.data());
    });
  }
  const std::vector<ChildResult> results = run_children(bodies, kDeadlineS, 2);

  std::map<int, int> by_status;
  double slowest = 0.0;
  int failures = 0;
  for (int k = 0; k < kMutations; ++k) {
    const ChildResult& r = results[k];
    const std::string problem = check_tool_run(r);
    if (!problem.empty() && ++failures <= 20) ADD_FAILURE() << paths[k] << ": " << problem;
    ++by_status[r.exited ? r.status : -1];
    slowest = std::max(slowest, r.seconds);
  }
  std::printf("%s: %d mutations, status 0: %d, 1: %d, 2: %d; slowest run %.3f s\n",
              seed_name.c_str(), kMutations, by_status[0], by_status[1], by_status[2], slowest);
  EXPECT_EQ(failures, 0);
  // Each mutation kind reaches the decoder, and some reach the detector.
  EXPECT_GT(by_status[0], 0);
  EXPECT_GT(by_status[1], 0);

  // A seeded sample through the program: it must end as the forked run did.
  std::mt19937 sample(seed + 1);
  for (int n = 0; n < kProgramRuns; ++n) {
    const auto k = static_cast<int>(pick(sample, kMutations));
    std::vector<std::string> args{VISTASK_DETECT_TAGS_EXE, paths[k]};
    args.insert(args.end(), options[k].begin(), options[k].end());
    // The program's start (loading ViSP) is not the input's: a longer deadline.
    const ChildResult p = run_program(args, 30.0);
    EXPECT_EQ(check_tool_run(p), "") << paths[k];
    EXPECT_EQ(p.status, results[k].status) << paths[k];
    EXPECT_EQ(p.err, results[k].err) << paths[k];
  }
  if (failures == 0)
    for (const std::string& path : paths) std::remove(path.c_str());
}

}  // namespace

TEST(DetectTagsMutations, PgmMutationsEndWithAStatusAndOneLine) {
  run_mutations("tag36h11_0_100x100.pgm", mutate_pgm, 2024);
}

TEST(DetectTagsMutations, PngMutationsEndWithAStatusAndOneLine) {
  run_mutations("tag36h11_0_100x100.png", mutate_png, 4048);
}
