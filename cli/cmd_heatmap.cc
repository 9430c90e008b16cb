// vidx heatmap : where people were (or how fast they went), over the video's
// empty background, with a colour scale and the zones drawn.
#include <memory>

#include "analytics/pictures.h"
#include "cli/cli.h"
#include "cli/output.h"
#include "cli/track_query.h"

namespace vidx {
namespace {

struct HeatmapCliOptions {
  std::string db_path = "vidx.db";
  TrackQueryOptions query;
  std::string zones_file;
  std::string measure = "presence";
  HeatmapOptions heatmap;
  std::string output = "heatmap.png";
  bool force = false;
  int background_frames = 25;
};

// The one video a picture shows: --video, or the index's only video.
StatusOr<VideoRecord> PictureVideo(IndexDb* db, TrackFilter* filter) {
  VIDX_ASSIGN_OR_RETURN(const std::vector<VideoRecord> videos, db->ListVideos());
  if (filter->video_ids.empty() && videos.size() == 1) filter->video_ids = {videos[0].id};
  if (filter->video_ids.size() != 1)
    return Status::InvalidArgument("a picture shows one video; choose it with --video");
  for (const VideoRecord& v : videos) {
    if (v.id == filter->video_ids[0]) return v;
  }
  return Status::NotFound("the video is no longer in the index");
}

int RunHeatmap(const HeatmapCliOptions& o, CliContext& ctx) {
  Status valid = ValidateTrackQuery(o.query);
  if (valid.ok()) valid = o.heatmap.Validate();
  if (!valid.ok()) return ReportError(ctx, valid);
  valid = CheckPictureName(o.output);
  if (!valid.ok()) return ReportError(ctx, valid);
  std::optional<PlaceSet> places;
  if (!o.zones_file.empty()) {
    auto read = ReadPlacesFile(o.zones_file);
    if (!read.ok()) return ReportError(ctx, read.status());
    places = std::move(*read);
  }
  auto target = CheckOutputForIndex(o.output, o.db_path, o.force);
  if (!target.ok()) return ReportError(ctx, target.status());
  auto db = OpenQueryIndex(o.db_path, ctx);
  if (!db.ok()) return ReportError(ctx, db.status());
  auto filter = BuildPeopleFilter(db->get(), o.query);
  if (!filter.ok()) return ReportError(ctx, filter.status());
  auto video = PictureVideo(db->get(), &*filter);
  if (!video.ok()) return ReportError(ctx, video.status());
  auto paths = (*db)->LoadTrackPaths(*filter);
  if (!paths.ok()) return ReportError(ctx, paths.status());
  auto camera = LoadVideoCamera(db->get(), *video);
  if (!camera.ok()) return ReportError(ctx, camera.status());
  auto background = MedianBackground(video->info.path, o.background_frames);
  if (!background.ok()) return ReportError(ctx, background.status());
  HeatmapOptions h = o.heatmap;
  h.measure = o.measure == "speed" ? HeatmapMeasure::kMeanSpeed : HeatmapMeasure::kPresence;
  bool places_drawn = true;
  auto draw_places = [&](cv::Mat* canvas) { places_drawn = DrawPlaces(*places, *camera, canvas); };
  const std::string caption = BaseName(video->info.path) + ": " + std::to_string(paths->size()) + " people, " +
                              (h.measure == HeatmapMeasure::kPresence ? "where they were" : "how fast they went");
  cv::Mat picture = RenderHeatmap(*background, *paths, h, *camera ? "m/s" : "px/s", caption,
                                  places ? std::function<void(cv::Mat*)>(draw_places) : nullptr);
  if (!places_drawn) {
    ctx.err << "vidx: " << o.zones_file << " is in ground metres and " << BaseName(video->info.path)
            << " has no camera: its places are not drawn\n";
  }
  const Status written = WritePicture(*target, o.output, picture);
  if (!written.ok()) return ReportError(ctx, written);
  ctx.err << "wrote " << o.output << " (" << paths->size() << " tracks)\n";
  return kExitOk;
}

}  // namespace

CommandFn RegisterHeatmapCommand(CLI::App& app, CliContext& ctx) {
  auto o = std::make_shared<HeatmapCliOptions>();
  CLI::App* sub =
      app.add_subcommand("heatmap", "Picture where people were (or their mean speed) over the background (PNG)");
  sub->footer("Example:\n  vidx heatmap --video vtest.avi --zones samples/pets-places.geojson -o heatmap.png");
  AddDbOption(sub, &o->db_path);
  AddTrackQueryOptions(sub, &o->query);
  sub->add_option("--zones", o->zones_file, "zones file (GeoJSON) to draw")->check(ReadableFile());
  sub->add_option("--measure", o->measure, "presence (time spent per cell) or speed (mean speed per cell)")
      ->capture_default_str()
      ->check(CLI::IsMember({"presence", "speed"}));
  sub->add_option("--cell", o->heatmap.cell_frame_w, "cell side, fraction of the frame width")
      ->capture_default_str()
      ->check(FiniteNumber());
  sub->add_option("--blur", o->heatmap.blur_cells, "smoothing, Gaussian sigma in cells")
      ->capture_default_str()
      ->check(FiniteNumber());
  sub->add_option("--opacity", o->heatmap.opacity, "opacity of the colour where the measure is highest, 0..1")
      ->capture_default_str()
      ->check(FiniteNumber());
  sub->add_option("-o,--output", o->output, "picture to write (.png or .jpg)")->capture_default_str();
  AddForceFlag(sub, &o->force);
  return [o, &ctx]() { return RunHeatmap(*o, ctx); };
}

}  // namespace vidx
