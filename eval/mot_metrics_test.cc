#include "eval/mot_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <set>

namespace vidx {
namespace {

constexpr double kTol = 1e-12;

// A 10x10 box at column `x_px`: boxes of one x have IoU 1, boxes 50 px apart
// have IoU 0, so every hand-worked case below has IoU 1 for every match and
// all 19 HOTA alphas agree.
MotBox At(int64_t frame, int64_t id, double x_px) { return MotBox{frame, id, BoxPx{x_px, 0, 10, 10}, 1.0}; }

// Boxes for `id` at x_px in every frame of [first, last].
void AddRun(std::vector<MotBox>& boxes, int64_t id, double x_px, int64_t first, int64_t last) {
  for (int64_t f = first; f <= last; ++f) boxes.push_back(At(f, id, x_px));
}

void ExpectAllAlphasEqual(const MotMetrics& m) {
  ASSERT_EQ(m.hota_by_alpha.size(), 19u);
  for (const HotaAtAlpha& row : m.hota_by_alpha) {
    EXPECT_NEAR(row.hota, m.hota, kTol) << "alpha " << row.alpha;
    EXPECT_NEAR(row.deta, m.deta, kTol) << "alpha " << row.alpha;
    EXPECT_NEAR(row.assa, m.assa, kTol) << "alpha " << row.alpha;
  }
}

TEST(MotMetricsTest, PerfectTrackerScoresOneEverywhere) {
  // Two people over 3 frames, tracked exactly under other id numbers.
  // CLEAR: TP 6, FN = FP = IDSW = 0, MOTA = 1 - 0/6 = 1, MOTP = 6/6 = 1.
  // Identity: c(1,7) = c(2,9) = 3, IDTP = 6, IDF1 = 6 / (6 + 0) = 1.
  // HOTA: per frame S = 1 / (1 + 1 - 1) = 1 on the true pairs, P = 3,
  // A = 3 / (3 + 3 - 3) = 1; TPA = 3 for both pairs and
  // AssA = (3*3/3 + 3*3/3) / 6 = 1, DetA = 6/6 = 1, HOTA = 1, LocA = 1.
  std::vector<MotBox> gt, hyp;
  AddRun(gt, 1, 0, 1, 3);
  AddRun(gt, 2, 100, 1, 3);
  AddRun(hyp, 7, 0, 1, 3);
  AddRun(hyp, 9, 100, 1, 3);
  const MotMetrics m = EvaluateMot(gt, hyp);
  EXPECT_DOUBLE_EQ(m.mota, 1);
  EXPECT_DOUBLE_EQ(m.motp, 1);
  EXPECT_DOUBLE_EQ(m.idf1, 1);
  EXPECT_DOUBLE_EQ(m.idp, 1);
  EXPECT_DOUBLE_EQ(m.idr, 1);
  EXPECT_DOUBLE_EQ(m.hota, 1);
  EXPECT_DOUBLE_EQ(m.deta, 1);
  EXPECT_DOUBLE_EQ(m.assa, 1);
  EXPECT_DOUBLE_EQ(m.loca, 1);
  EXPECT_DOUBLE_EQ(m.recall, 1);
  EXPECT_DOUBLE_EQ(m.precision, 1);
  EXPECT_EQ(m.tp, 6);
  EXPECT_EQ(m.fp, 0);
  EXPECT_EQ(m.fn, 0);
  EXPECT_EQ(m.id_switches, 0);
  EXPECT_EQ(m.fragmentations, 0);
  EXPECT_EQ(m.mostly_tracked, 2);
  EXPECT_EQ(m.partially_tracked, 0);
  EXPECT_EQ(m.mostly_lost, 0);
  EXPECT_EQ(m.num_gt_ids, 2);
  EXPECT_EQ(m.num_hyp_ids, 2);
  EXPECT_EQ(m.num_frames, 3);
  ExpectAllAlphasEqual(m);
}

TEST(MotMetricsTest, EmptyHypothesisMissesEverything) {
  // 6 GT boxes, no hypothesis: FN = 6, MOTA = 1 - 6/6 = 0, recall 0, both ids
  // mostly lost, IDFN = 6, IDF1 = 0; HOTA has FN = 6 at every alpha, DetA =
  // AssA = HOTA = 0 and LocA = 1 by TrackEval's convention.
  std::vector<MotBox> gt;
  AddRun(gt, 1, 0, 1, 3);
  AddRun(gt, 2, 100, 1, 3);
  const MotMetrics m = EvaluateMot(gt, {});
  EXPECT_EQ(m.fn, 6);
  EXPECT_EQ(m.tp, 0);
  EXPECT_DOUBLE_EQ(m.mota, 0);
  EXPECT_DOUBLE_EQ(m.recall, 0);
  EXPECT_EQ(m.mostly_lost, 2);
  EXPECT_EQ(m.idfn, 6);
  EXPECT_DOUBLE_EQ(m.idf1, 0);
  EXPECT_DOUBLE_EQ(m.hota, 0);
  EXPECT_DOUBLE_EQ(m.deta, 0);
  EXPECT_DOUBLE_EQ(m.loca, 1);
  EXPECT_EQ(m.hota_by_alpha[0].fn, 6);
}

TEST(MotMetricsTest, HypothesesElsewhereAreMissesAndFalsePositives) {
  // The same 6 GT boxes and 6 hypothesis boxes 50 px away (IoU 0):
  // FN = 6, FP = 6, MOTA = 1 - (6 + 6)/6 = -1, precision 0, IDF1 0;
  // HOTA: the per-frame matches have IoU 0 < 0.05, DetA = 0/(0+6+6) = 0.
  std::vector<MotBox> gt, hyp;
  AddRun(gt, 1, 0, 1, 3);
  AddRun(gt, 2, 100, 1, 3);
  AddRun(hyp, 1, 50, 1, 3);
  AddRun(hyp, 2, 150, 1, 3);
  const MotMetrics m = EvaluateMot(gt, hyp);
  EXPECT_EQ(m.fn, 6);
  EXPECT_EQ(m.fp, 6);
  EXPECT_DOUBLE_EQ(m.mota, -1);
  EXPECT_DOUBLE_EQ(m.precision, 0);
  EXPECT_DOUBLE_EQ(m.idf1, 0);
  EXPECT_DOUBLE_EQ(m.hota, 0);
  EXPECT_EQ(m.hota_by_alpha[0].fp, 6);
  EXPECT_EQ(m.mostly_lost, 2);
}

TEST(MotMetricsTest, OneIdSwitch) {
  // GT id 1 in frames 1-4; hyp id 10 covers frames 1-2, hyp id 20 frames 3-4.
  // CLEAR: TP 4, IDSW 1 (frame 3: last match 10, now 20), Frag 0 (matched in
  // every frame), MOTA = 1 - 1/4 = 0.75, MT 1.
  // Identity: c(1,10) = c(1,20) = 2, one can be paired: IDTP 2, IDFN = 4 - 2
  // = 2, IDFP = 4 - 2 = 2, IDF1 = 2 / (2 + 2) = 0.5 = IDP = IDR.
  // HOTA: |g| = 4, |10| = |20| = 2, every frame a TP at every alpha, TPA = 2
  // for both pairs: AssA = (2*2/(4+2-2) + 2*2/(4+2-2)) / 4 = 0.5, DetA = 1,
  // HOTA = sqrt(0.5); AssRe = (2*2/4 + 2*2/4)/4 = 0.5, AssPr = (2*2/2 +
  // 2*2/2)/4 = 1.
  std::vector<MotBox> gt, hyp;
  AddRun(gt, 1, 0, 1, 4);
  AddRun(hyp, 10, 0, 1, 2);
  AddRun(hyp, 20, 0, 3, 4);
  const MotMetrics m = EvaluateMot(gt, hyp);
  EXPECT_EQ(m.tp, 4);
  EXPECT_EQ(m.id_switches, 1);
  EXPECT_EQ(m.fragmentations, 0);
  EXPECT_DOUBLE_EQ(m.mota, 0.75);
  EXPECT_EQ(m.mostly_tracked, 1);
  EXPECT_EQ(m.idtp, 2);
  EXPECT_EQ(m.idfn, 2);
  EXPECT_EQ(m.idfp, 2);
  EXPECT_DOUBLE_EQ(m.idf1, 0.5);
  EXPECT_DOUBLE_EQ(m.idp, 0.5);
  EXPECT_DOUBLE_EQ(m.idr, 0.5);
  EXPECT_NEAR(m.assa, 0.5, kTol);
  EXPECT_NEAR(m.deta, 1, kTol);
  EXPECT_NEAR(m.hota, std::sqrt(0.5), kTol);
  EXPECT_NEAR(m.ass_re, 0.5, kTol);
  EXPECT_NEAR(m.ass_pr, 1, kTol);
  ExpectAllAlphasEqual(m);
}

TEST(MotMetricsTest, OneFragmentation) {
  // GT 1 (x=0) and GT 2 (x=100) in frames 1-5. Hyp 8 tracks GT 2 in all five
  // frames; hyp 7 tracks GT 1 in frames 1, 2, 4, 5 and misses frame 3.
  // CLEAR: TP 9, FN 1, FP 0, IDSW 0 (7 resumes), Frag 1 (GT 1 has two
  // matched runs), MOTA = 1 - 1/10 = 0.9. GT 1 is matched in 4/5 = 0.8 of its
  // frames, not > 0.8: PT; GT 2 is MT.
  // Identity: c(1,7) = 4, c(2,8) = 5, IDTP 9, IDFN 1, IDFP 0,
  // IDF1 = 9 / (9 + 0.5) = 18/19, IDR 0.9, IDP 1.
  // HOTA: |1| = 5, |2| = 5, |7| = 4, |8| = 5; TP 9, FN 1, DetA = 9/10;
  // AssA = (4*4/(5+4-4) + 5*5/(5+5-5)) / 9 = (3.2 + 5)/9 = 8.2/9,
  // HOTA = sqrt(0.9 * 8.2/9) = sqrt(0.82).
  std::vector<MotBox> gt, hyp;
  AddRun(gt, 1, 0, 1, 5);
  AddRun(gt, 2, 100, 1, 5);
  AddRun(hyp, 7, 0, 1, 2);
  AddRun(hyp, 7, 0, 4, 5);
  AddRun(hyp, 8, 100, 1, 5);
  const MotMetrics m = EvaluateMot(gt, hyp);
  EXPECT_EQ(m.tp, 9);
  EXPECT_EQ(m.fn, 1);
  EXPECT_EQ(m.fp, 0);
  EXPECT_EQ(m.id_switches, 0);
  EXPECT_EQ(m.fragmentations, 1);
  EXPECT_DOUBLE_EQ(m.mota, 0.9);
  EXPECT_EQ(m.mostly_tracked, 1);
  EXPECT_EQ(m.partially_tracked, 1);
  EXPECT_EQ(m.mostly_lost, 0);
  EXPECT_EQ(m.idtp, 9);
  EXPECT_NEAR(m.idf1, 18.0 / 19.0, kTol);
  EXPECT_NEAR(m.idr, 0.9, kTol);
  EXPECT_NEAR(m.idp, 1, kTol);
  EXPECT_NEAR(m.deta, 0.9, kTol);
  EXPECT_NEAR(m.assa, 8.2 / 9, kTol);
  EXPECT_NEAR(m.hota, std::sqrt(0.82), kTol);
  ExpectAllAlphasEqual(m);
}

TEST(MotMetricsTest, FrameWithoutAnyHypothesisKeepsContinuityAsTrackEval) {
  // Only GT 1 and hyp 7 of the case above: frame 3 has no hypothesis box at
  // all, and TrackEval's CLEAR skips such a frame without clearing the
  // previous frame's matches, so no fragmentation is counted; the miss is.
  std::vector<MotBox> gt, hyp;
  AddRun(gt, 1, 0, 1, 5);
  AddRun(hyp, 7, 0, 1, 2);
  AddRun(hyp, 7, 0, 4, 5);
  const MotMetrics m = EvaluateMot(gt, hyp);
  EXPECT_EQ(m.fn, 1);
  EXPECT_EQ(m.fragmentations, 0);
  EXPECT_EQ(m.id_switches, 0);
}

TEST(MotMetricsTest, FalsePositives) {
  // GT 1 in frames 1-2 tracked exactly by hyp 5; hyp 6 is 50 px away in frames
  // 1-2 and alone in frame 3 (no GT there).
  // CLEAR: TP 2, FN 0, FP 3, MOTA = 1 - 3/2 = -0.5, precision 2/5, recall 1.
  // Identity: IDTP 2, IDFP = 5 - 2 = 3, IDF1 = 2 / (2 + 1.5) = 4/7, IDP 0.4.
  // HOTA: P(1,5) = 2, A(1,5) = 2/(2+2-2) = 1; TP 2, FP 3: DetA = 2/5,
  // AssA = (2*2/(2+2-2))/2 = 1, HOTA = sqrt(0.4); DetPr 0.4, DetRe 1.
  std::vector<MotBox> gt, hyp;
  AddRun(gt, 1, 0, 1, 2);
  AddRun(hyp, 5, 0, 1, 2);
  AddRun(hyp, 6, 50, 1, 3);
  const MotMetrics m = EvaluateMot(gt, hyp);
  EXPECT_EQ(m.tp, 2);
  EXPECT_EQ(m.fp, 3);
  EXPECT_EQ(m.fn, 0);
  EXPECT_DOUBLE_EQ(m.mota, -0.5);
  EXPECT_DOUBLE_EQ(m.precision, 0.4);
  EXPECT_DOUBLE_EQ(m.recall, 1);
  EXPECT_EQ(m.idfp, 3);
  EXPECT_NEAR(m.idf1, 4.0 / 7.0, kTol);
  EXPECT_NEAR(m.idp, 0.4, kTol);
  EXPECT_NEAR(m.deta, 0.4, kTol);
  EXPECT_NEAR(m.assa, 1, kTol);
  EXPECT_NEAR(m.hota, std::sqrt(0.4), kTol);
  EXPECT_NEAR(m.det_pr, 0.4, kTol);
  EXPECT_NEAR(m.det_re, 1, kTol);
  EXPECT_EQ(m.num_frames, 3);
}

TEST(MotMetricsTest, IdF1AndMotaDisagree) {
  // GT 1 in frames 1-10.
  // Tracker A sees every frame but as id 10 in 1-5 and id 20 in 6-10:
  //   MOTA = 1 - 1/10 = 0.9 (one switch); IDTP 5, IDFN 5, IDFP 5, IDF1 0.5.
  // Tracker B sees only frames 1-6, all as id 30:
  //   MOTA = 1 - 4/10 = 0.6 (four misses); IDTP 6, IDFN 4, IDFP 0,
  //   IDF1 = 6 / (6 + 2) = 0.75.
  // MOTA prefers A, IDF1 prefers B.
  // HOTA, A: AssA = 2 * (5*5/(10+5-5)) / 10 = 0.5, DetA 1, HOTA sqrt(0.5);
  //       B: AssA = (6*6/(10+6-6)) / 6 = 0.6, DetA 0.6, HOTA 0.6.
  std::vector<MotBox> gt, a, b;
  AddRun(gt, 1, 0, 1, 10);
  AddRun(a, 10, 0, 1, 5);
  AddRun(a, 20, 0, 6, 10);
  AddRun(b, 30, 0, 1, 6);
  const MotMetrics ma = EvaluateMot(gt, a);
  const MotMetrics mb = EvaluateMot(gt, b);
  EXPECT_DOUBLE_EQ(ma.mota, 0.9);
  EXPECT_DOUBLE_EQ(ma.idf1, 0.5);
  EXPECT_DOUBLE_EQ(mb.mota, 0.6);
  EXPECT_DOUBLE_EQ(mb.idf1, 0.75);
  EXPECT_GT(ma.mota, mb.mota);
  EXPECT_LT(ma.idf1, mb.idf1);
  EXPECT_NEAR(ma.hota, std::sqrt(0.5), kTol);
  EXPECT_NEAR(mb.assa, 0.6, kTol);
  EXPECT_NEAR(mb.deta, 0.6, kTol);
  EXPECT_NEAR(mb.hota, 0.6, kTol);
}

TEST(MotMetricsTest, HotaPartialAssociationOfSwappedIds) {
  // GT a (x=0) and b (x=100) in frames 1-4. Hyp X follows a in frames 1-2 and
  // b in 3-4; hyp Y follows b then a. All boxes exact (IoU 1).
  // Every frame: S = 1 on the covered pairs, so P(a,X) = P(a,Y) = P(b,X) =
  // P(b,Y) = 2 with every id seen 4 times: A = 2/(4+4-2) = 1/3 for all.
  // All 8 boxes are TPs, each id pair shares TPA = 2:
  // AssA = 4 * (2*2/(4+4-2)) / 8 = 1/3, DetA = 1, HOTA = sqrt(1/3);
  // AssRe = 4 * (2*2/4) / 8 = 0.5 = AssPr.
  // CLEAR: both GT ids switch in frame 3: IDSW 2, MOTA = 1 - 2/8 = 0.75.
  // Identity: all c = 2, IDTP = 4, IDF1 = 4 / (4 + (4 + 4)/2) = 0.5.
  std::vector<MotBox> gt, hyp;
  AddRun(gt, 1, 0, 1, 4);
  AddRun(gt, 2, 100, 1, 4);
  AddRun(hyp, 11, 0, 1, 2);
  AddRun(hyp, 11, 100, 3, 4);
  AddRun(hyp, 12, 100, 1, 2);
  AddRun(hyp, 12, 0, 3, 4);
  const MotMetrics m = EvaluateMot(gt, hyp);
  EXPECT_NEAR(m.deta, 1, kTol);
  EXPECT_NEAR(m.assa, 1.0 / 3.0, kTol);
  EXPECT_NEAR(m.hota, std::sqrt(1.0 / 3.0), kTol);
  EXPECT_NEAR(m.ass_re, 0.5, kTol);
  EXPECT_NEAR(m.ass_pr, 0.5, kTol);
  EXPECT_NEAR(m.loca, 1, kTol);
  EXPECT_EQ(m.id_switches, 2);
  EXPECT_DOUBLE_EQ(m.mota, 0.75);
  EXPECT_DOUBLE_EQ(m.idf1, 0.5);
  ExpectAllAlphasEqual(m);
}

TEST(MotMetricsTest, HotaAlphasSplitAtTheMatchIoU) {
  // GT 10x10 boxes inside hyp 20x10 boxes: IoU = 100/200 = 0.5 in 3 frames.
  // For alpha = 0.05..0.50 (10 alphas) every box is a TP: DetA = AssA =
  // HOTA = 1, LocA = 0.5; for alpha = 0.55..0.95 (9 alphas) no TP: DetA =
  // HOTA = 0, LocA = 1. Means: HOTA = DetA = AssA = 10/19, LocA = (10*0.5 +
  // 9)/19 = 14/19. CLEAR at threshold 0.5 matches them: MOTP = 0.5, MOTA = 1.
  std::vector<MotBox> gt, hyp;
  for (int64_t f = 1; f <= 3; ++f) {
    gt.push_back(MotBox{f, 1, BoxPx{0, 0, 10, 10}, 1});
    hyp.push_back(MotBox{f, 2, BoxPx{0, 0, 20, 10}, 1});
  }
  const MotMetrics m = EvaluateMot(gt, hyp);
  ASSERT_EQ(m.hota_by_alpha.size(), 19u);
  for (int a = 0; a < 19; ++a) {
    const HotaAtAlpha& row = m.hota_by_alpha[a];
    EXPECT_NEAR(row.alpha, 0.05 * (a + 1), 1e-12);
    EXPECT_EQ(row.tp, a < 10 ? 3 : 0) << "alpha " << row.alpha;
    EXPECT_NEAR(row.hota, a < 10 ? 1.0 : 0.0, kTol) << "alpha " << row.alpha;
    EXPECT_NEAR(row.loca, a < 10 ? 0.5 : 1.0, kTol) << "alpha " << row.alpha;
  }
  EXPECT_NEAR(m.hota, 10.0 / 19.0, kTol);
  EXPECT_NEAR(m.deta, 10.0 / 19.0, kTol);
  EXPECT_NEAR(m.assa, 10.0 / 19.0, kTol);
  EXPECT_NEAR(m.loca, 14.0 / 19.0, kTol);
  EXPECT_DOUBLE_EQ(m.motp, 0.5);
  EXPECT_DOUBLE_EQ(m.mota, 1);

  // At a CLEAR threshold of 0.6 the same boxes are all misses and FPs.
  MotEvalOptions strict;
  strict.iou_threshold = 0.6;
  const MotMetrics s = EvaluateMot(gt, hyp, strict);
  EXPECT_EQ(s.tp, 0);
  EXPECT_DOUBLE_EQ(s.mota, -1);
  EXPECT_EQ(s.idtp, 0);
  EXPECT_NEAR(s.hota, 10.0 / 19.0, kTol);  // HOTA does not use iou_threshold.
}

TEST(MotMetricsTest, ContinuationIsPreferredOverHigherIoU) {
  // Frame 1: GT 1 and hyp 5 coincide (IoU 1). Frame 2: hyp 5 has moved 2 px
  // (IoU 80/120 = 2/3 with GT 1) and a new hyp 6 coincides with GT 1 (IoU 1).
  // TrackEval keeps the match 1-5 because it continues the previous frame:
  // no ID switch, one FP (hyp 6), MOTP = (1 + 2/3)/2 = 5/6.
  std::vector<MotBox> gt{At(1, 1, 0), At(2, 1, 0)};
  std::vector<MotBox> hyp{At(1, 5, 0), At(2, 5, 2), At(2, 6, 0)};
  const MotMetrics m = EvaluateMot(gt, hyp);
  EXPECT_EQ(m.id_switches, 0);
  EXPECT_EQ(m.tp, 2);
  EXPECT_EQ(m.fp, 1);
  EXPECT_NEAR(m.motp, 5.0 / 6.0, kTol);
}

TEST(MotMetricsTest, ZeroMarkedGroundTruthIsIgnored) {
  // Frame 2's GT box carries confidence 0: it is not evaluated, so the
  // hypothesis box there (50 px away) is a FP and nothing is missed. Kept,
  // the same GT box is a miss.
  std::vector<MotBox> gt{At(1, 1, 0), At(2, 1, 0)};
  gt[1].confidence = 0;
  std::vector<MotBox> hyp{At(1, 3, 0), At(2, 3, 50)};
  const MotMetrics m = EvaluateMot(gt, hyp);
  EXPECT_EQ(m.num_gt, 1);
  EXPECT_EQ(m.fn, 0);
  EXPECT_EQ(m.fp, 1);

  MotEvalOptions keep;
  keep.ignore_zero_marked_gt = false;
  EXPECT_EQ(EvaluateMot(gt, hyp, keep).fn, 1);
}

TEST(MotMetricsTest, CombineSumsLikeOneSequenceWithDisjointIds) {
  // Two sequences (the ID-switch and the false-positive cases); combining
  // their results equals evaluating both as one sequence with frames and ids
  // moved apart, for every field but the frame count (summed vs last frame).
  std::vector<MotBox> gt1, hyp1, gt2, hyp2;
  AddRun(gt1, 1, 0, 1, 4);
  AddRun(hyp1, 10, 0, 1, 2);
  AddRun(hyp1, 20, 0, 3, 4);
  AddRun(gt2, 1, 0, 1, 2);
  AddRun(hyp2, 5, 0, 1, 2);
  AddRun(hyp2, 6, 50, 1, 3);
  std::vector<MotBox> gt = gt1, hyp = hyp1;
  for (MotBox b : gt2) {
    b.frame += 100;
    b.id += 1000;
    gt.push_back(b);
  }
  for (MotBox b : hyp2) {
    b.frame += 100;
    b.id += 1000;
    hyp.push_back(b);
  }
  const MotMetrics combined = CombineMot({EvaluateMot(gt1, hyp1), EvaluateMot(gt2, hyp2)});
  const MotMetrics joint = EvaluateMot(gt, hyp);
  const auto cf = MotMetricsFields(combined);
  const auto jf = MotMetricsFields(joint);
  ASSERT_EQ(cf.size(), jf.size());
  for (size_t i = 0; i < cf.size(); ++i) {
    if (cf[i].first == "num_frames") continue;
    EXPECT_NEAR(cf[i].second, jf[i].second, 1e-12) << cf[i].first;
  }
  EXPECT_EQ(combined.num_frames, 4 + 3);
  // By hand: TP 6, FP 3, IDSW 1 over 6 GT boxes: MOTA = 1 - 4/6 = 1/3.
  EXPECT_NEAR(combined.mota, 1.0 / 3.0, kTol);

  // One sequence combines to itself.
  const MotMetrics single = EvaluateMot(gt1, hyp1);
  const auto sf = MotMetricsFields(CombineMot({single}));
  const auto of = MotMetricsFields(single);
  for (size_t i = 0; i < sf.size(); ++i) EXPECT_NEAR(sf[i].second, of[i].second, 1e-12) << sf[i].first;
}

TEST(MotMetricsTest, FieldsListEveryScalarOnce) {
  const MotMetrics m = EvaluateMot({At(1, 1, 0)}, {At(1, 2, 0)});
  const auto fields = MotMetricsFields(m);
  std::set<std::string> names;
  for (const auto& [name, value] : fields) EXPECT_TRUE(names.insert(name).second) << name;
  EXPECT_EQ(fields.front().first, "hota");
  EXPECT_TRUE(names.count("mota") && names.count("idf1") && names.count("id_switches") && names.count("num_frames"));
}

TEST(MotMetricsTest, PreconditionsAndOptions) {
  EXPECT_THROW(EvaluateMot({At(0, 1, 0)}, {}), CheckError);
  EXPECT_THROW(EvaluateMot({At(1, 1, 0), At(1, 1, 5)}, {}), CheckError);
  MotEvalOptions bad;
  bad.iou_threshold = 0;
  EXPECT_FALSE(bad.Validate().ok());
  EXPECT_NE(bad.Validate().message().find("iou_threshold"), std::string::npos);
  EXPECT_THROW(EvaluateMot({}, {}, bad), CheckError);
  MotEvalOptions ratios;
  ratios.mostly_lost_ratio = 0.9;
  EXPECT_NE(ratios.Validate().message().find("mostly_lost_ratio"), std::string::npos);
  EXPECT_TRUE(MotEvalOptions{}.Validate().ok());
}

TEST(MotTextTest, ParsesFormatsAndRoundTrips) {
  const std::string text =
      "1,9,499,158,31.03,75.17,1,-1,-1,-1\n"
      "\n"
      "2, 9, 497.5, 158, 31.03, 75.17, 0.25, -1, -1, -1\r\n"
      "3 4 1 2 3 4\n";
  const StatusOr<std::vector<MotBox>> parsed = ParseMotText(text, "a.txt");
  ASSERT_TRUE(parsed.ok()) << parsed.status().ToString();
  ASSERT_EQ(parsed->size(), 3u);
  EXPECT_EQ((*parsed)[1].frame, 2);
  EXPECT_EQ((*parsed)[1].id, 9);
  EXPECT_DOUBLE_EQ((*parsed)[1].box.x, 497.5);
  EXPECT_DOUBLE_EQ((*parsed)[1].box.w, 31.03);
  EXPECT_DOUBLE_EQ((*parsed)[1].confidence, 0.25);
  EXPECT_DOUBLE_EQ((*parsed)[2].confidence, 1);  // Absent: 1.
  EXPECT_EQ((*parsed)[2].id, 4);

  const std::string formatted = FormatMotText(*parsed);
  EXPECT_EQ(formatted.substr(0, formatted.find('\n')), "1,9,499,158,31.03,75.17,1,-1,-1,-1");
  const StatusOr<std::vector<MotBox>> again = ParseMotText(formatted, "b.txt");
  ASSERT_TRUE(again.ok());
  ASSERT_EQ(again->size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ((*again)[i].frame, (*parsed)[i].frame);
    EXPECT_EQ((*again)[i].box.h, (*parsed)[i].box.h);
    EXPECT_EQ((*again)[i].confidence, (*parsed)[i].confidence);
  }
}

TEST(MotTextTest, MalformedLinesNameSourceAndLine) {
  struct Case {
    std::string text;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {"1,1,0,0,1,1\n1,2,0,0\n", "gt.txt:2: expected at least 6 fields"},
      {"\n\nx,1,0,0,1,1\n", "gt.txt:3: frame 'x'"},
      {"0,1,0,0,1,1\n", "gt.txt:1: frame 0 is not >= 1"},
      {"1,1.5,0,0,1,1\n", "gt.txt:1: id '1.5'"},
      {"1,1,0,0,-1,1\n", "gt.txt:1: width and height"},
      {"1,1,0,nan,1,1\n", "gt.txt:1: top 'nan'"},
      {"1,1,0,0,1,1,abc\n", "gt.txt:1: confidence 'abc'"},
      {"1,1,0,0,1,1\n2,1,0,0,1,1\n1,1,5,5,1,1\n", "gt.txt:3: id 1 occurs twice in frame 1 (also line 1)"},
  };
  for (const Case& c : cases) {
    const StatusOr<std::vector<MotBox>> parsed = ParseMotText(c.text, "gt.txt");
    ASSERT_FALSE(parsed.ok()) << c.text;
    EXPECT_EQ(parsed.status().code(), Status::Code::kCorrupt);
    EXPECT_EQ(parsed.status().message().rfind(c.expected, 0), 0u) << parsed.status().message() << " vs " << c.expected;
  }
  EXPECT_TRUE(ParseMotText("", "empty.txt").ok());
  EXPECT_EQ(ReadMotFile("/nonexistent/gt.txt").status().code(), Status::Code::kIoError);
}

TEST(MotTextTest, BoxesFromTracksAreOneBased) {
  Track track;
  track.local_id = 4;
  TrackPoint p;
  p.frame_index = 0;
  p.box = BoxPx{1, 2, 3, 4};
  track.points.push_back(p);
  const std::vector<MotBox> boxes = MotBoxesFromTracks({track});
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_EQ(boxes[0].frame, 1);
  EXPECT_EQ(boxes[0].id, 4);
  EXPECT_DOUBLE_EQ(boxes[0].box.h, 4);
}

}  // namespace
}  // namespace vidx
