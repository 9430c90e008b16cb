// vidx review : the segments most worth a person's look (unknown, low margin),
// with the commands that label them and retrain.
#include <memory>

#include <nlohmann/json.hpp>

#include "cli/cli.h"
#include "cli/output.h"
#include "db/index_db.h"
#include "recognizer/track_segmenter.h"

namespace vidx {
namespace {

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
  const Status videos = ResolveVideoQuery(db->get(), o.video, &video_ids);
  if (!videos.ok()) return ReportError(ctx, videos);
  auto queue = (*db)->ReviewQueue(kUnknownLabel, kStandingLabel, o.max_score, video_ids, o.limit);
  if (!queue.ok()) return ReportError(ctx, queue.status());
  auto why = [&](const SegmentRecord& s) {
    return s.label == kUnknownLabel ? std::string("no class near enough")
                                    : "low margin (score " + FormatFixed(s.score, 2) + ")";
  };
  if (o.json) {
    nlohmann::json j = nlohmann::json::array();
    for (const SegmentRecord& s : *queue) {
      j.push_back({{"segment", s.id},
                   {"video", s.video_path},
                   {"track", s.track_local_id},
                   {"label", s.label},
                   {"start", FormatHms(s.start_ms)},
                   {"end", FormatHms(s.end_ms)},
                   {"duration_ms", s.DurationMs()},
                   {"score", s.score},
                   {"margin", s.margin},
                   {"reason", why(s)}});
    }
    ctx.out << j.dump(2) << std::endl;
    return kExitOk;
  }
  if (o.csv) {
    WriteCsvRow(ctx.out, {"segment", "video", "track", "label", "start", "end", "duration_s", "score", "reason"});
    for (const SegmentRecord& s : *queue) {
      WriteCsvRow(ctx.out,
                  {std::to_string(s.id), s.video_path, std::to_string(s.track_local_id), s.label, FormatHms(s.start_ms),
                   FormatHms(s.end_ms), FormatFixed(s.DurationMs() / 1000, 3), FormatFixed(s.score, 4), why(s)});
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

}  // namespace

CommandFn RegisterReviewCommand(CLI::App& app, CliContext& ctx) {
  auto o = std::make_shared<ReviewOptions>();
  CLI::App* sub = app.add_subcommand("review", "List the segments most worth a person's look (unknown, low margin)");
  sub->footer(
      "Unknown segments come first (longest first), then labelled ones whose score (relative margin\n"
      "over the runner-up class) is below --max-score, lowest first.\n"
      "Examples:\n  vidx review\n  vidx review --video vtest.avi --max-score 0.3 --csv > queue.csv");
  AddDbOption(sub, &o->db_path);
  AddVideoOption(sub, &o->video);
  sub->add_option("--max-score", o->max_score, "labelled segments below this score are listed")
      ->capture_default_str()
      ->check(FiniteNumber());
  sub->add_option("-n,--limit", o->limit, "at most this many")->capture_default_str()->check(CLI::PositiveNumber);
  AddJsonCsvFlags(sub, &o->json, &o->csv);
  return [o, &ctx]() { return RunReview(*o, ctx); };
}

}  // namespace vidx
