#include "cli/output.h"

#include <unistd.h>

#include <cstdio>
#include <fstream>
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

TEST(OutputTest, AFailedFinalFlushIsAnError) {
  // /dev/full accepts the open and fails every write with ENOSPC; the text
  // is small enough to sit in the stream's buffer until the final flush.
  OutputTarget full{"/dev/full", true};
  Status s = WriteFileAtomically(full, [](std::ostream& out) {
    out << "a few bytes";
    return Status::Ok();
  });
  EXPECT_EQ(s.code(), Status::Code::kIoError) << s.message();
}

TEST(OutputTest, TheTemporaryFileIsCreatedExclusively) {
  const std::string dir = ::testing::TempDir();
  const std::string path = dir + "/vidx_output_test_target.txt";
  // A planted "<path>.partial" symbolic link is neither followed nor truncated.
  const std::string victim = dir + "/vidx_output_test_victim.txt";
  { std::ofstream(victim) << "precious"; }
  std::remove((path + ".partial").c_str());
  ASSERT_EQ(symlink(victim.c_str(), (path + ".partial").c_str()), 0);
  auto target = CheckOutputPath(path, OutputPolicy{});
  ASSERT_TRUE(target.ok()) << target.status().message();
  ASSERT_TRUE(WriteFileAtomically(*target, [](std::ostream& out) {
                out << "new";
                return Status::Ok();
              }).ok());
  std::ifstream in(victim);
  std::string text;
  in >> text;
  EXPECT_EQ(text, "precious");
  std::remove((path + ".partial").c_str());
  std::remove(path.c_str());
  std::remove(victim.c_str());
}

}  // namespace
}  // namespace vidx
