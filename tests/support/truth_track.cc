#include "tests/support/truth_track.h"

namespace vidx {

Track SyntheticTruthTrack(const SyntheticVideo& video, int64_t figure_id, const std::string& kind) {
  Track track;
  track.local_id = figure_id;
  track.kind = kind;
  for (const SyntheticTruth& t : video.truth) {
    if (t.id != figure_id) continue;
    TrackPoint p;
    p.frame_index = t.frame_index;
    p.timestamp_ms = video.TimestampMs(t.frame_index);
    p.box = t.box;
    track.points.push_back(p);
  }
  return track;
}

}  // namespace vidx
