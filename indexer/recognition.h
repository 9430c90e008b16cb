// Action recognition over one indexed video (thesis chapter 4 along the
// tracks of chapter 3): decodes the video again and feeds every pedestrian
// track's boxes to a TrackSegmenter (recognizer/track_segmenter.h), on frames
// scaled to SegmenterOptions::working_height lines. Used by
// the indexer after tracking, and by `vidx rescore` on stored tracks (no
// re-tracking).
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

// Segments of the pedestrian tracks of `tracks` in the video at `path`.
// `progress` (may be empty) receives the frames decoded so far. Fails when
// the video cannot be opened; a video that stops decoding early gives the
// segments of what decoded, with a warning. kAborted when `cancel` is set.
StatusOr<RecognitionResult> RecognizeVideoActions(const std::string& path, const std::vector<Track>& tracks,
                                                  const WindowClassifier& classifier, const SegmenterOptions& options,
                                                  const std::atomic<bool>* cancel = nullptr,
                                                  const std::function<void(int64_t)>& progress = {});

}  // namespace vidx
