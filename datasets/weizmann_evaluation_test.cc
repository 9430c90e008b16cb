// Real-data benchmark: leave-one-performer-out on ../shared/data/weizmann-subset
// (4 actions x 9 performers) with the thesis's default parameters.
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>

#include "datasets/readers.h"
#include "recognizer/evaluation.h"

namespace vidx {
namespace {

TEST(WeizmannEvaluationTest, LeaveOnePerformerOutMda) {
  const std::string dir = std::string(VIDX_SHARED_DATA_DIR) + "/weizmann-subset";
  if (!std::filesystem::exists(dir + "/index.csv")) {
    GTEST_SKIP() << dir << "/index.csv is absent";
  }
  StatusOr<std::vector<LabelledClip>> clips = ReadWeizmannSubset(dir);
  ASSERT_TRUE(clips.ok()) << clips.status().ToString();
  EvaluationProtocol protocol;
  protocol.name = "leave-one-performer-out";
  StatusOr<EvaluationReport> report = Evaluate(*clips, RecognizerOptions(), protocol);
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  std::printf("%s", FormatEvaluationReport(*report).c_str());
  // Measured with the defaults (alpha 0.3, 25x31, L = 12, m = 50): 36/36 for
  // MD, MAD and MDA. The test allows 3 points below that.
  const ClassifierReport& mda = report->For(ClassifierKind::kMinimumDistanceToAverage);
  EXPECT_EQ(mda.clips, 36);
  EXPECT_GE(mda.accuracy, 0.97);
  EXPECT_GE(mda.top2_accuracy, 0.97);
  EXPECT_GE(report->For(ClassifierKind::kMinimumAverageDistance).accuracy, 0.97);
  EXPECT_GE(report->For(ClassifierKind::kMinimumDistance).accuracy, 0.97);
}

}  // namespace
}  // namespace vidx
