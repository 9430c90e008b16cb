// vidx search LABEL : every segment where someone does LABEL, best first.
#include <limits>
#include <memory>
#include <optional>
#include <set>

#include <nlohmann/json.hpp>

#include "analytics/place_query.h"
#include "cli/cli.h"
#include "cli/output.h"
#include "cli/place_flags.h"
#include "db/index_db.h"
#include "recognizer/track_segmenter.h"

namespace vidx {
namespace {

struct SearchOptions {
  std::string db_path = "vidx.db";
  std::string label;
  std::string video;
  double min_score = 0;
  double min_duration_s = 0;
  std::string from;
  std::string to;
  int64_t limit = 50;
  bool json = false;
  bool csv = false;
  std::string zones_file;  // With zone: only segments inside this zone.
  std::string zone;
  PlaceEventOptions zone_rules;
};

// Labels a user may search for: those found in segments and those any stored
// model can produce.
StatusOr<std::set<std::string>> KnownLabels(IndexDb* db) {
  std::set<std::string> labels;
  VIDX_ASSIGN_OR_RETURN(auto summaries, db->ListLabels());
  for (const LabelSummary& l : summaries) labels.insert(l.label);
  // The segmenter's own labels (recognizer/track_segmenter.h) exist whenever a model does.
  VIDX_ASSIGN_OR_RETURN(const int64_t models, db->CountRows("models"));
  if (models > 0) labels.insert({kUnknownLabel, kStandingLabel});
  VIDX_ASSIGN_OR_RETURN(auto stmt, db->database()->Prepare("SELECT labels_json FROM models"));
  while (true) {
    VIDX_ASSIGN_OR_RETURN(bool row, stmt->Step());
    if (!row) break;
    const auto j = nlohmann::json::parse(stmt->ColumnText(0), nullptr, false);
    if (j.is_array()) {
      for (const auto& l : j) {
        if (l.is_string()) labels.insert(l.get<std::string>());
      }
    }
  }
  return labels;
}

// The segment filter and the zone's places from the flags; the first bad
// flag gives InvalidArgument (or the error reading the zones file).
Status ParseSearchFlags(const SearchOptions& o, SegmentFilter* f, std::optional<PlaceSet>* places) {
  f->label = o.label;
  f->min_score = o.min_score;
  f->min_duration_ms = o.min_duration_s * 1000;
  f->limit = o.limit;
  for (auto [text, slot] : {std::pair{o.from, &f->from_ms}, std::pair{o.to, &f->to_ms}}) {
    if (text.empty()) continue;
    VIDX_ASSIGN_OR_RETURN(*slot, ParseTimeMs(text));
  }
  if (f->from_ms && f->to_ms && *f->from_ms > *f->to_ms) {
    return Status::InvalidArgument("--from " + o.from + " is after --to " + o.to);
  }
  if (o.json && o.csv) return Status::InvalidArgument("choose one of --json and --csv");
  if (o.zone.empty() != o.zones_file.empty()) {
    return Status::InvalidArgument("--zone NAME needs --zones FILE, and --zones needs --zone");
  }
  if (!o.zone.empty()) {
    VIDX_ASSIGN_OR_RETURN(*places, ReadPlacesFile(o.zones_file));
    f->limit = -1;  // The zone filter comes after the query; the limit after it.
  }
  return Status::Ok();
}

// NotFound naming the labels the index knows when `label` is not one of them.
Status CheckKnownLabel(IndexDb* db, const std::string& label) {
  VIDX_ASSIGN_OR_RETURN(const std::set<std::string> known, KnownLabels(db));
  if (known.count(label)) return Status::Ok();
  std::string list;
  for (const std::string& l : known) list += (list.empty() ? "" : ", ") + l;
  return Status::NotFound("unknown label '" + label + "'; " +
                          (list.empty() ? "the index has no action segments yet" : "labels in this index: " + list));
}

// The segments as JSON, CSV or a table with a count line.
void PrintSegments(const SearchOptions& o, const std::vector<SegmentRecord>& found, CliContext& ctx) {
  if (o.json) {
    nlohmann::json j = nlohmann::json::array();
    for (const SegmentRecord& s : found) {
      j.push_back({{"segment", s.id},
                   {"video", s.video_path},
                   {"track", s.track_local_id},
                   {"label", s.label},
                   {"start", FormatHms(s.start_ms)},
                   {"end", FormatHms(s.end_ms)},
                   {"start_ms", s.start_ms},
                   {"end_ms", s.end_ms},
                   {"start_frame", s.start_frame},
                   {"end_frame", s.end_frame},
                   {"duration_ms", s.DurationMs()},
                   {"score", s.score},
                   {"margin", s.margin}});
    }
    ctx.out << j.dump(2) << std::endl;
    return;
  }
  if (o.csv) {
    WriteCsvRow(ctx.out, {"segment", "video", "track", "label", "start", "end", "duration_s", "score", "margin"});
    for (const SegmentRecord& s : found) {
      WriteCsvRow(ctx.out, {std::to_string(s.id), s.video_path, std::to_string(s.track_local_id), s.label,
                            FormatHms(s.start_ms), FormatHms(s.end_ms), FormatFixed(s.DurationMs() / 1000, 3),
                            FormatFixed(s.score, 4), FormatFixed(s.margin, 4)});
    }
    return;
  }
  if (found.empty()) {
    ctx.out << "No '" << o.label << "' segments match.\n";
    return;
  }
  Table t({"SEGMENT", "VIDEO", "TRACK", "START", "END", "DURATION", "SCORE"});
  for (size_t c : {0, 2, 5, 6}) t.RightAlign(c);
  for (const SegmentRecord& s : found) {
    t.AddRow({std::to_string(s.id), BaseName(s.video_path), std::to_string(s.track_local_id), FormatHms(s.start_ms),
              FormatHms(s.end_ms), FormatDuration(s.DurationMs()), FormatFixed(s.score, 2)});
  }
  t.Print(ctx.out);
  ctx.out << found.size() << " segment" << (found.size() == 1 ? "" : "s")
          << (static_cast<int64_t>(found.size()) == o.limit ? " (limit reached; see --limit)" : "") << "\n";
}

int RunSearch(const SearchOptions& o, CliContext& ctx) {
  SegmentFilter f;
  std::optional<PlaceSet> places;
  const Status flags = ParseSearchFlags(o, &f, &places);
  if (!flags.ok()) return ReportError(ctx, flags);
  auto db = OpenQueryIndex(o.db_path, ctx);
  if (!db.ok()) return ReportError(ctx, db.status());
  const Status label = CheckKnownLabel(db->get(), o.label);
  if (!label.ok()) return ReportError(ctx, label);
  const Status videos = ResolveVideoQuery(db->get(), o.video, &f.video_ids);
  if (!videos.ok()) return ReportError(ctx, videos);
  auto found = (*db)->SearchSegments(f);
  if (!found.ok()) return ReportError(ctx, found.status());
  if (places) {
    found = SegmentsInZone(db->get(), *places, o.zone, *found, o.zone_rules);
    if (!found.ok()) return ReportError(ctx, found.status());
    if (o.limit >= 0 && static_cast<int64_t>(found->size()) > o.limit) found->resize(o.limit);
  }
  PrintSegments(o, *found, ctx);
  return kExitOk;
}

}  // namespace

CommandFn RegisterSearchCommand(CLI::App& app, CliContext& ctx) {
  auto o = std::make_shared<SearchOptions>();
  CLI::App* sub = app.add_subcommand("search", "Find every segment of an action, best first");
  sub->footer(
      "Examples:\n  vidx search run --min-duration 1 --limit 20\n  vidx search walk --video cam2.mp4 --from 1:00:00 "
      "--csv\n  vidx search run --zones site.geojson --zone car-park");
  sub->add_option("label", o->label, "the action, e.g. walk or run (see `vidx labels`)")->required();
  AddDbOption(sub, &o->db_path);
  AddVideoOption(sub, &o->video);
  sub->add_option("--min-score", o->min_score, "only segments scoring at least this, 0..1")
      ->check(FiniteNumber())
      ->check(CLI::Range(0.0, 1.0));
  sub->add_option("--min-duration", o->min_duration_s, "only segments at least this long, seconds")
      ->check(FiniteNumber())
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--from", o->from, "only segments at or after this time (s, MM:SS or HH:MM:SS.mmm)")
      ->check(TimeValue());
  sub->add_option("--to", o->to, "only segments at or before this time")->check(TimeValue());
  sub->add_option("--limit", o->limit, "at most this many segments (-1: all)")
      ->capture_default_str()
      ->check(CLI::Range(int64_t{-1}, std::numeric_limits<int64_t>::max()));
  sub->add_option("--zones", o->zones_file, "zones file (GeoJSON, as for `vidx zones`)")->check(ReadableFile());
  sub->add_option("--zone", o->zone, "only segments whose person is inside this zone of --zones meanwhile");
  AddPlaceEventFlags(sub, &o->zone_rules);
  AddJsonCsvFlags(sub, &o->json, &o->csv);
  return [o, &ctx]() { return RunSearch(*o, ctx); };
}

}  // namespace vidx
