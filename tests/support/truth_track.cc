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

ActionSegment SyntheticSegment(const SyntheticVideo& video, int64_t track_local_id, const std::string& label,
                               int64_t start_frame, int64_t end_frame, double score) {
  ActionSegment s;
  s.track_local_id = track_local_id;
  s.label = label;
  s.start_frame = start_frame;
  s.end_frame = end_frame;
  s.start_ms = video.TimestampMs(start_frame);
  s.end_ms = video.TimestampMs(end_frame);
  s.score = score;
  return s;
}

}  // namespace vidx
