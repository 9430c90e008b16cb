// Real-motion benchmark: mocap-bandai takes rendered by synth/ (renderings of
// real motion capture, not real video), leave-one-recording-group-out, one
// model over ten labels, with the default recognizer options.
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>

#include "recognizer/evaluation.h"
#include "synth/mocap_dataset.h"

namespace vidx {
namespace {

constexpr char kTenLabels[] =
    "walk,run,dash,walk-left,walk-right,walk-back,wave-right-hand,wave-both-hands,"
    "raise-up-both-hands,bow";

// Renders every selected take with `render`, extracts features with the
// default recognizer options and evaluates leave-one-recording-group-out.
EvaluationReport Evaluate(const std::string& dir, const MocapDatasetOptions& render) {
  const RecognizerOptions options;
  std::vector<LabelledFeatures> samples;
  Status failure;
  const Status status = ForEachMocapClip(dir, render, {}, [&](MocapClip&& rendered) {
    const LabelledClip clip = ToLabelledClip(std::move(rendered));
    StatusOr<ActionFeatures> features = ExtractActionFeatures(clip, options);
    if (!features.ok()) {
      failure = features.status();
      return false;
    }
    samples.push_back({clip.label, clip.group, clip.source, std::move(*features)});
    return true;
  });
  EXPECT_TRUE(status.ok()) << status.ToString();
  EXPECT_TRUE(failure.ok()) << failure.ToString();
  EXPECT_EQ(samples.size(), 225u);
  StatusOr<EvaluationReport> report = EvaluateFeatures(samples, options);
  EXPECT_TRUE(report.ok()) << report.status().ToString();
  if (!report.ok()) return EvaluationReport();
  std::printf("%s", FormatEvaluationReport(*report).c_str());
  return *report;
}

double Accuracy(const EvaluationReport& report, ClassifierKind kind) {
  for (const ClassifierReport& c : report.classifiers) {
    if (c.kind == kind) return c.accuracy;
  }
  return 0;
}

TEST(MocapEvaluationTest, LeaveOneRecordingGroupOut) {
  const std::string dir = std::string(VIDX_SHARED_DATA_DIR) + "/mocap-bandai";
  if (!std::filesystem::exists(dir + "/index.csv")) GTEST_SKIP() << dir << "/index.csv is absent";
  MocapDatasetOptions render;
  render.labels = kTenLabels;
  const EvaluationReport report = Evaluate(dir, render);
  // With the synth defaults (80-px figure, 3-s centred windows, walk-left /
  // walk-right from the world-fixed camera on +Z, everything else
  // perpendicular to travel): MD 69.3%, MAD 73.3%, MDA 68.9%. walk-left is mostly taken
  // for walk (both go left-to-right), run and dash are confused (dash exists
  // only in dataset 1, whose dashes look like dataset 2's runs). 3 points of
  // slack below the measurement.
  EXPECT_GE(Accuracy(report, ClassifierKind::kMinimumDistance), 0.663);
  EXPECT_GE(Accuracy(report, ClassifierKind::kMinimumAverageDistance), 0.703);
  EXPECT_GE(Accuracy(report, ClassifierKind::kMinimumDistanceToAverage), 0.658);
}

TEST(MocapEvaluationTest, WalksFromTheWorldFixedCamera) {
  const std::string dir = std::string(VIDX_SHARED_DATA_DIR) + "/mocap-bandai";
  if (!std::filesystem::exists(dir + "/index.csv")) GTEST_SKIP() << dir << "/index.csv is absent";
  MocapDatasetOptions render;
  render.labels = kTenLabels;
  // All three walks by one static camera on +Z: walk (along +-Z) comes towards
  // or goes away from it, walk-left / walk-right cross it in opposite ways.
  render.world_view_labels = "walk,walk-left,walk-right";
  const EvaluationReport report = Evaluate(dir, render);
  // MD 75.1%, MAD 72.4%, MDA 74.2%; 3 points of slack.
  EXPECT_GE(Accuracy(report, ClassifierKind::kMinimumDistance), 0.721);
  EXPECT_GE(Accuracy(report, ClassifierKind::kMinimumAverageDistance), 0.694);
  EXPECT_GE(Accuracy(report, ClassifierKind::kMinimumDistanceToAverage), 0.712);
}

}  // namespace
}  // namespace vidx
