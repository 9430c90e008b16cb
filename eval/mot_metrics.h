// Multi-object tracking metrics computed by vidx itself, to the MOTChallenge
// conventions of TrackEval (J. Luiten and A. Hoffhues, 2020), the MOTChallenge
// reference evaluator:
//  - CLEAR MOT (Bernardin & Stiefelhagen 2008): MOTA, MOTP, ID switches,
//    fragmentations, mostly tracked / partially tracked / mostly lost;
//  - identity metrics (Ristani et al. 2016): IDF1, IDP, IDR;
//  - HOTA (Luiten et al. 2020, IJCV): HOTA, DetA, AssA, LocA and their
//    recall/precision parts, averaged over 19 localisation thresholds.
// Used by `vidx eval tracks` to score the tracker (thesis chapter 3) against
// a ground truth such as PETS 2009 S2.L1.
//
// Boxes are image pixels (core/types.h: origin top-left, x right, y down);
// the similarity of two boxes is their IoU, computed with TrackEval's
// floating-point steps so that IoUs on a threshold fall on the same side.
// Frames are 1-based as in MOTChallenge files. Evaluation is a pure function
// of its inputs and is thread-compatible.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/options.h"
#include "core/status.h"
#include "core/types.h"

namespace vidx {

// One box of one object in one frame (a line of a MOTChallenge file).
struct MotBox {
  int64_t frame = 0;  // 1-based frame number.
  int64_t id = 0;     // Object (ground truth) or track (hypothesis) id.
  BoxPx box;
  double confidence = 1;  // Ground truth: 0 marks a box not to be evaluated. Hypothesis: score.
};

struct MotEvalOptions {
  double iou_threshold = 0.5;         // Least IoU of a match for CLEAR and identity metrics (TrackEval 0.5).
  bool ignore_zero_marked_gt = true;  // Drop ground-truth boxes with confidence 0 (MOTChallenge flag).
  int64_t num_frames = 0;             // Sequence length in frames (seqinfo seqLength); 0 = last frame seen.
  double mostly_tracked_ratio = 0.8;  // A GT id matched in more than this share of its frames is MT.
  double mostly_lost_ratio = 0.2;     // A GT id matched in less than this share is ML; else PT.

  template <typename V>
  void VisitFields(V& v) {
    v.Field("iou_threshold", iou_threshold, "least box IoU of a match for CLEAR MOT and IDF1, (0, 1] (TrackEval: 0.5)");
    v.Field("ignore_zero_marked_gt", ignore_zero_marked_gt,
            "ignore ground-truth boxes whose confidence column is 0 (MOTChallenge convention)");
    v.Field("num_frames", num_frames, "sequence length in frames for the frame count; 0 = last frame in either input");
    v.Field("mostly_tracked_ratio", mostly_tracked_ratio,
            "share of its frames above which a GT id is mostly tracked (CLEAR: 0.8)", Range(0.0, 1.0));
    v.Field("mostly_lost_ratio", mostly_lost_ratio,
            "share of its frames below which a GT id is mostly lost, at most mostly_tracked_ratio (0.2)",
            Range(0.0, mostly_tracked_ratio));
  }
  // InvalidArgument naming the field when iou_threshold is outside (0, 1],
  // num_frames < 0, or the ratios are not 0 <= mostly_lost <= mostly_tracked <= 1.
  Status Validate() const;
};

// HOTA at one localisation threshold alpha (Luiten et al. 2020, §4-5).
struct HotaAtAlpha {
  double alpha = 0;  // 0.05, 0.10, ..., 0.95.
  int64_t tp = 0;    // Matched detections with IoU >= alpha.
  int64_t fn = 0;
  int64_t fp = 0;
  double hota = 0;    // sqrt(DetA * AssA).
  double deta = 0;    // TP / (TP + FN + FP).
  double assa = 0;    // Mean over TPs of the association Jaccard of their id pair.
  double loca = 0;    // Mean IoU of the TPs (1 when there are none, as TrackEval).
  double det_re = 0;  // TP / (TP + FN).
  double det_pr = 0;  // TP / (TP + FP).
  double ass_re = 0;
  double ass_pr = 0;
};

// Every ratio is in [0, 1] except MOTA, which is in (-inf, 1]. Ratios with an
// empty denominator follow TrackEval (denominators clamped to >= 1): e.g.
// MOTP is 0 without matches, and MOTA is -FP when there is no ground truth.
struct MotMetrics {
  // Summary ratios.
  double mota = 0;       // 1 - (FN + FP + IDSW) / num_gt.
  double motp = 0;       // Mean IoU of the CLEAR matches (TrackEval's MOTP, higher is better).
  double idf1 = 0;       // IDTP / (IDTP + (IDFP + IDFN) / 2).
  double idp = 0;        // IDTP / (IDTP + IDFP).
  double idr = 0;        // IDTP / (IDTP + IDFN).
  double hota = 0;       // Mean over the 19 alphas of HotaAtAlpha::hota.
  double deta = 0;       // Mean over the alphas of DetA.
  double assa = 0;       // Mean over the alphas of AssA.
  double loca = 0;       // Mean over the alphas of LocA.
  double recall = 0;     // CLEAR TP / num_gt.
  double precision = 0;  // CLEAR TP / num_hyp.
  // Counts (CLEAR unless noted).
  int64_t num_gt = 0;   // Ground-truth boxes evaluated.
  int64_t num_hyp = 0;  // Hypothesis boxes.
  int64_t tp = 0;
  int64_t fp = 0;
  int64_t fn = 0;
  int64_t id_switches = 0;
  int64_t fragmentations = 0;
  int64_t mostly_tracked = 0;     // GT ids matched in more than 80% of their frames (default options).
  int64_t partially_tracked = 0;  // Matched in 20%..80% of their frames.
  int64_t mostly_lost = 0;        // Matched in less than 20%.
  int64_t num_gt_ids = 0;
  int64_t num_hyp_ids = 0;
  int64_t num_frames = 0;
  // Added to the required fields: the parts of the ratios above, kept so that
  // sequences can be combined exactly (CombineMot).
  double moda = 0;           // 1 - (FN + FP) / num_gt.
  double sum_match_iou = 0;  // Sum of IoU over CLEAR matches (MOTP numerator).
  int64_t idtp = 0;
  int64_t idfp = 0;
  int64_t idfn = 0;
  double det_re = 0;  // Means over the alphas, like hota.
  double det_pr = 0;
  double ass_re = 0;
  double ass_pr = 0;
  std::vector<HotaAtAlpha> hota_by_alpha;  // 19 rows, alpha ascending.
};

// Scores hypothesis boxes `hyp` against ground truth `gt` of one sequence.
//
// CLEAR (TrackEval clear.py): per frame, a GT/hyp pair is allowed when IoU >=
// iou_threshold; among allowed pairs a Hungarian matching first maximises the
// number of pairs that continue a match of the previous frame, then the sum
// of IoU. An ID switch is a matched GT id whose hyp id differs from the one it
// was last matched to (any number of frames before); a fragmentation is a GT
// track resuming after a gap in its matched frames. As in TrackEval, a frame
// with no GT or no hypothesis boxes at all leaves "the previous frame's
// matches" unchanged, so such a frame neither breaks continuity nor counts a
// fragmentation.
// Identity (TrackEval identity.py): a GT and a hyp id co-occur in a frame when
// their IoU >= iou_threshold; the one-to-one pairing of ids that maximises the
// co-occurrence count gives IDTP; IDFN = num_gt - IDTP, IDFP = num_hyp - IDTP.
// HOTA (TrackEval hota.py): per frame a Hungarian matching maximises
// IoU x global id alignment, then each alpha keeps the pairs with IoU >= alpha.
//
// All boxes are treated as one class: there is no class filtering or
// distractor removal (TrackEval's MOT16/17 preprocessing); ground-truth boxes
// marked with confidence 0 are dropped (options.ignore_zero_marked_gt), as
// in MOT15-style evaluation. Checked against a transcription of TrackEval's
// eval_sequence code on PETS S2.L1 with perturbed trackers: every count and
// ratio agrees (to 1e-9).
//
// Preconditions (VIDX_CHECK throws): frames >= 1, widths and heights >= 0,
// and no id occurs twice in one frame within gt or within hyp (ParseMotText
// reports these as a Status). options.Validate() must be ok.
MotMetrics EvaluateMot(const std::vector<MotBox>& gt, const std::vector<MotBox>& hyp,
                       const MotEvalOptions& options = {});

// Combines per-sequence results into one, as TrackEval's COMBINED_SEQ row:
// counts are summed, AssA/AssRe/AssPr are averaged weighted by each
// sequence's HOTA TPs, LocA by its TPs, and every ratio is recomputed from the
// sums. Ids of different sequences count as different ids. An empty input
// gives zero counts and the ratios of an empty sequence (LocA 1, others 0).
// Precondition (VIDX_CHECK): every element comes from EvaluateMot.
MotMetrics CombineMot(const std::vector<MotMetrics>& sequences);

// The MOTChallenge text format (mot_text.cc).

// Parses MOTChallenge text: one box a line, `frame,id,left,top,width,height`
// optionally followed by `conf,x,y,z` (or by conf,class,visibility in MOT16+
// ground truth); fields may also be separated by whitespace. Empty lines are
// ignored; confidence defaults to 1. A malformed line (too few or
// non-numeric fields, frame < 1, non-integral id, negative size, an id twice
// in one frame) gives Status::Corrupt "<source>:<line>: <what is wrong>".
StatusOr<std::vector<MotBox>> ParseMotText(const std::string& text, const std::string& source);

// Reads and parses a MOTChallenge file; IoError when it cannot be read.
StatusOr<std::vector<MotBox>> ReadMotFile(const std::string& path);

// One line `frame,id,x,y,w,h,conf,-1,-1,-1` per box, in the given order, with
// the shortest decimal form that parses back to the same double.
std::string FormatMotText(const std::vector<MotBox>& boxes);

// Boxes of tracks for evaluation: frame = frame_index + 1 (TrackPoint frames
// are 0-based), id = local_id, confidence 1.
std::vector<MotBox> MotBoxesFromTracks(const std::vector<Track>& tracks);

// The scalar fields of `m` as (name, value) pairs in a fixed order, names as
// the struct fields ("hota", "deta", ..., "mota", ..., "num_frames"), for
// tables, CSV and JSON. Per-alpha rows are not included.
std::vector<std::pair<std::string, double>> MotMetricsFields(const MotMetrics& m);

}  // namespace vidx
