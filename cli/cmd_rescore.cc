// vidx rescore [VIDEO...] : re-run action recognition on stored tracks with a
// model (indexer/rescore.h).
#include <memory>

#include <nlohmann/json.hpp>

#include "cli/cli.h"
#include "cli/model_spec.h"
#include "cli/output.h"
#include "cli/progress.h"
#include "db/index_db.h"
#include "indexer/rescore.h"

namespace vidx {
namespace {

struct RescoreCommandOptions {
  std::vector<std::string> videos;
  std::string db_path = "vidx.db";
  std::string model;
  RescoreOptions rescore;
  bool json = false;
  bool quiet = false;
  bool no_progress = false;
};

void PrintReport(const RescoreReport& r, const std::string& model, bool json, CliContext& ctx) {
  const int64_t rescored = static_cast<int64_t>(r.videos.size()) - r.failed;
  if (json) {
    nlohmann::json j = {{"run_id", r.run_id},       {"model", model},           {"interrupted", r.interrupted},
                        {"segments", r.Segments()}, {"labels", r.label_counts}, {"videos", nlohmann::json::array()}};
    for (const VideoOutcome& v : r.videos) {
      j["videos"].push_back({{"path", v.path},
                             {"status", v.kind == VideoOutcomeKind::kFailed ? "failed" : "rescored"},
                             {"message", v.message},
                             {"tracks", v.tracks},
                             {"segments", v.segments}});
    }
    ctx.out << j.dump(2) << std::endl;
    return;
  }
  ctx.out << "\n"
          << (r.interrupted ? "Interrupted: " : "Done: ") << rescored << " rescored, " << r.failed << " failed — "
          << r.Segments() << " segments:";
  for (const auto& [label, n] : r.label_counts) ctx.out << " " << label << " " << n;
  ctx.out << "\n";
  if (r.interrupted) ctx.out << "The video in progress kept its old segments; run the same command again.\n";
  for (const VideoOutcome& v : r.videos) {
    if (v.kind == VideoOutcomeKind::kFailed) ctx.err << "  " << v.path << ": " << v.message << "\n";
  }
}

int RunRescore(const RescoreCommandOptions& o, CliContext& ctx) {
  if (o.model == "none") {
    return ReportError(ctx, Status::InvalidArgument("--model none: rescore needs a model (a file, id or name)"));
  }
  const Status valid = o.rescore.Validate();
  if (!valid.ok()) return ReportError(ctx, valid);
  auto db = IndexDb::Open(o.db_path);
  if (!db.ok()) return ReportError(ctx, db.status());
  auto videos = SelectVideosToRescore(db->get(), o.videos);
  if (!videos.ok()) return ReportError(ctx, videos.status());
  if (videos->empty()) {
    ctx.out << "Nothing to rescore: the index has no videos (run `vidx index` first).\n";
    return kExitOk;
  }
  auto model = ResolveActionModel(db->get(), o.model);
  if (!model.ok()) return ReportError(ctx, model.status());
  if (!o.quiet && !o.json) ctx.err << "Rescoring " << videos->size() << " video(s) with " << model->description << "\n";

  IndexProgress progress(ctx.out, ctx.err, ctx.err_is_terminal && !o.no_progress && !o.json, o.quiet || o.json);
  StatusOr<RescoreReport> report = Status::Internal("not run");
  {
    InterruptScope interrupt;
    report = RescoreVideos(db->get(), *videos, *model, o.rescore, &progress, interrupt.flag());
  }
  progress.Clear();
  if (!report.ok()) return ReportError(ctx, report.status());
  if (!report->warning.empty()) ctx.err << "vidx: warning: " << report->warning << "\n";
  PrintReport(*report, model->description, o.json, ctx);
  if (report->interrupted) return kExitInterrupted;
  return report->failed ? kExitFailure : kExitOk;
}

}  // namespace

CommandFn RegisterRescoreCommand(CLI::App& app, CliContext& ctx) {
  auto o = std::make_shared<RescoreCommandOptions>();
  CLI::App* sub = app.add_subcommand("rescore", "Re-run action recognition on indexed videos with a model");
  sub->footer(
      "Reuses the stored tracks (no re-tracking) and replaces each video's segments in one transaction.\n"
      "Examples:\n  vidx rescore --model mine              # newest version of the model 'mine'\n"
      "  vidx rescore vtest.avi --model 3        # model id 3 (see `vidx models`)\n"
      "  vidx rescore --model mine.vidxmodel --actions.reject_distance 0.9");
  sub->add_option("videos", o->videos, "indexed videos (id, path or file name); default: all");
  AddDbOption(sub, &o->db_path);
  sub->add_option("-m,--model", o->model, "a model file, a model id or name in the index (default: the shipped model)");
  sub->add_flag("--json", o->json, "print the report as JSON");
  sub->add_flag("-q,--quiet", o->quiet, "no line per video, only the summary");
  sub->add_flag("--no-progress", o->no_progress, "no progress bar, even on a terminal");
  AddOptionFlags(sub, o->rescore.actions, "actions.", "Action recognition options");
  return [o, &ctx]() { return RunRescore(*o, ctx); };
}

}  // namespace vidx
