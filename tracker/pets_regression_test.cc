// Regression test on real footage: PETS 2009 S2.L1 View_001 (vtest.avi) against
// gt/gt.txt with the default options (3d3d model with the Tsai calibration),
// causal, IoU 0.5. Fails if MOTA or IDF1 drop more than 2 points below what the
// tracker reached when this test was written (see kReached*), and checks the
// issue's targets (MOTA >= 65, IDF1 >= 65, HOTA >= 50).
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <opencv2/videoio.hpp>

#include "eval/mot_metrics.h"
#include "tracker/tracker.h"

namespace vidx {
namespace {

// Measured with this commit's defaults (tools/track_video.cc prints the same);
// 2026-12-15: overlaps on the blobs' smoothed pixels (pedestrian.pixel_overlap,
// blob.pixel_blur_fraction 0.5). Before, with the thesis's box x density:
// 0.732 / 0.748 / 0.703 / 0.713. One run's IDF1 moves by up to 10 points when
// the Kalman noise changes by 7% (docs/RESULTS.md compares the two on the mean
// of five such runs), so these guard against regressions; they do not rank
// small changes.
constexpr double kReachedMota = 0.747;
constexpr double kReachedIdf1 = 0.698;
constexpr double kReachedCausalMota = 0.717;
constexpr double kReachedCausalIdf1 = 0.693;
constexpr double kAllowedDrop = 0.02;

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

struct PetsRun {
  bool skipped = false;
  std::string skip_reason;
  MotMetrics metrics;
};

PetsRun RunPets(const TrackerOptions& options) {
  PetsRun run;
  const std::string dir = std::string(VIDX_SHARED_DATA_DIR) + "/pets09-s2l1";
  const std::string video_path = dir + "/vtest.avi";
  const std::string gt_path = dir + "/gt/gt.txt";
  const std::string calibration_path = dir + "/calibration/View_001.xml";
  if (!std::ifstream(video_path) || !std::ifstream(gt_path) || !std::ifstream(calibration_path)) {
    run.skipped = true;
    run.skip_reason = "PETS 2009 data absent under " + dir;
    return run;
  }
  cv::VideoCapture capture(video_path);
  if (!capture.isOpened()) {
    run.skipped = true;
    run.skip_reason = "cannot decode " + video_path + " with this OpenCV build";
    return run;
  }
  TrackerSetup setup;
  auto camera = Camera::FromTsaiXml(ReadText(calibration_path), calibration_path);
  EXPECT_TRUE(camera.ok()) << camera.status().ToString();
  if (!camera.ok()) return run;
  setup.camera = *camera;
  Tracker tracker(options, setup);
  const double fps = capture.get(cv::CAP_PROP_FPS);
  cv::Mat frame;
  int64_t index = 0;
  while (capture.read(frame)) {
    tracker.ProcessFrame(frame, index, 1000.0 * static_cast<double>(index) / fps);
    ++index;
  }
  EXPECT_EQ(index, 795);
  const TrackingResult result = tracker.Finish();
  std::vector<MotBox> hypotheses;
  for (const Track& track : result.tracks) {
    for (const TrackPoint& p : track.points) {
      hypotheses.push_back({p.frame_index + 1, track.local_id, p.box, 1.0});
    }
  }
  auto gt = ParseMotText(ReadText(gt_path), gt_path);
  EXPECT_TRUE(gt.ok()) << gt.status().ToString();
  if (gt.ok()) run.metrics = EvaluateMot(*gt, hypotheses);
  return run;
}

TEST(PetsRegressionTest, DefaultsKeepMotaAndIdf1) {
  const PetsRun run = RunPets(TrackerOptions{});
  if (run.skipped) GTEST_SKIP() << run.skip_reason;
  const MotMetrics& m = run.metrics;
  RecordProperty("mota", std::to_string(m.mota));
  RecordProperty("idf1", std::to_string(m.idf1));
  RecordProperty("hota", std::to_string(m.hota));
  EXPECT_GE(m.mota, kReachedMota - kAllowedDrop) << "MOTA " << m.mota;
  EXPECT_GE(m.idf1, kReachedIdf1 - kAllowedDrop) << "IDF1 " << m.idf1;
  // The targets.
  EXPECT_GE(m.mota, 0.65);
  EXPECT_GE(m.idf1, 0.65);
  EXPECT_GE(m.hota, 0.50);
}

// Strictly causal: no replay of the training frames (no output for them), so
// the output of every frame depends on past frames only.
TEST(PetsRegressionTest, StrictlyCausalMeetsTheTargets) {
  TrackerOptions options;
  options.background.replay_training_frames = false;
  options.min_track_frames = 1;
  const PetsRun run = RunPets(options);
  if (run.skipped) GTEST_SKIP() << run.skip_reason;
  const MotMetrics& m = run.metrics;
  EXPECT_GE(m.mota, kReachedCausalMota - kAllowedDrop) << "MOTA " << m.mota;
  EXPECT_GE(m.idf1, kReachedCausalIdf1 - kAllowedDrop) << "IDF1 " << m.idf1;
  EXPECT_GE(m.mota, 0.65);
  EXPECT_GE(m.idf1, 0.65);
  EXPECT_GE(m.hota, 0.50);
}

}  // namespace
}  // namespace vidx
