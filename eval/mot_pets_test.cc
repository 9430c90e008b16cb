// The MOT metrics on real ground truth: PETS 2009 S2.L1's gt.txt against
// trackers made from it, compared with TrackEval's figures.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "eval/mot_metrics.h"

namespace vidx {
namespace {

// Real data: PETS 2009 S2.L1 ground truth (4650 boxes, 19 ids, 795 frames;
// every id is annotated without gaps).
std::string PetsGtPath() { return std::string(VIDX_SHARED_DATA_DIR) + "/pets09-s2l1/gt/gt.txt"; }

// A deterministic imperfect tracker made from the ground truth: 10% of boxes
// dropped, boxes shifted by up to 6 px and resized by up to 10%, ids 1 and 9
// exchanged from frame 301 on, every track renamed every 150 + 10*id frames,
// and a false positive every 20th frame.
std::vector<MotBox> PerturbedHypothesis(const std::vector<MotBox>& gt) {
  std::vector<MotBox> hyp;
  for (const MotBox& g : gt) {
    const int64_t f = g.frame;
    const int64_t id = g.id;
    if ((f * 7 + id * 13) % 10 == 0) continue;
    int64_t person = id;
    if (f > 300 && (id == 1 || id == 9)) person = id == 1 ? 9 : 1;
    MotBox h = g;
    h.id = person + 100 * (f / (150 + person * 10));
    h.box.x += static_cast<double>((f * 37 + id * 11) % 13 - 6);
    h.box.y += static_cast<double>((f * 17 + id * 29) % 9 - 4);
    h.box.w *= 1.0 + 0.05 * static_cast<double>((f + id) % 5 - 2);
    h.box.h *= 1.0 + 0.05 * static_cast<double>((f * 3 + id) % 5 - 2);
    hyp.push_back(h);
  }
  for (int64_t f = 20; f <= 795; f += 20) {
    hyp.push_back(MotBox{f, 900 + f / 100, BoxPx{static_cast<double>(f % 700), 300, 30, 80}, 1});
  }
  return hyp;
}

TEST(MotPetsTest, AgreesWithTrackEvalOnAPerturbedTracker) {
  if (!std::filesystem::exists(PetsGtPath())) GTEST_SKIP() << "no " << PetsGtPath();
  const StatusOr<std::vector<MotBox>> gt = ReadMotFile(PetsGtPath());
  ASSERT_TRUE(gt.ok()) << gt.status().ToString();
  const std::vector<MotBox> hyp = PerturbedHypothesis(*gt);
  ASSERT_EQ(hyp.size(), 4222u);
  const MotMetrics m = EvaluateMot(*gt, hyp);
  // Reference values: TrackEval's CLEAR, Identity and HOTA eval_sequence
  // (scipy linear_sum_assignment, numpy 1.24) run on gt.txt and
  // FormatMotText(PerturbedHypothesis(gt)), printed to 12 digits. The
  // perturbation puts many IoUs exactly on alphas 0.90/0.95, which only agree
  // because the IoU is computed with TrackEval's rounding.
  EXPECT_EQ(m.tp, 4112);
  EXPECT_EQ(m.fp, 110);
  EXPECT_EQ(m.fn, 538);
  EXPECT_EQ(m.id_switches, 20);
  EXPECT_EQ(m.fragmentations, 511);
  EXPECT_EQ(m.mostly_tracked, 19);
  EXPECT_EQ(m.partially_tracked, 0);
  EXPECT_EQ(m.mostly_lost, 0);
  EXPECT_EQ(m.idtp, 2816);
  EXPECT_EQ(m.idfp, 1406);
  EXPECT_EQ(m.idfn, 1834);
  EXPECT_NEAR(m.mota, 0.856344086022, 1e-11);
  EXPECT_NEAR(m.motp, 0.73267978671, 1e-10);
  EXPECT_NEAR(m.idf1, 0.63480613165, 1e-10);
  EXPECT_NEAR(m.hota, 0.486685424937, 1e-11);
  EXPECT_NEAR(m.deta, 0.623077176662, 1e-11);
  EXPECT_NEAR(m.assa, 0.380322810423, 1e-11);
  EXPECT_NEAR(m.loca, 0.778679394309, 1e-11);
  EXPECT_NEAR(m.det_re, 0.665897000566, 1e-11);
  EXPECT_NEAR(m.det_pr, 0.733401480964, 1e-11);
  EXPECT_NEAR(m.ass_re, 0.397790570575, 1e-11);
  EXPECT_NEAR(m.ass_pr, 0.726351585524, 1e-11);
}

TEST(MotPetsTest, GroundTruthAgainstItselfIsPerfect) {
  if (!std::filesystem::exists(PetsGtPath())) GTEST_SKIP() << "no " << PetsGtPath();
  const StatusOr<std::vector<MotBox>> gt = ReadMotFile(PetsGtPath());
  ASSERT_TRUE(gt.ok()) << gt.status().ToString();
  EXPECT_EQ(gt->size(), 4650u);
  const MotMetrics m = EvaluateMot(*gt, *gt);
  EXPECT_EQ(m.num_gt_ids, 19);
  EXPECT_EQ(m.num_frames, 795);
  EXPECT_EQ(m.tp, 4650);
  EXPECT_EQ(m.id_switches, 0);
  EXPECT_EQ(m.fragmentations, 0);
  EXPECT_EQ(m.mostly_tracked, 19);
  for (const char* name :
       {"hota", "deta", "assa", "loca", "mota", "motp", "idf1", "idp", "idr", "recall", "precision"}) {
    for (const auto& [field, value] : MotMetricsFields(m)) {
      if (field == name) {
        EXPECT_NEAR(value, 1.0, 1e-12) << name;
      }
    }
  }
}

TEST(MotPetsTest, IdsPermutedInTheSecondHalfSwitchOnce) {
  if (!std::filesystem::exists(PetsGtPath())) GTEST_SKIP() << "no " << PetsGtPath();
  const StatusOr<std::vector<MotBox>> gt = ReadMotFile(PetsGtPath());
  ASSERT_TRUE(gt.ok()) << gt.status().ToString();
  // From frame 398 on (second half of 795 frames), every hypothesis id is
  // replaced by the next gt id in ascending order (cyclically). Only the ids
  // seen in both halves can switch, each once, at its first frame >= 398.
  const int64_t half = 398;
  std::set<int64_t> ids, before, after;
  for (const MotBox& b : *gt) {
    ids.insert(b.id);
    (b.frame < half ? before : after).insert(b.id);
  }
  std::map<int64_t, int64_t> next;
  for (auto it = ids.begin(); it != ids.end(); ++it) {
    auto following = std::next(it);
    next[*it] = following == ids.end() ? *ids.begin() : *following;
  }
  std::vector<MotBox> hyp = *gt;
  for (MotBox& b : hyp) {
    if (b.frame >= half) b.id = next.at(b.id);
  }
  int64_t both = 0;
  std::map<int64_t, int64_t> count_before, count_after;
  for (const MotBox& b : *gt) ++(b.frame < half ? count_before : count_after)[b.id];
  for (int64_t id : ids) both += (before.count(id) && after.count(id)) ? 1 : 0;
  EXPECT_EQ(both, 3);  // Ids 1, 9 and 14 cross frame 398.

  const MotMetrics m = EvaluateMot(*gt, hyp);
  EXPECT_EQ(m.id_switches, both);
  EXPECT_EQ(m.tp, 4650);
  EXPECT_EQ(m.fragmentations, 0);
  EXPECT_NEAR(m.mota, 1.0 - static_cast<double>(both) / 4650.0, 1e-12);
  EXPECT_NEAR(m.motp, 1.0, 1e-12);
  EXPECT_NEAR(m.deta, 1.0, 1e-12);
  // HOTA: GT g shares n1(g) TPs with hyp g and n2(g) with hyp next(g); hyp h
  // is seen |h| = n1(h) + n2(prev(h)) times, so
  // AssA = sum_g [n1^2/(n_g + |g| - n1) + n2^2/(n_g + |next(g)| - n2)] / 4650.
  std::map<int64_t, double> hyp_count;
  for (const MotBox& b : hyp) hyp_count[b.id] += 1;
  double assa = 0;
  for (int64_t id : ids) {
    const double n1 = static_cast<double>(count_before[id]);
    const double n2 = static_cast<double>(count_after[id]);
    const double n = n1 + n2;
    if (n1 > 0) assa += n1 * n1 / (n + hyp_count[id] - n1);
    if (n2 > 0) assa += n2 * n2 / (n + hyp_count[next.at(id)] - n2);
  }
  assa /= 4650.0;
  EXPECT_NEAR(m.assa, assa, 1e-9);
  EXPECT_NEAR(m.hota, std::sqrt(assa), 1e-9);
  EXPECT_LT(m.idf1, 1.0);
}

TEST(MotPetsTest, IdsRenamedInTheSecondHalfSplitIdentity) {
  if (!std::filesystem::exists(PetsGtPath())) GTEST_SKIP() << "no " << PetsGtPath();
  const StatusOr<std::vector<MotBox>> gt = ReadMotFile(PetsGtPath());
  ASSERT_TRUE(gt.ok()) << gt.status().ToString();
  // From frame 398 on, hypothesis id g becomes the new id g + 1000. A GT id
  // seen n1 frames before and n2 after is split over two hypothesis ids that
  // cover nothing else: the id matching keeps the longer part, IDTP =
  // sum max(n1, n2); AssA = sum (n1^2 + n2^2) / (n1 + n2) / 4650; ids 1, 9
  // and 14 switch once each.
  const int64_t half = 398;
  std::vector<MotBox> hyp = *gt;
  for (MotBox& b : hyp) {
    if (b.frame >= half) b.id += 1000;
  }
  std::map<int64_t, double> count_before, count_after;
  for (const MotBox& b : *gt) (b.frame < half ? count_before : count_after)[b.id] += 1;
  std::set<int64_t> ids;
  for (const MotBox& b : *gt) ids.insert(b.id);
  double idtp = 0, assa = 0;
  for (int64_t id : ids) {
    const double n1 = count_before[id];
    const double n2 = count_after[id];
    idtp += std::max(n1, n2);
    assa += (n1 * n1 + n2 * n2) / (n1 + n2);
  }
  assa /= 4650.0;
  const MotMetrics m = EvaluateMot(*gt, hyp);
  EXPECT_EQ(m.id_switches, 3);
  EXPECT_EQ(static_cast<double>(m.idtp), idtp);
  EXPECT_NEAR(m.idf1, idtp / 4650.0, 1e-12);  // IDFP = IDFN = 4650 - IDTP.
  EXPECT_NEAR(m.assa, assa, 1e-9);
  EXPECT_NEAR(m.hota, std::sqrt(assa), 1e-9);
}

}  // namespace
}  // namespace vidx
