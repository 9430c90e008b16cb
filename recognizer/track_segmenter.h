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
// The tracks may be known in advance (stored tracks) or arrive while they grow
// (the tracker's, during the same decode); the segments are the same when each
// frame is fed once ReadyFor() says so.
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
  // with all their points (as the tracker returns them), all closed.
  // `video_fps` > 0.
  TrackSegmenter(const WindowClassifier& classifier, const SegmenterOptions& options, const std::vector<Track>& tracks,
                 double video_fps);
  // For tracks that arrive while they grow (AddTrackPoints), e.g. from the
  // tracker during the same decode.
  TrackSegmenter(const WindowClassifier& classifier, const SegmenterOptions& options, double video_fps);
  ~TrackSegmenter();

  // Appends `points` (in the frames' pixels, increasing frame order) to track
  // `id`; a new id starts a track. `closed`: no point will follow. The points
  // of a frame come before that frame is fed.
  void AddTrackPoints(int64_t id, const std::vector<TrackPoint>& points, bool closed);
  // Whether every point at `frame_index` has the later points its feature box
  // height looks at (height_window_s): the frame's features are then those
  // the finished tracks give. A frame fed earlier uses the points known.
  bool ReadyFor(int64_t frame_index) const;
  // Every decoded frame in order (CV_8UC1 or CV_8UC3, one size).
  void AddFrame(const cv::Mat& frame, int64_t frame_index);
  // The frames AddFrame uses (frame_index % frame_step() == 0).
  bool Uses(int64_t frame_index) const { return frame_index % step_ == 0; }
  // The last frame index any track added so far needs (frames after it change nothing).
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
  // Feature frames held for all tracks (for tests of the memory bound).
  size_t stored_features() const;
  // The frame indices of the kinematic change points of every closed track
  // (empty when change_speed_h_s is 0), for inspection.
  std::map<int64_t, std::vector<int64_t>> change_frames() const;

 private:
  struct TrackState;
  // The feature frames of a finished track into windows, as a ring of
  // window_frames_ sliding over them every stride_frames_ would classify them.
  void ClassifyTrack(TrackState* track);
  // Slides the window on to feature frame `end` (exclusive), classifying
  // every stride, and drops the frames left behind.
  void SlideWindows(TrackState* track, int end);
  // For an open track: slides the window over the frames whose windows'
  // change points are final.
  void ClassifySettledWindows(TrackState* track);
  // Classifies the feature frames [first, last] (numbered from the track's first).
  void ClassifyWindow(TrackState* track, int first, int last);
  // The window's span, speeds, energies and orientation; `centre_energy`
  // is the mean energy over its central standing_window_s.
  WindowResult MeasureWindow(const TrackState& track, int first, int last, int from, int to,
                             double* centre_energy) const;
  // The window's label, distance, margin and score from its ranked labels.
  void LabelWindow(std::vector<RankedLabel> ranked, double centre_energy, WindowResult* w) const;
  // A closed track's heights, change points and still spans.
  void Settle(TrackState* track) const;
  // The feature frame of `track` at `frame_index`, if it has a point there.
  void ExtractFeature(TrackState* track, int64_t frame_index);
  // Windows and segments of a track whose points are all fed; frees its features.
  void FinishTrack(TrackState* track);

  const WindowClassifier& classifier_;
  SegmenterOptions options_;
  FeatureImageExtractor extractor_;
  int step_ = 1;
  double reject_distance_ = 0;  // options_.reject_distance, or the model's, or kDefaultRejectDistance.
  double travel_gate_ = 0;      // options_.travel_gate, or the model's when that is < 0.
  double sampled_fps_ = 0;
  int window_frames_ = 0;
  int stride_frames_ = 0;
  int height_half_ = 0;  // Points on each side of the feature box height's median.
  int64_t last_needed_frame_ = -1;
  std::map<int64_t, std::unique_ptr<TrackState>> tracks_;
  std::vector<TrackState*> active_;  // Tracks with points still to feed, by first frame.
  std::map<int64_t, std::vector<WindowResult>> windows_;
  std::vector<ActionSegment> segments_;
  bool finished_ = false;
};

}  // namespace vidx
