// vidx count : how many people (tracks) per video and per time bucket, as in
// the thesis's counting experiment (§3.4).
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli/cli.h"
#include "cli/output.h"
#include "cli/track_query.h"
#include "core/limits.h"

namespace vidx {
namespace {

struct CountOptions {
  std::string db_path = "vidx.db";
  TrackQueryOptions query;
  double bucket_s = 60;
  bool json = false;
  bool csv = false;
};

struct Bucket {
  double start_ms = 0;
  double end_ms = 0;
  int64_t present = 0;  // Tracks overlapping the bucket.
  int64_t entered = 0;  // Tracks whose first point is in the bucket.
};

// The buckets of every counted video (path -> buckets) and its people.
struct Counts {
  std::map<std::string, std::vector<Bucket>> per_video;
  std::map<std::string, int64_t> totals;
};

// Counts `tracks` per bucket of `bucket_s` in the videos `filter` selects
// (failed videos left out). kInvalidArgument when the buckets would be more
// than kMaxCountBuckets: they are counted before any is made, so that a tiny
// bucket cannot fill memory.
StatusOr<Counts> CountTracks(const std::vector<VideoRecord>& videos, const std::vector<TrackRecord>& tracks,
                             const TrackFilter& filter, double bucket_s) {
  const double bucket_ms = bucket_s * 1000;
  std::vector<const VideoRecord*> counted;
  double num_buckets = 0;
  for (const VideoRecord& v : videos) {
    if (!filter.video_ids.empty() &&
        std::find(filter.video_ids.begin(), filter.video_ids.end(), v.id) == filter.video_ids.end()) {
      continue;
    }
    if (v.status == kVideoFailed) continue;
    counted.push_back(&v);
    num_buckets += std::max(1.0, std::ceil(std::max(0.0, v.info.duration_ms) / bucket_ms));
  }
  if (!(num_buckets <= static_cast<double>(kMaxCountBuckets))) {
    return Status::InvalidArgument("--bucket " + FormatFixed(bucket_s, 6) + " s makes " + FormatFixed(num_buckets, 0) +
                                   " buckets, more than " + std::to_string(kMaxCountBuckets) +
                                   "; choose a longer bucket");
  }
  Counts c;
  for (const VideoRecord* v : counted) {
    const int64_t n =
        std::max<int64_t>(1, static_cast<int64_t>(std::ceil(std::max(0.0, v->info.duration_ms) / bucket_ms)));
    auto& buckets = c.per_video[v->info.path];
    for (int64_t i = 0; i < n; ++i) {
      buckets.push_back({i * bucket_ms, std::min((i + 1) * bucket_ms, v->info.duration_ms), 0, 0});
    }
    c.totals[v->info.path] = 0;
  }
  for (const TrackRecord& t : tracks) {
    auto it = c.per_video.find(t.video_path);
    if (it == c.per_video.end()) continue;
    ++c.totals[t.video_path];
    for (Bucket& b : it->second) {
      if (t.end_ms >= b.start_ms && t.start_ms < b.end_ms) ++b.present;
      if (t.start_ms >= b.start_ms && t.start_ms < b.end_ms) ++b.entered;
    }
  }
  return c;
}

void PrintCounts(const CountOptions& o, const std::string& kind, Counts& c, CliContext& ctx) {
  if (o.json) {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& [path, buckets] : c.per_video) {
      nlohmann::json jb = nlohmann::json::array();
      for (const Bucket& b : buckets) {
        jb.push_back({{"start_ms", b.start_ms}, {"end_ms", b.end_ms}, {"present", b.present}, {"entered", b.entered}});
      }
      j.push_back({{"video", path}, {"kind", kind}, {"people", c.totals[path]}, {"buckets", jb}});
    }
    ctx.out << j.dump(2) << std::endl;
    return;
  }
  if (o.csv) {
    WriteCsvRow(ctx.out, {"video", "start", "end", "present", "entered"});
    for (const auto& [path, buckets] : c.per_video) {
      for (const Bucket& b : buckets) {
        WriteCsvRow(ctx.out, {path, FormatHms(b.start_ms), FormatHms(b.end_ms), std::to_string(b.present),
                              std::to_string(b.entered)});
      }
    }
    return;
  }
  if (c.per_video.empty()) {
    ctx.out << "No videos match.\n";
    return;
  }
  for (const auto& [path, buckets] : c.per_video) {
    ctx.out << path << ": " << c.totals[path] << " " << kind << " track" << (c.totals[path] == 1 ? "" : "s") << "\n";
    Table t({"FROM", "TO", "PRESENT", "ENTERED"});
    t.RightAlign(2);
    t.RightAlign(3);
    for (const Bucket& b : buckets) {
      t.AddRow({FormatHms(b.start_ms), FormatHms(b.end_ms), std::to_string(b.present), std::to_string(b.entered)});
    }
    t.Print(ctx.out);
    ctx.out << "\n";
  }
}

int RunCount(const CountOptions& o, CliContext& ctx) {
  if (!(o.bucket_s > 0)) return ReportError(ctx, Status::InvalidArgument("--bucket must be > 0 seconds"));
  Status valid = ValidateTrackQuery(o.query);
  if (!valid.ok()) return ReportError(ctx, valid);
  auto db = OpenQueryIndex(o.db_path, ctx);
  if (!db.ok()) return ReportError(ctx, db.status());
  auto filter = BuildPeopleFilter(db->get(), o.query);
  if (!filter.ok()) return ReportError(ctx, filter.status());
  auto tracks = (*db)->ListTracks(*filter);
  if (!tracks.ok()) return ReportError(ctx, tracks.status());
  auto videos = (*db)->ListVideos();
  if (!videos.ok()) return ReportError(ctx, videos.status());
  auto counts = CountTracks(*videos, *tracks, *filter, o.bucket_s);
  if (!counts.ok()) return ReportError(ctx, counts.status());
  PrintCounts(o, filter->kind, *counts, ctx);
  return kExitOk;
}

}  // namespace

CommandFn RegisterCountCommand(CLI::App& app, CliContext& ctx) {
  auto o = std::make_shared<CountOptions>();
  CLI::App* sub = app.add_subcommand("count", "Count people per video and per time bucket");
  sub->footer(
      "A person is a track of --kind (default pedestrian) lasting at least --min-duration.\n"
      "Example:\n  vidx count --video vtest.avi --bucket 10 --min-duration 2");
  AddDbOption(sub, &o->db_path);
  AddTrackQueryOptions(sub, &o->query);
  sub->add_option("--bucket", o->bucket_s, "bucket length, seconds")->capture_default_str()->check(FiniteNumber());
  AddJsonCsvFlags(sub, &o->json, &o->csv);
  return [o, &ctx]() { return RunCount(*o, ctx); };
}

}  // namespace vidx
