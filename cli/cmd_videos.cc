// vidx videos : what is in the index, one row per video.
#include <memory>

#include <nlohmann/json.hpp>

#include "cli/cli.h"
#include "cli/output.h"
#include "db/index_db.h"

namespace vidx {
namespace {

struct VideosCommandOptions {
  std::string db_path = "vidx.db";
  bool json = false;
  std::string status;  // Only videos with this status.
};

int RunVideosCommand(const VideosCommandOptions& o, CliContext& ctx) {
  if (!o.status.empty() && o.status != kVideoIndexed && o.status != kVideoPartial && o.status != kVideoFailed) {
    ctx.err << "vidx: --status must be indexed, partial or failed, got '" << o.status << "'\n";
    return kExitUsage;
  }
  auto db = OpenQueryIndex(o.db_path, ctx);
  if (!db.ok()) return ReportError(ctx, db.status());
  auto videos = (*db)->ListVideos();
  if (!videos.ok()) return ReportError(ctx, videos.status());

  std::vector<VideoRecord> shown;
  for (const VideoRecord& v : *videos) {
    if (o.status.empty() || v.status == o.status) shown.push_back(v);
  }
  if (o.json) {
    nlohmann::json j = nlohmann::json::array();
    for (const VideoRecord& v : shown) {
      j.push_back({{"id", v.id},
                   {"path", v.info.path},
                   {"status", v.status},
                   {"error", v.error},
                   {"frames", v.info.frame_count},
                   {"fps", v.info.fps},
                   {"width", v.info.width},
                   {"height", v.info.height},
                   {"duration_ms", v.info.duration_ms},
                   {"size_bytes", v.info.size_bytes},
                   {"fingerprint", v.info.fingerprint},
                   {"tracks", v.num_tracks},
                   {"indexed_at", v.indexed_at},
                   {"run_id", v.run_id},
                   {"shard", v.shard.empty() ? nlohmann::json(nullptr) : nlohmann::json(v.shard)},
                   {"shard_db", v.source_db.empty() ? nlohmann::json(nullptr) : nlohmann::json(v.source_db)},
                   {"shard_run_id", v.source_run_id > 0 ? nlohmann::json(v.source_run_id) : nlohmann::json(nullptr)},
                   {"camera_id", v.camera_id ? nlohmann::json(*v.camera_id) : nlohmann::json(nullptr)}});
    }
    ctx.out << j.dump(2) << std::endl;
    return kExitOk;
  }
  if (shown.empty()) {
    ctx.out << "No videos" << (o.status.empty() ? "" : " with status " + o.status) << " in " << o.db_path << ".\n";
    return kExitOk;
  }
  Table table({"ID", "STATUS", "DURATION", "FRAMES", "SIZE", "TRACKS", "INDEXED (UTC)", "PATH"});
  for (size_t c : {0, 2, 3, 5}) table.RightAlign(c);
  int problems = 0;
  for (const VideoRecord& v : shown) {
    table.AddRow({std::to_string(v.id), v.status, v.status == kVideoFailed ? "-" : FormatHms(v.info.duration_ms),
                  std::to_string(v.info.frame_count),
                  v.info.width > 0 ? std::to_string(v.info.width) + "x" + std::to_string(v.info.height) : "-",
                  std::to_string(v.num_tracks), v.indexed_at.substr(0, 19), v.info.path});
    problems += !v.error.empty();
  }
  table.Print(ctx.out);
  if (problems) {
    ctx.out << "\n";
    for (const VideoRecord& v : shown) {
      if (!v.error.empty()) ctx.out << v.status << " " << v.info.path << ": " << v.error << "\n";
    }
  }
  return kExitOk;
}

}  // namespace

CommandFn RegisterVideosCommand(CLI::App& app, CliContext& ctx) {
  auto o = std::make_shared<VideosCommandOptions>();
  CLI::App* sub = app.add_subcommand("videos", "List the indexed videos with their status");
  AddDbOption(sub, &o->db_path);
  sub->add_option("--status", o->status, "only videos with this status: indexed, partial or failed");
  sub->add_flag("--json", o->json, "print JSON instead of a table");
  return [o, &ctx]() { return RunVideosCommand(*o, ctx); };
}

}  // namespace vidx
