// docs/troubleshooting.md has a row for every vs::ServoStatus in its stage table and for
// every vs::ExplorationStatus in its exploration table, so that a status added to the
// library without a cause and a fix on the page fails the suite.
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include <vistask/vs/exploration.hpp>
#include <vistask/vs/servo_status.hpp>

using namespace vistask;

namespace {

// The text of the page between the heading that starts with `from` and the next "## ".
std::string section(const std::string& page, const std::string& from) {
  const std::size_t at = page.find("\n## " + from);
  if (at == std::string::npos) return {};
  const std::size_t end = page.find("\n## ", at + 4);
  return page.substr(at, end == std::string::npos ? std::string::npos : end - at);
}

std::string read_page() {
  std::ifstream in(VISTASK_SOURCE_DIR "/docs/troubleshooting.md");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// True when a table row of `text` starts with the status's name in backquotes.
bool has_row(const std::string& text, const std::string& name) {
  return text.find("\n| `" + name + "` |") != std::string::npos;
}

}  // namespace

TEST(TroubleshootingPage, EveryStatusHasARow) {
  const std::string page = read_page();
  ASSERT_FALSE(page.empty()) << "docs/troubleshooting.md could not be read";
  const std::string stages = section(page, "Stage statuses");
  const std::string explorations = section(page, "Exploration statuses");
  ASSERT_FALSE(stages.empty());
  ASSERT_FALSE(explorations.empty());
  // The enumerations run from Running to CallableThrew and from Ok to CallableThrew.
  for (int s = static_cast<int>(vs::ServoStatus::Running);
       s <= static_cast<int>(vs::ServoStatus::CallableThrew); ++s) {
    const std::string name = vs::to_string(static_cast<vs::ServoStatus>(s));
    EXPECT_TRUE(has_row(stages, name)) << "no row for vs::ServoStatus::" << name;
  }
  for (int s = static_cast<int>(vs::ExplorationStatus::Ok);
       s <= static_cast<int>(vs::ExplorationStatus::CallableThrew); ++s) {
    const std::string name = vs::to_string(static_cast<vs::ExplorationStatus>(s));
    EXPECT_TRUE(has_row(explorations, name)) << "no row for vs::ExplorationStatus::" << name;
  }
}

TEST(TroubleshootingPage, ARowIsFoundOnlyInItsOwnTable) {
  // The check above is not satisfied by a name elsewhere on the page.
  const std::string text = "\n## A\n| `Ok` | x |\n## B\n| `Other` | y |\n";
  EXPECT_TRUE(has_row(section(text, "A"), "Ok"));
  EXPECT_FALSE(has_row(section(text, "B"), "Ok"));
  EXPECT_FALSE(has_row(section(text, "C"), "Ok"));
}
