// Scores labelled action segments (the recognizer's output, thesis chapter 4)
// against ground-truth segments by temporal IoU, as temporal action
// detection is scored (e.g. THUMOS'14 / ActivityNet at one tIoU threshold),
// with a one-to-one optimal matching instead of a greedy one.
//
// Frames are those of ActionSegment: start_frame and end_frame inclusive,
// any consistent origin. Pure functions, thread-compatible.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/status.h"
#include "core/types.h"

namespace vidx {

struct SegmentEvalOptions {
  double tiou_threshold = 0.5;  // Least temporal IoU of a match, (0, 1].
  bool match_track_ids = true;  // Only segments of the same track_local_id can match.

  template <typename V>
  void VisitFields(V& v) {
    v.Field("tiou_threshold", tiou_threshold,
            "least temporal IoU of a matched segment pair, (0, 1] (detection convention: 0.5)");
    v.Field("match_track_ids", match_track_ids,
            "only segments on the same track can match; off when the tracks of the ground truth "
            "and the prediction are numbered independently");
  }
  // InvalidArgument naming the field when tiou_threshold is outside (0, 1].
  Status Validate() const;
};

// Counts and ratios of one label, or of all labels together.
struct SegmentCounts {
  std::string label;     // Empty for the total over all labels.
  int64_t num_gt = 0;    // Ground-truth segments.
  int64_t num_pred = 0;  // Predicted segments.
  int64_t tp = 0;        // Matched pairs.
  int64_t fp = 0;        // Predictions left unmatched.
  int64_t fn = 0;        // Ground truth left unmatched.
  double precision = 0;  // TP / num_pred (0 when there are no predictions).
  double recall = 0;     // TP / num_gt (0 when there is no ground truth).
  double f1 = 0;         // TP / (TP + (FP + FN) / 2).
  double mean_tiou = 0;  // Mean temporal IoU of the matched pairs (0 without matches).
};

struct SegmentMetrics {
  SegmentCounts total;                   // Over all labels (micro average).
  std::vector<SegmentCounts> per_label;  // Every label of gt or predictions, sorted by label.
  double macro_f1 = 0;                   // Mean of per_label F1 (0 without labels).
};

// Temporal IoU of the inclusive frame ranges of a and b:
//   |a ∩ b| / |a ∪ b|, with |[s, e]| = e - s + 1 frames.
// Precondition (VIDX_CHECK): end_frame >= start_frame for both.
double TemporalIoU(const ActionSegment& a, const ActionSegment& b);

// Within each group of segments that may match (same label, and the same
// track when options.match_track_ids), pairs with tIoU >= tiou_threshold are
// allowed; a Hungarian matching takes as many allowed pairs as possible and,
// among those, the largest sum of tIoU. Matched pairs are TPs, unmatched
// predictions FPs, unmatched ground truth FNs. A prediction with the right
// time but the wrong label is thus one FP and one FN.
// Preconditions (VIDX_CHECK): options.Validate() is ok and every segment has
// end_frame >= start_frame.
SegmentMetrics EvaluateSegments(const std::vector<ActionSegment>& gt, const std::vector<ActionSegment>& pred,
                                const SegmentEvalOptions& options = {});

// Scalar fields as (name, value) pairs for tables and JSON: the totals
// ("precision", "recall", "f1", "mean_tiou", "macro_f1", "num_gt", ...) then
// "<label>.precision", "<label>.recall", "<label>.f1", "<label>.num_gt", ... per label.
std::vector<std::pair<std::string, double>> SegmentMetricsFields(const SegmentMetrics& m);

}  // namespace vidx
