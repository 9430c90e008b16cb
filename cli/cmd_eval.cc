// vidx eval tracks   : tracking accuracy against MOTChallenge ground truth
//                      (CLEAR MOT, identity metrics and HOTA, computed by eval/).
// vidx eval segments : action segment precision, recall and F1 against
//                      ground-truth segments (eval/segment_metrics.h).
// vidx eval actions is in cmd_eval_actions.cc.
#include <map>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli/annotation_io.h"
#include "cli/cli.h"
#include "cli/output.h"
#include "core/options.h"
#include "db/index_db.h"
#include "eval/mot_metrics.h"
#include "eval/segment_csv.h"
#include "eval/segment_metrics.h"
#include "eval/segment_pairing.h"
#include "recognizer/track_segmenter.h"

namespace vidx {
namespace {

struct EvalTracksOptions {
  std::string db_path = "vidx.db";
  std::string gt_path;
  std::string hyp_path;  // Evaluate this MOT file instead of the index.
  std::string video;     // The indexed video to evaluate.
  std::string kind;      // Only tracks of this kind.
  MotEvalOptions mot;
  bool json = false;
};

StatusOr<std::vector<MotBox>> HypothesisFromIndex(const EvalTracksOptions& o, CliContext& ctx, int64_t* num_frames) {
  VIDX_ASSIGN_OR_RETURN(auto db, OpenQueryIndex(o.db_path, ctx));
  std::vector<int64_t> ids;
  if (o.video.empty()) {
    VIDX_ASSIGN_OR_RETURN(auto videos, db->ListVideos());
    if (videos.size() != 1) {
      return Status::InvalidArgument("the index holds " + std::to_string(videos.size()) +
                                     " videos; choose the one the ground truth belongs to with --video");
    }
    ids.push_back(videos[0].id);
  } else {
    VIDX_ASSIGN_OR_RETURN(ids, db->ResolveVideos(o.video));
    if (ids.empty()) return Status::NotFound("no indexed video matches '" + o.video + "' (see `vidx videos`)");
    if (ids.size() > 1)
      return Status::InvalidArgument("'" + o.video + "' matches several videos; give its id or full path");
  }
  VIDX_ASSIGN_OR_RETURN(auto videos, db->ListVideos());
  for (const VideoRecord& v : videos) {
    if (v.id == ids[0]) *num_frames = v.info.frame_count;
  }
  TrackFilter filter;
  filter.video_ids = ids;
  filter.kind = o.kind;
  VIDX_ASSIGN_OR_RETURN(const std::vector<Track> tracks, db->LoadTracks(filter));
  return MotBoxesFromTracks(tracks);
}

int RunEvalTracks(EvalTracksOptions o, CliContext& ctx) {
  Status valid = o.mot.Validate();
  if (!valid.ok()) return ReportError(ctx, Status::InvalidArgument("--" + valid.message()));
  auto gt = ReadEvalBoxes(o.gt_path);
  if (!gt.ok()) return ReportError(ctx, gt.status());
  int64_t num_frames = 0;
  StatusOr<std::vector<MotBox>> hyp =
      o.hyp_path.empty() ? HypothesisFromIndex(o, ctx, &num_frames) : ReadEvalBoxes(o.hyp_path);
  if (!hyp.ok()) return ReportError(ctx, hyp.status());
  if (o.mot.num_frames == 0) o.mot.num_frames = num_frames;
  const MotMetrics m = EvaluateMot(*gt, *hyp, o.mot);

  if (o.json) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& [name, value] : MotMetricsFields(m)) j[name] = value;
    j["gt"] = o.gt_path;
    j["hypothesis"] = o.hyp_path.empty() ? "index:" + o.db_path : o.hyp_path;
    j["iou_threshold"] = o.mot.iou_threshold;
    ctx.out << j.dump(2) << std::endl;
    return kExitOk;
  }
  auto pct = [](double v) { return FormatFixed(100.0 * v, 1); };
  ctx.out << "Ground truth " << o.gt_path << ": " << m.num_gt << " boxes, " << m.num_gt_ids << " identities, "
          << m.num_frames << " frames\n";
  ctx.out << "Hypothesis   " << (o.hyp_path.empty() ? o.db_path : o.hyp_path) << ": " << m.num_hyp << " boxes, "
          << m.num_hyp_ids << " identities (IoU >= " << FormatFixed(o.mot.iou_threshold, 2) << ")\n\n";
  Table t({"HOTA", "DetA", "AssA", "MOTA", "MOTP", "IDF1", "IDP", "IDR", "Rcll", "Prcn"});
  for (size_t c = 0; c < 10; ++c) t.RightAlign(c);
  t.AddRow({pct(m.hota), pct(m.deta), pct(m.assa), pct(m.mota), pct(m.motp), pct(m.idf1), pct(m.idp), pct(m.idr),
            pct(m.recall), pct(m.precision)});
  t.Print(ctx.out);
  ctx.out << "\n";
  Table c({"TP", "FP", "FN", "IDSW", "Frag", "MT", "PT", "ML"});
  for (size_t i = 0; i < 8; ++i) c.RightAlign(i);
  c.AddRow({std::to_string(m.tp), std::to_string(m.fp), std::to_string(m.fn), std::to_string(m.id_switches),
            std::to_string(m.fragmentations), std::to_string(m.mostly_tracked), std::to_string(m.partially_tracked),
            std::to_string(m.mostly_lost)});
  c.Print(ctx.out);
  return kExitOk;
}

struct EvalSegmentsOptions {
  std::string db_path = "vidx.db";
  std::string gt_path;         // track,label,start_frame,end_frame,start_ms,end_ms
  std::string gt_tracks_path;  // MOT boxes of the same people, to pair index tracks with them
  std::string video;
  SegmentEvalOptions segments;
  bool score_unknown = false;  // Count `unknown` segments (rejections) as predictions too.
  // How a found segment gets its ground-truth person (eval/segment_pairing.h).
  std::string pairing = SegmentPairingName(SegmentPairing::kSegment);
  bool json = false;
};

// The one video `vidx eval segments` scores: --video, or the index's only one.
StatusOr<int64_t> SegmentsVideo(IndexDb* db, const std::string& video) {
  if (!video.empty()) {
    VIDX_ASSIGN_OR_RETURN(const std::vector<int64_t> ids, db->ResolveVideos(video));
    if (ids.size() != 1) return Status::NotFound("'" + video + "' must match exactly one indexed video");
    return ids[0];
  }
  VIDX_ASSIGN_OR_RETURN(const std::vector<VideoRecord> videos, db->ListVideos());
  if (videos.size() != 1) {
    return Status::InvalidArgument("the index holds " + std::to_string(videos.size()) +
                                   " videos; choose one with --video");
  }
  return videos[0].id;
}

// What `vidx eval segments` scores: the found segments, each with its
// ground-truth person, and how many `unknown` ones were left out.
struct ScoredSegments {
  std::vector<ActionSegment> pred;
  int64_t unknown = 0;
  size_t tracks_paired = 0;
  bool paired = false;  // The people's boxes were given, so tracks are paired with them.
};

// `gt_boxes`: the people's boxes (--gt-tracks), or none.
StatusOr<ScoredSegments> FoundSegments(const EvalSegmentsOptions& o, IndexDb* db, int64_t video_id,
                                       const std::vector<MotBox>& gt_boxes, SegmentPairing pairing) {
  SegmentFilter f;
  f.video_ids = {video_id};
  f.best_first = false;
  VIDX_ASSIGN_OR_RETURN(const std::vector<SegmentRecord> found, db->SearchSegments(f));
  std::vector<Track> tracks;
  if (!gt_boxes.empty()) {
    TrackFilter tf;
    tf.video_ids = {video_id};
    VIDX_ASSIGN_OR_RETURN(tracks, db->LoadTracks(tf));
  }
  const TrackPersonPairing people(tracks, gt_boxes, pairing);
  ScoredSegments out;
  out.paired = !gt_boxes.empty();
  out.tracks_paired = people.NumPairedTracks();
  for (const SegmentRecord& r : found) {
    // An `unknown` segment is the recognizer declining to name an action
    // (rejection, §4.4.3): no claim, so not a prediction, as detection
    // benchmarks score only detections of their classes. Counted apart.
    if (r.label == kUnknownLabel && !o.score_unknown) {
      ++out.unknown;
      continue;
    }
    ActionSegment s = r;  // The segment without where it is stored.
    s.track_local_id = people.PersonOf(r.track_local_id, r.start_frame, r.end_frame);
    out.pred.push_back(s);
  }
  return out;
}

void PrintSegmentMetrics(const EvalSegmentsOptions& o, const SegmentEvalOptions& options, const ScoredSegments& scored,
                         const SegmentMetrics& m, CliContext& ctx) {
  if (o.json) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& [name, value] : SegmentMetricsFields(m)) j[name] = value;
    j["gt"] = o.gt_path;
    j["tracks_paired"] = scored.tracks_paired;
    j["pairing"] = options.match_track_ids ? o.pairing : "none";
    j["unknown_segments_not_scored"] = scored.unknown;
    ctx.out << j.dump(2) << std::endl;
    return;
  }
  ctx.out << "Ground truth " << o.gt_path << ": " << m.total.num_gt << " segments; index: " << m.total.num_pred
          << " segments (temporal IoU >= " << FormatFixed(options.tiou_threshold, 2)
          << (!options.match_track_ids ? ", any track"
              : o.pairing == "segment" ? ", same person under the segment's boxes"
                                       : ", same person as the whole track")
          << ")";
  if (scored.unknown > 0) {
    ctx.out << "; " << scored.unknown << " unknown segments not scored (--score-unknown scores them)";
  }
  ctx.out << "\n\n";
  Table t({"LABEL", "GT", "FOUND", "TP", "PRECISION", "RECALL", "F1", "MEAN tIoU"});
  for (size_t c = 1; c < 8; ++c) t.RightAlign(c);
  auto row = [&](const SegmentCounts& c, const std::string& name) {
    t.AddRow({name, std::to_string(c.num_gt), std::to_string(c.num_pred), std::to_string(c.tp),
              FormatFixed(c.precision, 3), FormatFixed(c.recall, 3), FormatFixed(c.f1, 3),
              FormatFixed(c.mean_tiou, 3)});
  };
  for (const SegmentCounts& c : m.per_label) row(c, c.label);
  row(m.total, "all");
  t.Print(ctx.out);
}

int RunEvalSegments(const EvalSegmentsOptions& o, CliContext& ctx) {
  Status valid = o.segments.Validate();
  if (!valid.ok()) return ReportError(ctx, Status::InvalidArgument("--" + valid.message()));
  auto pairing = ParseSegmentPairing(o.pairing);
  if (!pairing.ok()) return ReportError(ctx, pairing.status());
  StatusOr<std::vector<MotBox>> gt_boxes = std::vector<MotBox>();
  if (!o.gt_tracks_path.empty()) gt_boxes = ReadEvalBoxes(o.gt_tracks_path);
  if (!gt_boxes.ok()) return ReportError(ctx, gt_boxes.status());
  auto db = OpenQueryIndex(o.db_path, ctx);
  if (!db.ok()) return ReportError(ctx, db.status());
  auto video_id = SegmentsVideo(db->get(), o.video);
  if (!video_id.ok()) return ReportError(ctx, video_id.status());
  // An annotation file (CVAT XML, GeoJSON, ELAN with the video's frame
  // rate) gives the segments, and the people's boxes unless --gt-tracks does.
  auto gt = IsAnnotationFile(o.gt_path) ? ReadEvalSegments(db->get(), *video_id, o.gt_path, &*gt_boxes)
                                        : ReadSegmentCsv(o.gt_path);
  if (!gt.ok()) return ReportError(ctx, gt.status());
  auto scored = FoundSegments(o, db->get(), *video_id, *gt_boxes, *pairing);
  if (!scored.ok()) return ReportError(ctx, scored.status());
  SegmentEvalOptions options = o.segments;
  if (!scored->paired) options.match_track_ids = false;  // Without the people's boxes, tracks cannot be paired.
  const SegmentMetrics m = EvaluateSegments(*gt, scored->pred, options);
  PrintSegmentMetrics(o, options, *scored, m, ctx);
  return kExitOk;
}

}  // namespace

CommandFn RegisterEvalCommand(CLI::App& app, CliContext& ctx) {
  CLI::App* sub = app.add_subcommand("eval", "Measure accuracy against ground truth");
  sub->require_subcommand(1);
  auto o = std::make_shared<EvalTracksOptions>();
  CLI::App* tracks =
      sub->add_subcommand("tracks", "CLEAR MOT, IDF1 and HOTA of the indexed tracks against MOT ground truth");
  tracks->footer(
      "Matching: IoU >= --iou_threshold, MOTChallenge/TrackEval conventions; HOTA averaged over alpha 0.05..0.95.\n"
      "Example:\n  vidx eval tracks --gt ../shared/data/pets09-s2l1/gt/gt.txt --video vtest.avi");
  tracks
      ->add_option("--gt", o->gt_path,
                   "ground truth: MOTChallenge text (frame,id,left,top,w,h,...), CVAT XML, KW18 or GeoJSON")
      ->required();
  tracks->add_option("--hyp", o->hyp_path, "evaluate this file (MOT, CVAT XML, KW18, GeoJSON) instead of the index");
  tracks->add_option("--video", o->video, "the indexed video the ground truth belongs to (id, path or file name)");
  tracks->add_option("--kind", o->kind, "only tracks of this kind (blob, pedestrian, vehicle)");
  AddDbOption(tracks, &o->db_path);
  tracks->add_flag("--json", o->json, "print JSON");
  AddOptionFlags(tracks, o->mot, "", "Matching options");
  auto so = std::make_shared<EvalSegmentsOptions>();
  CLI::App* segments =
      sub->add_subcommand("segments", "Segment precision, recall and F1 of the indexed action segments");
  segments->footer(
      "A found segment matches a ground-truth one of the same label, the same person and temporal IoU >= 0.5.\n"
      "A found segment's person is the one its track's boxes overlap most (IoU >= 0.5) during the segment\n"
      "(--pairing segment), or during the whole track (--pairing track) (--gt-tracks).\n"
      "Segments labelled unknown (the recognizer's rejections) are no claim and are not scored unless "
      "--score-unknown.\n"
      "Example:\n  vidx eval segments --gt scene/gt_segments.csv --gt-tracks scene/gt_tracks.txt");
  segments
      ->add_option("--gt", so->gt_path,
                   "ground truth: CSV track,label,start_frame,end_frame,start_ms,end_ms, or CVAT XML, GeoJSON, "
                   "ELAN .eaf")
      ->required();
  segments->add_option("--gt-tracks", so->gt_tracks_path,
                       "the ground-truth people's boxes (MOT text, CVAT XML, KW18, GeoJSON; default: those of --gt)");
  segments->add_option("--video", so->video, "the indexed video (id, path or file name)");
  AddDbOption(segments, &so->db_path);
  segments->add_flag("--json", so->json, "print JSON");
  segments->add_flag("--score-unknown", so->score_unknown, "count unknown segments as predictions (false positives)");
  segments
      ->add_option("--pairing", so->pairing,
                   "a segment's person: the one under its boxes during the segment (segment) or during its whole "
                   "track (track)")
      ->check(CLI::IsMember({"segment", "track"}))
      ->capture_default_str();
  AddOptionFlags(segments, so->segments, "", "Matching options");
  auto actions_run = std::make_shared<CommandFn>();
  CLI::App* actions = AddEvalActionsCommand(sub, ctx, actions_run.get());
  return [o, so, tracks, segments, actions, actions_run, &ctx]() {
    if (tracks->parsed()) return RunEvalTracks(*o, ctx);
    if (segments->parsed()) return RunEvalSegments(*so, ctx);
    if (actions->parsed()) return (*actions_run)();
    return kExitUsage;
  };
}

}  // namespace vidx
