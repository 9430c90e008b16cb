// vidx tracks : the trajectories in the index, filtered.
#include <memory>

#include <nlohmann/json.hpp>

#include "cli/cli.h"
#include "cli/output.h"
#include "cli/track_query.h"

namespace vidx {
namespace {

struct TracksCommandOptions {
  std::string db_path = "vidx.db";
  TrackQueryOptions query;
  bool json = false;
};

nlohmann::json TrackJson(const TrackRecord& t, bool estimated) {
  nlohmann::json j = {{"id", t.id},
                      {"video_id", t.video_id},
                      {"video", t.video_path},
                      {"track", t.local_id},
                      {"kind", t.kind},
                      {"first_frame", t.first_frame},
                      {"last_frame", t.last_frame},
                      {"start_ms", t.start_ms},
                      {"end_ms", t.end_ms},
                      {"duration_ms", t.DurationMs()},
                      {"points", t.num_points},
                      {"path_length_px", t.path_length_px},
                      {"mean_width_px", t.mean_width_px},
                      {"mean_height_px", t.mean_height_px},
                      {"metres_estimated", estimated}};
  j["path_length_m"] = t.path_length_m ? nlohmann::json(*t.path_length_m) : nlohmann::json(nullptr);
  j["mean_speed_mps"] = t.mean_speed_mps ? nlohmann::json(*t.mean_speed_mps) : nlohmann::json(nullptr);
  return j;
}

int RunTracksCommand(const TracksCommandOptions& o, CliContext& ctx) {
  Status valid = ValidateTrackQuery(o.query);
  if (!valid.ok()) return ReportError(ctx, valid);
  auto db = OpenQueryIndex(o.db_path, ctx);
  if (!db.ok()) return ReportError(ctx, db.status());
  auto filter = BuildTrackFilter(db->get(), o.query);
  if (!filter.ok()) return ReportError(ctx, filter.status());
  auto tracks = (*db)->ListTracks(*filter);
  if (!tracks.ok()) return ReportError(ctx, tracks.status());
  auto estimated = (*db)->VideosWithEstimatedCamera();
  if (!estimated.ok()) return ReportError(ctx, estimated.status());

  if (o.json) {
    nlohmann::json j = nlohmann::json::array();
    for (const TrackRecord& t : *tracks) j.push_back(TrackJson(t, estimated->count(t.video_id) > 0));
    ctx.out << j.dump(2) << std::endl;
    return kExitOk;
  }
  if (tracks->empty()) {
    ctx.out << "No tracks match.\n";
    return kExitOk;
  }
  Table table({"VIDEO", "TRACK", "KIND", "START", "END", "DURATION", "POINTS", "BOX WxH", "PATH", "SPEED"});
  for (size_t c : {1, 5, 6, 7, 8, 9}) table.RightAlign(c);
  for (const TrackRecord& t : *tracks) {
    std::string path = FormatFixed(t.path_length_px, 0) + " px";
    std::string speed = "-";
    if (t.path_length_m) path = FormatFixed(*t.path_length_m, 1) + " m";
    if (t.mean_speed_mps) speed = FormatFixed(*t.mean_speed_mps, 2) + " m/s";
    if (estimated->count(t.video_id) && t.path_length_m) {
      path = "~" + path;  // Metres through a camera estimated from the footage.
      speed = "~" + speed;
    }
    table.AddRow({BaseName(t.video_path), std::to_string(t.local_id), t.kind, FormatHms(t.start_ms),
                  FormatHms(t.end_ms), FormatDuration(t.DurationMs()), std::to_string(t.num_points),
                  FormatFixed(t.mean_width_px, 0) + "x" + FormatFixed(t.mean_height_px, 0), path, speed});
  }
  table.Print(ctx.out);
  ctx.out << tracks->size() << " track" << (tracks->size() == 1 ? "" : "s") << "\n";
  if (!estimated->empty()) ctx.out << "~: approximate metres, through a camera estimated from the footage\n";
  return kExitOk;
}

}  // namespace

CommandFn RegisterTracksCommand(CLI::App& app, CliContext& ctx) {
  auto o = std::make_shared<TracksCommandOptions>();
  CLI::App* sub = app.add_subcommand("tracks", "List the trajectories in the index");
  sub->footer(
      "Examples:\n  vidx tracks --video vtest.avi --min-duration 5\n  vidx tracks --from 0:30 --to 1:00 --json");
  AddDbOption(sub, &o->db_path);
  AddTrackQueryOptions(sub, &o->query);
  sub->add_flag("--json", o->json, "print JSON instead of a table");
  return [o, &ctx]() { return RunTracksCommand(*o, ctx); };
}

}  // namespace vidx
