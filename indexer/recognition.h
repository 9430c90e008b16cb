// Action recognition over one indexed video (thesis chapter 4 along the
// tracks of chapter 3): every pedestrian track's boxes feed a TrackSegmenter
// (recognizer/track_segmenter.h), on frames scaled to
// SegmenterOptions::working_height lines. The indexer recognises in the
// tracking pass's own decode (ActionsWhileTracking); `vidx rescore` decodes
// the video again along stored tracks (RecognizeVideoActions, no re-tracking).
// Both give the same segments for the same tracks.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/status.h"
#include "core/types.h"
#include "recognizer/track_segmenter.h"
#include "tracker/tracker.h"

namespace vidx {

// The model the indexer recognises with, shared by all workers.
struct ActionModelSetup {
  std::shared_ptr<const WindowClassifier> classifier;  // Null: no recognition.
  std::optional<int64_t> model_id;                     // Its id in the index.
  std::string description;                             // For messages, e.g. "default v1 (id 1)".
};

struct RecognitionResult {
  std::vector<ActionSegment> segments;
  int64_t frames_decoded = 0;
  std::string warning;  // Set when decoding stopped before the tracks' last frame.
};

// Recognition during tracking, from the same decoded frames. Each frame waits,
// at the recognition size in gray, until the tracker's tracks around it are
// final (TrackSegmenter::ReadyFor: the tracker has output it and every track
// there has the later points its height looks at), so the segments are those
// of RecognizeVideoActions on the finished tracks. At most `max_lag_s` seconds
// of frames wait (the tracker's training period and the height window); a
// frame pushed out earlier is recognised with the points known, and the
// result says how many were. `threaded`: the segmenter runs in a thread of
// its own, a few frames behind the tracker (the same segments).
class ActionsWhileTracking {
 public:
  // `options` must be valid; `info` is the video's (size, pixel aspect, fps).
  ActionsWhileTracking(const WindowClassifier& classifier, const SegmenterOptions& options, const VideoInfo& info,
                       double max_lag_s, bool threaded = false);
  ~ActionsWhileTracking();
  // After tracker->ProcessFrame(frame.bgr, ...): takes what the tracker's
  // tracks gained and feeds the frames that are ready.
  void AddFrame(const cv::Mat& bgr, int64_t frame_index, Tracker* tracker);
  // After tracker->Finish() gave `tracking`: the segments of its pedestrian
  // tracks, under their final ids. Rethrows what the worker thread threw.
  RecognitionResult Finish(const TrackingResult& tracking);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Segments of the pedestrian tracks of `tracks` in the video at `path`.
// `progress` (may be empty) receives the frames decoded so far. Fails when
// the video cannot be opened; a video that stops decoding early gives the
// segments of what decoded, with a warning. kAborted when `cancel` is set.
StatusOr<RecognitionResult> RecognizeVideoActions(const std::string& path, const std::vector<Track>& tracks,
                                                  const WindowClassifier& classifier, const SegmenterOptions& options,
                                                  const std::atomic<bool>* cancel = nullptr,
                                                  const std::function<void(int64_t)>& progress = {});

}  // namespace vidx
