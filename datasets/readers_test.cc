#include "datasets/readers.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "testing/temp_dir.h"

namespace vidx {
namespace {
namespace fs = std::filesystem;

// A strip of `frames` square gray frames of side `side`; frame i has gray level 10 * i.
cv::Mat Strip(int frames, int side) {
  cv::Mat strip(side, side * frames, CV_8UC3);
  for (int i = 0; i < frames; ++i) {
    strip(cv::Rect(i * side, 0, side, side)).setTo(cv::Scalar::all(10 * i));
  }
  return strip;
}

TEST(ReadersTest, SplitStrip) {
  StatusOr<std::vector<cv::Mat>> frames = SplitStrip(Strip(4, 8), 8, "strip");
  ASSERT_TRUE(frames.ok());
  ASSERT_EQ(frames->size(), 4u);
  EXPECT_EQ((*frames)[2].type(), CV_8UC1);
  EXPECT_EQ((*frames)[2].at<uint8_t>(3, 3), 20);
  const StatusOr<std::vector<cv::Mat>> bad = SplitStrip(Strip(4, 8), 7, "strip.png");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("strip.png"), std::string::npos);
}

TEST(ReadersTest, ClipFolderWithStripsFramesVideoAndCsv) {
  const testing::TempDir tmp("datasets_folder");
  const fs::path root = tmp.path();
  fs::create_directories(root / "wave");
  fs::create_directories(root / "walk" / "anna2");
  ASSERT_TRUE(cv::imwrite((root / "wave" / "anna1.png").string(), Strip(5, 16)));
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(cv::imwrite((root / "walk" / "anna2" / ("f" + std::to_string(i) + ".png")).string(),
                            cv::Mat(12, 20, CV_8UC1, cv::Scalar(50 * i))));
  }
  {
    cv::VideoWriter writer((root / "walk" / "bob1.avi").string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10,
                           cv::Size(32, 24));
    ASSERT_TRUE(writer.isOpened());
    for (int i = 0; i < 20; ++i) writer.write(cv::Mat(24, 32, CV_8UC3, cv::Scalar::all(10 * i)));
  }
  std::ofstream(root / "clips.csv") << "file,performer,x,y,w,h,start_s,end_s\n"
                                    << "wave/anna1.png,anna,2,3,4,10,,\n"
                                    << "walk/bob1.avi,bob,,,,,0.5,1.2\n";
  StatusOr<std::vector<LabelledClip>> clips = ReadClipFolder(root.string());
  ASSERT_TRUE(clips.ok()) << clips.status().ToString();
  ASSERT_EQ(clips->size(), 3u);
  // Sorted by label, then path: walk/anna2, walk/bob1.avi, wave/anna1.png.
  const LabelledClip& frames = (*clips)[0];
  EXPECT_EQ(frames.label, "walk");
  EXPECT_EQ(frames.group, "anna2");  // Not listed: the clip's own name.
  EXPECT_EQ(frames.frames.size(), 3u);
  EXPECT_TRUE(frames.boxes.empty());
  const LabelledClip& video = (*clips)[1];
  EXPECT_EQ(video.group, "bob");
  // 10 fps, [0.5, 1.2) s: frames 5..11.
  EXPECT_EQ(video.frames.size(), 7u);
  EXPECT_DOUBLE_EQ(video.fps, 10);
  EXPECT_EQ(video.frames.front().type(), CV_8UC1);
  EXPECT_NEAR(video.frames.front().at<uint8_t>(5, 5), 50, 6);
  const LabelledClip& strip = (*clips)[2];
  EXPECT_EQ(strip.label, "wave");
  EXPECT_EQ(strip.group, "anna");
  ASSERT_EQ(strip.frames.size(), 5u);
  ASSERT_EQ(strip.boxes.size(), 5u);
  EXPECT_DOUBLE_EQ(strip.boxes[4].h, 10);
  fs::remove_all(root);
}

TEST(ReadersTest, ErrorsNameTheFile) {
  const testing::TempDir tmp("datasets_errors");
  const fs::path root = tmp.path();
  fs::create_directories(root / "wave");
  std::ofstream(root / "clips.csv") << "file,performer\nwave/missing.avi,anna\n";
  StatusOr<std::vector<LabelledClip>> clips = ReadClipFolder(root.string());
  ASSERT_FALSE(clips.ok());
  EXPECT_NE(clips.status().message().find("missing.avi"), std::string::npos);

  std::ofstream(root / "wave" / "broken.png") << "not a png";
  fs::remove(root / "clips.csv");
  clips = ReadClipFolder(root.string());
  ASSERT_FALSE(clips.ok());
  EXPECT_NE(clips.status().message().find("broken.png"), std::string::npos);

  StatusOr<LabelledClip> video = ReadVideoClip((root / "none.avi").string(), 0, 0, "a", "b");
  ASSERT_FALSE(video.ok());
  EXPECT_EQ(video.status().code(), Status::Code::kNotFound);
  EXPECT_FALSE(ReadWeizmannSubset(root.string()).ok());
  fs::remove_all(root);
}

TEST(ReadersTest, WeizmannSubset) {
  const std::string dir = std::string(VIDX_SHARED_DATA_DIR) + "/weizmann-subset";
  if (!fs::exists(dir + "/index.csv")) GTEST_SKIP() << dir << "/index.csv is absent";
  StatusOr<std::vector<LabelledClip>> clips = ReadWeizmannSubset(dir);
  ASSERT_TRUE(clips.ok()) << clips.status().ToString();
  ASSERT_EQ(clips->size(), 36u);
  int frames = 0;
  for (const LabelledClip& clip : *clips) {
    frames += static_cast<int>(clip.frames.size());
    EXPECT_EQ(clip.frames.front().size(), cv::Size(64, 64));
    EXPECT_EQ(clip.boxes.size(), clip.frames.size());
  }
  EXPECT_GE(frames, 36 * 51);
  EXPECT_EQ(clips->front().label, "bend");
  EXPECT_EQ(clips->front().group, "actor0");
  EXPECT_EQ(clips->front().frames.size(), 61u);
  StatusOr<std::vector<LabelledClip>> detected = ReadDataset(dir);
  ASSERT_TRUE(detected.ok());
  EXPECT_EQ(detected->size(), 36u);
}

TEST(ReadersTest, TimeRangeOfALongerVideo) {
  const std::string path = std::string(VIDX_SHARED_DATA_DIR) + "/pets09-s2l1/vtest.avi";
  if (!fs::exists(path)) GTEST_SKIP() << path << " is absent";
  // The container says 10 fps: [2 s, 4 s) is frames 20..39.
  StatusOr<LabelledClip> clip = ReadVideoClip(path, 2.0, 4.0, "walk", "pets");
  ASSERT_TRUE(clip.ok()) << clip.status().ToString();
  EXPECT_EQ(clip->frames.size(), 20u);
  EXPECT_EQ(clip->frames.front().size(), cv::Size(768, 576));
  EXPECT_EQ(clip->frames.front().type(), CV_8UC1);
  EXPECT_NE(clip->source.find("@2-4s"), std::string::npos);
  EXPECT_FALSE(ReadVideoClip(path, 500, 0, "walk", "pets").ok());  // Past the end.
}

// Annotated footage: a 40-frame video in which a bright 10x20 block (the
// "person") moves 2 px right per frame, its MOT boxes, and two segments.
fs::path AnnotatedScene(const fs::path& root, const std::string& name) {
  const fs::path scene = root / name;
  fs::create_directories(scene);
  cv::VideoWriter writer((scene / "video.avi").string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 20,
                         cv::Size(160, 60));
  EXPECT_TRUE(writer.isOpened());
  std::ofstream tracks(scene / "gt_tracks.txt");
  for (int k = 0; k < 40; ++k) {
    cv::Mat frame(60, 160, CV_8UC3, cv::Scalar::all(40));
    frame(cv::Rect(20 + 2 * k, 30, 10, 20)).setTo(cv::Scalar::all(220));
    writer.write(frame);
    tracks << k + 1 << ",7," << 20 + 2 * k << ",30,10,20,1,-1,-1,-1\n";
  }
  std::ofstream segments(scene / "gt_segments.csv");
  segments << "track,label,start_frame,end_frame,start_ms,end_ms\n7,walk,0,29,0,1450\n7,bow,30,39,1500,1950\n";
  return scene;
}

TEST(ReadersTest, AnnotatedFootageGivesOneClipPerSegmentInThePersonsBoxes) {
  const testing::TempDir tmp("datasets_annotated");
  const fs::path root = tmp.path();
  AnnotatedScene(root, "scene-a");
  fs::create_directories(root / "not-a-scene");
  EXPECT_TRUE(IsAnnotatedVideoFolder(root.string()));
  EXPECT_FALSE(IsAnnotatedVideoFolder((root / "not-a-scene").string()));

  AnnotatedVideoOptions o;
  o.max_seconds = 1.0;  // 20 frames: the central 20 of the walk's 30.
  o.min_seconds = 0.25;
  o.margin_h = 0.5;  // 10 px around the boxes.
  auto clips = ReadAnnotatedVideos(root.string(), o);
  ASSERT_TRUE(clips.ok()) << clips.status().ToString();
  ASSERT_EQ(clips->size(), 2u);
  const LabelledClip& walk = (*clips)[0];
  EXPECT_EQ(walk.label, "walk");
  EXPECT_EQ(walk.group, "scene-a#7");
  EXPECT_DOUBLE_EQ(walk.fps, 20);
  ASSERT_EQ(walk.frames.size(), 20u);
  ASSERT_EQ(walk.boxes.size(), 20u);
  // Frames 5..24; the crop spans the boxes' union (x 30..78, y 30..50) plus 10 px, clipped to the frame.
  EXPECT_EQ(walk.frames[0].type(), CV_8UC1);
  EXPECT_EQ(walk.frames[0].cols, 88 - 20);
  EXPECT_EQ(walk.frames[0].rows, 60 - 20);  // y 20..60 (the frame's bottom).
  for (size_t k = 0; k < walk.frames.size(); ++k) {
    const BoxPx& b = walk.boxes[k];
    EXPECT_DOUBLE_EQ(b.x, 20 + 2 * (5.0 + k) - 20);
    EXPECT_DOUBLE_EQ(b.y, 10);
    // The person is where its box says, in the cropped frame.
    EXPECT_GT(walk.frames[k].at<uint8_t>(static_cast<int>(b.y + 10), static_cast<int>(b.x + 5)), 180);
    EXPECT_LT(walk.frames[k].at<uint8_t>(5, 2), 80);
  }
  EXPECT_EQ((*clips)[1].label, "bow");
  EXPECT_EQ((*clips)[1].frames.size(), 10u);

  o.labels = "bow";
  clips = ReadAnnotatedVideos(root.string(), o);
  ASSERT_TRUE(clips.ok());
  ASSERT_EQ(clips->size(), 1u);
  EXPECT_EQ((*clips)[0].label, "bow");
  o.labels = "";
  o.min_seconds = 0.6;  // The bow's 0.5 s is skipped.
  clips = ReadAnnotatedVideos(root.string(), o);
  ASSERT_TRUE(clips.ok());
  EXPECT_EQ(clips->size(), 1u);
  fs::remove_all(root);
}

TEST(ReadersTest, AnnotatedFootageErrorsNameTheFileAndLine) {
  const testing::TempDir tmp("datasets_annotated_bad");
  const fs::path root = tmp.path();
  const fs::path scene = AnnotatedScene(root, "s");
  auto expect_error = [&](Status::Code code, const std::string& needle) {
    auto clips = ReadAnnotatedVideos(root.string());
    ASSERT_FALSE(clips.ok());
    EXPECT_EQ(clips.status().code(), code) << clips.status().ToString();
    EXPECT_NE(clips.status().message().find(needle), std::string::npos) << clips.status().ToString();
  };
  std::ofstream(scene / "gt_segments.csv") << "track,label,start_frame,end_frame\n7,walk,0,99\n";
  expect_error(Status::Code::kCorrupt, "40 frames, but");  // The central 3 s reach frame 79.
  std::ofstream(scene / "gt_segments.csv") << "track,label,start_frame,end_frame\n3,walk,0,20\n";
  expect_error(Status::Code::kCorrupt, "gt_segments.csv:2: track 3 has no box");
  std::ofstream(scene / "gt_segments.csv") << "track,label,start_frame,end_frame\n7,walk,9,2\n";
  expect_error(Status::Code::kCorrupt, "gt_segments.csv:2");
  std::ofstream(scene / "gt_segments.csv") << "track,label,first,end_frame\n7,walk,0,20\n";
  expect_error(Status::Code::kCorrupt, "no 'start_frame' column");
  std::ofstream(scene / "gt_segments.csv") << "track,label,start_frame,end_frame\n7,walk,0,20\n";
  std::ofstream(scene / "gt_tracks.txt") << "1,7,20,30,10,20,1,-1,-1,-1\n2,7,x,30,10,20\n";
  expect_error(Status::Code::kCorrupt, "gt_tracks.txt:2");
  fs::remove(scene / "video.avi");
  std::ofstream(scene / "gt_tracks.txt") << "1,7,20,30,10,20,1,-1,-1,-1\n";
  expect_error(Status::Code::kNotFound, "no video file");
  EXPECT_EQ(ReadAnnotatedVideos((root / "s").string()).status().code(), Status::Code::kNotFound);
  fs::remove_all(root);
}

}  // namespace
}  // namespace vidx
