// Every example, the study and the tools on their command line (examples/common/cli.hpp):
// --help exits 0 with the usage on stdout and nothing on stderr; an unknown option exits 2
// with one line on stderr that names it, before any work; no program ends by a signal.
#include <cctype>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_detect_tags_child.hpp"

using ::testing::HasSubstr;
using ::testing::StartsWith;
using vistask::tools::testing::ChildResult;
using vistask::tools::testing::run_program;

namespace {

struct Program {
  std::string name, path;
};

// The test's name says the program.
void PrintTo(const Program& p, std::ostream* os) {
  *os << p.name;
}

// VISTASK_PROGRAMS: "name=path,name=path,...".
std::vector<Program> programs() {
  std::vector<Program> out;
  std::stringstream list(VISTASK_PROGRAMS);
  std::string entry;
  while (std::getline(list, entry, ','))
    if (const auto eq = entry.find('='); eq != std::string::npos)
      out.push_back({entry.substr(0, eq), entry.substr(eq + 1)});
  return out;
}

// Starting a program loads ViSP's libraries: up to seconds on a loaded machine.
constexpr double kDeadlineS = 60.0;

class ProgramCli : public ::testing::TestWithParam<Program> {};

std::string ended(const ChildResult& r) {
  if (r.timed_out) return "timed out";
  if (!r.exited) return "signal " + std::to_string(r.signal);
  return "exit " + std::to_string(r.status);
}

}  // namespace

TEST_P(ProgramCli, HelpIsTheUsageOnStdoutAndExitZero) {
  const ChildResult r = run_program({GetParam().path, "--help"}, kDeadlineS);
  ASSERT_TRUE(r.exited) << ended(r);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("Usage: "));
  EXPECT_THAT(r.out, HasSubstr("--help"));
  EXPECT_EQ(r.err, "");
}

TEST_P(ProgramCli, UnknownOptionIsOneLineAndExitTwo) {
  // The tools take a positional input; given one, the unknown option is what is wrong.
  std::vector<std::string> args{GetParam().path};
  if (GetParam().name.rfind("vistask_", 0) == 0) args.push_back("input");
  args.push_back("--no-such-option");
  const ChildResult r = run_program(args, kDeadlineS);
  ASSERT_TRUE(r.exited) << ended(r);
  EXPECT_EQ(r.status, 2) << r.out << r.err;
  EXPECT_THAT(r.err, StartsWith(GetParam().name + ": "));
  EXPECT_THAT(r.err, HasSubstr("--no-such-option"));
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
  EXPECT_EQ(r.out, "");  // refused before any work
}

// Each option that takes a value shows its default ("--seed UINT=1"); a program whose only
// option is --help has none to show.
TEST_P(ProgramCli, HelpShowsTheDefaults) {
  const ChildResult r = run_program({GetParam().path, "--help"}, kDeadlineS);
  ASSERT_TRUE(r.exited) << ended(r);
  if (r.out.find("\n  --") == std::string::npos) GTEST_SKIP() << "no option but --help";
  EXPECT_THAT(r.out, ::testing::ContainsRegex("(TEXT|UINT|FLOAT|INT)[^ ]*=[^ ]+"));
}

INSTANTIATE_TEST_SUITE_P(Programs, ProgramCli, ::testing::ValuesIn(programs()),
                         [](const ::testing::TestParamInfo<Program>& param) {
                           std::string n = "p" + param.param.name;
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

TEST(ProgramCli, EveryProgramIsListed) {
  EXPECT_EQ(programs().size(), 16u);
}
