#include "recognizer/track_segmenter.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <iterator>
#include <vector>

#include "core/check.h"
#include "recognizer/normalization.h"

namespace vidx {
namespace {

// The mean of the largest `share` of the values of x (at least one value):
// a waving hand lights a few per cent of the feature image, which the mean
// over the whole image hides.
double PeakEnergy(const Eigen::VectorXf& x, double share) {
  const int n = static_cast<int>(x.size());
  if (n == 0) return 0;
  const int k = std::clamp(static_cast<int>(std::lround(share * n)), 1, n);
  std::vector<float> v(x.data(), x.data() + n);
  std::nth_element(v.begin(), v.begin() + (n - k), v.end());
  double sum = 0;
  for (int i = n - k; i < n; ++i) sum += v[i];
  return sum / k;
}

// The feature box height of point i of `points`: the median box height over
// the points at most `half` away, steadier than one frame's box (arms,
// shadows, partial blobs). `window` is scratch.
double MedianHeightAt(const std::vector<TrackPoint>& points, int i, int half, std::vector<double>* window) {
  const int n = static_cast<int>(points.size());
  window->clear();
  for (int j = std::max(0, i - half); j <= std::min(n - 1, i + half); ++j) window->push_back(points[j].box.h);
  std::nth_element(window->begin(), window->begin() + window->size() / 2, window->end());
  return (*window)[window->size() / 2];
}

// MedianHeightAt of every point of `track`.
std::vector<double> MedianHeights(const Track& track, int half) {
  const int n = static_cast<int>(track.points.size());
  std::vector<double> heights(n);
  std::vector<double> window;
  for (int i = 0; i < n; ++i) heights[i] = MedianHeightAt(track.points, i, half, &window);
  return heights;
}

// One sampled frame of a track: its feature image and what the window tests need.
struct FeatureFrame {
  int point = 0;
  double height = 0;  // The feature box height, px.
  Eigen::VectorXf x;  // The size-normalised, stacked feature image.
  WindowClassifier::FrameProjection projection;
  double peak = 0;  // Mean of the largest standing_peak_share of the feature image's values.
};
using FeatureRing = std::deque<FeatureFrame>;

// Narrows the window [first, last] of `ring` to [*from, *to], the part
// between the kinematic change points (ascending point indices) nearest the
// window's centre, so that the window sees one side of each change only.
void KeepCentreSide(const FeatureRing& ring, const std::vector<int>& changes, int first, int last, int* from, int* to) {
  *from = first;
  *to = last;
  if (changes.empty()) return;
  const int size = last - first + 1;
  const int centre_point = ring[first + (size - 1) / 2].point;
  auto next = std::upper_bound(changes.begin(), changes.end(), centre_point);
  if (next != changes.begin() && *std::prev(next) > ring[first].point) {
    while (ring[*from].point < *std::prev(next)) ++*from;
  }
  if (next != changes.end() && *next <= ring[last].point) {
    while (ring[*to].point >= *next) --*to;
  }
}

// The box speed between ring entries i and j, person heights (`height` px) per s; 0 over no time.
double BoxSpeedHS(const std::vector<TrackPoint>& points, const FeatureRing& ring, int i, int j, double height) {
  const TrackPoint& a = points[ring[i].point];
  const TrackPoint& b = points[ring[j].point];
  const double dt_s = (b.timestamp_ms - a.timestamp_ms) / 1000.0;
  const double travel_px = std::hypot(b.box.CenterX() - a.box.CenterX(), b.box.Bottom() - a.box.Bottom());
  return dt_s > 0 ? travel_px / height / dt_s : 0.0;
}

// The ground speed between ring entries i and j in person heights
// (`person_height_m`) per s; 0 without ground positions or time.
double GroundSpeedHS(const std::vector<TrackPoint>& points, const FeatureRing& ring, int i, int j,
                     double person_height_m) {
  const TrackPoint& a = points[ring[i].point];
  const TrackPoint& b = points[ring[j].point];
  const double dt_s = (b.timestamp_ms - a.timestamp_ms) / 1000.0;
  if (!a.world_x_m || !a.world_y_m || !b.world_x_m || !b.world_y_m || !(dt_s > 0)) return 0.0;
  const double travel_m = std::hypot(*b.world_x_m - *a.world_x_m, *b.world_y_m - *a.world_y_m);
  return std::isfinite(travel_m) ? travel_m / person_height_m / dt_s : 0.0;
}

// The travel gate: the window travels slower than travel_gate times the
// label's fast (90th percentile) training speed.
bool TravelGated(const WindowClassifier& classifier, double travel_gate, const WindowResult& w, const RankedLabel& r) {
  const double fast = classifier.FastSpeed(r.label);
  return travel_gate > 0 && fast > 0 && w.travel_h_s < travel_gate * fast;
}

// Kinematic gates: a label whose training samples all moved much faster than
// the window (e.g. run for a stroll) is not a candidate, nor one whose
// samples all moved much slower (e.g. bow for a walker):
//   out if  v < speed_gate * v_10(label)  or  v > max(floor, fast_speed_gate * v_90(label)),
// and, with a travel gate g, if the window's travel speed t < g * v_90(label).
void ApplySpeedGates(const WindowClassifier& classifier, const SegmenterOptions& options, double travel_gate,
                     const WindowResult& w, std::vector<RankedLabel>* ranked) {
  const double speed_h_s = w.speed_h_s;
  auto gated = [&](const RankedLabel& r) {
    const double slow = classifier.SlowSpeed(r.label);
    const double fast = classifier.FastSpeed(r.label);
    if (options.speed_gate > 0 && slow > 0 && speed_h_s < options.speed_gate * slow) return true;
    if (TravelGated(classifier, travel_gate, w, r)) return true;
    return options.fast_speed_gate > 0 && fast >= 0 &&
           speed_h_s > std::max(options.fast_speed_floor_h_s, options.fast_speed_gate * fast);
  };
  ranked->erase(std::remove_if(ranked->begin(), ranked->end(), gated), ranked->end());
}

// An open track's feature frames wait for its end to be classified, unless
// more than this many pile up: then the windows whose change points are
// already final are classified and their frames dropped (bounded memory for
// people who stay in view for hours).
constexpr size_t kMaxPendingFeatures = 600;

// The last point of a growing track whose kinematic change status
// (KinematicChangePoints with `window_ms`, heights over `height_half` points
// on each side) no later point can alter; -1 if none.
int LastSettledPoint(const std::vector<TrackPoint>& p, double window_ms, int height_half) {
  const int m = static_cast<int>(p.size()) - 1;
  int j = m;  // The last point less than window_ms after i.
  for (int i = m; i >= 0; --i) {
    while (j > i && p[j].timestamp_ms - p[i].timestamp_ms >= window_ms) --j;
    // Every change value the peak test at i reads (points up to j) has its
    // median height and the end of its own window known.
    if (j <= m - height_half && p[m].timestamp_ms > p[j].timestamp_ms + window_ms) return i;
  }
  return -1;
}

}  // namespace

struct TrackSegmenter::TrackState {
  Track track;                   // The points so far; local_id is the segmenter's track id.
  bool closed = false;           // No point will follow.
  std::vector<double> heights;   // Feature box height per point, px (once closed).
  std::vector<int> changes;      // Kinematic change points (point indices), ascending (once closed).
  std::vector<StillSpan> spans;  // Still spans, ascending (once closed).
  size_t cursor = 0;             // Next point to look at.
  // One per sampled frame with a point: features[i] is feature frame
  // feature_base + i; those no window to come reaches are dropped.
  FeatureRing features;
  int feature_base = 0;
  int next_feature = 0;                          // The next feature frame to slide the window onto.
  int since_window = 0;                          // Feature frames since the last window was classified.
  size_t classify_beyond = kMaxPendingFeatures;  // Pending frames that make an open track classify.
  std::vector<WindowResult> windows;
};

TrackSegmenter::TrackSegmenter(const WindowClassifier& classifier, const SegmenterOptions& options, double video_fps)
    : classifier_(classifier),
      options_(options),
      extractor_(classifier.model().options.feature, NormalizedSize(classifier.model().options.normalization)) {
  const Status status = options.Validate();
  VIDX_CHECK(status.ok()) << status.ToString();
  VIDX_CHECK(video_fps > 0) << "video fps must be > 0";
  const double model_fps = classifier_.model().options.fps;
  if (model_fps > 0 && video_fps > options_.max_fps_ratio * model_fps) {
    step_ = std::max(1, static_cast<int>(std::lround(video_fps / model_fps)));
  }
  sampled_fps_ = video_fps / step_;
  const double recommended = classifier_.model().reject_distance;
  reject_distance_ = options_.reject_distance > 0 ? options_.reject_distance
                     : recommended > 0            ? recommended
                                                  : kDefaultRejectDistance;
  travel_gate_ = options_.travel_gate >= 0 ? options_.travel_gate : classifier_.model().options.travel_gate;
  window_frames_ = std::max(2, static_cast<int>(std::lround(options_.window_s * sampled_fps_)));
  stride_frames_ = std::max(1, static_cast<int>(std::lround(options_.stride_s * sampled_fps_)));
  height_half_ = static_cast<int>(std::lround(0.5 * options_.height_window_s * video_fps));
}

TrackSegmenter::TrackSegmenter(const WindowClassifier& classifier, const SegmenterOptions& options,
                               const std::vector<Track>& tracks, double video_fps)
    : TrackSegmenter(classifier, options, video_fps) {
  for (const Track& track : tracks) AddTrackPoints(track.local_id, track.points, true);
}

TrackSegmenter::~TrackSegmenter() = default;

void TrackSegmenter::AddTrackPoints(int64_t id, const std::vector<TrackPoint>& points, bool closed) {
  VIDX_CHECK(!finished_) << "AddTrackPoints after Finish";
  auto it = tracks_.find(id);
  if (it == tracks_.end()) {
    if (points.empty()) return;
    auto state = std::make_unique<TrackState>();
    state->track.local_id = id;
    state->track.kind = kTrackKindPedestrian;
    TrackState* t = state.get();
    it = tracks_.emplace(id, std::move(state)).first;
    const auto later = [](const TrackState* a, const TrackState* b) {
      return a->track.FirstFrame() < b->track.FirstFrame();
    };
    t->track.points = points;
    active_.insert(std::upper_bound(active_.begin(), active_.end(), t, later), t);
  } else {
    VIDX_CHECK(!it->second->closed) << "points added to closed track " << id;
    it->second->track.points.insert(it->second->track.points.end(), points.begin(), points.end());
  }
  TrackState* t = it->second.get();
  if (!t->track.points.empty()) last_needed_frame_ = std::max(last_needed_frame_, t->track.LastFrame());
  if (closed) {
    t->closed = true;
    Settle(t);
  }
}

void TrackSegmenter::Settle(TrackState* t) const {
  t->heights = MedianHeights(t->track, height_half_);
  if (options_.change_speed_h_s > 0) {
    t->changes = KinematicChangePoints(t->track, t->heights, options_.change_window_s, options_.change_speed_h_s);
  }
  t->spans = FindStillSpans(t->track, t->heights, options_.standing_window_s, options_.still_speed_h_s,
                            options_.still_min_s, options_.still_max_s);
}

bool TrackSegmenter::ReadyFor(int64_t frame_index) const {
  for (const TrackState* t : active_) {
    if (t->track.FirstFrame() > frame_index) break;
    if (t->closed) continue;
    const std::vector<TrackPoint>& points = t->track.points;
    auto at = std::lower_bound(points.begin(), points.end(), frame_index,
                               [](const TrackPoint& p, int64_t f) { return p.frame_index < f; });
    if (at == points.end()) return false;  // Its point at frame_index is yet to come.
    if (points.end() - at <= height_half_) return false;
  }
  return true;
}

size_t TrackSegmenter::stored_features() const {
  size_t n = 0;
  for (const auto& [id, t] : tracks_) n += t->features.size();
  return n;
}

std::map<int64_t, std::vector<int64_t>> TrackSegmenter::change_frames() const {
  std::map<int64_t, std::vector<int64_t>> frames;
  for (const auto& [id, t] : tracks_) {
    if (!t->closed) continue;
    std::vector<int64_t>& out = frames[id];
    for (int point : t->changes) out.push_back(t->track.points[point].frame_index);
  }
  return frames;
}

void TrackSegmenter::AddFrame(const cv::Mat& frame, int64_t frame_index) {
  VIDX_CHECK(!finished_) << "AddFrame after Finish";
  if (!Uses(frame_index)) return;
  extractor_.Update(frame);
  for (TrackState* t : active_) {
    if (t->track.FirstFrame() > frame_index) break;
    ExtractFeature(t, frame_index);
  }
  // Tracks that have ended.
  auto ended = [&](TrackState* t) {
    if (!t->closed || t->track.LastFrame() > frame_index) return false;
    FinishTrack(t);
    return true;
  };
  active_.erase(std::remove_if(active_.begin(), active_.end(), ended), active_.end());
}

void TrackSegmenter::ExtractFeature(TrackState* t, int64_t frame_index) {
  const std::vector<TrackPoint>& points = t->track.points;
  while (t->cursor < points.size() && points[t->cursor].frame_index < frame_index) ++t->cursor;
  if (t->cursor >= points.size() || points[t->cursor].frame_index != frame_index) return;
  const int point = static_cast<int>(t->cursor);
  std::vector<double> window;
  const double height = t->closed ? t->heights[point] : MedianHeightAt(points, point, height_half_, &window);
  if (!extractor_.ready() || !(height >= 2)) return;
  // Size-normalised as it is cut (§4.2.1; the extractor was made with the size).
  const Eigen::VectorXf x = StackColumns(extractor_.Extract(points[point].box, height));
  // The standing test looks at the motion channel (the first plane).
  // Projected lazily, in the orientations its windows need (ClassifyWindow).
  const NormalizationOptions& norm = classifier_.model().options.normalization;
  t->features.push_back(FeatureFrame{point, height, x, classifier_.Measure(x),
                                     PeakEnergy(x.head(norm.PixelCount()), options_.standing_peak_share)});
  // A closed track's change points are final: its windows slide on at once.
  if (t->closed) {
    SlideWindows(t, t->feature_base + static_cast<int>(t->features.size()));
  } else if (t->features.size() > t->classify_beyond) {
    ClassifySettledWindows(t);
    // Half as many again before the next try, should few windows have settled.
    t->classify_beyond = std::max(kMaxPendingFeatures, t->features.size() + kMaxPendingFeatures / 2);
  }
}

void TrackSegmenter::ClassifySettledWindows(TrackState* t) {
  // The change points of the track so far agree with the finished track's up
  // to the last settled point, and a window only looks at those inside it.
  const std::vector<double> heights = MedianHeights(t->track, height_half_);
  int settled = static_cast<int>(t->track.points.size()) - 1;
  if (options_.change_speed_h_s > 0) {
    t->changes = KinematicChangePoints(t->track, heights, options_.change_window_s, options_.change_speed_h_s);
    settled = LastSettledPoint(t->track.points, 1000.0 * options_.change_window_s, height_half_);
  }
  const int stored = t->feature_base + static_cast<int>(t->features.size());
  int end = t->next_feature;
  while (end < stored && t->features[end - t->feature_base].point <= settled) ++end;
  SlideWindows(t, end);
}

void TrackSegmenter::SlideWindows(TrackState* t, int end) {
  for (; t->next_feature < end; ++t->next_feature) {
    const int k = t->next_feature;
    ++t->since_window;
    const int first = k - window_frames_ + 1;
    if (first >= 0 && (t->windows.empty() || t->since_window >= stride_frames_)) {
      ClassifyWindow(t, first, k);
      t->since_window = 0;
    }
    // Frames that no later window (nor the track's tail window) reaches.
    while (t->feature_base < first) {
      t->features.pop_front();
      ++t->feature_base;
    }
  }
}

void TrackSegmenter::ClassifyTrack(TrackState* t) {
  const int n = t->feature_base + static_cast<int>(t->features.size());
  SlideWindows(t, n);
  // The track's tail (or its only window, if the track is shorter than one).
  const int needed = static_cast<int>(std::ceil(options_.min_window_fraction * window_frames_));
  const int have = std::min(n, window_frames_);
  if (have > 0 && (t->windows.empty() ? have >= std::max(1, needed) : 2 * t->since_window >= stride_frames_)) {
    ClassifyWindow(t, n - have, n - 1);
  }
}

void TrackSegmenter::ClassifyWindow(TrackState* t, int first_feature, int last_feature) {
  const int first = first_feature - t->feature_base, last = last_feature - t->feature_base;
  int from = first, to = last;
  KeepCentreSide(t->features, t->changes, first, last, &from, &to);
  double centre_energy = 0;
  WindowResult w = MeasureWindow(*t, first, last, from, to, &centre_energy);
  // Projected lazily: only the orientations this window needs.
  std::vector<const WindowClassifier::FrameProjection*> frames;
  const int orientations = classifier_.OrientationsFor(w.mirrored);
  for (int i = from; i <= to; ++i) {
    FeatureFrame& e = t->features[i];
    for (int o = 0; o < 2; ++o) {
      if (orientations & (1 << o)) classifier_.Project(e.x, o, &e.projection);
    }
    frames.push_back(&e.projection);
  }
  LabelWindow(classifier_.Rank(frames, w.mirrored), centre_energy, &w);
  t->windows.push_back(std::move(w));
}

WindowResult TrackSegmenter::MeasureWindow(const TrackState& t, int first, int last, int from, int to,
                                           double* centre_energy) const {
  const std::vector<TrackPoint>& points = t.track.points;
  const FeatureRing& ring = t.features;
  const int size = last - first + 1;
  std::vector<BoxPx> boxes;
  std::vector<double> heights;
  double energy = 0;
  for (int i = from; i <= to; ++i) {
    const FeatureFrame& e = ring[i];
    boxes.push_back(points[e.point].box);
    energy += e.projection.energy;
    heights.push_back(e.height);
  }
  energy /= static_cast<double>(to - from + 1);
  std::nth_element(heights.begin(), heights.begin() + heights.size() / 2, heights.end());
  const double height = heights[heights.size() / 2];

  WindowResult w;
  w.first_point = ring[first].point;
  w.last_point = ring[last].point;
  w.first_frame = points[w.first_point].frame_index;
  w.last_frame = points[w.last_point].frame_index;
  w.energy = energy;
  w.speed_h_s = BoxSpeedHS(points, ring, from, to, height);
  w.travel_h_s = std::max(w.speed_h_s, GroundSpeedHS(points, ring, from, to, options_.person_height_m));
  // Standing is judged on the window's centre (the frames the window owns
  // in SegmentsFromWindows), not on its whole length: a 2-s halt between
  // walks has few windows that are still from end to end.
  const int centre_frames =
      std::clamp(static_cast<int>(std::lround(options_.standing_window_s * sampled_fps_)), 2, size);
  const int c0 = first + (size - centre_frames) / 2, c1 = c0 + centre_frames - 1;
  *centre_energy = 0;
  for (int i = c0; i <= c1; ++i) {
    *centre_energy += ring[i].projection.energy;
    w.peak_energy += ring[i].peak;
  }
  *centre_energy /= centre_frames;
  w.peak_energy /= centre_frames;
  w.centre_speed_h_s = BoxSpeedHS(points, ring, c0, c1, height);

  // A window travelling left is mirrored (far enough, or fast enough).
  const DirectionOptions& direction = classifier_.model().options.direction;
  w.travel_h = NetTravelH(boxes, height);
  const double duration_s = (points[ring[to].point].timestamp_ms - points[ring[from].point].timestamp_ms) / 1000.0;
  const bool leftward_fast = options_.mirror_min_speed_h_s > 0 && duration_s > 0 && w.travel_h < 0 &&
                             -w.travel_h / duration_s >= options_.mirror_min_speed_h_s;
  w.mirrored = direction.mirror_leftward && (TravelDirectionOf(w.travel_h, direction) < 0 || leftward_fast);
  return w;
}

void TrackSegmenter::LabelWindow(std::vector<RankedLabel> ranked, double centre_energy, WindowResult* w) const {
  w->nearest = ranked.front().label;
  // Too slow for every label the model knows (a walk/run model, a person
  // who stands and shifts or talks): standing, whatever the motion energy.
  double slowest_gate_h_s = 0;  // The least travel speed that would pass the travel gate of some label.
  const bool too_slow_for_all =
      travel_gate_ > 0 && std::all_of(ranked.begin(), ranked.end(), [&](const RankedLabel& r) {
        slowest_gate_h_s = slowest_gate_h_s > 0
                               ? std::min(slowest_gate_h_s, travel_gate_ * classifier_.FastSpeed(r.label))
                               : travel_gate_ * classifier_.FastSpeed(r.label);
        return TravelGated(classifier_, travel_gate_, *w, r);
      });
  ApplySpeedGates(classifier_, options_, travel_gate_, *w, &ranked);
  if (!ranked.empty()) {
    const double d1 = ranked.front().distance;
    const double d2 = ranked.size() > 1 ? ranked[1].distance : reject_distance_;
    w->distance = d1;
    w->margin = d2 - d1;
    w->score = d2 > 0 ? std::clamp((d2 - d1) / d2, 0.0, 1.0) : 0.0;
  }
  w->candidates = ranked;
  if (too_slow_for_all ||
      (w->centre_speed_h_s < options_.standing_speed_h_s && centre_energy < options_.standing_energy &&
       w->peak_energy < options_.standing_peak_energy)) {
    w->label = kStandingLabel;
    w->score = too_slow_for_all                    ? 1.0 - w->travel_h_s / slowest_gate_h_s
               : options_.standing_peak_energy > 0 ? 1.0 - w->peak_energy / options_.standing_peak_energy
                                                   : 1.0;
  } else if (ranked.empty() || w->distance > reject_distance_ || w->score < options_.min_margin) {
    w->label = kUnknownLabel;
  } else {
    w->label = ranked.front().label;
  }
}

void TrackSegmenter::FinishTrack(TrackState* t) {
  if (!t->closed) {
    t->closed = true;
    Settle(t);
  }
  ClassifyTrack(t);
  t->features = FeatureRing();
  LabelStillSpans(t->track, t->spans, options_, &t->windows);
  std::vector<ActionSegment> s = SegmentsFromWindows(t->track, t->windows, options_);
  segments_.insert(segments_.end(), s.begin(), s.end());
  windows_[t->track.local_id] = std::move(t->windows);
}

std::vector<ActionSegment> TrackSegmenter::Finish() {
  VIDX_CHECK(!finished_) << "Finish called twice";
  finished_ = true;
  for (TrackState* t : active_) FinishTrack(t);
  active_.clear();
  // By track, then time (each track's segments are in time order).
  std::stable_sort(segments_.begin(), segments_.end(),
                   [](const ActionSegment& a, const ActionSegment& b) { return a.track_local_id < b.track_local_id; });
  return std::move(segments_);
}

}  // namespace vidx
