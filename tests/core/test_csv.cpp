// CSV cells: plain text as it is; a separator, a quote or a line break quoted, quotes doubled.

#include <gtest/gtest.h>

#include <vistask/core/csv.hpp>

using vistask::csv_cell;

TEST(CsvCell, PlainTextIsLeftAsItIs) {
  EXPECT_EQ(csv_cell("wam/q3"), "wam/q3");
  EXPECT_EQ(csv_cell(""), "");
}

TEST(CsvCell, SeparatorsQuotesAndLineBreaksAreQuoted) {
  EXPECT_EQ(csv_cell("p2p(a, b)"), "\"p2p(a, b)\"");
  EXPECT_EQ(csv_cell("say \"yes\""), "\"say \"\"yes\"\"\"");
  EXPECT_EQ(csv_cell("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(csv_cell("cr\r"), "\"cr\r\"");
}
