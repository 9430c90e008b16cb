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
// Incremental distances. Magnitude normalisation (§4.2.1) divides a window's
// feature images x_t by s = sqrt(sum_t |x_t|^2 / T), and a point is
// p_t = Phi^T x_t / s - Phi^T mu (4.8). With a_t = Phi^T x_t and c = Phi^T mu,
// the dot product of the unit point p_t/|p_t| with every unit reference point
// u_j is (u_j . a_t / s - u_j . c) / |p_t|, and
// |p_t|^2 = |a_t|^2 / s^2 - 2 a_t . c / s + |c|^2. So each frame is projected
// and compared with every reference point ONCE, in each orientation (mirrored
// or not) the first window that needs it asks for (O(mn + Nm) for N reference
// points); a window then costs O(TN) scalar operations
// whatever the length of the track, and its distances are exactly those of
// ActionRecognizer on the same window's features.
//
// Frame rate: a model records the frame rate it was trained at
// (RecognizerOptions::fps); footage more than `max_fps_ratio` times faster is
// sampled down to about that rate (every k-th frame feeds the IIR filter and
// the feature images), because the motion trail of (4.1) and the frames per
// action cycle depend on it.
//
// No I/O. Not thread-safe; one TrackSegmenter per video. The WindowClassifier
// is immutable and may be shared by several threads.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <opencv2/core.hpp>

#include "core/status.h"
#include "core/types.h"
#include "recognizer/action_model.h"
#include "recognizer/classifier.h"
#include "recognizer/feature_image.h"

namespace vidx {

inline constexpr const char* kUnknownLabel = "unknown";
inline constexpr const char* kStandingLabel = "standing";
// Rejection distance for models that recommend none: window distances of
// mocap-trained models on the composite scenes lie at 1.2-2.1 (docs/RESULTS.md).
inline constexpr double kDefaultRejectDistance = 2.6;

struct SegmenterOptions {
  double window_s = 1.5;           // Sliding window length, s (about one action cycle, Table 4.1).
  double stride_s = 0.25;          // Time between window ends, s.
  double min_window_fraction = 0.6;  // A track shorter than a window is classified once if it spans this share of one.
  // Best distance (4.10) above this: `unknown` (rejection). Windows of the
  // composite scenes lie at 1.2-2.1 (p10-p90) and real vtest walkers about 2.3.
  double reject_distance = 0;      // 0: the model's recommendation (ActionModel::reject_distance), else kDefaultRejectDistance.
  // Relative margin (d2 - d1) / d2 below this: `unknown` (ambiguous); 0 = off
  // (on the composite scenes an ambiguous window's nearest label is mostly right).
  double min_margin = 0.0;
  int hysteresis_windows = 2;      // A label change needs this many consecutive windows of the new label.
  // Shorter segments are absorbed by their neighbours, s. Over the 20
  // composite sets (session 10, docs/RESULTS.md) 1.0 / 1.1 / 1.2-1.3 / 1.4
  // gave F1 0.846 / 0.850 / 0.851 / 0.830: a 1.1-s run piece at the start of
  // a walk is flicker, but the shortest real segments (a 1.4-s burst of
  // running, a 1.5-s walk back) must survive.
  double min_segment_s = 1.25;
  // `standing`: over the window's central standing_window_s, box speed below
  // standing_speed_h_s (person heights per s), mean feature-image value below
  // standing_energy and peak energy (the mean of each feature image's largest
  // standing_peak_share values: a waving hand lights only a few per cent of
  // the image) below standing_peak_energy.
  double standing_speed_h_s = 0.15;
  double standing_energy = 0.006;
  double standing_peak_share = 0.03;
  // 0.01: over the four composite sets 0.008 / 0.010 / 0.012 / 0.015 / 0.020
  // gave F1 0.797 / 0.799 / 0.797 / 0.786 / 0.781 (held bows and raised
  // arms were called standing at 0.02; docs/RESULTS.md).
  double standing_peak_energy = 0.01;
  double standing_window_s = 0.8;
  double height_window_s = 1.0;    // The feature box height is the median box height over this centred window, s.
  double max_fps_ratio = 1.5;      // Footage faster than this times the model's fps is sampled down.
  // A window slower than this times a label's slow (10th percentile) training
  // speed cannot be it; 0 = off. A slow, "sad" walk at 0.2 person heights per
  // s fell under walk's gate at 0.5 (0.5 x 0.44) but not walk-back's
  // (0.5 x 0.31), and was called walk-back: walk-back was found 38 times for
  // 20 over the 20 composite sets, its false positives at 0.2-0.3 heights per
  // s. Session 10, over those sets: 0.3 / 0.4 / 0.5 / 0.6 gave F1 0.849 /
  // 0.853 / 0.846 / 0.834 (with min_segment_s 1.25: 0.35 / 0.4 / 0.45 gave
  // 0.857 / 0.857 / 0.853; on eight fresh sets, 21-28, the pair gave 0.776
  // against 0.769). Session 8 had tried 0.3 with an older recipe: better on
  // the 4 development sets, worse on 8 held-out ones, where slow walks became
  // runs.
  double speed_gate = 0.4;
  double fast_speed_gate = 2.0;    // A window faster than this times a label's fast training speed ...
  double fast_speed_floor_h_s = 0.2;  // ... and faster than this (person heights per s) cannot be it.
  // Kinematic change points: where the box velocity over the next change_window_s
  // differs from that over the last change_window_s by at least change_speed_h_s
  // (person heights per s; a walker stopping, turning back or breaking into a
  // run), at most one per change_window_s. A window is cut at the change points
  // nearest its centre so that it sees one side only. 0 = off. Over the four
  // composite sets (docs/RESULTS.md) 0.3 / 0.5 / 0.8 / 1.0 / 1.3 gave segment
  // F1 0.752 / 0.767 / 0.781 / 0.775 / 0.764 against 0.766 without cuts.
  double change_speed_h_s = 0.8;
  double change_window_s = 0.5;
  // Still spans: where the box moves slower than still_speed_h_s (person
  // heights per s, over a centred standing_window_s) for at least still_min_s,
  // the person does one thing, and every window of the span takes the
  // span's label: `standing` when at least still_standing_share of its
  // windows are, else the commonest label of its other windows. A 1.5-s
  // window sees part of a gesture (a bow's bend, its held pose, its rise; a
  // wave's first raise of the arms); the span sees all of it. Spans longer
  // than still_max_s are cut into equal parts. 0 = off. With 0.2 and share
  // 0.3, composite F1 is 0.819 on the development sets 13-16 (0.784 without
  // still spans) and 0.789 on the held-out sets 5-12 (0.754); docs/RESULTS.md
  // has the sweeps.
  double still_speed_h_s = 0.2;
  double still_min_s = 1.0;
  double still_max_s = 8.0;
  double still_standing_share = 0.3;
  // A window travelling left is mirrored (direction.mirror_leftward) when it
  // travels the model's direction.min_travel_h (person heights) or moves
  // left at least this fast (person heights per s; 0 = the distance alone).
  // Training clips are 3 s long, so 0.5 heights there is 0.17 heights per s;
  // a slow walker at 0.25 heights per s covers only 0.38 in a 1.5-s window,
  // was left unmirrored, and was taken for walk-back or unknown.
  double mirror_min_speed_h_s = 0.17;

  template <typename V>
  void VisitFields(V& v) {
    v.Field("window_s", window_s, "sliding window length, s (about one action cycle, thesis Table 4.1)");
    v.Field("stride_s", stride_s, "time between consecutive windows, s");
    v.Field("min_window_fraction", min_window_fraction, "a track shorter than one window is classified once if it covers this share of a window");
    v.Field("reject_distance", reject_distance, "best manifold distance (4.10) above which a window is unknown, in [0, 4]; 0 = the model's recommended one (2.6 if it has none)");
    v.Field("min_margin", min_margin, "relative margin (d2-d1)/d2 over the runner-up below which a window is unknown");
    v.Field("hysteresis_windows", hysteresis_windows, "consecutive windows of a new label needed to change label");
    v.Field("min_segment_s", min_segment_s, "shortest segment kept, s; shorter ones join their neighbours");
    v.Field("standing_speed_h_s", standing_speed_h_s, "box speed in person heights per s below which (with low motion energy) a window's centre is standing");
    v.Field("standing_energy", standing_energy, "mean feature-image value below which (with low speed and peak energy) a window's centre is standing");
    v.Field("standing_peak_share", standing_peak_share, "share of a feature image's largest values whose mean is its peak energy, (0, 1]");
    v.Field("standing_peak_energy", standing_peak_energy, "peak energy below which (with low speed and energy) a window is standing");
    v.Field("standing_window_s", standing_window_s, "standing is judged on this central part of each window, s");
    v.Field("height_window_s", height_window_s, "the feature box height is the median box height over this centred window, s");
    v.Field("max_fps_ratio", max_fps_ratio, "footage faster than this times the model's training fps is sampled down to it");
    v.Field("speed_gate", speed_gate, "a window moving slower than this times a label's slow (10th percentile) training speed cannot have that label; 0 = off");
    v.Field("fast_speed_gate", fast_speed_gate, "a window moving faster than this times a label's fast (90th percentile) training speed, and faster than fast_speed_floor_h_s, cannot have that label (a walker is not bowing); 0 = off");
    v.Field("fast_speed_floor_h_s", fast_speed_floor_h_s, "speed in person heights per s below which the fast speed gate never rules a label out");
    v.Field("change_speed_h_s", change_speed_h_s, "a change of box velocity (person heights per s) between the change_window_s before and after a point above which the point is a kinematic change point; windows are cut at change points; 0 = off");
    v.Field("change_window_s", change_window_s, "time on each side of a point over which the velocity change is measured, s; also the least time between change points");
    v.Field("still_speed_h_s", still_speed_h_s, "where the box moves slower than this (person heights per s) for at least still_min_s, all windows of the still span take its commonest label; 0 = off");
    v.Field("still_min_s", still_min_s, "shortest still span labelled as a whole, s");
    v.Field("still_max_s", still_max_s, "longer still spans are cut into equal parts of at most this, s");
    v.Field("still_standing_share", still_standing_share, "a still span is standing when at least this share of its windows are standing, [0, 1]");
    v.Field("mirror_min_speed_h_s", mirror_min_speed_h_s, "a window travelling left at least this fast (person heights per s), or as far as the model's direction.min_travel_h, is mirrored; 0 = the distance alone");
  }
  Status Validate() const;
};

// The model's manifolds, unit-normalised and stacked for per-frame dot
// products (MD and MAD use the reference manifolds, MDA the centroids; only
// the model's primary classifier is evaluated). Immutable.
class WindowClassifier {
 public:
  explicit WindowClassifier(const ActionModel& model);

  const ActionModel& model() const { return model_; }
  ClassifierKind kind() const { return kind_; }
  int num_points() const { return static_cast<int>(units_.cols()); }
  // The 10th percentile of the travel speeds of a label's training samples,
  // person heights per s (< 0: unknown; e.g. a version-1 model).
  double SlowSpeed(const std::string& label) const;
  // The 90th percentile of the same speeds (< 0: unknown).
  double FastSpeed(const std::string& label) const;

  // Per frame: the projections of one size-normalised, stacked feature image
  // x (not magnitude-normalised), unmirrored and mirrored.
  struct FrameProjection {
    Eigen::VectorXf dots[2];   // u_j . a for every reference point j; [0] unmirrored, [1] mirrored.
    double aa[2] = {0, 0};     // |a|^2.
    double ac[2] = {0, 0};     // a . c.
    bool projected[2] = {false, false};  // Whether orientation [o] has been computed.
    double xx = 0;             // |x|^2.
    double energy = 0;         // Mean value of x.
  };
  // Both orientations (the mirrored one when the model mirrors leftward travel).
  FrameProjection ProjectFrame(const Eigen::VectorXf& x) const;
  // Neither orientation yet: |x|^2 and the energy only.
  FrameProjection Measure(const Eigen::VectorXf& x) const;
  // Computes orientation o (0 unmirrored, 1 mirrored) of `p` from the same x, if not yet done.
  void Project(const Eigen::VectorXf& x, int orientation, FrameProjection* p) const;
  // The orientations a window needs: bit 0 unmirrored, bit 1 mirrored.
  int OrientationsFor(bool mirrored) const;

  // Ranked labels (nearest first, ties by label order) of the window made of
  // `frames`, mirrored when `mirrored` (labels marked directional always use
  // the unmirrored projections). The frames must have the orientations
  // OrientationsFor(mirrored).
  std::vector<RankedLabel> Rank(const std::vector<const FrameProjection*>& frames, bool mirrored) const;

 private:
  ActionModel model_;
  ClassifierKind kind_;
  Eigen::MatrixXf basis_[2];        // Phi, and Phi with rows permuted so that Phi_m^T x = Phi^T mirror(x).
  Eigen::VectorXf c_;               // Phi^T mu.
  double cc_ = 0;                   // |c|^2.
  Eigen::MatrixXf units_;           // m x N unit points of every manifold, manifold after manifold.
  Eigen::VectorXf uc_;              // u_j . c.
  std::vector<int> manifold_start_; // First column of each manifold; one extra entry = N.
  std::vector<int> manifold_label_; // Label index of each manifold.
  std::vector<bool> directional_;   // Per label.
  int mirrored_orientations_ = 0;   // OrientationsFor(true): 2, plus 1 if a label is directional.
  std::map<std::string, double> slow_speed_;  // Per label.
  std::map<std::string, double> fast_speed_;  // Per label.
};

// One classified window of a track.
struct WindowResult {
  int64_t first_frame = 0;   // Video frame indices, inclusive.
  int64_t last_frame = 0;
  int first_point = 0;       // Indices into the track's points.
  int last_point = 0;
  std::string label;         // Model label, kUnknownLabel or kStandingLabel.
  std::string nearest;       // The model's nearest label (also for unknown/standing windows).
  double distance = 0;       // Best distance (4.10); 0 for standing windows.
  double margin = 0;         // d2 - d1.
  double score = 0;          // Confidence in [0, 1]: (d2 - d1) / d2, or 1 - peak_energy / standing_peak_energy.
  double energy = 0;         // Mean feature-image value.
  double peak_energy = 0;    // Over the central standing_window_s: mean of each feature image's largest standing_peak_share values.
  double centre_speed_h_s = 0;  // Box speed over the central standing_window_s, person heights per s.
  double speed_h_s = 0;      // Box speed, person heights per s.
  double travel_h = 0;       // Net horizontal travel over the window, person heights (+ = right).
  bool mirrored = false;     // The window was mirrored (travel to the left).
  std::vector<RankedLabel> candidates;  // Model labels that pass the kinematic gates, nearest first.
};

class TrackSegmenter {
 public:
  // `classifier` must outlive the segmenter. `tracks` are the video's tracks
  // with all their points (as the tracker returns them). `video_fps` > 0.
  TrackSegmenter(const WindowClassifier& classifier, const SegmenterOptions& options,
                 const std::vector<Track>& tracks, double video_fps);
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
  void ClassifyWindow(TrackState* track, int size);
  void CloseTrack(TrackState* track);
  std::vector<ActionSegment> MakeSegments(const TrackState& track,
                                          const std::vector<WindowResult>& windows) const;

  const WindowClassifier& classifier_;
  SegmenterOptions options_;
  FeatureImageExtractor extractor_;
  int step_ = 1;
  double reject_distance_ = 0;  // options_.reject_distance, or the model's, or kDefaultRejectDistance.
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

// Kinematic change points of a track (exposed for tests): the indices of the
// points where the velocity of the box's bottom centre over the next
// `window_s` differs from that over the last `window_s` by at least
// `min_change_h_s` person heights per s (`heights`: per point, px), local
// maxima at least `window_s` apart. Points within 80% of window_s of either
// end of the track are never change points.
std::vector<int> KinematicChangePoints(const Track& track, const std::vector<double>& heights,
                                       double window_s, double min_change_h_s);

// A still span of a track: its points first_point..last_point, inclusive.
struct StillSpan {
  int first_point = 0;
  int last_point = 0;
};

// The still spans of a track (exposed for tests): maximal runs of points
// whose box (bottom centre) moves slower than max_speed_h_s person heights
// per s (`heights`: per point, px) over a centred window of speed_window_s,
// lasting at least min_s; runs longer than max_s are cut into the fewest
// equal parts of at most max_s. None when max_speed_h_s is 0.
std::vector<StillSpan> FindStillSpans(const Track& track, const std::vector<double>& heights,
                                      double speed_window_s, double max_speed_h_s, double min_s, double max_s);

// Relabels the windows whose centre point lies in a still span (exposed for
// tests; window centre times from `track`): all `standing` when at least
// still_standing_share of them are standing, else all the commonest label of
// the others (ties: the higher mean score); each window's score becomes the
// share of the span's windows that had that label. A run of standing windows
// that owns at least still_min_s beside a part of at least still_min_s that
// is not (a person who stands, then waves) splits the span: the run stays
// standing and each side is judged alone. Windows that own less than
// still_min_s in all (as in SegmentsFromWindows: up to the midpoints with
// their neighbours) are left as they are. Windows are in time order.
void LabelStillSpans(const Track& track, const std::vector<StillSpan>& spans, const SegmenterOptions& options,
                     std::vector<WindowResult>* windows);

// Labels and windows into segments (exposed for tests): window labels are
// smoothed with hysteresis, each window owns the points between the
// midpoints of its neighbours' centres (the first and last reach the track's
// ends), runs of one label merge, and segments shorter than min_segment_s
// join the neighbour with the higher score.
std::vector<ActionSegment> SegmentsFromWindows(const Track& track, const std::vector<WindowResult>& windows,
                                               const SegmenterOptions& options);

}  // namespace vidx
