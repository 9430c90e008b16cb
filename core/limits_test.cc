#include "core/limits.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace vidx {
namespace {

TEST(LimitsTest, FrameSizeBounds) {
  EXPECT_TRUE(CheckFrameSize(768, 576, "v").ok());
  EXPECT_TRUE(CheckFrameSize(7680, 4320, "v").ok());
  EXPECT_FALSE(CheckFrameSize(16000, 16000, "v").ok());  // 256 Mpx
  EXPECT_FALSE(CheckFrameSize(20000, 10, "v").ok());
  EXPECT_FALSE(CheckFrameSize(0, 576, "v").ok());
  EXPECT_NE(CheckFrameSize(16000, 16000, "clip.mp4").message().find("clip.mp4"), std::string::npos);
}

TEST(LimitsTest, BoxMustBeFiniteAndInTheFrame) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(CheckBoxInFrame({17, 6, 29, 58}, 180, 144, "--box").ok());
  EXPECT_FALSE(CheckBoxInFrame({nan, nan, nan, nan}, 180, 144, "--box").ok());
  EXPECT_FALSE(CheckBoxInFrame({1e308, 1e308, 1e308, 1e308}, 180, 144, "--box").ok());
  EXPECT_FALSE(CheckBoxInFrame({0, 0, 100000, 100000}, 180, 144, "--box").ok());
  EXPECT_FALSE(CheckBoxInFrame({500, 6, 29, 58}, 180, 144, "--box").ok());
  EXPECT_FALSE(CheckBoxInFrame({17, 6, 0, 58}, 180, 144, "--box").ok());
  EXPECT_FALSE(CheckBoxInFrame({17, 6, 29, -1}, 180, 144, "--box").ok());
}

TEST(LimitsTest, LabelsRefuseBlankControlAndLong) {
  EXPECT_TRUE(CheckLabel("wave-both-hands", "label").ok());
  EXPECT_TRUE(CheckLabel("walk fast", "label").ok());
  EXPECT_FALSE(CheckLabel("", "label").ok());
  EXPECT_FALSE(CheckLabel("   ", "label").ok());
  EXPECT_FALSE(CheckLabel("a\tb", "label").ok());
  EXPECT_FALSE(CheckLabel("a\nb", "label").ok());
  EXPECT_FALSE(CheckLabel(" run", "label").ok());
  EXPECT_FALSE(CheckLabel(std::string(65, 'a'), "label").ok());
}

TEST(LimitsTest, PrintableEscapesAndCuts) {
  EXPECT_EQ(Printable("abc"), "abc");
  EXPECT_EQ(Printable(std::string("a\x1b[2Jb\xff", 7)), "a\\x1b[2Jb\\xff");
  EXPECT_EQ(Printable(std::string(50, 'x'), 4), "xxxx...");
}

}  // namespace
}  // namespace vidx
