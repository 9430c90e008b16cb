// `vidx clip`: the footage of a segment, whole or cropped to the person.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/videoio.hpp>

#include "db/index_db.h"
#include "tests/cli_runner.h"
#include "tests/support/synthetic_scene.h"
#include "tests/support/truth_track.h"
#include "tests/synthetic_index.h"

namespace vidx {
namespace {

using testing::CliResult;
using testing::RunVidx;
using testing::TempDir;

TEST(ClipCliTest, WritesTheSegmentsFramesCroppedToThePerson) {
  TempDir dir("clip");
  const SyntheticVideo video = RenderSyntheticScene(OneWalkerScene(40, {0, 60, 120}, {39, 260, 120}));
  const std::string avi = dir.File("walker.avi");
  ASSERT_TRUE(WriteSyntheticAvi(video, avi).ok());

  // Index the truth as the track, with one "walk" segment over frames 10..30.
  VideoIndexData data = testing::SyntheticIndexData(video, avi);
  data.tracks = {SyntheticTruthTrack(video, 1, kTrackKindBlob)};
  data.segments = {SyntheticSegment(video, 1, "walk", 10, 30, 0.9)};  // 1 s to 3 s.
  const std::string db = dir.File("vidx.db");
  ASSERT_TRUE(testing::StoreInIndex(db, data).ok());
  const int64_t id = nlohmann::json::parse(RunVidx({"search", "walk", "--db", db, "--json"}).out)[0]["segment"];

  const std::string whole = dir.File("whole.mp4");
  CliResult r = RunVidx({"clip", std::to_string(id), "-o", whole, "--db", db});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  cv::VideoCapture in(whole, cv::CAP_FFMPEG);
  ASSERT_TRUE(in.isOpened());
  EXPECT_EQ(static_cast<int>(in.get(cv::CAP_PROP_FRAME_WIDTH)), 320);
  int frames = 0;
  cv::Mat m;
  while (in.read(m)) ++frames;
  EXPECT_EQ(frames, 21);  // frames 10..30 inclusive

  const std::string cropped = dir.File("crop.mp4");
  r = RunVidx({"clip", std::to_string(id), "-o", cropped, "--db", db, "--crop", "--margin", "0.2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  cv::VideoCapture c(cropped, cv::CAP_FFMPEG);
  ASSERT_TRUE(c.isOpened());
  // The walker moves from x = 60 + 200 * 10/39 to 60 + 200 * 30/39 (centre): about 103 px of
  // travel + 20 px width + 2 x 10 px margin, and 50 px height + 20 px margin.
  EXPECT_NEAR(c.get(cv::CAP_PROP_FRAME_WIDTH), 143, 6);
  EXPECT_NEAR(c.get(cv::CAP_PROP_FRAME_HEIGHT), 70, 4);

  EXPECT_EQ(RunVidx({"clip", "999", "-o", dir.File("x.mp4"), "--db", db}).exit_code, 1);
  EXPECT_EQ(RunVidx({"clip", "-o", dir.File("x.mp4"), "--db", db}).exit_code, 2);
}

}  // namespace
}  // namespace vidx
