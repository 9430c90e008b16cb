#include "core/json.h"

#include <gtest/gtest.h>

namespace vidx {
namespace {

TEST(JsonTest, ParsesADocument) {
  auto j = ParseJsonText(R"({"ignore": [[[0, 0], [1, 0], [1, 1]]]})", "s.json");
  ASSERT_TRUE(j.ok()) << j.status().message();
  EXPECT_EQ((*j)["ignore"][0].size(), 3u);
}

TEST(JsonTest, RefusesDeepNestingBeforeBuildingIt) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  auto j = ParseJsonText(deep, "s.json");
  ASSERT_FALSE(j.ok());
  EXPECT_NE(j.status().message().find("nested deeper"), std::string::npos) << j.status().message();
  EXPECT_TRUE(ParseJsonText(std::string(kMaxJsonDepth, '[') + std::string(kMaxJsonDepth, ']'), "s").ok());
}

TEST(JsonTest, ErrorsDoNotEchoRawBytes) {
  auto j = ParseJsonText(std::string("{\"a\": \x1b[2J\xff}", 12), "s.json");
  ASSERT_FALSE(j.ok());
  for (char c : j.status().message()) EXPECT_TRUE(c >= 0x20 && c < 0x7f) << j.status().message();
}

}  // namespace
}  // namespace vidx
