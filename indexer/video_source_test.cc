#include "indexer/video_source.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "testing/temp_dir.h"

namespace vidx {
namespace {

// A short MJPG clip whose frames all differ (a moving square).
std::string WriteClip(const testing::TempDir& dir, int frames) {
  const std::string path = dir.File("clip.avi");
  cv::VideoWriter writer(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10, cv::Size(64, 48));
  for (int i = 0; i < frames; ++i) {
    cv::Mat frame(48, 64, CV_8UC3, cv::Scalar(40, 80, 120));
    cv::rectangle(frame, cv::Rect(i % 50, 10, 12, 20), cv::Scalar(250, 250, 250), cv::FILLED);
    writer.write(frame);
  }
  return path;
}

std::vector<DecodedFrame> ReadAll(const std::string& path, int ahead, bool keep_buffers) {
  auto source = VideoSource::Open(path, {ahead});
  EXPECT_TRUE(source.ok()) << source.status().ToString();
  std::vector<DecodedFrame> frames;
  DecodedFrame frame;
  while ((*source)->Read(&frame)) {
    DecodedFrame kept = frame;
    kept.bgr = frame.bgr.clone();
    frames.push_back(kept);
    if (keep_buffers) frames.back().bgr = frame.bgr;  // Shares the buffer: it must not be decoded into again.
  }
  return frames;
}

TEST(VideoSourceTest, DecodingAheadGivesTheSameFramesInTheSameOrder) {
  testing::TempDir dir("video_source");
  const std::string path = WriteClip(dir, 37);
  const std::vector<DecodedFrame> plain = ReadAll(path, 0, false);
  ASSERT_EQ(plain.size(), 37u);
  for (int ahead : {1, 4}) {
    for (bool keep : {false, true}) {
      const std::vector<DecodedFrame> piped = ReadAll(path, ahead, keep);
      ASSERT_EQ(piped.size(), plain.size()) << "ahead " << ahead;
      for (size_t i = 0; i < plain.size(); ++i) {
        EXPECT_EQ(piped[i].index, plain[i].index);
        EXPECT_DOUBLE_EQ(piped[i].timestamp_ms, plain[i].timestamp_ms);
        EXPECT_EQ(cv::norm(piped[i].bgr, plain[i].bgr, cv::NORM_INF), 0) << "frame " << i << " ahead " << ahead;
      }
    }
  }
}

TEST(VideoSourceTest, ClosingBeforeTheEndStopsTheDecodingThread) {
  testing::TempDir dir("video_source");
  const std::string path = WriteClip(dir, 30);
  auto source = VideoSource::Open(path, {2});
  ASSERT_TRUE(source.ok());
  DecodedFrame frame;
  ASSERT_TRUE((*source)->Read(&frame));
  ASSERT_TRUE((*source)->Read(&frame));
  source->reset();  // Joins the thread, which waits with a full queue.
  SUCCEED();
}

}  // namespace
}  // namespace vidx
