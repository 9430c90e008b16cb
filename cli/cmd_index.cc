// vidx index PATH... : track every video into the index.
#include <atomic>
#include <memory>
#include <utility>

#include <nlohmann/json.hpp>

#include "cli/cli.h"
#include "cli/config_file.h"
#include "cli/model_spec.h"
#include "cli/output.h"
#include "cli/progress.h"
#include "core/files.h"
#include "core/options.h"
#include "indexer/indexer.h"

namespace vidx {
namespace {

struct IndexCommandOptions {
  std::vector<std::string> paths;
  std::vector<std::string> manifests;
  std::string db_path = "vidx.db";
  IndexOptions index;
  IndexSetupFiles setup;
  std::string model;
  std::string shard;  // "K/N", empty: the whole list.
  bool json = false;
  bool quiet = false;
  bool no_progress = false;
};

// Resolves --model: the setup to recognise with, or tracking only when no
// model was asked for and the default one is missing (with a warning).
StatusOr<ActionModelSetup> IndexModel(IndexDb* db, const IndexCommandOptions& o, CliContext& ctx) {
  auto model = ResolveActionModel(db, o.model);
  if (!model.ok()) {
    if (!o.model.empty() || model.status().code() != Status::Code::kNotFound) return model.status();
    ctx.err << "vidx: warning: " << model.status().message() << "\nvidx: indexing tracks only\n";
    return ActionModelSetup();
  }
  if (!o.quiet && !o.json && model->classifier) {
    ctx.err << "Actions: " << model->description << ", labels";
    for (const std::string& l : model->classifier->model().labels) ctx.err << " " << l;
    ctx.err << " (+ standing, unknown)\n";
  }
  return model;
}

void PrintIndexReport(const IndexCommandOptions& o, const IndexReport& report, const ActionModelSetup& model,
                      CliContext& ctx) {
  const int64_t indexed = report.Count(VideoOutcomeKind::kIndexed);
  const int64_t partial = report.Count(VideoOutcomeKind::kPartial);
  const int64_t skipped = report.Count(VideoOutcomeKind::kSkipped);
  const int64_t failed = report.Count(VideoOutcomeKind::kFailed);
  int64_t tracks = 0, segments = 0;
  for (const VideoOutcome& v : report.videos) {
    tracks += v.tracks;
    segments += v.segments;
  }
  if (o.json) {
    nlohmann::json j;
    j["run_id"] = report.run_id;
    j["db"] = o.db_path;
    j["interrupted"] = report.interrupted;
    j["indexed"] = indexed;
    j["partial"] = partial;
    j["skipped"] = skipped;
    j["failed"] = failed;
    j["frames"] = report.TotalFrames();
    j["tracks"] = tracks;
    j["segments"] = segments;
    j["model"] = model.classifier ? nlohmann::json(model.description) : nlohmann::json(nullptr);
    j["wall_seconds"] = report.wall_seconds;
    j["videos"] = nlohmann::json::array();
    for (const VideoOutcome& v : report.videos) {
      j["videos"].push_back({{"path", v.path},
                             {"status", VideoOutcomeName(v.kind)},
                             {"message", v.message},
                             {"frames", v.frames},
                             {"tracks", v.tracks},
                             {"segments", v.segments},
                             {"seconds", v.seconds}});
    }
    ctx.out << j.dump(2) << std::endl;
    return;
  }
  const double fps = report.wall_seconds > 0 ? report.TotalFrames() / report.wall_seconds : 0;
  ctx.out << "\n" << (report.interrupted ? "Interrupted: " : "Done: ") << indexed << " indexed";
  if (partial) ctx.out << ", " << partial << " partial";
  ctx.out << ", " << skipped << " skipped, " << failed << " failed";
  ctx.out << " — " << report.TotalFrames() << " frames, " << tracks << " tracks";
  if (model.classifier) ctx.out << ", " << segments << " action segments";
  ctx.out << " in " << FormatFixed(report.wall_seconds, 1) << " s (" << FormatFixed(fps, 0) << " frames/s) into "
          << o.db_path << "\n";
  if (report.interrupted) ctx.out << "Videos in progress were not written; run the same command again to finish.\n";
  if (failed) {
    ctx.err << "Failed:\n";
    for (const VideoOutcome& v : report.videos) {
      if (v.kind == VideoOutcomeKind::kFailed) ctx.err << "  " << v.path << ": " << v.message << "\n";
    }
  }
}

int RunIndexCommand(const IndexCommandOptions& o, CliContext& ctx) {
  if (o.paths.empty() && o.manifests.empty()) {
    ctx.err << "vidx: nothing to index: give video files, folders, globs or --manifest FILE\n";
    return kExitUsage;
  }
  IndexOptions options = o.index;
  if (!o.shard.empty()) {
    auto shard = ParseShard(o.shard);
    if (!shard.ok()) return ReportError(ctx, shard.status());
    options.shard = *shard;
  }
  Status valid = options.Validate();
  if (!valid.ok()) return ReportError(ctx, valid);
  for (const auto& [path, what] :
       {std::pair{o.setup.camera_path, "camera file"}, std::pair{o.setup.scene_path, "scene file"}}) {
    if (path.empty()) continue;
    auto text = ReadTextFile(path, what);  // Its size bounded before the indexer reads it.
    if (!text.ok()) return ReportError(ctx, text.status());
  }
  auto db = IndexDb::Open(o.db_path);
  if (!db.ok()) return ReportError(ctx, db.status());
  IndexSetupFiles setup = o.setup;
  auto model = IndexModel(db->get(), o, ctx);
  if (!model.ok()) return ReportError(ctx, model.status());
  setup.model = *model;

  IndexProgress progress(ctx.out, ctx.err, ctx.err_is_terminal && !o.no_progress && !o.json, o.quiet || o.json);
  StatusOr<IndexReport> report = Status::Internal("not run");
  {
    InterruptScope interrupt;
    report = RunIndex(db->get(), o.paths, o.manifests, options, &progress, interrupt.flag(), setup);
  }
  progress.Clear();
  if (!report.ok()) return ReportError(ctx, report.status());
  PrintIndexReport(o, *report, setup.model, ctx);
  if (report->interrupted) return kExitInterrupted;
  return report->Count(VideoOutcomeKind::kFailed) ? kExitFailure : kExitOk;
}

}  // namespace

CommandFn RegisterIndexCommand(CLI::App& app, CliContext& ctx) {
  auto o = std::make_shared<IndexCommandOptions>();
  CLI::App* sub = app.add_subcommand("index", "Track every video and store its trajectories in the index");
  sub->footer(
      "Videos already indexed and unchanged (size, mtime, content fingerprint) are skipped. A video that fails\n"
      "gets status 'failed' and the batch goes on. Ctrl-C stops cleanly: nothing is half-written.\n"
      "Examples:\n  vidx index footage/              # a folder, recursively\n"
      "  vidx index 'cam*/2026-*.mp4' --jobs 2\n  vidx index --manifest archive.txt --db archive.db\n"
      "  vidx index footage/ --model mine.vidxmodel --actions.window_s 2\n"
      "  vidx index footage/ --shard 3/8 --db shard-3.db   # one of 8 parts, then `vidx merge`\n"
      "Actions are recognised along every pedestrian track with a sliding window (thesis ch. 4);\n"
      "find them with `vidx search LABEL`, re-run them with another model with `vidx rescore`.");
  sub->add_option("paths", o->paths, "video files, folders (recursive) or glob patterns");
  sub->add_option("--manifest", o->manifests, "a file listing one video path a line (repeatable)")
      ->check(ReadableFile());
  AddDbOption(sub, &o->db_path);
  sub->add_option("--camera", o->setup.camera_path,
                  "camera: a Tsai calibration XML (as PETS 2009's) or a vidx camera JSON (`vidx calibrate`), "
                  "made at this or any size of the same aspect; gives ground positions in metres. Without "
                  "one, the camera is estimated from the people walking alone (--calibration.*)")
      ->check(ReadableFile());
  sub->add_option("--scene", o->setup.scene_path, "scene knowledge JSON: entry zones and ignore masks (§3.4)")
      ->check(ReadableFile());
  sub->add_option("-j,--jobs", o->index.jobs, "videos decoded and tracked at once")->capture_default_str();
  sub->add_option("--shard", o->shard,
                  "index only part K of N of the expanded inputs (K from 0; the same K/N always gives the same "
                  "videos, balanced by file size), into its own --db; fold the parts with `vidx merge`")
      ->type_name("K/N");
  sub->add_flag("--reindex", o->index.reindex, "index again videos that are already indexed and unchanged");
  sub->add_flag("--json", o->json, "print the report as JSON");
  sub->add_flag("-q,--quiet", o->quiet, "no line per video, only the summary");
  sub->add_flag("--no-progress", o->no_progress, "no progress bar, even on a terminal");
  sub->add_option("-m,--model", o->model,
                  "action model: a file from `vidx train`, a model id or name in the index, or 'none' "
                  "(default: the model that ships with vidx)");
  AddOptionFlags(sub, o->index.tracker, "tracker.", "Tracker options");
  AddOptionFlags(sub, o->index.calibration, "calibration.", "Self-calibration options (no --camera)");
  AddOptionFlags(sub, o->index.actions, "actions.", "Action recognition options");
  auto preset = AddPresetFlag<TrackerPreset>(sub, &o->index.tracker, "tracker.", TrackerPresetOptions,
                                             "tracker options to start from (--tracker.* flags still apply)");
  auto print_config = std::make_shared<bool>(false);
  sub->add_flag("--print-config", *print_config,
                "print the options in effect (defaults, --config file, flags) as a config file, and index nothing")
      ->configurable(false);
  return [o, sub, print_config, preset, &ctx]() {
    preset();
    if (*print_config) {
      ctx.out << EffectiveConfig(*sub);
      return kExitOk;
    }
    return RunIndexCommand(*o, ctx);
  };
}

}  // namespace vidx
