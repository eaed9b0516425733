// Seeded mutations of valid PCD files (tests/data/pcd): bit flips, truncation, header-token
// changes, dimension changes, duplicated and deleted blocks. Each mutation goes through the
// library in-process (parse_pcd, then the segmenter the tool would run), which may only
// return or throw vistask::Error. FORK_RUNS of them, spread over the MUTATIONS, also go
// through the tool's function in a forked child (this process has its libraries loaded
// already), and PROGRAM_RUNS of those through the program TOOL too (fork and exec), each
// with a 5 s limit (the test's, not the tool's): it must end by exit 0, 1 or 2, never by a
// signal, with exit 1 exactly when the library refused the file, one line on stderr for 1
// and 2, and one "status" line on stdout for 0; the program as the forked function did.
//
//   pcd_mutations TOOL SEED_DIR MUTATIONS FORK_RUNS PROGRAM_RUNS [SEED]
//
// Exit 0 when every mutation passes; otherwise each failure is printed with its index and
// the mutated file is kept in the scratch folder (derive_seed(SEED, index) remakes it).
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <vistask/core/error.hpp>
#include <vistask/core/random.hpp>
#include <vistask/perception/pcd_io.hpp>
#include <vistask/perception/tabletop.hpp>

#include "vistask_tabletop_pcd.hpp"

namespace {

using namespace vistask;
using MutationRng = std::mt19937_64;

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::size_t below(MutationRng& rng, std::size_t n) {
  return n == 0 ? 0 : std::uniform_int_distribution<std::size_t>(0, n - 1)(rng);
}

//! Where the header ends (after the DATA line), or the whole size.
std::size_t header_end(const std::string& s) {
  const std::size_t d = s.find("\nDATA ");
  if (d == std::string::npos) return s.size();
  const std::size_t nl = s.find('\n', d + 1);
  return nl == std::string::npos ? s.size() : nl + 1;
}

const char* const kHostileTokens[] = {"-1",
                                      "0",
                                      "1",
                                      "2",
                                      "3",
                                      "7",
                                      "8",
                                      "16",
                                      "255",
                                      "65536",
                                      "2147483647",
                                      "2147483648",
                                      "4294967295",
                                      "4294967296",
                                      "18446744073709551615",
                                      "99999999999999999999",
                                      "200000000",
                                      "1e9",
                                      "nan",
                                      "inf",
                                      "-nan",
                                      "abc",
                                      "F",
                                      "U",
                                      "I",
                                      "x",
                                      "y",
                                      "z",
                                      "rgb",
                                      "_",
                                      "ascii",
                                      "binary",
                                      "binary_compressed",
                                      "foo",
                                      "2.9e38",
                                      "-0",
                                      "+4",
                                      "0x10",
                                      "4 4",
                                      ""};

//! Replaces one token of a header line (or adds or removes one).
void change_header_token(std::string& s, MutationRng& rng) {
  const std::size_t end = header_end(s);
  std::vector<std::pair<std::size_t, std::size_t>> tokens;  // offset, length
  for (std::size_t i = 0; i < end;) {
    while (i < end && (s[i] == ' ' || s[i] == '\n')) ++i;
    const std::size_t start = i;
    while (i < end && s[i] != ' ' && s[i] != '\n') ++i;
    if (i > start) tokens.emplace_back(start, i - start);
  }
  if (tokens.empty()) return;
  const auto [at, len] = tokens[below(rng, tokens.size())];
  const std::string value = kHostileTokens[below(rng, std::size(kHostileTokens))];
  switch (below(rng, 4)) {
    case 0:
    case 1:
      s.replace(at, len, value);
      break;
    case 2:
      s.insert(at, value + " ");  // one more token
      break;
    default:
      s.erase(at, std::min(len + 1, s.size() - at));  // one token fewer
  }
}

//! Sets WIDTH, HEIGHT and POINTS to other values, consistent or not.
void change_dimensions(std::string& s, MutationRng& rng) {
  auto set = [&](const std::string& key, std::uint64_t v) {
    const std::size_t k = s.find("\n" + key + " ");
    if (k == std::string::npos || k > header_end(s)) return;
    const std::size_t from = k + key.size() + 2, to = s.find('\n', from);
    if (to == std::string::npos) return;
    s.replace(from, to - from, std::to_string(v));
  };
  const std::uint64_t choices[] = {0,
                                   1,
                                   2,
                                   3,
                                   47,
                                   48,
                                   64,
                                   3071,
                                   3072,
                                   3073,
                                   6144,
                                   100000,
                                   200000000,
                                   4294967295ull,
                                   4294967296ull};
  std::uint64_t w = 64, h = 48;
  switch (below(rng, 4)) {
    case 0:  // swapped
      std::swap(w, h);
      break;
    case 1:  // unorganised
      w = 64 * 48;
      h = 1;
      break;
    case 2:
      w = choices[below(rng, std::size(choices))];
      break;
    default:
      h = choices[below(rng, std::size(choices))];
  }
  set("WIDTH", w);
  set("HEIGHT", h);
  if (below(rng, 3) != 0)
    set("POINTS", w * h);
  else
    set("POINTS", choices[below(rng, std::size(choices))]);
}

std::string mutate(std::string s, MutationRng& rng) {
  const std::size_t ops = 1 + below(rng, 3);
  for (std::size_t op = 0; op < ops && !s.empty(); ++op) {
    switch (below(rng, 6)) {
      case 0: {  // bit flips, half of the time in the header or just after it
        const std::size_t flips = 1 + below(rng, 8);
        const std::size_t span =
            below(rng, 2) == 0 ? std::min(s.size(), header_end(s) + 16) : s.size();
        for (std::size_t k = 0; k < flips; ++k)
          s[below(rng, span)] ^= static_cast<char>(1u << below(rng, 8));
        break;
      }
      case 1:  // truncation
        s.resize(below(rng, s.size()));
        break;
      case 2:
        change_header_token(s, rng);
        break;
      case 3:
        change_dimensions(s, rng);
        break;
      case 4: {  // a duplicated block
        const std::size_t from = below(rng, s.size());
        const std::size_t len = 1 + below(rng, std::min<std::size_t>(s.size() - from, 4096));
        s.insert(below(rng, s.size() + 1), s.substr(from, len));
        break;
      }
      default: {  // a deleted block
        const std::size_t from = below(rng, s.size());
        s.erase(from, 1 + below(rng, std::min<std::size_t>(s.size() - from, 256)));
      }
    }
  }
  return s;
}

perception::TabletopParams tool_params() {
  perception::TabletopParams p;  // as the tool's options below set them
  p.up_k = vpTranslationVector(0.0, 0.0, -1.0);
  p.min_cluster_points = 20;
  return p;
}
const char* const kToolOptions[] = {"--up", "0,0,-1", "--min-points", "20"};

struct Run {
  bool finished{false};  //!< within the time limit
  bool signalled{false};
  int code{-1};
  std::string out, err;
  double seconds{0.0};
};

//! The tool on one file in a child process, killed after `limit` seconds: the program
//! (fork and exec), or, with `in_fork`, the tool's function in a fork of this process, which
//! has the libraries loaded already.
Run run_tool(const std::string& tool, const std::string& file, const std::string& scratch,
             double limit, bool in_fork) {
  Run r;
  const std::string out_path = scratch + "/stdout", err_path = scratch + "/stderr";
  std::vector<std::string> args{tool, file};
  args.insert(args.end(), std::begin(kToolOptions), std::end(kToolOptions));
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const auto start = std::chrono::steady_clock::now();
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) {
    r.err = std::string("cannot fork: ") + std::strerror(errno);
    return r;
  }
  if (pid == 0) {
    const int out = open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out < 0 || err < 0) _exit(125);
    dup2(out, STDOUT_FILENO);
    dup2(err, STDERR_FILENO);
    close(out);
    close(err);
    if (!in_fork) {
      execv(argv[0], argv.data());
      std::perror("execv");
      _exit(126);
    }
    const int code = vistask_tabletop_pcd(static_cast<int>(args.size()), argv.data());
    std::fflush(nullptr);
    _exit(code);  // not exit(): this process's atexit handlers belong to the parent
  }
  int status = 0;
  for (;;) {
    const pid_t done = waitpid(pid, &status, WNOHANG);
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (done == pid) break;
    if (r.seconds > limit) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      r.out = slurp(out_path);
      r.err = slurp(err_path);
      return r;  // not finished
    }
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  r.finished = true;
  r.signalled = WIFSIGNALED(status);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out_path);
  r.err = slurp(err_path);
  return r;
}

std::size_t count_lines(const std::string& s) {
  return std::count(s.begin(), s.end(), '\n');
}

constexpr double kLimitS = 5.0;

//! What a run of the tool must look like: it ended by itself within kLimitS with 0, 1 or 2;
//! 1 exactly when the library refused the file, with one line of the tool's on stderr; 0
//! with a status line on stdout. Empty when it does, else what is wrong.
std::string check_run(const Run& run, bool refused) {
  const std::string prefix = "vistask_tabletop_pcd: ";
  if (!run.finished) return "the tool ran past 5 s";
  if (run.signalled) return "the tool ended by a signal";
  if (run.code != 0 && run.code != 1 && run.code != 2)
    return "the tool's exit status is " + std::to_string(run.code) + ": " + run.err;
  if (run.code != (refused ? 1 : 0))
    return "the tool's exit status " + std::to_string(run.code) + " but the library " +
           (refused ? "refused" : "read") + " the file";
  if (run.code != 0 && (count_lines(run.err) != 1 || run.err.rfind(prefix, 0) != 0))
    return "not one line on stderr: " + run.err;
  if (run.code == 0 && run.out.find("\nstatus ") == std::string::npos)
    return "no status line on stdout: " + run.out;
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 6) {
    std::fprintf(stderr,
                 "usage: pcd_mutations TOOL SEED_DIR MUTATIONS FORK_RUNS PROGRAM_RUNS [SEED]\n");
    return 2;
  }
  const std::string tool = argv[1], dir = argv[2];
  const std::size_t mutations = std::stoul(argv[3]), fork_runs = std::stoul(argv[4]),
                    program_runs = std::stoul(argv[5]);
  const std::uint64_t seed = argc > 6 ? std::stoull(argv[6]) : 1;
  const std::vector<std::string> names{"tabletop_64x48_ascii.pcd", "tabletop_64x48_binary.pcd",
                                       "tabletop_64x48_compressed.pcd"};
  std::vector<std::string> seeds;
  for (const std::string& n : names) {
    seeds.push_back(slurp(dir + "/" + n));
    if (seeds.back().empty()) {
      std::fprintf(stderr, "pcd_mutations: cannot read %s/%s\n", dir.c_str(), n.c_str());
      return 2;
    }
  }
  std::string scratch = (std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp");
  scratch += "/vistask_pcd_mutations_XXXXXX";
  if (!mkdtemp(scratch.data())) {
    std::perror("pcd_mutations: mkdtemp");
    return 2;
  }

  const perception::TabletopParams params = tool_params();
  perception::TabletopSegmenter fast(params);
  std::map<std::string, std::size_t> outcomes;
  std::size_t failures = 0, forked = 0, spawned = 0;
  double slowest = 0.0, fork_seconds = 0.0, program_seconds = 0.0;
  const auto start = std::chrono::steady_clock::now();
  const std::size_t every = fork_runs == 0 ? 0 : std::max<std::size_t>(1, mutations / fork_runs);
  const std::size_t program_every =
      program_runs == 0 ? 0 : std::max<std::size_t>(1, fork_runs / program_runs);
  for (std::size_t k = 0; k < mutations; ++k) {
    MutationRng rng(derive_seed(seed, k));
    const std::string name = "mutation_" + std::to_string(k) + ".pcd";
    const std::string bytes = mutate(seeds[k % seeds.size()], rng);
    std::string failure;
    bool refused = false;
    // In-process: a vistask::Error or a result, nothing else.
    try {
      const perception::OrganisedCloud cloud = perception::parse_pcd(bytes, name);
      const perception::TabletopResult r =
          cloud.organised() ? fast.segment(cloud) : perception::segment_tabletop_pcl(cloud, params);
      ++outcomes["read, " + perception::to_string(r.status)];
    } catch (const Error& e) {
      refused = true;
      ++outcomes["refused"];
      if (std::string(e.what()).find(name) == std::string::npos)
        failure = "the error does not name the file: " + std::string(e.what());
    } catch (const std::exception& e) {
      failure = std::string("an exception that is not vistask::Error: ") + e.what();
    }
    if (failure.empty() && every > 0 && k % every == 0 && forked < fork_runs) {
      const std::string file = scratch + "/" + name;
      std::ofstream(file, std::ios::binary) << bytes;
      const Run run = run_tool(tool, file, scratch, kLimitS, true);
      ++forked;
      fork_seconds += run.seconds;
      slowest = std::max(slowest, run.seconds);
      failure = check_run(run, refused);
      // A spread sample also through the program, which must end the same way.
      if (failure.empty() && program_every > 0 && (forked - 1) % program_every == 0 &&
          spawned < program_runs) {
        const Run program = run_tool(tool, file, scratch, kLimitS, false);
        ++spawned;
        program_seconds += program.seconds;
        failure = check_run(program, refused);
        if (failure.empty() && (program.code != run.code || program.err != run.err))
          failure = "the program ended with " + std::to_string(program.code) + " '" + program.err +
                    "', the forked tool with " + std::to_string(run.code) + " '" + run.err + "'";
      }
      if (failure.empty()) std::remove(file.c_str());
    }
    if (!failure.empty()) {
      ++failures;
      const std::string kept = scratch + "/failed_" + name;
      std::ofstream(kept, std::ios::binary) << bytes;
      std::printf("FAILED mutation %zu (of %s): %s\n  kept as %s\n", k,
                  names[k % names.size()].c_str(), failure.c_str(), kept.c_str());
    }
  }
  const double total =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "%zu mutations (seed %llu) in-process; %zu of them through the tool in a forked child "
      "(slowest %.3f s, %.3f s each on average) and %zu of those through %s too (%.3f s each "
      "on average); %.1f s in all\n",
      mutations, static_cast<unsigned long long>(seed), forked, slowest,
      forked ? fork_seconds / static_cast<double>(forked) : 0.0, spawned, tool.c_str(),
      spawned ? program_seconds / static_cast<double>(spawned) : 0.0, total);
  for (const auto& [what, n] : outcomes) std::printf("  %-22s %zu\n", what.c_str(), n);
  std::printf("%zu failures\n", failures);
  std::remove((scratch + "/stdout").c_str());
  std::remove((scratch + "/stderr").c_str());
  if (failures == 0) rmdir(scratch.c_str());
  return failures == 0 ? 0 : 1;
}
