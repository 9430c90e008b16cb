#include "core/status.h"

#include <gtest/gtest.h>

namespace vidx {
namespace {

StatusOr<int> ParsePositive(int v) {
  if (v <= 0) return Status::InvalidArgument("value must be > 0, got " + std::to_string(v));
  return v;
}

Status UsesMacros(int v, int* out) {
  VIDX_ASSIGN_OR_RETURN(int x, ParsePositive(v));
  *out = x * 2;
  return Status::Ok();
}

TEST(StatusTest, OkAndErrorsCarryCodeAndMessage) {
  EXPECT_TRUE(Status::Ok().ok());
  const Status s = Status::NotFound("no such file: a.avi").WithContext("index");
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.code(), Status::Code::kNotFound);
  EXPECT_EQ(s.ToString(), "not found: index: no such file: a.avi");
}

TEST(StatusTest, AssignOrReturnPropagates) {
  int out = 0;
  EXPECT_TRUE(UsesMacros(3, &out).ok());
  EXPECT_EQ(out, 6);
  const Status s = UsesMacros(-1, &out);
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(out, 6);
}

TEST(StatusTest, CheckThrowsWithLocation) {
  try {
    VIDX_CHECK(1 + 1 == 3) << "arithmetic";
    FAIL() << "no throw";
  } catch (const CheckError& e) {
    EXPECT_NE(std::string(e.what()).find("status_test.cc"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("arithmetic"), std::string::npos);
  }
}

}  // namespace
}  // namespace vidx
