#include "indexer/recognition.h"

#include "indexer/video_source.h"

namespace vidx {

StatusOr<RecognitionResult> RecognizeVideoActions(const std::string& path, const std::vector<Track>& tracks,
                                                  const WindowClassifier& classifier, const SegmenterOptions& options,
                                                  const std::atomic<bool>* cancel,
                                                  const std::function<void(int64_t)>& progress) {
  VIDX_RETURN_IF_ERROR(options.Validate());
  RecognitionResult result;
  std::vector<Track> pedestrians;
  for (const Track& t : tracks) {
    if (t.kind == kTrackKindPedestrian && !t.points.empty()) pedestrians.push_back(t);
  }
  if (pedestrians.empty()) return result;
  VIDX_ASSIGN_OR_RETURN(std::unique_ptr<VideoSource> source, VideoSource::Open(path, {kPipelineDecodeAheadFrames}));
  const double fps = source->info().fps > 0 ? source->info().fps : 25.0;
  TrackSegmenter segmenter(classifier, options, pedestrians, fps);
  DecodedFrame frame;
  const int64_t last = segmenter.last_needed_frame();
  int64_t decoded = 0;
  while (decoded <= last && source->Read(&frame)) {
    if (cancel && cancel->load()) return Status::Aborted("recognition interrupted");
    segmenter.AddFrame(frame.bgr, frame.index);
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
