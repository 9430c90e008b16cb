// CLEAR MOT, identity and HOTA metrics and their combination over sequences.
#include "eval/mot_metrics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <unordered_map>

#include "core/check.h"
#include "core/linear_assignment.h"
#include "core/options.h"

namespace vidx {
namespace {

// TrackEval compares similarities against thresholds with a tolerance of one
// machine epsilon (np.finfo('float').eps); the same tolerance is used here so
// that IoU values that equal a threshold in exact arithmetic count as passing.
constexpr double kEps = std::numeric_limits<double>::epsilon();

// HOTA localisation thresholds alpha = 0.05, 0.10, ..., 0.95 (Luiten et al.
// 2020, eq. 2), computed as TrackEval's np.arange(0.05, 0.99, 0.05) does:
// alpha_a = 0.05 + a * 0.05, so that comparisons agree to the last bit.
constexpr int kNumAlphas = 19;
double AlphaAt(int a) { return 0.05 + a * 0.05; }

// TrackEval clamps LocA's numerator and denominator to 1e-10 so that LocA is 1
// when nothing is matched.
constexpr double kLocaFloor = 1e-10;

double SafeDivide(double numerator, double denominator_clamped_to_one) {
  return numerator / std::max(1.0, denominator_clamped_to_one);
}

// Box IoU with TrackEval's floating-point steps (_calculate_box_ious): the
// corners x + w, y + h are formed first and the areas are taken from the
// corners, so IoUs that lie exactly on a threshold (0.5, or an alpha such as
// 0.95 for a box shrunk by 5%) round the same way as TrackEval's, and the
// counts agree with it to the box. Degenerate boxes have IoU 0.
double TrackEvalIoU(const BoxPx& a, const BoxPx& b) {
  const double ax1 = a.x + a.w, ay1 = a.y + a.h;
  const double bx1 = b.x + b.w, by1 = b.y + b.h;
  const double inter =
      std::max(std::min(ax1, bx1) - std::max(a.x, b.x), 0.0) * std::max(std::min(ay1, by1) - std::max(a.y, b.y), 0.0);
  const double area_a = (ax1 - a.x) * (ay1 - a.y);
  const double area_b = (bx1 - b.x) * (by1 - b.y);
  const double uni = area_a + area_b - inter;
  if (area_a <= kEps || area_b <= kEps || uni <= kEps) return 0.0;
  return inter / uni;
}

// One frame that has at least one box: the dense id index of each box, in
// input order, and the IoU of every GT x hyp pair (row-major).
struct Frame {
  std::vector<int> gt;
  std::vector<int> hyp;
  std::vector<double> iou;
  double Iou(size_t g, size_t h) const { return iou[g * hyp.size() + h]; }
};

// The inputs regrouped by frame (ascending) with ids renumbered 0..n-1 in
// ascending order of the original id, as TrackEval does.
struct Sequence {
  std::vector<Frame> frames;
  int num_gt_ids = 0;
  int num_hyp_ids = 0;
  int64_t num_gt = 0;
  int64_t num_hyp = 0;
  int64_t last_frame = 0;
};

void CheckBoxes(const std::vector<MotBox>& boxes, const char* what) {
  std::set<std::pair<int64_t, int64_t>> seen;
  for (const MotBox& b : boxes) {
    VIDX_CHECK(b.frame >= 1) << what << " box of id " << b.id << " has frame " << b.frame << " (frames are 1-based)";
    VIDX_CHECK(b.box.w >= 0 && b.box.h >= 0)
        << what << " box of id " << b.id << " in frame " << b.frame << " has negative size";
    VIDX_CHECK(seen.insert({b.frame, b.id}).second) << what << " id " << b.id << " occurs twice in frame " << b.frame;
  }
}

std::map<int64_t, int> DenseIds(const std::vector<const MotBox*>& boxes) {
  std::map<int64_t, int> ids;
  for (const MotBox* b : boxes) ids.emplace(b->id, 0);
  int next = 0;
  for (auto& entry : ids) entry.second = next++;
  return ids;
}

Sequence Prepare(const std::vector<MotBox>& gt_in, const std::vector<MotBox>& hyp_in, const MotEvalOptions& options) {
  CheckBoxes(gt_in, "ground-truth");
  CheckBoxes(hyp_in, "hypothesis");
  std::vector<const MotBox*> gt;
  std::vector<const MotBox*> hyp;
  Sequence seq;
  for (const MotBox& b : gt_in) {
    seq.last_frame = std::max(seq.last_frame, b.frame);
    if (options.ignore_zero_marked_gt && b.confidence == 0) continue;
    gt.push_back(&b);
  }
  for (const MotBox& b : hyp_in) {
    seq.last_frame = std::max(seq.last_frame, b.frame);
    hyp.push_back(&b);
  }
  const std::map<int64_t, int> gt_ids = DenseIds(gt);
  const std::map<int64_t, int> hyp_ids = DenseIds(hyp);
  seq.num_gt_ids = static_cast<int>(gt_ids.size());
  seq.num_hyp_ids = static_cast<int>(hyp_ids.size());
  seq.num_gt = static_cast<int64_t>(gt.size());
  seq.num_hyp = static_cast<int64_t>(hyp.size());

  std::map<int64_t, std::pair<std::vector<const MotBox*>, std::vector<const MotBox*>>> by_frame;
  for (const MotBox* b : gt) by_frame[b->frame].first.push_back(b);
  for (const MotBox* b : hyp) by_frame[b->frame].second.push_back(b);
  seq.frames.reserve(by_frame.size());
  for (const auto& entry : by_frame) {
    const auto& [gt_boxes, hyp_boxes] = entry.second;
    Frame frame;
    for (const MotBox* b : gt_boxes) frame.gt.push_back(gt_ids.at(b->id));
    for (const MotBox* b : hyp_boxes) frame.hyp.push_back(hyp_ids.at(b->id));
    frame.iou.reserve(gt_boxes.size() * hyp_boxes.size());
    for (const MotBox* g : gt_boxes) {
      for (const MotBox* h : hyp_boxes) frame.iou.push_back(TrackEvalIoU(g->box, h->box));
    }
    seq.frames.push_back(std::move(frame));
  }
  return seq;
}

// CLEAR MOT (Bernardin & Stiefelhagen 2008) with TrackEval's matching
// (clear.py): per frame the score of an allowed pair (IoU >= threshold) is
//   s(g, h) = B * [h continues g's match of the previous frame] + IoU(g, h),
// with B = min(#gt, #hyp) + 1 > any sum of IoUs in the frame, so the
// Hungarian maximum of sum s first keeps as many previous matches as possible,
// then maximises IoU (TrackEval uses B = 1000, identical below 1000 objects).
void EvaluateClear(const Sequence& seq, const MotEvalOptions& options, MotMetrics& m) {
  m.num_gt_ids = seq.num_gt_ids;
  if (seq.num_hyp == 0) {
    m.fn = seq.num_gt;
    m.mostly_lost = seq.num_gt_ids;
    return;
  }
  if (seq.num_gt == 0) {
    m.fp = seq.num_hyp;
    return;
  }
  const int num_ids = seq.num_gt_ids;
  std::vector<int64_t> gt_frames(num_ids, 0);    // Frames in which each GT id exists.
  std::vector<int64_t> gt_matched(num_ids, 0);   // Frames in which it is matched.
  std::vector<int64_t> gt_segments(num_ids, 0);  // Runs of consecutive matched frames.
  std::vector<int> last_hyp(num_ids, -1);        // Hyp id of the last match, any time before (IDSW).
  std::vector<int> prev_frame_hyp(num_ids, -1);  // Hyp id matched in the previous frame (matching).

  for (const Frame& frame : seq.frames) {
    const int n = static_cast<int>(frame.gt.size());
    const int k = static_cast<int>(frame.hyp.size());
    if (n == 0) {
      m.fp += k;
      continue;
    }
    if (k == 0) {
      m.fn += n;
      for (int g : frame.gt) ++gt_frames[g];
      continue;
    }
    const double continuation_bonus = std::min(n, k) + 1.0;
    CostMatrix cost(n, k);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < k; ++j) {
        const double iou = frame.Iou(i, j);
        if (iou < options.iou_threshold - kEps) continue;  // Score 0: never a match.
        const bool continues = prev_frame_hyp[frame.gt[i]] == frame.hyp[j];
        cost(i, j) = -((continues ? continuation_bonus : 0.0) + iou);
      }
    }
    const LinearAssignment assignment = SolveLinearAssignment(cost);

    std::vector<int> matched_hyp(num_ids, -1);
    int64_t matches = 0;
    for (int i = 0; i < n; ++i) {
      const int j = assignment.col_of_row[i];
      if (j < 0 || -cost(i, j) <= kEps) continue;  // A zero-score pair is no match.
      const int g = frame.gt[i];
      const int h = frame.hyp[j];
      if (last_hyp[g] >= 0 && last_hyp[g] != h) ++m.id_switches;
      last_hyp[g] = h;
      matched_hyp[g] = h;
      ++gt_matched[g];
      ++matches;
      m.sum_match_iou += frame.Iou(i, j);
    }
    for (int g : frame.gt) ++gt_frames[g];
    // A matched run starts where an id is matched now but was not in the
    // previous frame; Frag counts the runs after the first.
    for (int g = 0; g < num_ids; ++g) {
      if (prev_frame_hyp[g] < 0 && matched_hyp[g] >= 0) ++gt_segments[g];
    }
    prev_frame_hyp = std::move(matched_hyp);
    m.tp += matches;
    m.fn += n - matches;
    m.fp += k - matches;
  }

  for (int g = 0; g < num_ids; ++g) {
    if (gt_segments[g] > 0) m.fragmentations += gt_segments[g] - 1;
    if (gt_frames[g] == 0) continue;
    const double ratio = static_cast<double>(gt_matched[g]) / static_cast<double>(gt_frames[g]);
    if (ratio > options.mostly_tracked_ratio) {
      ++m.mostly_tracked;
    } else if (ratio >= options.mostly_lost_ratio) {
      ++m.partially_tracked;
    }
  }
  m.mostly_lost = num_ids - m.mostly_tracked - m.partially_tracked;
}

// Identity metrics (Ristani et al. 2016, §4; TrackEval identity.py). With
// c(g, h) the number of frames where GT id g and hyp id h overlap with IoU >=
// threshold, the bipartite id matching minimising IDFN + IDFP maximises
// sum c(g, h) over matched id pairs, which is IDTP; then
//   IDFN = num_gt - IDTP,  IDFP = num_hyp - IDTP.
void EvaluateIdentity(const Sequence& seq, const MotEvalOptions& options, MotMetrics& m) {
  if (seq.num_hyp == 0 || seq.num_gt == 0) {
    m.idfn = seq.num_gt;
    m.idfp = seq.num_hyp;
    return;
  }
  CostMatrix cost(seq.num_gt_ids, seq.num_hyp_ids);
  for (const Frame& frame : seq.frames) {
    for (size_t i = 0; i < frame.gt.size(); ++i) {
      for (size_t j = 0; j < frame.hyp.size(); ++j) {
        if (frame.Iou(i, j) >= options.iou_threshold) cost(frame.gt[i], frame.hyp[j]) -= 1;
      }
    }
  }
  const LinearAssignment assignment = SolveLinearAssignment(cost);
  m.idtp = static_cast<int64_t>(std::llround(-assignment.total_cost));
  m.idfn = seq.num_gt - m.idtp;
  m.idfp = seq.num_hyp - m.idtp;
}

// HOTA (Luiten et al. 2020; TrackEval hota.py).
//
// Global alignment: each frame spreads a soft match count over id pairs,
//   S(g,h) = sim(g,h) / (sum_h' sim(g,h') + sum_g' sim(g',h) - sim(g,h)),
// summed over frames into P(g,h); the alignment of ids g and h is the Jaccard
//   A(g,h) = P(g,h) / (|g| + |h| - P(g,h)),   |g| = frames of id g.
// Each frame's matching maximises sum A(g,h) * sim(g,h) (one Hungarian for all
// alphas); at alpha a pair is a TP when sim >= alpha. With TPA(c) the TPs
// shared by the id pair c at that alpha,
//   AssA = (1/|TP|) sum_c TPA(c)^2 / (|g| + |h| - TPA(c)),
//   DetA = |TP| / (|TP| + |FN| + |FP|),  HOTA_alpha = sqrt(DetA * AssA).
// The global alignment A(g,h) of every id pair, with the frames of each id.
struct HotaAlignment {
  int num_hyp_ids = 0;
  std::vector<double> alignment;  // A(g,h) at g * num_hyp_ids + h.
  std::vector<double> gt_count;   // |g|
  std::vector<double> hyp_count;  // |h|
  size_t Index(int g, int h) const {
    return static_cast<size_t>(g) * static_cast<size_t>(num_hyp_ids) + static_cast<size_t>(h);
  }
};

HotaAlignment AlignIds(const Sequence& seq) {
  HotaAlignment out;
  out.num_hyp_ids = seq.num_hyp_ids;
  std::vector<double> potential(static_cast<size_t>(seq.num_gt_ids) * seq.num_hyp_ids, 0.0);
  out.gt_count.assign(seq.num_gt_ids, 0.0);
  out.hyp_count.assign(seq.num_hyp_ids, 0.0);
  for (const Frame& frame : seq.frames) {
    const size_t n = frame.gt.size();
    const size_t k = frame.hyp.size();
    std::vector<double> row_sum(n, 0.0), col_sum(k, 0.0);
    for (size_t i = 0; i < n; ++i) {
      for (size_t j = 0; j < k; ++j) {
        row_sum[i] += frame.Iou(i, j);
        col_sum[j] += frame.Iou(i, j);
      }
    }
    for (size_t i = 0; i < n; ++i) {
      for (size_t j = 0; j < k; ++j) {
        const double sim = frame.Iou(i, j);
        const double denominator = row_sum[i] + col_sum[j] - sim;
        if (denominator > kEps) potential[out.Index(frame.gt[i], frame.hyp[j])] += sim / denominator;
      }
    }
    for (int g : frame.gt) out.gt_count[g] += 1;
    for (int h : frame.hyp) out.hyp_count[h] += 1;
  }
  out.alignment.assign(potential.size(), 0.0);
  for (int g = 0; g < seq.num_gt_ids; ++g) {
    for (int h = 0; h < seq.num_hyp_ids; ++h) {
      const double p = potential[out.Index(g, h)];
      out.alignment[out.Index(g, h)] = p / (out.gt_count[g] + out.hyp_count[h] - p);
    }
  }
  return out;
}

// TPs per id pair and alpha, from each frame's matching.
using PairTps = std::unordered_map<size_t, std::array<int64_t, kNumAlphas>>;

// Matches every frame (maximising sum A(g,h) * sim(g,h)) and counts TP, FN
// and FP per alpha into m.hota_by_alpha; the TPs' similarity sums into
// *sum_similarity, the TPs of each id pair into *pair_tps.
void MatchFramesForHota(const Sequence& seq, const HotaAlignment& a, MotMetrics& m,
                        std::array<double, kNumAlphas>* sum_similarity, PairTps* pair_tps) {
  for (const Frame& frame : seq.frames) {
    const int n = static_cast<int>(frame.gt.size());
    const int k = static_cast<int>(frame.hyp.size());
    if (n == 0 || k == 0) {
      for (HotaAtAlpha& row : m.hota_by_alpha) {
        row.fp += k;
        row.fn += n;
      }
      continue;
    }
    CostMatrix cost(n, k);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < k; ++j) cost(i, j) = -a.alignment[a.Index(frame.gt[i], frame.hyp[j])] * frame.Iou(i, j);
    }
    const LinearAssignment assignment = SolveLinearAssignment(cost);
    for (int alpha = 0; alpha < kNumAlphas; ++alpha) {
      HotaAtAlpha& row = m.hota_by_alpha[alpha];
      int64_t matches = 0;
      for (int i = 0; i < n; ++i) {
        const int j = assignment.col_of_row[i];
        if (j < 0) continue;
        const double sim = frame.Iou(i, j);
        if (sim < row.alpha - kEps) continue;
        ++matches;
        (*sum_similarity)[alpha] += sim;
        ++(*pair_tps)[a.Index(frame.gt[i], frame.hyp[j])][alpha];
      }
      row.tp += matches;
      row.fn += n - matches;
      row.fp += k - matches;
    }
  }
}

void EvaluateHota(const Sequence& seq, MotMetrics& m) {
  m.hota_by_alpha.assign(kNumAlphas, HotaAtAlpha{});
  for (int a = 0; a < kNumAlphas; ++a) m.hota_by_alpha[a].alpha = AlphaAt(a);
  if (seq.num_hyp == 0 || seq.num_gt == 0) {
    for (HotaAtAlpha& row : m.hota_by_alpha) {
      row.fn = seq.num_gt;
      row.fp = seq.num_hyp;
      row.loca = 1;
    }
    return;
  }
  const HotaAlignment alignment = AlignIds(seq);
  PairTps pair_tps;
  std::array<double, kNumAlphas> sum_similarity{};
  MatchFramesForHota(seq, alignment, m, &sum_similarity, &pair_tps);
  const size_t num_hyp_ids = static_cast<size_t>(seq.num_hyp_ids);
  for (int a = 0; a < kNumAlphas; ++a) {
    HotaAtAlpha& row = m.hota_by_alpha[a];
    double assa = 0, ass_re = 0, ass_pr = 0;
    for (const auto& [index, tps] : pair_tps) {
      const double c = static_cast<double>(tps[a]);
      if (c == 0) continue;
      const double g_count = alignment.gt_count[index / num_hyp_ids];
      const double h_count = alignment.hyp_count[index % num_hyp_ids];
      assa += c * SafeDivide(c, g_count + h_count - c);
      ass_re += c * SafeDivide(c, g_count);
      ass_pr += c * SafeDivide(c, h_count);
    }
    const double tp = static_cast<double>(row.tp);
    row.assa = SafeDivide(assa, tp);
    row.ass_re = SafeDivide(ass_re, tp);
    row.ass_pr = SafeDivide(ass_pr, tp);
    row.loca = std::max(kLocaFloor, sum_similarity[a]) / std::max(kLocaFloor, tp);
  }
}

// Ratios from counts (TrackEval's _compute_final_fields of CLEAR, Identity
// and HOTA); shared by EvaluateMot and CombineMot.
void ComputeRatios(MotMetrics& m) {
  const double tp = static_cast<double>(m.tp);
  m.num_gt = m.tp + m.fn;
  m.num_hyp = m.tp + m.fp;
  m.recall = SafeDivide(tp, static_cast<double>(m.num_gt));
  m.precision = SafeDivide(tp, static_cast<double>(m.num_hyp));
  m.moda = SafeDivide(tp - static_cast<double>(m.fp), static_cast<double>(m.num_gt));
  m.mota = SafeDivide(tp - static_cast<double>(m.fp + m.id_switches), static_cast<double>(m.num_gt));
  m.motp = SafeDivide(m.sum_match_iou, tp);

  const double idtp = static_cast<double>(m.idtp);
  m.idr = SafeDivide(idtp, idtp + static_cast<double>(m.idfn));
  m.idp = SafeDivide(idtp, idtp + static_cast<double>(m.idfp));
  m.idf1 = SafeDivide(idtp, idtp + 0.5 * static_cast<double>(m.idfp + m.idfn));

  m.hota = m.deta = m.assa = m.loca = 0;
  m.det_re = m.det_pr = m.ass_re = m.ass_pr = 0;
  for (HotaAtAlpha& row : m.hota_by_alpha) {
    const double htp = static_cast<double>(row.tp);
    row.det_re = SafeDivide(htp, htp + static_cast<double>(row.fn));
    row.det_pr = SafeDivide(htp, htp + static_cast<double>(row.fp));
    row.deta = SafeDivide(htp, htp + static_cast<double>(row.fn + row.fp));
    row.hota = std::sqrt(row.deta * row.assa);
    m.hota += row.hota;
    m.deta += row.deta;
    m.assa += row.assa;
    m.loca += row.loca;
    m.det_re += row.det_re;
    m.det_pr += row.det_pr;
    m.ass_re += row.ass_re;
    m.ass_pr += row.ass_pr;
  }
  const double rows = static_cast<double>(std::max<size_t>(1, m.hota_by_alpha.size()));
  for (double* mean : {&m.hota, &m.deta, &m.assa, &m.loca, &m.det_re, &m.det_pr, &m.ass_re, &m.ass_pr}) {
    *mean /= rows;
  }
}

}  // namespace

Status MotEvalOptions::Validate() const {
  VIDX_RETURN_IF_ERROR(CheckPositiveFraction("iou_threshold", iou_threshold));
  VIDX_RETURN_IF_ERROR(CheckRange<int64_t>("num_frames", num_frames, 0, std::numeric_limits<int64_t>::max()));
  return ValidateRanges(*this, "");
}

MotMetrics EvaluateMot(const std::vector<MotBox>& gt, const std::vector<MotBox>& hyp, const MotEvalOptions& options) {
  const Status valid = options.Validate();
  VIDX_CHECK(valid.ok()) << valid.ToString();
  const Sequence seq = Prepare(gt, hyp, options);
  MotMetrics m;
  m.num_hyp_ids = seq.num_hyp_ids;
  m.num_frames = std::max(options.num_frames, seq.last_frame);
  EvaluateClear(seq, options, m);
  EvaluateIdentity(seq, options, m);
  EvaluateHota(seq, m);
  ComputeRatios(m);
  return m;
}

MotMetrics CombineMot(const std::vector<MotMetrics>& sequences) {
  MotMetrics total;
  total.hota_by_alpha.assign(kNumAlphas, HotaAtAlpha{});
  for (int a = 0; a < kNumAlphas; ++a) total.hota_by_alpha[a].alpha = AlphaAt(a);
  // Weighted sums first, divided by the summed TPs below.
  std::array<double, kNumAlphas> assa{}, ass_re{}, ass_pr{}, loca{};
  for (const MotMetrics& s : sequences) {
    VIDX_CHECK(s.hota_by_alpha.size() == static_cast<size_t>(kNumAlphas))
        << "CombineMot needs results of EvaluateMot (19 HOTA rows), got " << s.hota_by_alpha.size();
    total.tp += s.tp;
    total.fp += s.fp;
    total.fn += s.fn;
    total.id_switches += s.id_switches;
    total.fragmentations += s.fragmentations;
    total.mostly_tracked += s.mostly_tracked;
    total.partially_tracked += s.partially_tracked;
    total.mostly_lost += s.mostly_lost;
    total.num_gt_ids += s.num_gt_ids;
    total.num_hyp_ids += s.num_hyp_ids;
    total.num_frames += s.num_frames;
    total.sum_match_iou += s.sum_match_iou;
    total.idtp += s.idtp;
    total.idfp += s.idfp;
    total.idfn += s.idfn;
    for (int a = 0; a < kNumAlphas; ++a) {
      const HotaAtAlpha& row = s.hota_by_alpha[a];
      HotaAtAlpha& out = total.hota_by_alpha[a];
      out.tp += row.tp;
      out.fn += row.fn;
      out.fp += row.fp;
      const double tp = static_cast<double>(row.tp);
      assa[a] += row.assa * tp;
      ass_re[a] += row.ass_re * tp;
      ass_pr[a] += row.ass_pr * tp;
      loca[a] += row.loca * tp;
    }
  }
  for (int a = 0; a < kNumAlphas; ++a) {
    HotaAtAlpha& out = total.hota_by_alpha[a];
    const double tp = static_cast<double>(out.tp);
    out.assa = SafeDivide(assa[a], tp);
    out.ass_re = SafeDivide(ass_re[a], tp);
    out.ass_pr = SafeDivide(ass_pr[a], tp);
    out.loca = std::max(kLocaFloor, loca[a]) / std::max(kLocaFloor, tp);
  }
  ComputeRatios(total);
  return total;
}

std::vector<std::pair<std::string, double>> MotMetricsFields(const MotMetrics& m) {
  auto count = [](int64_t x) { return static_cast<double>(x); };
  return {
      {"hota", m.hota},
      {"deta", m.deta},
      {"assa", m.assa},
      {"loca", m.loca},
      {"det_re", m.det_re},
      {"det_pr", m.det_pr},
      {"ass_re", m.ass_re},
      {"ass_pr", m.ass_pr},
      {"mota", m.mota},
      {"motp", m.motp},
      {"moda", m.moda},
      {"idf1", m.idf1},
      {"idp", m.idp},
      {"idr", m.idr},
      {"recall", m.recall},
      {"precision", m.precision},
      {"num_gt", count(m.num_gt)},
      {"num_hyp", count(m.num_hyp)},
      {"tp", count(m.tp)},
      {"fp", count(m.fp)},
      {"fn", count(m.fn)},
      {"id_switches", count(m.id_switches)},
      {"fragmentations", count(m.fragmentations)},
      {"mostly_tracked", count(m.mostly_tracked)},
      {"partially_tracked", count(m.partially_tracked)},
      {"mostly_lost", count(m.mostly_lost)},
      {"num_gt_ids", count(m.num_gt_ids)},
      {"num_hyp_ids", count(m.num_hyp_ids)},
      {"num_frames", count(m.num_frames)},
      {"idtp", count(m.idtp)},
      {"idfp", count(m.idfp)},
      {"idfn", count(m.idfn)},
      {"sum_match_iou", m.sum_match_iou},
  };
}

}  // namespace vidx
