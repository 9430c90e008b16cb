#include "core/strings.h"

#include <gtest/gtest.h>

namespace vidx {
namespace {

TEST(SplitListTest, TrimsAndDropsEmptyItems) {
  EXPECT_EQ(SplitList("a, b,,c ,\t"), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_TRUE(SplitList("").empty());
  EXPECT_TRUE(SplitList(" , ").empty());
  EXPECT_EQ(SplitList("x;y z", ';'), (std::vector<std::string>{"x", "y z"}));
}

TEST(ParseNumberListTest, ParsesNumbersInRange) {
  StatusOr<std::vector<double>> values = ParseNumberList("angles", "0, -30,45.5", -90, 90);
  ASSERT_TRUE(values.ok()) << values.status().ToString();
  EXPECT_EQ(*values, (std::vector<double>{0, -30, 45.5}));
}

TEST(ParseNumberListTest, RejectsBadItemsNamingTheField) {
  for (const char* text : {"1,abc", "1,2x", "100", "", " , "}) {
    StatusOr<std::vector<double>> values = ParseNumberList("angles", text, -90, 90);
    ASSERT_FALSE(values.ok()) << text;
    EXPECT_EQ(values.status().code(), Status::Code::kInvalidArgument);
    EXPECT_NE(values.status().message().find("angles"), std::string::npos) << values.status().message();
  }
}

}  // namespace
}  // namespace vidx
