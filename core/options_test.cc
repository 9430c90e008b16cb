#include "core/options.h"

#include <cmath>
#include <limits>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "core/options_json.h"

namespace vidx {
namespace {

struct Inner {
  int count = 3;
  template <typename V>
  void VisitFields(V& v) {
    v.Field("count", count, "how many", Range(1, 10));
  }
};

struct Sample {
  double low = 0.2;
  double high = 0.8;
  std::string name = "x";
  Inner inner;
  template <typename V>
  void VisitFields(V& v) {
    v.Field("low", low, "lower bound", Range(0.0, 1.0));
    v.Field("high", high, "upper bound, at least low", Range(low, 1.0));
    v.Field("name", name, "a name without a range");
    v.Group("inner", inner);
  }
};

TEST(ValidateRangesTest, AcceptsValuesInsideAndOnTheBounds) {
  Sample s;
  EXPECT_TRUE(ValidateRanges(s).ok());
  s.low = 0.0;
  s.high = 1.0;
  EXPECT_TRUE(ValidateRanges(s).ok());
}

TEST(ValidateRangesTest, NamesTheFirstFieldOutsideItsRange) {
  Sample s;
  s.low = 1.5;
  s.high = 2.0;
  const Status status = ValidateRanges(s, "sample.");
  EXPECT_EQ(status.code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(status.message(), "sample.low must be in [0, 1], got 1.5");
}

TEST(ValidateRangesTest, ABoundMayBeAnotherField) {
  Sample s;
  s.low = 0.6;
  s.high = 0.5;
  const Status status = ValidateRanges(s);
  EXPECT_EQ(status.message(), "high must be in [0.6, 1], got 0.5");
}

TEST(ValidateRangesTest, NanAndInfinityAreOutsideEveryRange) {
  Sample s;
  s.low = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(ValidateRanges(s).ok());
  s.low = 0.5;
  s.high = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(ValidateRanges(s).ok());
}

TEST(ValidateRangesTest, LeavesGroupsToTheirOwnValidation) {
  Sample s;
  s.inner.count = 0;
  EXPECT_TRUE(ValidateRanges(s).ok());
  EXPECT_EQ(ValidateRanges(s.inner, "inner.").message(), "inner.count must be in [1, 10], got 0");
}

TEST(ForEachOptionTest, PassesTheRangeToAFunctionThatTakesIt) {
  Sample s;
  std::map<std::string, std::string> seen;
  ForEachOption(s, [&](const std::string& name, auto&, const char*, const Range* range) {
    seen[name] = range ? std::to_string(range->lo) + ".." + std::to_string(range->hi) : "none";
  });
  EXPECT_EQ(seen.at("low"), "0.000000..1.000000");
  EXPECT_EQ(seen.at("high"), "0.200000..1.000000");
  EXPECT_EQ(seen.at("name"), "none");
  EXPECT_EQ(seen.at("inner.count"), "1.000000..10.000000");
  int three_argument_calls = 0;
  ForEachOption(s, [&](const std::string&, auto&, const char*) { ++three_argument_calls; });
  EXPECT_EQ(three_argument_calls, 4);
}

TEST(OptionsJsonTest, RangedFieldsRoundTrip) {
  Sample s;
  s.low = 0.3;
  s.inner.count = 7;
  Sample back;
  ASSERT_TRUE(OptionsFromJson(OptionsToJson(s), &back).ok());
  EXPECT_DOUBLE_EQ(back.low, 0.3);
  EXPECT_EQ(back.inner.count, 7);
}

}  // namespace
}  // namespace vidx
