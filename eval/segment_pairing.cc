#include "eval/segment_pairing.h"

namespace vidx {
namespace {

// Sets *person to the key of the largest value; false (nothing set) when no
// value is positive.
bool MostVoted(const std::map<int64_t, double>& votes, int64_t* person) {
  double best = 0;
  for (const auto& [candidate, v] : votes) {
    if (v > best) {
      best = v;
      *person = candidate;
    }
  }
  return best > 0;
}

}  // namespace

const char* SegmentPairingName(SegmentPairing pairing) {
  return pairing == SegmentPairing::kTrack ? "track" : "segment";
}

StatusOr<SegmentPairing> ParseSegmentPairing(const std::string& name) {
  for (SegmentPairing p : {SegmentPairing::kSegment, SegmentPairing::kTrack}) {
    if (name == SegmentPairingName(p)) return p;
  }
  return Status::InvalidArgument("unknown pairing '" + name + "' (segment or track)");
}

TrackPersonPairing::TrackPersonPairing(const std::vector<Track>& tracks, const std::vector<MotBox>& gt_boxes,
                                       SegmentPairing pairing, double min_iou) {
  std::multimap<int64_t, const MotBox*> gt_by_frame;  // 0-based frame -> box
  for (const MotBox& b : gt_boxes) gt_by_frame.emplace(b.frame - 1, &b);
  for (const Track& t : tracks) {
    std::map<int64_t, double> votes;  // person -> sum of IoU over shared frames
    for (const TrackPoint& p : t.points) {
      auto range = gt_by_frame.equal_range(p.frame_index);
      for (auto it = range.first; it != range.second; ++it) {
        const double iou = IoU(p.box, it->second->box);
        if (iou < min_iou) continue;
        votes[it->second->id] += iou;
        if (pairing == SegmentPairing::kSegment) votes_by_frame_[t.local_id][p.frame_index][it->second->id] = iou;
      }
    }
    int64_t person = 0;
    if (MostVoted(votes, &person)) person_of_track_[t.local_id] = person;
  }
}

int64_t TrackPersonPairing::PersonOf(int64_t track_local_id, int64_t start_frame, int64_t end_frame) const {
  auto it = person_of_track_.find(track_local_id);
  const int64_t whole = it != person_of_track_.end() ? it->second : -track_local_id;
  auto frames = votes_by_frame_.find(track_local_id);
  if (frames == votes_by_frame_.end()) return whole;
  std::map<int64_t, double> votes;
  for (auto f = frames->second.lower_bound(start_frame); f != frames->second.end() && f->first <= end_frame; ++f) {
    for (const auto& [person, iou] : f->second) votes[person] += iou;
  }
  int64_t person = whole;
  MostVoted(votes, &person);
  return person;
}

}  // namespace vidx
