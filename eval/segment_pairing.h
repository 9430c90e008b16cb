// Which ground-truth person a found action segment belongs to, for `vidx
// eval segments`: the found tracks are numbered by the tracker, the ground
// truth by its annotators, so each track is paired with the person whose
// boxes it overlaps (box IoU >= min_iou) most, summed over the frames they
// share. Several track fragments may pair with one person.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/status.h"
#include "core/types.h"
#include "eval/mot_metrics.h"

namespace vidx {

// How a found segment gets its person.
enum class SegmentPairing {
  // The person its track's boxes overlap most during the segment's own
  // frames (as spatio-temporal action detection matches tubes); the whole
  // track's person when they overlap no one then.
  kSegment,
  // The person the whole track overlaps most, so that a segment after an
  // identity switch is charged to the track's first person.
  kTrack,
};

// "segment" or "track".
const char* SegmentPairingName(SegmentPairing pairing);
// The pairing named `name`; kInvalidArgument listing the names otherwise.
StatusOr<SegmentPairing> ParseSegmentPairing(const std::string& name);

class TrackPersonPairing {
 public:
  // `tracks`: the found tracks with their points (frame_index 0-based);
  // `gt_boxes`: the people's MOT boxes (frame 1-based).
  TrackPersonPairing(const std::vector<Track>& tracks, const std::vector<MotBox>& gt_boxes, SegmentPairing pairing,
                     double min_iou = 0.5);

  // Tracks paired with a person.
  size_t NumPairedTracks() const { return person_of_track_.size(); }
  // The ground-truth person id of the segment's frames of track
  // `track_local_id`, or -track_local_id when the track overlaps no one
  // (so that the segment matches no ground truth).
  int64_t PersonOf(int64_t track_local_id, int64_t start_frame, int64_t end_frame) const;

 private:
  std::map<int64_t, int64_t> person_of_track_;  // track -> person over the whole track
  // kSegment: track -> frame -> person -> IoU of the overlaps >= min_iou.
  std::map<int64_t, std::map<int64_t, std::map<int64_t, double>>> votes_by_frame_;
};

}  // namespace vidx
