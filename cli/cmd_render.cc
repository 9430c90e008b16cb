// vidx render VIDEO -o out.mp4 : the footage with boxes, identities, trails
// and action labels drawn, for review and for showing others.
#include <cstdio>
#include <memory>

#include "analytics/render.h"
#include "cli/cli.h"
#include "cli/output.h"

namespace vidx {
namespace {

struct RenderCliOptions {
  std::string db_path = "vidx.db";
  std::string video;
  std::string output;
  std::string from;
  std::string to;
  int64_t track = 0;  // 0: everyone.
  RenderOptions render;
  bool force = false;
};

int RunRender(RenderCliOptions o, CliContext& ctx) {
  for (auto [text, slot] : {std::pair{o.from, &o.render.from_ms}, std::pair{o.to, &o.render.to_ms}}) {
    if (text.empty()) continue;
    auto ms = ParseTimeMs(text);
    if (!ms.ok()) return ReportError(ctx, ms.status());
    *slot = *ms;
  }
  if (o.track > 0) o.render.track_local_id = o.track;
  Status valid = o.render.Validate();
  if (!valid.ok()) return ReportError(ctx, valid);
  auto target = CheckOutputForIndex(o.output, o.db_path, o.force);
  if (!target.ok()) return ReportError(ctx, target.status());
  if (target->in_place) {
    return ReportError(
        ctx, Status::InvalidArgument("will not write " + o.output + ": a video is written to a regular file"));
  }
  auto db = OpenQueryIndex(o.db_path, ctx);
  if (!db.ok()) return ReportError(ctx, db.status());
  auto ids = (*db)->ResolveVideos(o.video);
  if (!ids.ok()) return ReportError(ctx, ids.status());
  if (ids->size() != 1) {
    return ReportError(
        ctx, Status::InvalidArgument(ids->empty() ? "no indexed video matches '" + o.video + "'"
                                                  : "'" + o.video + "' matches several videos; give more of its path"));
  }
  auto videos = (*db)->ListVideos();
  if (!videos.ok()) return ReportError(ctx, videos.status());
  const VideoRecord* video = nullptr;
  for (const VideoRecord& v : *videos) {
    if (v.id == (*ids)[0]) video = &v;
  }
  if (!video) return ReportError(ctx, Status::NotFound("the video is no longer in the index"));
  auto tmp = CreateTempBeside(target->path, ".partial.mp4");
  if (!tmp.ok()) return ReportError(ctx, tmp.status());
  InterruptScope interrupt;
  auto frames = RenderTracksVideo(db->get(), *video, o.render, *tmp, interrupt.flag());
  if (!frames.ok()) {
    std::remove(tmp->c_str());
    if (frames.status().code() == Status::Code::kAborted) return kExitInterrupted;
    return ReportError(ctx, frames.status());
  }
  Status renamed = ReplaceWithTemp(*tmp, target->path);
  if (!renamed.ok()) return ReportError(ctx, renamed);
  ctx.out << "Wrote " << o.output << ": " << *frames << " frames of " << BaseName(video->info.path) << "\n";
  return kExitOk;
}

}  // namespace

CommandFn RegisterRenderCommand(CLI::App& app, CliContext& ctx) {
  auto o = std::make_shared<RenderCliOptions>();
  CLI::App* sub =
      app.add_subcommand("render", "Write the footage with boxes, identities, trails and actions drawn (.mp4)");
  sub->footer(
      "Examples:\n  vidx render vtest.avi -o vtest-tracks.mp4\n  vidx render vtest.avi --track 7 --from 0:20 --to 0:45 "
      "-o person7.mp4");
  sub->add_option("video", o->video, "the video: its id, path or file name")->required();
  sub->add_option("-o,--output", o->output, "video file to write (.mp4)")->required();
  AddForceFlag(sub, &o->force);
  AddDbOption(sub, &o->db_path);
  sub->add_option("--from", o->from, "start at this time (s, MM:SS or HH:MM:SS.mmm)")->check(TimeValue());
  sub->add_option("--to", o->to, "stop at this time")->check(TimeValue());
  sub->add_option("--track", o->track, "draw only this person (the track id of `vidx tracks`)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--trail", o->render.trail_s, "length of the foot-point trail, seconds")
      ->capture_default_str()
      ->check(FiniteNumber());
  return [o, &ctx]() { return RunRender(*o, ctx); };
}

}  // namespace vidx
