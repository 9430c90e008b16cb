// vidx zones FILE : entries, exits, people present and dwell per zone and bucket.
// vidx lines FILE : crossings per line and direction and bucket.
// Both read the stored track paths (analytics/place_query.h): no re-tracking.
#include <algorithm>
#include <memory>

#include <nlohmann/json.hpp>

#include "analytics/place_query.h"
#include "cli/cli.h"
#include "cli/output.h"
#include "cli/place_flags.h"
#include "cli/track_query.h"

namespace vidx {
namespace {

struct PlacesOptions {
  bool lines = false;  // `vidx lines` (else `vidx zones`).
  std::string db_path = "vidx.db";
  std::string file;
  TrackQueryOptions query;
  std::string bucket;  // Empty: one bucket per video.
  PlaceEventOptions events;
  bool json = false;
  bool csv = false;
};

std::string Seconds(double s) { return FormatFixed(s, 1); }

// With --csv a row is written at once; else it joins the table.
void AddPlaceRow(const PlacesOptions& o, CliContext& ctx, const std::vector<std::string>& row, Table* t) {
  if (o.csv)
    WriteCsvRow(ctx.out, row);
  else
    t->AddRow(row);
}

// Prints the table, or a line saying it is empty; false when it is.
bool PrintPlaceTable(const Table& t, CliContext& ctx) {
  if (t.size() == 0) {
    ctx.out << "No videos match.\n";
    return false;
  }
  t.Print(ctx.out);
  return true;
}

void PrintZones(const PlaceReport& r, const PlacesOptions& o, CliContext& ctx) {
  if (o.json) {
    nlohmann::json j = nlohmann::json::array();
    for (const ZoneBucketRow& z : r.zones) {
      j.push_back({{"video", z.video},
                   {"zone", z.zone},
                   {"start_ms", z.start_ms},
                   {"end_ms", z.end_ms},
                   {"entries", z.entries},
                   {"exits", z.exits},
                   {"present", z.present},
                   {"mean_inside", z.mean_inside},
                   {"dwell",
                    {{"visits", z.dwell.visits},
                     {"mean_s", z.dwell.mean_s},
                     {"median_s", z.dwell.median_s},
                     {"p90_s", z.dwell.p90_s}}}});
    }
    ctx.out << j.dump(2) << std::endl;
    return;
  }
  const std::vector<std::string> header = {"zone",         "video",          "start",      "end",
                                           "entries",      "exits",          "present",    "mean_inside",
                                           "dwell_mean_s", "dwell_median_s", "dwell_p90_s"};
  if (o.csv) WriteCsvRow(ctx.out, header);
  Table t({"ZONE", "VIDEO", "FROM", "TO", "ENTRIES", "EXITS", "PRESENT", "MEAN INSIDE", "DWELL MEAN", "MEDIAN", "P90"});
  for (size_t c = 4; c <= 10; ++c) t.RightAlign(c);
  for (const ZoneBucketRow& z : r.zones) {
    const bool dwell = z.dwell.visits > 0;
    std::vector<std::string> row = {z.zone,
                                    o.csv ? z.video : BaseName(z.video),
                                    FormatHms(z.start_ms),
                                    FormatHms(z.end_ms),
                                    std::to_string(z.entries),
                                    std::to_string(z.exits),
                                    std::to_string(z.present),
                                    FormatFixed(z.mean_inside, 2),
                                    dwell ? Seconds(z.dwell.mean_s) : "-",
                                    dwell ? Seconds(z.dwell.median_s) : "-",
                                    dwell ? Seconds(z.dwell.p90_s) : "-"};
    AddPlaceRow(o, ctx, row, &t);
  }
  if (o.csv || !PrintPlaceTable(t, ctx)) return;
  ctx.out << "Dwell in seconds, of the visits that began in the bucket; " << r.tracks << " tracks read.\n";
}

void PrintLines(const PlaceReport& r, const PlacesOptions& o, CliContext& ctx) {
  if (o.json) {
    nlohmann::json j = nlohmann::json::array();
    for (const LineBucketRow& l : r.lines) {
      j.push_back({{"video", l.video},
                   {"line", l.line},
                   {"start_ms", l.start_ms},
                   {"end_ms", l.end_ms},
                   {"crossings", {{l.forward_name, l.forward}, {l.backward_name, l.backward}}},
                   {"total", l.forward + l.backward}});
    }
    ctx.out << j.dump(2) << std::endl;
    return;
  }
  if (o.csv) WriteCsvRow(ctx.out, {"line", "video", "start", "end", "direction", "crossings"});
  Table t({"LINE", "VIDEO", "FROM", "TO", "DIRECTION", "CROSSINGS"});
  t.RightAlign(5);
  for (const LineBucketRow& l : r.lines) {
    for (const auto& [name, n] : {std::pair{l.forward_name, l.forward}, std::pair{l.backward_name, l.backward}}) {
      std::vector<std::string> row = {
          l.line,           o.csv ? l.video : BaseName(l.video), FormatHms(l.start_ms), FormatHms(l.end_ms), name,
          std::to_string(n)};
      AddPlaceRow(o, ctx, row, &t);
    }
  }
  if (o.csv || !PrintPlaceTable(t, ctx)) return;
  ctx.out << r.tracks << " tracks read.\n";
}

int RunPlaces(const PlacesOptions& o, CliContext& ctx) {
  if (o.json && o.csv) return ReportError(ctx, Status::InvalidArgument("choose one of --json and --csv"));
  Status valid = ValidateTrackQuery(o.query);
  if (!valid.ok()) return ReportError(ctx, valid);
  PlaceQuery q;
  q.events = o.events;
  if (!o.bucket.empty()) {
    auto bucket = ParseDurationSeconds(o.bucket);
    if (!bucket.ok()) return ReportError(ctx, bucket.status().WithContext("--bucket"));
    q.bucket_s = *bucket;
  }
  auto places = ReadPlacesFile(o.file);
  if (!places.ok()) return ReportError(ctx, places.status());
  const size_t wanted = o.lines ? places->Lines().size() : places->Zones().size();
  if (wanted == 0) {
    return ReportError(ctx, Status::InvalidArgument(o.file + " has no " + (o.lines ? "LineString" : "Polygon") +
                                                    " features for `vidx " + (o.lines ? "lines" : "zones") + "`"));
  }
  // Only the places this command reports.
  auto& list = places->places;
  list.erase(std::remove_if(list.begin(), list.end(), [&](const Place& p) { return p.is_line != o.lines; }),
             list.end());
  auto db = OpenQueryIndex(o.db_path, ctx);
  if (!db.ok()) return ReportError(ctx, db.status());
  auto filter = BuildPeopleFilter(db->get(), o.query);
  if (!filter.ok()) return ReportError(ctx, filter.status());
  q.filter = *filter;
  auto report = QueryPlaces(db->get(), *places, q);
  if (!report.ok()) return ReportError(ctx, report.status());
  if (o.lines)
    PrintLines(*report, o, ctx);
  else
    PrintZones(*report, o, ctx);
  return kExitOk;
}

CommandFn RegisterPlaces(CLI::App& app, CliContext& ctx, bool lines) {
  auto o = std::make_shared<PlacesOptions>();
  o->lines = lines;
  CLI::App* sub = lines ? app.add_subcommand("lines", "Count crossings of lines drawn after indexing, per direction")
                        : app.add_subcommand("zones", "Entries, exits, people present and dwell time in zones");
  sub->footer(std::string("FILE is GeoJSON: a FeatureCollection of named ") +
              (lines ? "LineString features; \"directions\": [\"in\", \"out\"] names the two ways across"
                     : "Polygon features") +
              ", in image pixels or, with \"units\": \"m\" and a camera, ground metres (see samples/).\n"
              "Example:\n  vidx " +
              (lines ? "lines" : "zones") + " samples/pets-zones.geojson --video vtest.avi --bucket 1min");
  sub->add_option("file", o->file, "zones file (GeoJSON)")->required()->check(ReadableFile());
  AddDbOption(sub, &o->db_path);
  AddTrackQueryOptions(sub, &o->query);
  sub->add_option("--bucket", o->bucket,
                  "bucket length: seconds, or with a unit (30s, 15min, 1h); default: whole video");
  AddPlaceEventFlags(sub, &o->events);
  AddJsonCsvFlags(sub, &o->json, &o->csv);
  return [o, &ctx]() { return RunPlaces(*o, ctx); };
}

}  // namespace

CommandFn RegisterZonesCommand(CLI::App& app, CliContext& ctx) { return RegisterPlaces(app, ctx, false); }
CommandFn RegisterLinesCommand(CLI::App& app, CliContext& ctx) { return RegisterPlaces(app, ctx, true); }

}  // namespace vidx
