// The whole-body tracker of thesis chapter 3, as one object fed frame by frame.
//
// Levels (thesis Figure 3.2): image level (background subtraction, §3.1) ->
// blob level (extraction §3.2.1 and the blob graph §3.2.2) -> pedestrian level
// (§3.3). Each level is its own class in this folder; Tracker wires them.
//
// Contract:
//  - Frames arrive in increasing frame_index order, all of one size, CV_8UC3 BGR.
//  - Each frame is scaled once to the working size (TrackerOptions::
//    working_height lines, square pixels); every level works there. Tracks and
//    events come back in the frames' own pixels.
//  - The options' seconds and person heights become frames and pixels at the
//    end of the training period, from the working size and the frame interval
//    of the training frames' timestamps (tracker_params.h).
//  - Causal: the output for frame i depends only on frames <= i, except that
//    with background.replay_training_frames (the default) the output of the
//    training period's frames depends on the whole training period (the
//    background is learned from it first, then those frames are replayed).
//    Tracks shorter than min_track_s are dropped at Finish().
//  - No I/O: the tracker never touches files, SQLite or the terminal.
//  - Not thread-safe; one Tracker per video. Independent Trackers may run in
//    parallel threads.
#pragma once

#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/status.h"
#include "core/types.h"
#include "tracker/camera.h"
#include "tracker/scene.h"
#include "tracker/self_calibration.h"
#include "tracker/tracker_options.h"

namespace vidx {

struct TrackingResult {
  std::vector<Track> tracks;      // Finished tracks, local ids 1..n, ordered by first frame.
                                  // Kind per TrackerOptions::output / pedestrian.kind.
  std::vector<BlobEvent> events;  // Split/merge/appear/vanish events, ordered by frame.
  Summary summary;                // Counters: frames, blobs, events, graph bound hits, ...
  // With TrackerSetup::collect_people: blobs that held exactly one person
  // wholly in view, their head and foot rows from the silhouette, in
  // working-frame pixels (for self-calibration).
  std::vector<PersonObservation> people;
  cv::Size working_size;  // The frame the tracker worked on.
  // Per track: the running id Tracker::TakeGrowth() reported it under.
  std::vector<int64_t> running_ids;
};

// What a track gained since the last Tracker::TakeGrowth(), for consumers that
// follow the tracks while they grow (recognition in the same decode).
struct TrackGrowth {
  int64_t running_id = 0;          // Stable while tracking; TrackingResult::running_ids maps it.
  std::string kind;                // As Track::kind.
  std::vector<TrackPoint> points;  // The new points, in the video's pixels.
  bool closed = false;             // No point will follow.
};

// Data about the scene that is not a tunable option: a calibrated camera
// (e.g. Camera::FromTsaiXml of the file given to `vidx index --camera`) and
// scene knowledge (§3.4). Without a camera here, TrackerOptions::camera is
// used when its height_m > 0; without any camera the 2d2d model runs.
// The camera may be calibrated at another size of the same display aspect; it
// is scaled to the working size. Scene knowledge is in the video's pixels.
struct TrackerSetup {
  std::optional<Camera> camera;
  std::optional<SceneKnowledge> scene;
  double pixel_aspect = 1.0;    // Sample aspect ratio of the video's pixels (width / height).
  bool collect_people = false;  // Fill TrackingResult::people.
  // Fraction of a collected person's silhouette pixels left above the head
  // row and below the foot row: stray pixels and the tips of shadows do not
  // move them as they move the box's edges.
  double people_trim_fraction = 0.02;
  // When it becomes true the tracker stops learning or replaying its training
  // period and ignores further frames (the caller is abandoning the video).
  const std::atomic<bool>* cancel = nullptr;
};

// The working frame size for a video of width x height pixels of the given
// sample aspect ratio: working_height lines (or the video's own) with square pixels.
cv::Size WorkingSize(const TrackerOptions& options, int width_px, int height_px, double pixel_aspect);
// The same for `working_height` lines (0 = the video's own), e.g. recognition's.
cv::Size WorkingSize(int working_height, int width_px, int height_px, double pixel_aspect);

// Scales a frame to `size` (e.g. WorkingSize's). Shrinking averages by the
// largest whole factor that divides both sides (INTER_AREA's fast path) and
// interpolates the rest bilinearly; enlarging is bilinear. `scratch` holds the
// intermediate frame between calls.
void ResizeToWorking(const cv::Mat& src, cv::Size size, cv::Mat* scratch, cv::Mat* dst);

// Checks that a video of width x height can be tracked with this setup: the
// options are valid and a calibrated camera has the video's display aspect.
Status ValidateTrackerSetup(const TrackerOptions& options, const TrackerSetup& setup, int width_px, int height_px);

class Tracker {
 public:
  explicit Tracker(const TrackerOptions& options);
  // Throws CheckError if ValidateTrackerSetup would fail for the first frame.
  Tracker(const TrackerOptions& options, const TrackerSetup& setup);
  ~Tracker();
  Tracker(const Tracker&) = delete;
  Tracker& operator=(const Tracker&) = delete;

  // Feeds one decoded frame. `timestamp_ms` is the stream's presentation time.
  void ProcessFrame(const cv::Mat& bgr, int64_t frame_index, double timestamp_ms);

  // The points added and the tracks closed since the last call. A track's
  // points are final once reported (tracks shorter than the minimum are still
  // dropped at Finish()).
  std::vector<TrackGrowth> TakeGrowth();
  // The last frame whose output is out (-1 during the training period): every
  // point of frames up to it has been added.
  int64_t last_output_frame() const;
  // The last frame fed, scaled to the working size, or null when it did not
  // need scaling (it was that size already). Valid until the next ProcessFrame.
  const cv::Mat* scaled_frame() const;

  // Ends the video: closes open tracks, drops those shorter than the minimum
  // and returns everything. The tracker cannot be fed after this.
  TrackingResult Finish();

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vidx
