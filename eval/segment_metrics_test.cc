#include "eval/segment_metrics.h"

#include <gtest/gtest.h>

#include <map>

namespace vidx {
namespace {

constexpr double kTol = 1e-12;

ActionSegment Seg(int64_t track, const std::string& label, int64_t start, int64_t end) {
  ActionSegment s;
  s.track_local_id = track;
  s.label = label;
  s.start_frame = start;
  s.end_frame = end;
  return s;
}

const SegmentCounts& Label(const SegmentMetrics& m, const std::string& label) {
  for (const SegmentCounts& c : m.per_label) {
    if (c.label == label) return c;
  }
  ADD_FAILURE() << "no label " << label;
  return m.total;
}

TEST(SegmentMetricsTest, TemporalIoUOfInclusiveRanges) {
  // [0,9] vs [5,14]: frames 5..9 shared = 5, union 10 + 10 - 5 = 15: 1/3.
  EXPECT_NEAR(TemporalIoU(Seg(1, "a", 0, 9), Seg(1, "a", 5, 14)), 1.0 / 3.0, kTol);
  // [0,9] vs [2,7]: 6 shared of 10: 0.6.
  EXPECT_NEAR(TemporalIoU(Seg(1, "a", 0, 9), Seg(1, "a", 2, 7)), 0.6, kTol);
  EXPECT_DOUBLE_EQ(TemporalIoU(Seg(1, "a", 3, 3), Seg(1, "a", 3, 3)), 1);
  EXPECT_DOUBLE_EQ(TemporalIoU(Seg(1, "a", 0, 9), Seg(1, "a", 10, 19)), 0);
  EXPECT_THROW(TemporalIoU(Seg(1, "a", 5, 4), Seg(1, "a", 0, 9)), CheckError);
}

TEST(SegmentMetricsTest, HandWorkedMixOfHitsMissesAndWrongLabels) {
  // Ground truth: t1 walk [0,99], t1 wave [100,149], t2 walk [0,49].
  // Predictions:
  //   t1 walk [10,99]: tIoU 90/100 = 0.9 with t1 walk -> TP;
  //   t1 wave [130,179]: shares 130..149 = 20 of 50 + 50 - 20 = 80 frames,
  //     tIoU 0.25 < 0.5 -> FP, and the wave ground truth is a FN;
  //   t2 run [0,49]: right time, wrong label -> FP (run) and FN (t2 walk);
  //   t3 walk [0,49]: no ground truth on track 3 -> FP.
  // Total: gt 3, pred 4, TP 1, FP 3, FN 2; precision 1/4, recall 1/3,
  // F1 = 1 / (1 + (3 + 2)/2) = 2/7; mean tIoU 0.9.
  // Per label: walk gt 2 pred 2 TP 1 -> P = R = F1 = 0.5; wave TP 0 -> 0;
  // run (no gt) -> 0. Macro F1 = (0.5 + 0 + 0)/3 = 1/6.
  const std::vector<ActionSegment> gt = {Seg(1, "walk", 0, 99), Seg(1, "wave", 100, 149), Seg(2, "walk", 0, 49)};
  const std::vector<ActionSegment> pred = {Seg(1, "walk", 10, 99), Seg(1, "wave", 130, 179), Seg(2, "run", 0, 49),
                                           Seg(3, "walk", 0, 49)};
  const SegmentMetrics m = EvaluateSegments(gt, pred);
  EXPECT_EQ(m.total.num_gt, 3);
  EXPECT_EQ(m.total.num_pred, 4);
  EXPECT_EQ(m.total.tp, 1);
  EXPECT_EQ(m.total.fp, 3);
  EXPECT_EQ(m.total.fn, 2);
  EXPECT_NEAR(m.total.precision, 0.25, kTol);
  EXPECT_NEAR(m.total.recall, 1.0 / 3.0, kTol);
  EXPECT_NEAR(m.total.f1, 2.0 / 7.0, kTol);
  EXPECT_NEAR(m.total.mean_tiou, 0.9, kTol);
  ASSERT_EQ(m.per_label.size(), 3u);
  EXPECT_EQ(m.per_label[0].label, "run");  // Sorted by label.
  EXPECT_NEAR(Label(m, "walk").f1, 0.5, kTol);
  EXPECT_NEAR(Label(m, "walk").precision, 0.5, kTol);
  EXPECT_EQ(Label(m, "wave").fn, 1);
  EXPECT_EQ(Label(m, "run").fp, 1);
  EXPECT_NEAR(m.macro_f1, 1.0 / 6.0, kTol);

  // Ignoring track ids, walk [0,49] on t3 now matches t2's walk [0,49]
  // (tIoU 1); [0,99]-[10,99] still matches (0.9), and the other pairing is
  // not allowed ([0,49]-[10,99]: 40/100 = 0.4). TP 2, FP 2, FN 1.
  SegmentEvalOptions any_track;
  any_track.match_track_ids = false;
  const SegmentMetrics a = EvaluateSegments(gt, pred, any_track);
  EXPECT_EQ(a.total.tp, 2);
  EXPECT_EQ(a.total.fp, 2);
  EXPECT_EQ(a.total.fn, 1);
  EXPECT_NEAR(a.total.mean_tiou, 0.95, kTol);
  EXPECT_NEAR(Label(a, "walk").f1, 1.0, kTol);
}

TEST(SegmentMetricsTest, MatchingIsOneToOneAndOptimal) {
  // One ground truth [0,99], two predictions [0,99] (tIoU 1) and [0,89]
  // (0.9): only one can match; the better one is taken. TP 1, FP 1.
  const SegmentMetrics dup = EvaluateSegments({Seg(1, "bend", 0, 99)}, {Seg(1, "bend", 0, 89), Seg(1, "bend", 0, 99)});
  EXPECT_EQ(dup.total.tp, 1);
  EXPECT_EQ(dup.total.fp, 1);
  EXPECT_NEAR(dup.total.mean_tiou, 1.0, kTol);

  // Ground truth A [0,9] and B [2,10]; predictions P1 [0,8] and P2 [0,5].
  // tIoU(A,P1) = 9/10 = 0.9, tIoU(B,P1) = 7/(9+9-7) = 7/11, tIoU(A,P2) =
  // 6/10 = 0.6, tIoU(B,P2) = 4/(9+6-4) = 4/11 < 0.5. Greedy by best tIoU
  // would pair A-P1 and leave B and P2 alone; the optimal matching is
  // A-P2 + B-P1: TP 2, mean tIoU (0.6 + 7/11)/2.
  const SegmentMetrics opt =
      EvaluateSegments({Seg(1, "jack", 0, 9), Seg(1, "jack", 2, 10)}, {Seg(1, "jack", 0, 8), Seg(1, "jack", 0, 5)});
  EXPECT_EQ(opt.total.tp, 2);
  EXPECT_NEAR(opt.total.mean_tiou, (0.6 + 7.0 / 11.0) / 2.0, kTol);
}

TEST(SegmentMetricsTest, EmptyInputsAndOptions) {
  const SegmentMetrics none = EvaluateSegments({}, {});
  EXPECT_EQ(none.total.tp, 0);
  EXPECT_DOUBLE_EQ(none.total.f1, 0);
  EXPECT_TRUE(none.per_label.empty());
  const SegmentMetrics missed = EvaluateSegments({Seg(1, "wave", 0, 9)}, {});
  EXPECT_EQ(missed.total.fn, 1);
  EXPECT_DOUBLE_EQ(missed.total.recall, 0);

  SegmentEvalOptions bad;
  bad.tiou_threshold = 1.5;
  EXPECT_NE(bad.Validate().message().find("tiou_threshold"), std::string::npos);
  EXPECT_THROW(EvaluateSegments({}, {}, bad), CheckError);
  EXPECT_THROW(EvaluateSegments({Seg(1, "a", 9, 0)}, {}), CheckError);

  // A stricter threshold turns the 0.9 match into a miss and a FP.
  SegmentEvalOptions strict;
  strict.tiou_threshold = 0.95;
  const SegmentMetrics s = EvaluateSegments({Seg(1, "walk", 0, 99)}, {Seg(1, "walk", 10, 99)}, strict);
  EXPECT_EQ(s.total.tp, 0);
  EXPECT_EQ(s.total.fp, 1);
}

TEST(SegmentMetricsTest, FieldsNameTotalsThenLabels) {
  const SegmentMetrics m = EvaluateSegments({Seg(1, "walk", 0, 9)}, {Seg(1, "walk", 0, 9)});
  std::map<std::string, double> fields;
  for (const auto& [name, value] : SegmentMetricsFields(m)) fields[name] = value;
  EXPECT_DOUBLE_EQ(fields.at("f1"), 1);
  EXPECT_DOUBLE_EQ(fields.at("macro_f1"), 1);
  EXPECT_DOUBLE_EQ(fields.at("walk.recall"), 1);
  EXPECT_DOUBLE_EQ(fields.at("walk.num_gt"), 1);
}

}  // namespace
}  // namespace vidx
