#include <vistask/core/tag_family.hpp>

#include <gtest/gtest.h>

using vistask::TagFamily;

TEST(TagFamily, NamesAreLibapriltagsSpelling) {
  EXPECT_EQ(to_string(TagFamily::Tag36h11), "tag36h11");
  EXPECT_EQ(to_string(TagFamily::Tag25h9), "tag25h9");
  EXPECT_EQ(to_string(TagFamily::Tag16h5), "tag16h5");
  EXPECT_EQ(to_string(TagFamily::TagCircle21h7), "tagCircle21h7");
  EXPECT_EQ(to_string(TagFamily::TagCircle49h12), "tagCircle49h12");
  EXPECT_EQ(to_string(TagFamily::TagCustom48h12), "tagCustom48h12");
  EXPECT_EQ(to_string(TagFamily::TagStandard41h12), "tagStandard41h12");
  EXPECT_EQ(to_string(TagFamily::TagStandard52h13), "tagStandard52h13");
}

TEST(TagFamily, AValueOutsideTheEnumerationIsNamedByItsNumber) {
  EXPECT_EQ(to_string(static_cast<TagFamily>(42)), "TagFamily(42)");
}
