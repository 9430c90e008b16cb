// Online action recognition along pedestrian tracks (thesis §4.4.3 and
// §5.3.2: "the distance measure is updated upon receiving new frames"), and
// the segments it produces: the indexer's half of chapter 4.
//
// For every track of a video, each sampled frame gives one feature image
// (§4.1) in the track's box, and a sliding window of `window_s` seconds every
// `stride_s` seconds is classified against the model's manifolds (4.10). A
// window is `standing` when the person neither moves nor shows motion, and
// `unknown` when its nearest class is too far (rejection) or too close to the
// runner-up (ambiguity). A window that spans a kinematic change point (a
// sudden change of the box velocity: a stop, a turn, a break into a run) is
// classified on the side of its centre only. Where the person stays in place
// (a still span), all the span's windows take one label, its commonest.
// Consecutive windows of one label merge into a segment, with hysteresis
// against flicker and a minimum duration.
//
// Frame rate: a model records the frame rate it was trained at
// (RecognizerOptions::fps); footage more than `max_fps_ratio` times faster is
// sampled down to about that rate (every k-th frame feeds the IIR filter and
// the feature images), because the motion trail of (4.1) and the frames per
// action cycle depend on it.
//
// The parts: recognizer/window_classifier.h (incremental window distances),
// recognizer/track_kinematics.h (change points, still spans) and
// recognizer/window_segments.h (windows to segments); the options are in
// recognizer/segmenter_options.h.
//
// No I/O. Not thread-safe; one TrackSegmenter per video. The WindowClassifier
// is immutable and may be shared by several threads.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "core/types.h"
#include "recognizer/feature_image.h"
#include "recognizer/segmenter_options.h"
#include "recognizer/track_kinematics.h"
#include "recognizer/window_classifier.h"
#include "recognizer/window_segments.h"

namespace vidx {

class TrackSegmenter {
 public:
  // `classifier` must outlive the segmenter. `tracks` are the video's tracks
  // with all their points (as the tracker returns them). `video_fps` > 0.
  TrackSegmenter(const WindowClassifier& classifier, const SegmenterOptions& options, const std::vector<Track>& tracks,
                 double video_fps);
  ~TrackSegmenter();

  // Every decoded frame in order (CV_8UC1 or CV_8UC3, one size).
  void AddFrame(const cv::Mat& frame, int64_t frame_index);
  // The last frame index any track needs; later frames may be skipped.
  int64_t last_needed_frame() const { return last_needed_frame_; }
  // Every k-th frame is used (1 = all).
  int frame_step() const { return step_; }
  // The rejection distance in force.
  double reject_distance() const { return reject_distance_; }

  // Closes every track and returns the segments of all tracks, ordered by
  // track then time. Call once, after the last AddFrame.
  std::vector<ActionSegment> Finish();
  // The windows of every track, after Finish (for inspection and tests).
  const std::map<int64_t, std::vector<WindowResult>>& windows() const { return windows_; }
  // The frame indices of every track's kinematic change points (known from
  // construction; empty when change_speed_h_s is 0), for inspection.
  std::map<int64_t, std::vector<int64_t>> change_frames() const;

 private:
  struct TrackState;
  // Classifies the last `size` feature frames of the track's ring.
  void ClassifyWindow(TrackState* track, int size);
  // The window's span, speeds, energies and orientation; `centre_energy`
  // is the mean energy over its central standing_window_s.
  WindowResult MeasureWindow(const TrackState& track, int first, int size, int from, int to,
                             double* centre_energy) const;
  // The window's label, distance, margin and score from its ranked labels.
  void LabelWindow(std::vector<RankedLabel> ranked, double centre_energy, WindowResult* w) const;
  void CloseTrack(TrackState* track);
  std::vector<ActionSegment> MakeSegments(const TrackState& track, const std::vector<WindowResult>& windows) const;

  const WindowClassifier& classifier_;
  SegmenterOptions options_;
  FeatureImageExtractor extractor_;
  int step_ = 1;
  double reject_distance_ = 0;  // options_.reject_distance, or the model's, or kDefaultRejectDistance.
  double travel_gate_ = 0;      // options_.travel_gate, or the model's when that is < 0.
  double sampled_fps_ = 0;
  int window_frames_ = 0;
  int stride_frames_ = 0;
  int64_t last_needed_frame_ = -1;
  std::vector<std::unique_ptr<TrackState>> tracks_;
  std::map<int64_t, std::vector<TrackState*>> starts_;  // First frame -> tracks starting there.
  std::vector<TrackState*> active_;
  std::map<int64_t, std::vector<WindowResult>> windows_;
  bool finished_ = false;
};

}  // namespace vidx
