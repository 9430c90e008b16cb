// vidx export tracks : trajectories as CSV, MOTChallenge text or JSON.
#include <fstream>
#include <memory>
#include <set>

#include <nlohmann/json.hpp>

#include "cli/cli.h"
#include "cli/output.h"
#include "cli/track_query.h"

namespace vidx {
namespace {

struct ExportTracksOptions {
  std::string db_path = "vidx.db";
  TrackQueryOptions query;
  std::string format = "csv";
  std::string output;  // Empty or "-": standard output.
};

std::string Num(double v, int decimals) { return FormatFixed(v, decimals); }
std::string OptNum(const std::optional<double>& v, int decimals) { return v ? FormatFixed(*v, decimals) : ""; }

Status ExportTracks(IndexDb* db, const ExportTracksOptions& o, std::ostream& out) {
  VIDX_ASSIGN_OR_RETURN(TrackFilter filter, BuildTrackFilter(db, o.query));
  VIDX_ASSIGN_OR_RETURN(std::vector<TrackRecord> tracks, db->ListTracks(filter));
  if (o.format == "mot") {
    std::set<int64_t> videos;
    for (const TrackRecord& t : tracks) videos.insert(t.video_id);
    if (videos.size() > 1) {
      return Status::InvalidArgument("the MOT format holds one video and " + std::to_string(videos.size()) +
                                     " match; choose one with --video");
    }
    // MOTChallenge: frame (1-based), id, left, top, width, height, conf, x, y, z.
    struct Row {
      int64_t frame, id;
      BoxPx box;
      double conf;
    };
    std::vector<Row> rows;
    for (const TrackRecord& t : tracks) {
      VIDX_ASSIGN_OR_RETURN(auto points, db->LoadTrackPoints(t.id));
      for (const TrackPoint& p : points) rows.push_back({p.frame_index + 1, t.local_id, p.box, p.covered_fraction});
    }
    std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) {
      return a.frame != b.frame ? a.frame < b.frame : a.id < b.id;
    });
    for (const Row& r : rows) {
      out << r.frame << ',' << r.id << ',' << Num(r.box.x, 2) << ',' << Num(r.box.y, 2) << ',' << Num(r.box.w, 2)
          << ',' << Num(r.box.h, 2) << ',' << Num(r.conf, 3) << ",-1,-1,-1\n";
    }
  } else if (o.format == "csv") {
    WriteCsvRow(out, {"video", "track", "kind", "frame", "time_ms", "x_px", "y_px", "w_px", "h_px", "world_x_m",
                      "world_y_m", "vx", "vy", "covered"});
    for (const TrackRecord& t : tracks) {
      VIDX_ASSIGN_OR_RETURN(auto points, db->LoadTrackPoints(t.id));
      for (const TrackPoint& p : points) {
        WriteCsvRow(out, {t.video_path, std::to_string(t.local_id), t.kind, std::to_string(p.frame_index),
                          Num(p.timestamp_ms, 1), Num(p.box.x, 2), Num(p.box.y, 2), Num(p.box.w, 2), Num(p.box.h, 2),
                          OptNum(p.world_x_m, 3), OptNum(p.world_y_m, 3), Num(p.velocity_x, 3),
                          Num(p.velocity_y, 3), Num(p.covered_fraction, 3)});
      }
    }
  } else {
    nlohmann::json j = nlohmann::json::array();
    for (const TrackRecord& t : tracks) {
      VIDX_ASSIGN_OR_RETURN(auto points, db->LoadTrackPoints(t.id));
      nlohmann::json jt = {{"video", t.video_path}, {"track", t.local_id},   {"kind", t.kind},
                           {"start_ms", t.start_ms}, {"end_ms", t.end_ms}, {"points", nlohmann::json::array()}};
      for (const TrackPoint& p : points) {
        nlohmann::json jp = {{"frame", p.frame_index}, {"time_ms", p.timestamp_ms},
                             {"box", {p.box.x, p.box.y, p.box.w, p.box.h}}, {"velocity", {p.velocity_x, p.velocity_y}},
                             {"covered", p.covered_fraction}};
        if (p.world_x_m && p.world_y_m) jp["world_m"] = {*p.world_x_m, *p.world_y_m};
        jt["points"].push_back(std::move(jp));
      }
      j.push_back(std::move(jt));
    }
    out << j.dump(1) << "\n";
  }
  return Status::Ok();
}

int RunExportTracks(const ExportTracksOptions& o, CliContext& ctx) {
  Status valid = ValidateTrackQuery(o.query);
  if (!valid.ok()) return ReportError(ctx, valid);
  auto db = IndexDb::Open(o.db_path, IndexDb::Mode::kReadOnly);
  if (!db.ok()) return ReportError(ctx, db.status());
  if (o.output.empty() || o.output == "-") {
    Status s = ExportTracks(db->get(), o, ctx.out);
    return s.ok() ? kExitOk : ReportError(ctx, s);
  }
  // Write beside the target and rename, so an existing file is never left half-written.
  const std::string tmp = o.output + ".partial";
  {
    std::ofstream file(tmp);
    if (!file) return ReportError(ctx, Status::IoError("cannot write " + o.output));
    Status s = ExportTracks(db->get(), o, file);
    file.close();
    if (!s.ok() || !file) {
      std::remove(tmp.c_str());
      return ReportError(ctx, s.ok() ? Status::IoError("writing " + o.output + " failed") : s);
    }
  }
  if (std::rename(tmp.c_str(), o.output.c_str()) != 0) {
    std::remove(tmp.c_str());
    return ReportError(ctx, Status::IoError("cannot write " + o.output));
  }
  ctx.err << "wrote " << o.output << "\n";
  return kExitOk;
}

}  // namespace

CommandFn RegisterExportCommand(CLI::App& app, CliContext& ctx) {
  CLI::App* sub = app.add_subcommand("export", "Export trajectories for other tools");
  sub->require_subcommand(1);
  auto o = std::make_shared<ExportTracksOptions>();
  CLI::App* tracks = sub->add_subcommand("tracks", "Export track points as CSV, MOTChallenge text or JSON");
  tracks->footer(
      "MOT columns: frame (1-based), id, left, top, width, height, confidence (covered fraction), -1, -1, -1.\n"
      "Example:\n  vidx export tracks --video vtest.avi --format mot -o vtest.mot.txt");
  AddDbOption(tracks, &o->db_path);
  AddTrackQueryOptions(tracks, &o->query);
  tracks->add_option("--format", o->format, "csv, mot or json")
      ->check(CLI::IsMember({"csv", "mot", "json"}))
      ->capture_default_str();
  tracks->add_option("-o,--output", o->output, "write to this file instead of standard output");
  return [o, tracks, &ctx]() {
    if (tracks->parsed()) return RunExportTracks(*o, ctx);
    return kExitUsage;
  };
}

}  // namespace vidx
