#include "eval/segment_metrics.h"

#include <algorithm>
#include <map>

#include "core/check.h"
#include "core/linear_assignment.h"
#include "core/options.h"

namespace vidx {
namespace {

double SafeDivide(double numerator, double denominator_clamped_to_one) {
  return numerator / std::max(1.0, denominator_clamped_to_one);
}

void Finish(SegmentCounts& c, double sum_tiou) {
  c.fp = c.num_pred - c.tp;
  c.fn = c.num_gt - c.tp;
  const double tp = static_cast<double>(c.tp);
  c.precision = SafeDivide(tp, static_cast<double>(c.num_pred));
  c.recall = SafeDivide(tp, static_cast<double>(c.num_gt));
  c.f1 = SafeDivide(tp, tp + 0.5 * static_cast<double>(c.fp + c.fn));
  c.mean_tiou = SafeDivide(sum_tiou, tp);
}

void AppendCounts(const SegmentCounts& c, const std::string& prefix, std::vector<std::pair<std::string, double>>& out) {
  out.emplace_back(prefix + "precision", c.precision);
  out.emplace_back(prefix + "recall", c.recall);
  out.emplace_back(prefix + "f1", c.f1);
  out.emplace_back(prefix + "mean_tiou", c.mean_tiou);
  out.emplace_back(prefix + "num_gt", static_cast<double>(c.num_gt));
  out.emplace_back(prefix + "num_pred", static_cast<double>(c.num_pred));
  out.emplace_back(prefix + "tp", static_cast<double>(c.tp));
  out.emplace_back(prefix + "fp", static_cast<double>(c.fp));
  out.emplace_back(prefix + "fn", static_cast<double>(c.fn));
}

}  // namespace

Status SegmentEvalOptions::Validate() const { return CheckPositiveFraction("tiou_threshold", tiou_threshold); }

double TemporalIoU(const ActionSegment& a, const ActionSegment& b) {
  VIDX_CHECK(a.end_frame >= a.start_frame && b.end_frame >= b.start_frame)
      << "segments [" << a.start_frame << ", " << a.end_frame << "] and [" << b.start_frame << ", " << b.end_frame
      << "] must have end_frame >= start_frame";
  // Inclusive ranges: |[s, e]| = e - s + 1.
  const int64_t inter =
      std::max<int64_t>(0, std::min(a.end_frame, b.end_frame) - std::max(a.start_frame, b.start_frame) + 1);
  const int64_t uni = (a.end_frame - a.start_frame + 1) + (b.end_frame - b.start_frame + 1) - inter;
  return static_cast<double>(inter) / static_cast<double>(uni);
}

SegmentMetrics EvaluateSegments(const std::vector<ActionSegment>& gt, const std::vector<ActionSegment>& pred,
                                const SegmentEvalOptions& options) {
  const Status valid = options.Validate();
  VIDX_CHECK(valid.ok()) << valid.ToString();

  for (const std::vector<ActionSegment>* segments : {&gt, &pred}) {
    for (const ActionSegment& s : *segments) {
      VIDX_CHECK(s.end_frame >= s.start_frame) << "segment '" << s.label << "' of track " << s.track_local_id
                                               << " ends at " << s.end_frame << " before its start " << s.start_frame;
    }
  }

  // Groups of segments that may match: (label, track or 0).
  using Key = std::pair<std::string, int64_t>;
  std::map<Key, std::pair<std::vector<const ActionSegment*>, std::vector<const ActionSegment*>>> groups;
  auto key_of = [&](const ActionSegment& s) { return Key(s.label, options.match_track_ids ? s.track_local_id : 0); };
  for (const ActionSegment& s : gt) groups[key_of(s)].first.push_back(&s);
  for (const ActionSegment& s : pred) groups[key_of(s)].second.push_back(&s);

  std::map<std::string, SegmentCounts> by_label;
  std::map<std::string, double> sum_tiou_by_label;
  for (const auto& [key, members] : groups) {
    const auto& [gt_segments, pred_segments] = members;
    SegmentCounts& counts = by_label[key.first];
    counts.label = key.first;
    counts.num_gt += static_cast<int64_t>(gt_segments.size());
    counts.num_pred += static_cast<int64_t>(pred_segments.size());
    if (gt_segments.empty() || pred_segments.empty()) continue;
    // Cost -tIoU on allowed pairs: the solver maximises the number of
    // allowed pairs first, then the sum of their tIoU.
    CostMatrix cost(static_cast<int>(gt_segments.size()), static_cast<int>(pred_segments.size()));
    for (size_t i = 0; i < gt_segments.size(); ++i) {
      for (size_t j = 0; j < pred_segments.size(); ++j) {
        const double tiou = TemporalIoU(*gt_segments[i], *pred_segments[j]);
        if (tiou >= options.tiou_threshold) {
          cost(static_cast<int>(i), static_cast<int>(j)) = -tiou;
        } else {
          cost.Forbid(static_cast<int>(i), static_cast<int>(j));
        }
      }
    }
    const LinearAssignment assignment = SolveLinearAssignment(cost);
    counts.tp += assignment.num_assigned;
    sum_tiou_by_label[key.first] += -assignment.total_cost;
  }

  SegmentMetrics m;
  m.total.label = "";
  double total_tiou = 0;
  for (auto& [label, counts] : by_label) {
    Finish(counts, sum_tiou_by_label[label]);
    m.total.num_gt += counts.num_gt;
    m.total.num_pred += counts.num_pred;
    m.total.tp += counts.tp;
    total_tiou += sum_tiou_by_label[label];
    m.macro_f1 += counts.f1;
    m.per_label.push_back(counts);
  }
  Finish(m.total, total_tiou);
  if (!m.per_label.empty()) m.macro_f1 /= static_cast<double>(m.per_label.size());
  return m;
}

std::vector<std::pair<std::string, double>> SegmentMetricsFields(const SegmentMetrics& m) {
  std::vector<std::pair<std::string, double>> out;
  AppendCounts(m.total, "", out);
  out.emplace_back("macro_f1", m.macro_f1);
  for (const SegmentCounts& c : m.per_label) AppendCounts(c, c.label + ".", out);
  return out;
}

}  // namespace vidx
