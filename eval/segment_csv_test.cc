#include "eval/segment_csv.h"

#include <gtest/gtest.h>

namespace vidx {
namespace {

TEST(SegmentCsvTest, ReadsRowsWithAndWithoutTimes) {
  auto s = ParseSegmentCsv(
      "track,label,start_frame,end_frame,start_ms,end_ms\r\n3,walk,0,9,0,360\r\n\r\n4,run,10,19\r\n", "gt.csv");
  ASSERT_TRUE(s.ok()) << s.status().message();
  ASSERT_EQ(s->size(), 2u);
  EXPECT_EQ((*s)[0].track_local_id, 3);
  EXPECT_EQ((*s)[0].label, "walk");
  EXPECT_EQ((*s)[0].end_frame, 9);
  EXPECT_DOUBLE_EQ((*s)[0].end_ms, 360);
  EXPECT_EQ((*s)[1].label, "run");
  EXPECT_EQ((*s)[1].start_frame, 10);
  EXPECT_DOUBLE_EQ((*s)[1].end_ms, 0);
}

TEST(SegmentCsvTest, BadInputNamesTheLine) {
  const std::string header = "track,label,start_frame,end_frame\n";
  for (const auto& [text, where] : std::vector<std::pair<std::string, std::string>>{
           {"label,track,start_frame,end_frame\n", "gt.csv:1:"},
           {"", "gt.csv:1:"},
           {header + "1,walk,0,9\n1,walk,x,9\n", "gt.csv:3:"},
           {header + "1,walk\n", "gt.csv:2:"},
           {header + "1,,0,9\n", "gt.csv:2:"},
           {header + "1,walk,9,0\n", "gt.csv:2:"},
           {header + "1,walk,-5,9\n", "gt.csv:2:"},
           {header + "1,walk,0,99999999999999999\n", "gt.csv:2:"},
       }) {
    auto s = ParseSegmentCsv(text, "gt.csv");
    ASSERT_FALSE(s.ok()) << text;
    EXPECT_EQ(s.status().code(), Status::Code::kCorrupt) << text;
    EXPECT_EQ(s.status().message().rfind(where, 0), 0u) << s.status().message();
  }
}

TEST(SegmentCsvTest, MissingFileIsNotFound) {
  auto s = ReadSegmentCsv("/nonexistent/gt_segments.csv");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), Status::Code::kNotFound);
}

}  // namespace
}  // namespace vidx
