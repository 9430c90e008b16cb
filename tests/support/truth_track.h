// The ground truth of a synthetic video (synthetic_scene.h) as a track, for
// tests that store it in an index instead of tracking the video.
#pragma once

#include <cstdint>
#include <string>

#include "core/types.h"
#include "tests/support/synthetic_scene.h"

namespace vidx {

// Figure `figure_id` as a track of `kind` (local id = figure_id): its boxes
// and timestamps, no world positions.
Track SyntheticTruthTrack(const SyntheticVideo& video, int64_t figure_id, const std::string& kind);

// A segment of track `track_local_id` labelled `label` over frames
// [start_frame, end_frame], its times those of `video`'s frames.
ActionSegment SyntheticSegment(const SyntheticVideo& video, int64_t track_local_id, const std::string& label,
                               int64_t start_frame, int64_t end_frame, double score);

}  // namespace vidx
