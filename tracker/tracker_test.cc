#include "tracker/tracker.h"

#include <map>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/synthetic_scene.h"

namespace vidx {
namespace {

TrackingResult RunTracker(const SyntheticVideo& video, const TrackerOptions& options) {
  Tracker tracker(options);
  for (size_t i = 0; i < video.frames.size(); ++i) {
    tracker.ProcessFrame(video.frames[i], static_cast<int64_t>(i), video.TimestampMs(static_cast<int64_t>(i)));
  }
  return tracker.Finish();
}

// One 16 x 40 px figure walking 240 px to the right in 40 frames.
SyntheticVideo OneWalker() {
  SyntheticScene scene;
  scene.frame_count = 40;
  SyntheticFigure f;
  f.path = {{0, 40, 120}, {39, 280, 120}};
  scene.figures.push_back(f);
  return RenderSyntheticScene(scene);
}

// Blob output after a 2-s background training period.
TrackerOptions BlobOptions() {
  TrackerOptions options;
  options.background.training_period_s = 2.0;
  options.output = TrackerOutput::kBlob;
  return options;
}

TEST(TrackerTest, BlobOutputOneWalkerGivesOneTrackOverAllFrames) {
  const SyntheticVideo video = OneWalker();
  TrackerOptions options = BlobOptions();
  const TrackingResult result = RunTracker(video, options);
  ASSERT_EQ(result.tracks.size(), 1u);
  const Track& track = result.tracks[0];
  EXPECT_EQ(track.kind, kTrackKindBlob);
  EXPECT_EQ(track.local_id, 1);
  // Replayed training frames get output too: the walker is seen in all 40 frames.
  EXPECT_EQ(track.points.size(), 40u);
  for (const TrackPoint& p : track.points) {
    EXPECT_GT(IoU(p.box, video.truth[static_cast<size_t>(p.frame_index)].box), 0.8) << p.frame_index;
  }
  // True speed: 240 px in 39 frames at 10 fps = 61.5 px/s.
  EXPECT_NEAR(track.points.back().velocity_x, 240.0 / 3.9, 3.0);
  EXPECT_EQ(result.summary.at("frames"), 40);
  EXPECT_EQ(result.summary.at("graph_bound_hits"), 0);
}

TEST(TrackerTest, StrictlyCausalModeHasNoOutputDuringTraining) {
  const SyntheticVideo video = OneWalker();
  TrackerOptions options = BlobOptions();
  options.background.replay_training_frames = false;
  const TrackingResult result = RunTracker(video, options);
  ASSERT_EQ(result.tracks.size(), 1u);
  EXPECT_EQ(result.tracks[0].FirstFrame(), 20);
  EXPECT_EQ(result.tracks[0].points.size(), 20u);
}

TEST(TrackerTest, GrowthReportedWhileTrackingAddsUpToTheFinishedTracks) {
  SyntheticScene scene;
  scene.frame_count = 80;
  SyntheticFigure a, b;
  a.path = {{0, 30, 120}, {79, 290, 120}};
  b.path = {{35, 290, 150}, {79, 150, 150}};  // Appears after the training period.
  scene.figures = {a, b};
  const SyntheticVideo video = RenderSyntheticScene(scene);
  TrackerOptions options;
  options.background.training_period_s = 2.0;
  Tracker tracker(options);
  std::map<int64_t, std::vector<TrackPoint>> grown;
  std::map<int64_t, bool> closed;
  for (size_t i = 0; i < video.frames.size(); ++i) {
    const int64_t index = static_cast<int64_t>(i);
    tracker.ProcessFrame(video.frames[i], index, video.TimestampMs(index));
    // Nothing is out during the training period; then every frame is, and it is final.
    EXPECT_EQ(tracker.last_output_frame(), index < 19 ? -1 : index) << index;
    for (const TrackGrowth& g : tracker.TakeGrowth()) {
      EXPECT_FALSE(closed[g.running_id]) << "points after closing, track " << g.running_id;
      for (const TrackPoint& p : g.points) EXPECT_LE(p.frame_index, index);
      grown[g.running_id].insert(grown[g.running_id].end(), g.points.begin(), g.points.end());
      closed[g.running_id] = g.closed;
    }
    EXPECT_TRUE(tracker.TakeGrowth().empty());
  }
  const TrackingResult result = tracker.Finish();
  ASSERT_EQ(result.running_ids.size(), result.tracks.size());
  ASSERT_GE(result.tracks.size(), 2u);
  for (size_t i = 0; i < result.tracks.size(); ++i) {
    const std::vector<TrackPoint>& got = grown[result.running_ids[i]];
    ASSERT_EQ(got.size(), result.tracks[i].points.size()) << "track " << i;
    for (size_t k = 0; k < got.size(); ++k) {
      EXPECT_EQ(got[k].frame_index, result.tracks[i].points[k].frame_index);
      EXPECT_EQ(got[k].box.x, result.tracks[i].points[k].box.x);
      EXPECT_EQ(got[k].box.h, result.tracks[i].points[k].box.h);
    }
  }
}

TEST(TrackerTest, RejectsOutOfOrderFrames) {
  Tracker tracker(TrackerOptions{});
  cv::Mat frame(20, 20, CV_8UC3, cv::Scalar::all(0));
  tracker.ProcessFrame(frame, 3, 300);
  EXPECT_THROW(tracker.ProcessFrame(frame, 3, 300), CheckError);
}

}  // namespace
}  // namespace vidx
