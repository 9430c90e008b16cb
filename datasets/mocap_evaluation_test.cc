// Real-motion benchmark: mocap-bandai takes rendered by synth/ (renderings of
// real motion capture, not real video), leave-one-recording-group-out, one
// model over the ten labels of the issue, with the default options.
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>

#include "recognizer/evaluation.h"
#include "synth/mocap_dataset.h"

namespace vidx {
namespace {

TEST(MocapEvaluationTest, LeaveOneRecordingGroupOut) {
  const std::string dir = std::string(VIDX_SHARED_DATA_DIR) + "/mocap-bandai";
  if (!std::filesystem::exists(dir + "/index.csv")) GTEST_SKIP() << dir << "/index.csv is absent";
  MocapDatasetOptions render;
  render.labels =
      "walk,run,dash,walk-left,walk-right,walk-back,wave-right-hand,wave-both-hands,"
      "raise-up-both-hands,bow";
  const RecognizerOptions options;
  std::vector<LabelledFeatures> samples;
  Status failure;
  const Status status = ForEachMocapClip(dir, render, {}, [&](MocapClip&& rendered) {
    LabelledClip clip;
    clip.label = rendered.label;
    clip.group = rendered.group;
    clip.source = rendered.source;
    clip.fps = rendered.fps;
    clip.frames = std::move(rendered.frames);
    clip.boxes = std::move(rendered.boxes);
    StatusOr<ActionFeatures> features = ExtractActionFeatures(clip, options);
    if (!features.ok()) {
      failure = features.status();
      return false;
    }
    samples.push_back({clip.label, clip.group, clip.source, std::move(*features)});
    return true;
  });
  ASSERT_TRUE(status.ok()) << status.ToString();
  ASSERT_TRUE(failure.ok()) << failure.ToString();
  ASSERT_EQ(samples.size(), 225u);
  StatusOr<EvaluationReport> report = EvaluateFeatures(samples, options);
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  std::printf("%s", FormatEvaluationReport(*report).c_str());
  // Measured (2026-12-13, synth defaults: 80-px figure, 3-s centred windows):
  // MD 65.8%, MAD 66.7%, MDA 59.6%. walk-left and walk-right are forward walks
  // toward +-X in the capture room, rendered like `walk` (see the report), so
  // they cannot be told apart; the test allows 3 points below the measurement.
  EXPECT_GE(report->For(ClassifierKind::kMinimumDistanceToAverage).accuracy, 0.565);
  EXPECT_GE(report->For(ClassifierKind::kMinimumDistance).accuracy, 0.625);
  EXPECT_GE(report->For(ClassifierKind::kMinimumAverageDistance).accuracy, 0.635);
}

}  // namespace
}  // namespace vidx
