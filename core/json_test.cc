#include "core/json.h"

#include <string>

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

std::string ArrayOf(size_t n, const std::string& item) {
  std::string text = "[";
  for (size_t i = 0; i < n; ++i) text += (i ? "," : "") + item;
  return text + "]";
}

TEST(JsonTest, CountsTheItemsOfEachArrayAndObjectOnItsOwn) {
  const JsonLimits three{kMaxJsonDepth, 3};
  EXPECT_TRUE(ParseJsonText(ArrayOf(3, ArrayOf(3, "1")), "s", three).ok());
  EXPECT_TRUE(ParseJsonText(R"({"a": [1, 2, 3], "b": {"x": 1, "y": [1], "z": {}}})", "s", three).ok());
  for (const std::string& bad :
       {ArrayOf(4, "1"), ArrayOf(2, ArrayOf(4, "[]")), ArrayOf(1, ArrayOf(4, "{}")),
        std::string(R"({"a": 1, "b": 2, "c": 3, "d": 4})"), std::string(R"([{"a": [1, 2, 3, 4]}])")}) {
    auto j = ParseJsonText(bad, "s.json", three);
    ASSERT_FALSE(j.ok()) << bad;
    EXPECT_NE(j.status().message().find("s.json: a JSON array or object holds more than 3 items"), std::string::npos)
        << j.status().message();
  }
}

TEST(JsonTest, StopsAtTheFirstItemPastTheBound) {
  // A million-item polygon followed by broken JSON: the bound is reported,
  // not the syntax error, so the parser stopped before reading that far.
  const std::string huge = R"({"ignore": [)" + ArrayOf(1000000, "[1,5]") + "]} trailing garbage";
  auto j = ParseJsonText(huge, "s.json", kPolygonFileLimits);
  ASSERT_FALSE(j.ok());
  EXPECT_NE(j.status().message().find("more than 10000 items"), std::string::npos) << j.status().message();
}

TEST(JsonTest, ErrorsDoNotEchoRawBytes) {
  auto j = ParseJsonText(std::string("{\"a\": \x1b[2J\xff}", 12), "s.json");
  ASSERT_FALSE(j.ok());
  for (char c : j.status().message()) EXPECT_TRUE(c >= 0x20 && c < 0x7f) << j.status().message();
}

}  // namespace
}  // namespace vidx
