// vidx rescore [VIDEO...] : re-run action recognition on stored tracks with a model.
// vidx review             : the segments most worth a person's look.
// vidx models             : the action models in the index.
#include <filesystem>
#include <chrono>
#include <map>
#include <set>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli/cli.h"
#include "cli/model_spec.h"
#include "cli/output.h"
#include "cli/progress.h"
#include "db/index_db.h"
#include "indexer/inputs.h"
#include "indexer/options_json.h"
#include "indexer/recognition.h"

namespace vidx {
namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------- rescore

struct RescoreOptions {
  std::vector<std::string> videos;
  std::string db_path = "vidx.db";
  std::string model;
  SegmenterOptions actions;
  bool json = false;
  bool quiet = false;
  bool no_progress = false;
};

// The stored pedestrian tracks of a video, with their points.
StatusOr<std::vector<Track>> LoadTracks(IndexDb* db, int64_t video_id) {
  TrackFilter filter;
  filter.video_ids = {video_id};
  filter.kind = kTrackKindPedestrian;
  return db->LoadTracks(filter);
}

// Why a stored video cannot be rescored as it is on disk, or "".
std::string ChangedSinceIndexing(const VideoRecord& video) {
  auto st = StatFile(video.info.path);
  if (!st.ok()) return "the file is gone or unreadable (" + st.status().message() + ")";
  if (st->size_bytes != video.info.size_bytes) return "the file changed since it was indexed; index it again";
  auto fp = FingerprintFile(video.info.path);
  if (!fp.ok()) return fp.status().message();
  if (*fp != video.info.fingerprint) return "the file changed since it was indexed; index it again";
  return "";
}

int RunRescore(const RescoreOptions& o, CliContext& ctx) {
  if (o.model == "none") {
    return ReportError(ctx, Status::InvalidArgument("--model none: rescore needs a model (a file, id or name)"));
  }
  const Status valid = o.actions.Validate();
  if (!valid.ok()) return ReportError(ctx, Status::InvalidArgument("actions." + valid.message()));
  auto db = IndexDb::Open(o.db_path);
  if (!db.ok()) return ReportError(ctx, db.status());
  IndexDb* index = db->get();

  // Which videos.
  auto all = index->ListVideos();
  if (!all.ok()) return ReportError(ctx, all.status());
  std::map<int64_t, VideoRecord> by_id;
  for (const VideoRecord& v : *all) by_id[v.id] = v;
  std::vector<VideoRecord> videos;
  if (o.videos.empty()) {
    for (const VideoRecord& v : *all) {
      if (v.status != kVideoFailed) videos.push_back(v);
    }
  } else {
    std::set<int64_t> seen;
    for (const std::string& q : o.videos) {
      auto ids = index->ResolveVideos(q);
      if (!ids.ok()) return ReportError(ctx, ids.status());
      if (ids->empty()) return ReportError(ctx, Status::NotFound("no indexed video matches '" + q + "' (see `vidx videos`)"));
      for (int64_t id : *ids) {
        if (seen.insert(id).second) videos.push_back(by_id.at(id));
      }
    }
  }
  if (videos.empty()) {
    ctx.out << "Nothing to rescore: the index has no videos (run `vidx index` first).\n";
    return kExitOk;
  }
  auto model = ResolveActionModel(index, o.model);
  if (!model.ok()) return ReportError(ctx, model.status());
  if (!o.quiet && !o.json) ctx.err << "Rescoring " << videos.size() << " video(s) with " << model->description << "\n";

  nlohmann::json run_options = {{"model", model->description}, {"actions", OptionsToJson(o.actions)}};
  auto run_id = index->BeginRun("rescore", run_options.dump(), model->model_id);
  if (!run_id.ok()) return ReportError(ctx, run_id.status());

  IndexProgress progress(ctx.out, ctx.err, ctx.err_is_terminal && !o.no_progress && !o.json, o.quiet || o.json);
  progress.OnBatchStart(static_cast<int64_t>(videos.size()));
  InterruptScope interrupt;
  std::vector<VideoOutcome> outcomes;
  std::map<std::string, int64_t> label_counts;
  bool interrupted = false;
  int64_t failed = 0;
  for (const VideoRecord& v : videos) {
    if (interrupt.interrupted()) {
      interrupted = true;
      break;
    }
    VideoOutcome out;
    out.path = v.info.path;
    const auto start = std::chrono::steady_clock::now();
    auto fail = [&](const std::string& message) {
      out.kind = VideoOutcomeKind::kFailed;
      out.message = message;
      ++failed;
    };
    const std::string changed = ChangedSinceIndexing(v);
    auto tracks = changed.empty() ? LoadTracks(index, v.id) : StatusOr<std::vector<Track>>(Status::NotFound(changed));
    if (!tracks.ok()) {
      fail(tracks.status().message());
    } else {
      progress.OnVideoStart(v.info.path, v.info.frame_count, 1);
      auto result = RecognizeVideoActions(v.info.path, *tracks, *model->classifier, o.actions, interrupt.flag(),
                                          [&](int64_t frames) { progress.OnFrames(v.info.path, frames, 1); });
      if (!result.ok() && result.status().code() == Status::Code::kAborted) {
        interrupted = true;
        progress.OnFrames(v.info.path, 0, 1);
        break;
      }
      if (!result.ok()) {
        fail(result.status().message());
      } else {
        // One transaction per video: the old segments stay until the new ones are in.
        const Status stored = index->ReplaceSegments(v.id, result->segments, model->model_id, *run_id);
        if (!stored.ok()) {
          fail("could not write to the index: " + stored.message());
        } else {
          out.kind = VideoOutcomeKind::kIndexed;
          out.frames = result->frames_decoded;
          out.tracks = static_cast<int64_t>(tracks->size());
          out.segments = static_cast<int64_t>(result->segments.size());
          out.message = result->warning;
          for (const ActionSegment& s : result->segments) ++label_counts[s.label];
        }
      }
    }
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    outcomes.push_back(out);
    progress.OnVideoDone(out);
  }
  progress.Clear();
  nlohmann::json summary = {{"videos", outcomes.size()}, {"failed", failed}, {"labels", label_counts}};
  const Status finished =
      index->FinishRun(*run_id, interrupted ? "interrupted" : (failed ? "failed" : "finished"), summary.dump());
  if (!finished.ok()) ctx.err << "vidx: warning: could not record the run: " << finished.message() << "\n";

  int64_t segments = 0;
  for (const VideoOutcome& v : outcomes) segments += v.segments;
  if (o.json) {
    nlohmann::json j = {{"run_id", *run_id}, {"model", model->description}, {"interrupted", interrupted},
                        {"segments", segments}, {"labels", label_counts}, {"videos", nlohmann::json::array()}};
    for (const VideoOutcome& v : outcomes) {
      j["videos"].push_back({{"path", v.path}, {"status", v.kind == VideoOutcomeKind::kFailed ? "failed" : "rescored"},
                             {"message", v.message}, {"tracks", v.tracks}, {"segments", v.segments}});
    }
    ctx.out << j.dump(2) << std::endl;
  } else {
    ctx.out << "\n" << (interrupted ? "Interrupted: " : "Done: ") << (outcomes.size() - failed) << " rescored, "
            << failed << " failed — " << segments << " segments:";
    for (const auto& [label, n] : label_counts) ctx.out << " " << label << " " << n;
    ctx.out << "\n";
    if (interrupted) ctx.out << "The video in progress kept its old segments; run the same command again.\n";
    for (const VideoOutcome& v : outcomes) {
      if (v.kind == VideoOutcomeKind::kFailed) ctx.err << "  " << v.path << ": " << v.message << "\n";
    }
  }
  if (interrupted) return kExitInterrupted;
  return failed ? kExitFailure : kExitOk;
}

// ---------------------------------------------------------------- review

struct ReviewOptions {
  std::string db_path = "vidx.db";
  std::string video;
  double max_score = 0.15;
  int64_t limit = 20;
  bool json = false;
  bool csv = false;
};

int RunReview(const ReviewOptions& o, CliContext& ctx) {
  if (o.json && o.csv) return ReportError(ctx, Status::InvalidArgument("choose one of --json and --csv"));
  if (o.max_score < 0 || o.max_score > 1) {
    return ReportError(ctx, Status::InvalidArgument("--max-score must be in [0, 1]"));
  }
  auto db = OpenQueryIndex(o.db_path, ctx);
  if (!db.ok()) return ReportError(ctx, db.status());
  std::vector<int64_t> video_ids;
  if (!o.video.empty()) {
    auto ids = (*db)->ResolveVideos(o.video);
    if (!ids.ok()) return ReportError(ctx, ids.status());
    if (ids->empty()) return ReportError(ctx, Status::NotFound("no indexed video matches '" + o.video + "'"));
    video_ids = *ids;
  }
  auto queue = (*db)->ReviewQueue(kUnknownLabel, kStandingLabel, o.max_score, video_ids, o.limit);
  if (!queue.ok()) return ReportError(ctx, queue.status());
  auto why = [&](const SegmentRecord& s) {
    return s.label == kUnknownLabel ? std::string("no class near enough") : "low margin (score " + FormatFixed(s.score, 2) + ")";
  };
  if (o.json) {
    nlohmann::json j = nlohmann::json::array();
    for (const SegmentRecord& s : *queue) {
      j.push_back({{"segment", s.id}, {"video", s.video_path}, {"track", s.track_local_id}, {"label", s.label},
                   {"start", FormatHms(s.start_ms)}, {"end", FormatHms(s.end_ms)}, {"duration_ms", s.DurationMs()},
                   {"score", s.score}, {"margin", s.margin}, {"reason", why(s)}});
    }
    ctx.out << j.dump(2) << std::endl;
    return kExitOk;
  }
  if (o.csv) {
    WriteCsvRow(ctx.out, {"segment", "video", "track", "label", "start", "end", "duration_s", "score", "reason"});
    for (const SegmentRecord& s : *queue) {
      WriteCsvRow(ctx.out, {std::to_string(s.id), s.video_path, std::to_string(s.track_local_id), s.label,
                            FormatHms(s.start_ms), FormatHms(s.end_ms), FormatFixed(s.DurationMs() / 1000, 3),
                            FormatFixed(s.score, 4), why(s)});
    }
    return kExitOk;
  }
  if (queue->empty()) {
    ctx.out << "Nothing to review: no unknown segments and none with a score below " << FormatFixed(o.max_score, 2)
            << ".\n";
    return kExitOk;
  }
  Table t({"SEGMENT", "VIDEO", "TRACK", "LABEL", "START", "DURATION", "WHY"});
  for (size_t c : {0, 2, 5}) t.RightAlign(c);
  for (const SegmentRecord& s : *queue) {
    t.AddRow({std::to_string(s.id), BaseName(s.video_path), std::to_string(s.track_local_id), s.label,
              FormatHms(s.start_ms), FormatDuration(s.DurationMs()), why(s)});
  }
  t.Print(ctx.out);
  const SegmentRecord& first = queue->front();
  ctx.out << "\nLook at one:      vidx clip " << first.id << " -o review-" << first.id << ".mp4 --crop\n"
          << "Label it:         vidx samples add --segment " << first.id << " --label LABEL\n"
          << "Then retrain:     vidx train --from-samples -o mine.vidxmodel && vidx rescore --model mine\n";
  return kExitOk;
}

// ---------------------------------------------------------------- models

struct ModelsOptions {
  std::string db_path = "vidx.db";
  bool json = false;
};

int RunModels(const ModelsOptions& o, CliContext& ctx) {
  auto db = OpenQueryIndex(o.db_path, ctx);
  if (!db.ok()) return ReportError(ctx, db.status());
  auto models = (*db)->ListModels();
  if (!models.ok()) return ReportError(ctx, models.status());
  if (o.json) {
    nlohmann::json j = nlohmann::json::array();
    for (const ModelRecord& m : *models) {
      j.push_back({{"id", m.id}, {"name", m.name}, {"version", m.version}, {"labels", m.labels},
                   {"created_at", m.created_at},
                   {"provenance", nlohmann::json::parse(m.provenance_json, nullptr, false)}});
    }
    ctx.out << j.dump(2) << std::endl;
    return kExitOk;
  }
  if (models->empty()) {
    ctx.out << "No models in " << o.db_path << " yet (`vidx index` stores the default model on first use; "
            << "`vidx train` adds yours).\n";
    return kExitOk;
  }
  Table t({"ID", "NAME", "VERSION", "LABELS", "CREATED"});
  t.RightAlign(0);
  t.RightAlign(2);
  for (const ModelRecord& m : *models) {
    std::string labels;
    for (const std::string& l : m.labels) labels += (labels.empty() ? "" : ",") + l;
    t.AddRow({std::to_string(m.id), m.name, std::to_string(m.version), labels, m.created_at.substr(0, 19)});
  }
  t.Print(ctx.out);
  return kExitOk;
}

}  // namespace

CommandFn RegisterRescoreCommand(CLI::App& app, CliContext& ctx) {
  auto o = std::make_shared<RescoreOptions>();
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
  AddOptionFlags(sub, o->actions, "actions.", "Action recognition options");
  return [o, &ctx]() { return RunRescore(*o, ctx); };
}

CommandFn RegisterReviewCommand(CLI::App& app, CliContext& ctx) {
  auto o = std::make_shared<ReviewOptions>();
  CLI::App* sub = app.add_subcommand("review", "List the segments most worth a person's look (unknown, low margin)");
  sub->footer("Unknown segments come first (longest first), then labelled ones whose score (relative margin\n"
              "over the runner-up class) is below --max-score, lowest first.\n"
              "Examples:\n  vidx review\n  vidx review --video vtest.avi --max-score 0.3 --csv > queue.csv");
  AddDbOption(sub, &o->db_path);
  sub->add_option("--video", o->video, "only this video (id, path or file name)");
  sub->add_option("--max-score", o->max_score, "labelled segments below this score are listed")
      ->capture_default_str()
      ->check(FiniteNumber());
  sub->add_option("-n,--limit", o->limit, "at most this many")->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_flag("--json", o->json, "JSON for scripts");
  sub->add_flag("--csv", o->csv, "CSV for scripts");
  return [o, &ctx]() { return RunReview(*o, ctx); };
}

CommandFn RegisterModelsCommand(CLI::App& app, CliContext& ctx) {
  auto o = std::make_shared<ModelsOptions>();
  CLI::App* sub = app.add_subcommand("models", "List the action models stored in the index, newest first");
  AddDbOption(sub, &o->db_path);
  sub->add_flag("--json", o->json, "JSON, with each model's provenance");
  return [o, &ctx]() { return RunModels(*o, ctx); };
}

}  // namespace vidx
