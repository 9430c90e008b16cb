#include "indexer/recognition.h"

#include <algorithm>

#include "indexer/video_source.h"
#include "tracker/tracker.h"

namespace vidx {
namespace {

// The pedestrians of `tracks` with their boxes in the pixels of frames scaled
// by (sx, sy) (image velocities too; ground ones stay in m/s).
std::vector<Track> ScaledPedestrians(const std::vector<Track>& tracks, double sx, double sy) {
  std::vector<Track> out;
  for (const Track& t : tracks) {
    if (t.kind != kTrackKindPedestrian || t.points.empty()) continue;
    out.push_back(t);
    if (sx == 1 && sy == 1) continue;
    for (TrackPoint& p : out.back().points) {
      p.box = {p.box.x * sx, p.box.y * sy, p.box.w * sx, p.box.h * sy};
      if (!p.world_x_m) {
        p.velocity_x *= sx;
        p.velocity_y *= sy;
      }
    }
  }
  return out;
}

// The frame size recognition works at: options.working_height lines, square
// pixels; the video's own size when that is 0 or the same.
cv::Size RecognitionSize(const SegmenterOptions& options, const VideoInfo& info) {
  if (options.working_height <= 0 || info.height <= 0) return {info.width, info.height};
  return WorkingSize(options.working_height, info.width, info.height, info.pixel_aspect);
}

}  // namespace

StatusOr<RecognitionResult> RecognizeVideoActions(const std::string& path, const std::vector<Track>& tracks,
                                                  const WindowClassifier& classifier, const SegmenterOptions& options,
                                                  const std::atomic<bool>* cancel,
                                                  const std::function<void(int64_t)>& progress) {
  VIDX_RETURN_IF_ERROR(options.Validate());
  RecognitionResult result;
  const bool any = std::any_of(tracks.begin(), tracks.end(),
                               [](const Track& t) { return t.kind == kTrackKindPedestrian && !t.points.empty(); });
  if (!any) return result;
  VIDX_ASSIGN_OR_RETURN(std::unique_ptr<VideoSource> source, VideoSource::Open(path, {kPipelineDecodeAheadFrames}));
  const VideoInfo& info = source->info();
  const double fps = info.fps > 0 ? info.fps : 25.0;
  const cv::Size size = RecognitionSize(options, info);
  const bool scaled = size != cv::Size(info.width, info.height);
  const std::vector<Track> pedestrians = ScaledPedestrians(tracks, scaled ? 1.0 * size.width / info.width : 1.0,
                                                           scaled ? 1.0 * size.height / info.height : 1.0);
  TrackSegmenter segmenter(classifier, options, pedestrians, fps);
  DecodedFrame frame;
  cv::Mat scratch, working;
  const int64_t last = segmenter.last_needed_frame();
  int64_t decoded = 0;
  while (decoded <= last && source->Read(&frame)) {
    if (cancel && cancel->load()) return Status::Aborted("recognition interrupted");
    if (scaled) ResizeToWorking(frame.bgr, size, &scratch, &working);
    segmenter.AddFrame(scaled ? working : frame.bgr, frame.index);
    ++decoded;
    if (progress && decoded % 16 == 0) progress(decoded);
  }
  if (progress) progress(decoded);
  if (decoded <= last) {
    result.warning = "decoding stopped at frame " + std::to_string(decoded) + " before the tracks' last frame " +
                     std::to_string(last) + "; actions recognised in what decoded";
  }
  result.frames_decoded = decoded;
  result.segments = segmenter.Finish();
  return result;
}

}  // namespace vidx
