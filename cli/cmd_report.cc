// vidx report -o report.html : one self-contained HTML page about the index
// or one video (analytics/report.h).
#include <memory>

#include "analytics/report.h"
#include "cli/cli.h"
#include "cli/output.h"
#include "recognizer/segmenter_options.h"

namespace vidx {
namespace {

struct ReportCliOptions {
  std::string db_path = "vidx.db";
  std::string video;
  std::string output = "report.html";
  std::string zones_file;
  ReportOptions report;
  bool force = false;
};

int RunReport(const ReportCliOptions& o, CliContext& ctx) {
  if (o.report.top_hits < 0 || o.report.max_timeline_tracks < 0) {
    return ReportError(ctx, Status::InvalidArgument("--top and --tracks must be >= 0"));
  }
  auto target = CheckOutputForIndex(o.output, o.db_path, o.force);
  if (!target.ok()) return ReportError(ctx, target.status());
  auto db = OpenQueryIndex(o.db_path, ctx);
  if (!db.ok()) return ReportError(ctx, db.status());
  ReportOptions r = o.report;
  r.db_path = o.db_path;
  r.zones_file = o.zones_file;
  r.skip_labels = {kStandingLabel, kUnknownLabel};
  if (!o.video.empty()) {
    auto ids = (*db)->ResolveVideos(o.video);
    if (!ids.ok()) return ReportError(ctx, ids.status());
    if (ids->empty()) return ReportError(ctx, Status::NotFound("no indexed video matches '" + o.video + "'"));
    r.video_ids = *ids;
  }
  auto html = BuildHtmlReport(db->get(), r, [](const std::string& path) { return MedianBackground(path, 25); });
  if (!html.ok()) return ReportError(ctx, html.status());
  Status written = WriteFileAtomically(*target, [&html](std::ostream& out) {
    out << *html;
    return Status::Ok();
  });
  if (!written.ok()) return ReportError(ctx, written);
  ctx.err << "wrote " << o.output << " (" << FormatBytes(static_cast<int64_t>(html->size())) << ")\n";
  return kExitOk;
}

}  // namespace

CommandFn RegisterReportCommand(CLI::App& app, CliContext& ctx) {
  auto o = std::make_shared<ReportCliOptions>();
  CLI::App* sub = app.add_subcommand("report", "Write one self-contained HTML page about the index or a video");
  sub->footer(
      "The page has the videos and their status, people over time, the heatmap, each person's actions\n"
      "with a thumbnail, the top search hits and the command behind each part; no external files.\n"
      "Example:\n  vidx report --video vtest.avi --zones samples/pets-places.geojson -o report.html");
  AddDbOption(sub, &o->db_path);
  AddVideoOption(sub, &o->video);
  sub->add_option("--zones", o->zones_file, "zones file (GeoJSON) to draw on the heatmaps")->check(ReadableFile());
  sub->add_option("--bucket", o->report.bucket_s, "chart bucket, seconds (0: about 40 per video)")
      ->capture_default_str()
      ->check(FiniteNumber())
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--top", o->report.top_hits, "search hits listed")->capture_default_str();
  sub->add_option("--tracks", o->report.max_timeline_tracks, "longest tracks shown per video")->capture_default_str();
  sub->add_option("-o,--output", o->output, "page to write (.html)")->capture_default_str();
  AddForceFlag(sub, &o->force);
  return [o, &ctx]() { return RunReport(*o, ctx); };
}

}  // namespace vidx
