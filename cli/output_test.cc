#include "cli/output.h"

#include <sstream>

#include <gtest/gtest.h>

namespace vidx {
namespace {

TEST(OutputTest, ParseTimeAcceptsSecondsAndClockForms) {
  EXPECT_DOUBLE_EQ(*ParseTimeMs("75"), 75000);
  EXPECT_DOUBLE_EQ(*ParseTimeMs("75.5"), 75500);
  EXPECT_DOUBLE_EQ(*ParseTimeMs("1:15"), 75000);
  EXPECT_DOUBLE_EQ(*ParseTimeMs("01:01:15.250"), 3675250);
  for (const char* bad : {"", "abc", "1:75", "-3", "1:2:3:4", "1.5:00", "10:", "nan"}) {
    EXPECT_FALSE(ParseTimeMs(bad).ok()) << bad;
  }
}

TEST(OutputTest, FormatsTimesAndSizes) {
  EXPECT_EQ(FormatHms(3675250), "01:01:15.250");
  EXPECT_EQ(FormatHms(0), "00:00:00.000");
  EXPECT_EQ(FormatDuration(1500), "1.5 s");
  EXPECT_EQ(FormatDuration(125000), "2 min 05 s");
  EXPECT_EQ(FormatBytes(8131690), "8.1 MB");
}

TEST(OutputTest, CsvQuotesOnlyWhenNeeded) {
  std::ostringstream out;
  WriteCsvRow(out, {"plain", "with,comma", "say \"hi\"", ""});
  EXPECT_EQ(out.str(), "plain,\"with,comma\",\"say \"\"hi\"\"\",\n");
}

TEST(OutputTest, TableAlignsColumns) {
  Table t({"A", "NUM", "LAST"});
  t.RightAlign(1);
  t.AddRow({"xx", "5", "end"});
  t.AddRow({"y", "123", "e"});
  std::ostringstream out;
  t.Print(out);
  EXPECT_EQ(out.str(), "A   NUM  LAST\nxx    5  end\ny   123  e\n");
}

}  // namespace
}  // namespace vidx
