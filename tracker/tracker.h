// The whole-body tracker of thesis chapter 3, as one object fed frame by frame.
//
// Levels (thesis Figure 3.2): image level (background subtraction, §3.1) ->
// blob level (extraction §3.2.1 and the blob graph §3.2.2) -> pedestrian level
// (§3.3). Each level is its own class in this folder; Tracker wires them.
//
// Contract:
//  - Frames arrive in increasing frame_index order, all of one size, CV_8UC3 BGR.
//  - Causal: the output for frame i depends only on frames <= i.
//  - No I/O: the tracker never touches files, SQLite or the terminal.
//  - Not thread-safe; one Tracker per video. Independent Trackers may run in
//    parallel threads.
#pragma once

#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "core/status.h"
#include "core/types.h"
#include "tracker/tracker_options.h"

namespace vidx {

struct TrackingResult {
  std::vector<Track> tracks;         // Finished tracks, local ids 1..n, ordered by first frame.
  std::vector<BlobEvent> events;     // Split/merge/appear/vanish events, ordered by frame.
  Summary summary;                   // Counters: frames, blobs, events, graph bound hits, ...
};

class Tracker {
 public:
  explicit Tracker(const TrackerOptions& options);
  ~Tracker();
  Tracker(const Tracker&) = delete;
  Tracker& operator=(const Tracker&) = delete;

  // Feeds one decoded frame. `timestamp_ms` is the stream's presentation time.
  void ProcessFrame(const cv::Mat& bgr, int64_t frame_index, double timestamp_ms);

  // Ends the video: closes open tracks, drops those shorter than the minimum
  // and returns everything. The tracker cannot be fed after this.
  TrackingResult Finish();

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vidx
