// Progress on a file (not a terminal): a plain line now and then, and one at the end.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include <vistask/report/progress.hpp>

using vistask::report::Progress;

namespace {

std::vector<std::string> lines_of(std::FILE* f) {
  std::rewind(f);
  std::vector<std::string> out;
  char buf[256];
  while (std::fgets(buf, sizeof buf, f)) out.emplace_back(buf);
  return out;
}

}  // namespace

TEST(Progress, PlainLinesEveryTenPercentWhenNotATerminal) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    Progress p("run", 200, f);
    EXPECT_FALSE(p.terminal());
    for (int i = 0; i < 200; ++i) p.advance();
    p.finish();
  }
  const auto lines = lines_of(f);
  std::fclose(f);
  // 10 %, 20 %, ... 100 %, then the end line.
  ASSERT_EQ(lines.size(), 11u);
  EXPECT_EQ(lines[0], "run: 10 % (20 of 200)\n");
  EXPECT_EQ(lines[9], "run: 100 % (200 of 200)\n");
  EXPECT_EQ(lines[10], "run: done after 200 of 200 steps\n");
  for (const auto& l : lines) EXPECT_EQ(l.find('\r'), std::string::npos);
}

TEST(Progress, EarlyFinishSaysWhereItStopped) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    Progress p("servo", 300, f);
    for (int i = 0; i < 45; ++i) p.advance();
    p.finish("Converged");
    p.advance();  // after the end: nothing more
  }
  const auto lines = lines_of(f);
  std::fclose(f);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.back(), "servo: Converged after 45 of 300 steps\n");
  EXPECT_EQ(lines.size(), 2u);  // 10 %, then the end
}
