// vidx eval tracks : tracking accuracy against MOTChallenge ground truth
// (CLEAR MOT, identity metrics and HOTA, computed by eval/).
#include <memory>

#include <nlohmann/json.hpp>

#include "cli/cli.h"
#include "cli/output.h"
#include "core/options.h"
#include "db/index_db.h"
#include "eval/mot_metrics.h"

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

StatusOr<std::vector<MotBox>> HypothesisFromIndex(const EvalTracksOptions& o, int64_t* num_frames) {
  VIDX_ASSIGN_OR_RETURN(auto db, IndexDb::Open(o.db_path, IndexDb::Mode::kReadOnly));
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
    if (ids.size() > 1) return Status::InvalidArgument("'" + o.video + "' matches several videos; give its id or full path");
  }
  VIDX_ASSIGN_OR_RETURN(auto videos, db->ListVideos());
  for (const VideoRecord& v : videos) {
    if (v.id == ids[0]) *num_frames = v.info.frame_count;
  }
  TrackFilter filter;
  filter.video_ids = ids;
  filter.kind = o.kind;
  VIDX_ASSIGN_OR_RETURN(auto records, db->ListTracks(filter));
  std::vector<Track> tracks;
  for (const TrackRecord& r : records) {
    Track t;
    t.local_id = r.local_id;
    t.kind = r.kind;
    VIDX_ASSIGN_OR_RETURN(t.points, db->LoadTrackPoints(r.id));
    tracks.push_back(std::move(t));
  }
  return MotBoxesFromTracks(tracks);
}

int RunEvalTracks(EvalTracksOptions o, CliContext& ctx) {
  Status valid = o.mot.Validate();
  if (!valid.ok()) return ReportError(ctx, Status::InvalidArgument("--" + valid.message()));
  auto gt = ReadMotFile(o.gt_path);
  if (!gt.ok()) return ReportError(ctx, gt.status());
  int64_t num_frames = 0;
  StatusOr<std::vector<MotBox>> hyp = o.hyp_path.empty() ? HypothesisFromIndex(o, &num_frames) : ReadMotFile(o.hyp_path);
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

}  // namespace

CommandFn RegisterEvalCommand(CLI::App& app, CliContext& ctx) {
  CLI::App* sub = app.add_subcommand("eval", "Measure accuracy against ground truth");
  sub->require_subcommand(1);
  auto o = std::make_shared<EvalTracksOptions>();
  CLI::App* tracks = sub->add_subcommand("tracks", "CLEAR MOT, IDF1 and HOTA of the indexed tracks against MOT ground truth");
  tracks->footer(
      "Matching: IoU >= --iou_threshold, MOTChallenge/TrackEval conventions; HOTA averaged over alpha 0.05..0.95.\n"
      "Example:\n  vidx eval tracks --gt ../shared/data/pets09-s2l1/gt/gt.txt --video vtest.avi");
  tracks->add_option("--gt", o->gt_path, "ground truth in MOTChallenge format (frame,id,left,top,w,h,...)")
      ->required();
  tracks->add_option("--hyp", o->hyp_path, "evaluate this MOT file instead of the index");
  tracks->add_option("--video", o->video, "the indexed video the ground truth belongs to (id, path or file name)");
  tracks->add_option("--kind", o->kind, "only tracks of this kind (blob, pedestrian, vehicle)");
  AddDbOption(tracks, &o->db_path);
  tracks->add_flag("--json", o->json, "print JSON");
  AddOptionFlags(tracks, o->mot, "", "Matching options");
  auto actions_run = std::make_shared<CommandFn>();
  CLI::App* actions = AddEvalActionsCommand(sub, ctx, actions_run.get());
  return [o, tracks, actions, actions_run, &ctx]() {
    if (tracks->parsed()) return RunEvalTracks(*o, ctx);
    if (actions->parsed()) return (*actions_run)();
    return kExitUsage;
  };
}

}  // namespace vidx
