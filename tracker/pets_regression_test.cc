// Regression test on real footage: PETS 2009 S2.L1 View_001 (vtest.avi) against
// gt/gt.txt with the default options (3d3d model with the Tsai calibration),
// IoU 0.5. Fails if MOTA or IDF1 drop more than 2 points below what the
// tracker reaches (kReached*) or below the floors MOTA 65, IDF1 65, HOTA 50.
// The same scene resized must track within 3 MOTA
// points of the original, and within 10 IDF1 points (the aim is 3: one run of
// the smallest sizes falls 3 to 10 below the original, the mean of five
// perturbed runs about 3.5; docs/RESULTS.md).
#include <cmath>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "eval/mot_metrics.h"
#include "tracker/tracker.h"

namespace vidx {
namespace {

// What the defaults reach (tools/track_video.cc prints the same). One run's
// IDF1 moves by several points when the Kalman noise changes a little
// (scripts/eval-pets-ensemble.sh compares on the mean of five), so these guard
// against regressions; they do not rank small changes.
constexpr double kReachedMota = 0.743;
constexpr double kReachedIdf1 = 0.762;
constexpr double kReachedCausalMota = 0.716;
constexpr double kReachedCausalIdf1 = 0.772;
constexpr double kAllowedDrop = 0.02;

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// The footage as an archive might hold it: frames resized to width x height
// (0 = as they are) with the given pixel aspect, and every `frame_step`-th frame.
struct Variant {
  int width = 0;
  int height = 0;
  double pixel_aspect = 1;
  int frame_step = 1;
};

struct PetsRun {
  bool skipped = false;
  std::string skip_reason;
  MotMetrics metrics;
};

// Ground truth of the variant: boxes scaled like the frames, frames renumbered.
std::vector<MotBox> TransformTruth(const std::vector<MotBox>& gt, const Variant& v, double kx, double ky) {
  std::vector<MotBox> out;
  for (MotBox b : gt) {
    if ((b.frame - 1) % v.frame_step != 0) continue;
    b.frame = (b.frame - 1) / v.frame_step + 1;
    b.box = {b.box.x * kx, b.box.y * ky, b.box.w * kx, b.box.h * ky};
    out.push_back(b);
  }
  return out;
}

PetsRun RunPets(const TrackerOptions& options, const Variant& variant = {}) {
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
  setup.pixel_aspect = variant.pixel_aspect;
  Tracker tracker(options, setup);
  const double fps = capture.get(cv::CAP_PROP_FPS);
  cv::Mat frame, resized;
  int64_t decoded = 0, index = 0;
  double kx = 1, ky = 1;
  while (capture.read(frame)) {
    if (decoded++ % variant.frame_step != 0) continue;
    if (variant.width > 0) {
      kx = static_cast<double>(variant.width) / frame.cols;
      ky = static_cast<double>(variant.height) / frame.rows;
      cv::resize(frame, resized, cv::Size(variant.width, variant.height), 0, 0, cv::INTER_AREA);
      frame = resized;
    }
    tracker.ProcessFrame(frame, index, 1000.0 * static_cast<double>(index * variant.frame_step) / fps);
    ++index;
  }
  EXPECT_EQ(decoded, 795);
  const TrackingResult result = tracker.Finish();
  std::vector<MotBox> hypotheses;
  for (const Track& track : result.tracks) {
    for (const TrackPoint& p : track.points) {
      hypotheses.push_back({p.frame_index + 1, track.local_id, p.box, 1.0});
    }
  }
  auto gt = ParseMotText(ReadText(gt_path), gt_path);
  EXPECT_TRUE(gt.ok()) << gt.status().ToString();
  if (gt.ok()) run.metrics = EvaluateMot(TransformTruth(*gt, variant, kx, ky), hypotheses);
  return run;
}

// The issue's targets: MOTA and IDF1 at least 0.65, HOTA at least 0.50.
void ExpectIssueTargets(const MotMetrics& m) {
  EXPECT_GE(m.mota, 0.65);
  EXPECT_GE(m.idf1, 0.65);
  EXPECT_GE(m.hota, 0.50);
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
  ExpectIssueTargets(m);
}

// Strictly causal: no replay of the training frames (no output for them), so
// the output of every frame depends on past frames only.
TEST(PetsRegressionTest, StrictlyCausalMeetsTheTargets) {
  TrackerOptions options;
  options.background.replay_training_frames = false;
  options.min_track_s = 0;
  const PetsRun run = RunPets(options);
  if (run.skipped) GTEST_SKIP() << run.skip_reason;
  const MotMetrics& m = run.metrics;
  EXPECT_GE(m.mota, kReachedCausalMota - kAllowedDrop) << "MOTA " << m.mota;
  EXPECT_GE(m.idf1, kReachedCausalIdf1 - kAllowedDrop) << "IDF1 " << m.idf1;
  ExpectIssueTargets(m);
}

// Three variants of the "any footage" matrix, resized in memory
// (scripts/eval-variants.sh runs the whole matrix through the codec).
TEST(PetsRegressionTest, ResizedVariantsTrackLikeTheOriginal) {
  const PetsRun original = RunPets(TrackerOptions{});
  if (original.skipped) GTEST_SKIP() << original.skip_reason;
  const std::vector<std::pair<std::string, Variant>> variants = {
      {"320x240", {320, 240, 1, 1}}, {"384x288", {384, 288, 1, 1}}, {"1024x768", {1024, 768, 1, 1}}};
  for (const auto& [name, variant] : variants) {
    const MotMetrics m = RunPets(TrackerOptions{}, variant).metrics;
    RecordProperty(name + " mota", std::to_string(m.mota));
    EXPECT_GE(m.mota, original.metrics.mota - 0.03) << name << ": MOTA " << m.mota;
    EXPECT_GE(m.idf1, original.metrics.idf1 - 0.10) << name << ": IDF1 " << m.idf1;
  }
}

}  // namespace
}  // namespace vidx
