#include "recognizer/track_segmenter.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <numeric>

#include "core/check.h"
#include "core/options.h"
#include "recognizer/manifold_distance.h"
#include "recognizer/normalization.h"
#include "recognizer/recognizer.h"

namespace vidx {

Status SegmenterOptions::Validate() const {
  VIDX_RETURN_IF_ERROR(CheckRange("window_s", window_s, 0.1, 60.0));
  VIDX_RETURN_IF_ERROR(CheckRange("stride_s", stride_s, 0.01, window_s));
  VIDX_RETURN_IF_ERROR(CheckRange("min_window_fraction", min_window_fraction, 0.0, 1.0));
  VIDX_RETURN_IF_ERROR(CheckRange("reject_distance", reject_distance, 0.0, 4.0));
  VIDX_RETURN_IF_ERROR(CheckRange("min_margin", min_margin, 0.0, 1.0));
  VIDX_RETURN_IF_ERROR(CheckRange("hysteresis_windows", hysteresis_windows, 1, 100));
  VIDX_RETURN_IF_ERROR(CheckRange("min_segment_s", min_segment_s, 0.0, 3600.0));
  VIDX_RETURN_IF_ERROR(CheckRange("standing_speed_h_s", standing_speed_h_s, 0.0, 100.0));
  VIDX_RETURN_IF_ERROR(CheckRange("standing_energy", standing_energy, 0.0, 1.0));
  VIDX_RETURN_IF_ERROR(CheckRange("standing_peak_share", standing_peak_share, 1e-6, 1.0));
  VIDX_RETURN_IF_ERROR(CheckRange("standing_peak_energy", standing_peak_energy, 0.0, 1.0));
  VIDX_RETURN_IF_ERROR(CheckRange("standing_window_s", standing_window_s, 0.0, window_s));
  VIDX_RETURN_IF_ERROR(CheckRange("height_window_s", height_window_s, 0.0, 60.0));
  VIDX_RETURN_IF_ERROR(CheckRange("max_fps_ratio", max_fps_ratio, 1.0, 100.0));
  VIDX_RETURN_IF_ERROR(CheckRange("speed_gate", speed_gate, 0.0, 10.0));
  VIDX_RETURN_IF_ERROR(CheckRange("fast_speed_gate", fast_speed_gate, 0.0, 100.0));
  VIDX_RETURN_IF_ERROR(CheckRange("fast_speed_floor_h_s", fast_speed_floor_h_s, 0.0, 100.0));
  VIDX_RETURN_IF_ERROR(CheckRange("change_speed_h_s", change_speed_h_s, 0.0, 100.0));
  VIDX_RETURN_IF_ERROR(CheckRange("change_window_s", change_window_s, 0.04, 60.0));
  VIDX_RETURN_IF_ERROR(CheckRange("still_speed_h_s", still_speed_h_s, 0.0, 100.0));
  VIDX_RETURN_IF_ERROR(CheckRange("still_min_s", still_min_s, 0.0, 3600.0));
  VIDX_RETURN_IF_ERROR(CheckRange("still_max_s", still_max_s, std::max(0.1, still_min_s), 3600.0));
  VIDX_RETURN_IF_ERROR(CheckRange("still_standing_share", still_standing_share, 0.0, 1.0));
  VIDX_RETURN_IF_ERROR(CheckRange("mirror_min_speed_h_s", mirror_min_speed_h_s, 0.0, 100.0));
  return Status::Ok();
}

// ---------------------------------------------------------------------------
// WindowClassifier

namespace {

ClassifierKind KindOf(const ActionModel& model) {
  auto kind = ParseClassifierName(model.options.classifier.method);
  return kind.ok() ? *kind : ClassifierKind::kMinimumDistanceToAverage;
}

}  // namespace

WindowClassifier::WindowClassifier(const ActionModel& model) : model_(model), kind_(KindOf(model)) {
  const NormalizationOptions& norm = model_.options.normalization;
  basis_[0] = model_.eigenspace.basis;
  // mirror(x) = P x for a symmetric permutation P, so Phi^T P x = (P Phi)^T x.
  basis_[1] = MirrorStacked(basis_[0], norm.width_px, norm.height_px);
  c_ = basis_[0].transpose() * model_.eigenspace.mean;
  cc_ = c_.squaredNorm();
  directional_ = DirectionalLabelFlags(model_);

  std::vector<Eigen::MatrixXf> manifolds;
  if (kind_ == ClassifierKind::kMinimumDistanceToAverage) {
    for (size_t label = 0; label < model_.centroids.size(); ++label) {
      if (model_.centroids[label].cols() == 0) continue;
      manifolds.push_back(NormalizeColumns(model_.centroids[label]));
      manifold_label_.push_back(static_cast<int>(label));
    }
  } else {
    for (const ReferenceManifold& reference : model_.references) {
      manifolds.push_back(NormalizeColumns(reference.points));
      manifold_label_.push_back(reference.label_index);
    }
  }
  VIDX_CHECK(!manifolds.empty()) << "model without manifolds";
  int total = 0;
  for (const Eigen::MatrixXf& m : manifolds) {
    manifold_start_.push_back(total);
    total += static_cast<int>(m.cols());
  }
  manifold_start_.push_back(total);
  units_.resize(basis_[0].cols(), total);
  for (size_t k = 0; k < manifolds.size(); ++k) {
    units_.middleCols(manifold_start_[k], manifolds[k].cols()) = manifolds[k];
  }
  uc_ = units_.transpose() * c_;
  for (int label : manifold_label_) mirrored_orientations_ |= directional_[label] ? 1 : 2;

  std::vector<std::vector<double>> speeds(model_.labels.size());
  for (const ReferenceManifold& reference : model_.references) {
    if (reference.speed_h_s >= 0) speeds[reference.label_index].push_back(reference.speed_h_s);
  }
  for (size_t label = 0; label < speeds.size(); ++label) {
    std::vector<double>& v = speeds[label];
    if (v.empty()) continue;
    const size_t k = v.size() / 10;
    std::nth_element(v.begin(), v.begin() + k, v.end());
    slow_speed_[model_.labels[label]] = v[k];
    const size_t k9 = v.size() - 1 - v.size() / 10;
    std::nth_element(v.begin(), v.begin() + k9, v.end());
    fast_speed_[model_.labels[label]] = v[k9];
  }
}

double WindowClassifier::SlowSpeed(const std::string& label) const {
  auto it = slow_speed_.find(label);
  return it == slow_speed_.end() ? -1.0 : it->second;
}

double WindowClassifier::FastSpeed(const std::string& label) const {
  auto it = fast_speed_.find(label);
  return it == fast_speed_.end() ? -1.0 : it->second;
}

WindowClassifier::FrameProjection WindowClassifier::Measure(const Eigen::VectorXf& x) const {
  VIDX_CHECK(x.size() == basis_[0].rows()) << "feature image has " << x.size() << " values, model "
                                           << basis_[0].rows();
  FrameProjection p;
  p.xx = x.squaredNorm();
  // Energy of the motion channel (the first plane; the only one without flow).
  p.energy = x.head(model_.options.normalization.PixelCount()).mean();
  return p;
}

void WindowClassifier::Project(const Eigen::VectorXf& x, int o, FrameProjection* p) const {
  VIDX_CHECK(o == 0 || (o == 1 && model_.options.direction.mirror_leftward)) << "orientation " << o;
  if (p->projected[o]) return;
  const Eigen::VectorXf a = basis_[o].transpose() * x;  // Phi^T x, before mean removal (4.8).
  p->dots[o] = units_.transpose() * a;
  p->aa[o] = a.squaredNorm();
  p->ac[o] = a.dot(c_);
  p->projected[o] = true;
}

WindowClassifier::FrameProjection WindowClassifier::ProjectFrame(const Eigen::VectorXf& x) const {
  FrameProjection p = Measure(x);
  Project(x, 0, &p);
  if (model_.options.direction.mirror_leftward) Project(x, 1, &p);
  return p;
}

int WindowClassifier::OrientationsFor(bool mirrored) const { return mirrored ? mirrored_orientations_ : 1; }

std::vector<RankedLabel> WindowClassifier::Rank(const std::vector<const FrameProjection*>& frames,
                                                bool mirrored) const {
  VIDX_CHECK(!frames.empty()) << "empty window";
  const double T = static_cast<double>(frames.size());
  // Magnitude normalisation (§4.2.1): x / s with s = |X| / sqrt(T).
  double inv_s = 1;
  if (model_.options.normalization.magnitude) {
    double xx = 0;
    for (const FrameProjection* f : frames) xx += f->xx;
    const double s = std::sqrt(xx / T);
    inv_s = s > 0 ? 1.0 / s : 0.0;  // An all-zero window stays zero.
  }
  const int num_manifolds = static_cast<int>(manifold_label_.size());
  const int N = num_points();
  // |p_t/|p_t| - u_j| = sqrt(2 - 2 cos_tj) falls as cos_tj rises, so the
  // nearest points are found on the cosines and only the minima are rooted.
  std::vector<double> row_sum(num_manifolds, 0.0);  // sum_t min_j |p_t - u_j| per manifold.
  Eigen::ArrayXf column_max = Eigen::ArrayXf::Constant(N, -std::numeric_limits<float>::infinity());
  Eigen::ArrayXf cosines[2];
  auto distance_of = [](float cosine) { return std::sqrt(std::max(0.0f, 2.0f - 2.0f * cosine)); };
  const int needed = OrientationsFor(mirrored);
  for (const FrameProjection* f : frames) {
    for (int o = 0; o < 2; ++o) {
      if (!(needed & (1 << o))) continue;
      VIDX_CHECK(f->projected[o]) << "frame not projected in orientation " << o;
      const double norm2 = f->aa[o] * inv_s * inv_s - 2 * f->ac[o] * inv_s + cc_;
      const double norm = std::sqrt(std::max(0.0, norm2));
      if (norm > 1e-12) {
        cosines[o] = (f->dots[o].array() * static_cast<float>(inv_s) - uc_.array()) * static_cast<float>(1.0 / norm);
      } else {
        cosines[o] = Eigen::ArrayXf::Constant(N, 0.5f);  // A zero point is at distance 1 from any unit point.
      }
    }
    for (int k = 0; k < num_manifolds; ++k) {
      const int o = mirrored && !directional_[manifold_label_[k]] ? 1 : 0;
      const int start = manifold_start_[k], size = manifold_start_[k + 1] - start;
      const auto segment = cosines[o].segment(start, size);
      row_sum[k] += distance_of(segment.maxCoeff());
      column_max.segment(start, size) = column_max.segment(start, size).max(segment);
    }
  }
  // (4.10): D = d(test, ref) + d(ref, test).
  std::vector<double> distance(num_manifolds);
  for (int k = 0; k < num_manifolds; ++k) {
    double back = 0;
    for (int j = manifold_start_[k]; j < manifold_start_[k + 1]; ++j) back += distance_of(column_max[j]);
    distance[k] = row_sum[k] / T + back / (manifold_start_[k + 1] - manifold_start_[k]);
  }
  // Per label: MD the nearest manifold, MAD the mean, MDA the centroid's (§4.2.3.2).
  const size_t num_labels = model_.labels.size();
  const bool average = kind_ == ClassifierKind::kMinimumAverageDistance;
  std::vector<double> best(num_labels, std::numeric_limits<double>::infinity());
  std::vector<std::vector<double>> per_label(average ? num_labels : 0);
  for (int k = 0; k < num_manifolds; ++k) {
    const int label = manifold_label_[k];
    best[label] = std::min(best[label], distance[k]);
    if (average) per_label[label].push_back(distance[k]);
  }
  std::vector<RankedLabel> ranked;
  for (size_t label = 0; label < num_labels; ++label) {
    if (best[label] == std::numeric_limits<double>::infinity()) continue;  // No manifold of this label.
    const double d = average ? MeanOfNearest(&per_label[label], model_.options.classifier.mad_nearest) : best[label];
    ranked.push_back(RankedLabel{model_.labels[label], d});
  }
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const RankedLabel& a, const RankedLabel& b) { return a.distance < b.distance; });
  return ranked;
}

// ---------------------------------------------------------------------------
// TrackSegmenter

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

// For every point i of a track (in time order): the first point at most
// radius_ms before it and the last at most radius_ms after it.
std::vector<std::pair<int, int>> PointsWithin(const std::vector<TrackPoint>& p, double radius_ms) {
  const int n = static_cast<int>(p.size());
  std::vector<std::pair<int, int>> near(n);
  int before = 0, after = 0;
  for (int i = 0; i < n; ++i) {
    while (p[i].timestamp_ms - p[before].timestamp_ms > radius_ms) ++before;
    after = std::max(after, i);
    while (after + 1 < n && p[after + 1].timestamp_ms - p[i].timestamp_ms <= radius_ms) ++after;
    near[i] = {before, after};
  }
  return near;
}

}  // namespace

std::vector<int> KinematicChangePoints(const Track& track, const std::vector<double>& heights,
                                       double window_s, double min_change_h_s) {
  const std::vector<TrackPoint>& p = track.points;
  const int n = static_cast<int>(p.size());
  VIDX_CHECK(static_cast<int>(heights.size()) == n) << heights.size() << " heights for " << n << " points";
  const double window_ms = 1000.0 * window_s;
  // change[i]: |v_after - v_before| / h, each velocity of the box's bottom
  // centre over up to window_s; 0 where either side spans less than 80% of it.
  std::vector<double> change(n, 0.0);
  const std::vector<std::pair<int, int>> near = PointsWithin(p, window_ms);
  for (int i = 0; i < n; ++i) {
    const auto [before, after] = near[i];
    const double dt0 = (p[i].timestamp_ms - p[before].timestamp_ms) / 1000.0;
    const double dt1 = (p[after].timestamp_ms - p[i].timestamp_ms) / 1000.0;
    if (dt0 < 0.8 * window_s || dt1 < 0.8 * window_s || !(heights[i] > 0)) continue;
    const double vx0 = (p[i].box.CenterX() - p[before].box.CenterX()) / dt0;
    const double vy0 = (p[i].box.Bottom() - p[before].box.Bottom()) / dt0;
    const double vx1 = (p[after].box.CenterX() - p[i].box.CenterX()) / dt1;
    const double vy1 = (p[after].box.Bottom() - p[i].box.Bottom()) / dt1;
    change[i] = std::hypot(vx1 - vx0, vy1 - vy0) / heights[i];
  }
  // Local maxima above the threshold, at least window_s apart (the first of equals).
  std::vector<int> points;
  for (int i = 0; i < n; ++i) {
    if (change[i] < min_change_h_s) continue;
    bool peak = true;
    for (int j = i - 1; j >= 0 && p[i].timestamp_ms - p[j].timestamp_ms < window_ms && peak; --j) {
      peak = change[j] < change[i];
    }
    for (int j = i + 1; j < n && p[j].timestamp_ms - p[i].timestamp_ms < window_ms && peak; ++j) {
      peak = change[j] <= change[i];
    }
    if (peak) points.push_back(i);
  }
  return points;
}

std::vector<StillSpan> FindStillSpans(const Track& track, const std::vector<double>& heights,
                                      double speed_window_s, double max_speed_h_s, double min_s, double max_s) {
  const std::vector<TrackPoint>& p = track.points;
  const int n = static_cast<int>(p.size());
  VIDX_CHECK(static_cast<int>(heights.size()) == n) << heights.size() << " heights for " << n << " points";
  VIDX_CHECK(max_s > 0) << "max_s must be > 0";
  std::vector<StillSpan> spans;
  if (max_speed_h_s <= 0 || n < 2) return spans;
  const double half_ms = 500.0 * speed_window_s;
  // still[i]: the box speed between the points half a window before and after i.
  std::vector<bool> still(n, false);
  const std::vector<std::pair<int, int>> near = PointsWithin(p, half_ms);
  for (int i = 0; i < n; ++i) {
    const auto [before, after] = near[i];
    const double dt_s = (p[after].timestamp_ms - p[before].timestamp_ms) / 1000.0;
    if (!(dt_s > 0) || !(heights[i] > 0)) continue;
    const double travel_px = std::hypot(p[after].box.CenterX() - p[before].box.CenterX(),
                                        p[after].box.Bottom() - p[before].box.Bottom());
    still[i] = travel_px / heights[i] / dt_s < max_speed_h_s;
  }
  for (int a = 0; a < n;) {
    if (!still[a]) {
      ++a;
      continue;
    }
    int b = a;
    while (b + 1 < n && still[b + 1]) ++b;
    const double duration_s = (p[b].timestamp_ms - p[a].timestamp_ms) / 1000.0;
    if (duration_s >= min_s) {
      const int parts = std::max(1, static_cast<int>(std::ceil(duration_s / max_s - 1e-9)));
      const int count = b - a + 1;
      for (int k = 0; k < parts; ++k) {
        spans.push_back(StillSpan{a + k * count / parts, a + (k + 1) * count / parts - 1});
      }
    }
    a = b + 1;
  }
  return spans;
}

struct TrackSegmenter::TrackState {
  const Track* track = nullptr;
  std::vector<double> heights;  // Feature box height per point, px.
  std::vector<int> changes;     // Kinematic change points (point indices), ascending.
  std::vector<StillSpan> spans;  // Still spans, ascending.
  size_t cursor = 0;            // Next point to look at.
  struct Entry {
    int point = 0;
    Eigen::VectorXf x;  // The size-normalised, stacked feature image.
    WindowClassifier::FrameProjection projection;
    double peak = 0;  // Mean of the largest standing_peak_share of the feature image's values.
  };
  std::deque<Entry> ring;       // The last window_frames_ feature frames.
  int since_window = 0;         // Feature frames since the last window was classified.
  int feature_frames = 0;
  std::vector<WindowResult> windows;
};

TrackSegmenter::TrackSegmenter(const WindowClassifier& classifier, const SegmenterOptions& options,
                               const std::vector<Track>& tracks, double video_fps)
    : classifier_(classifier),
      options_(options),
      extractor_(classifier.model().options.feature,
                 NormalizedSize(classifier.model().options.normalization)) {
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
  window_frames_ = std::max(2, static_cast<int>(std::lround(options_.window_s * sampled_fps_)));
  stride_frames_ = std::max(1, static_cast<int>(std::lround(options_.stride_s * sampled_fps_)));
  const int height_half = static_cast<int>(std::lround(0.5 * options_.height_window_s * video_fps));
  for (const Track& track : tracks) {
    if (track.points.empty()) continue;
    auto state = std::make_unique<TrackState>();
    state->track = &track;
    // The feature box height: median box height over a centred window,
    // steadier than one frame's box (arms, shadows, partial blobs).
    const int n = static_cast<int>(track.points.size());
    state->heights.resize(n);
    std::vector<double> window;
    for (int i = 0; i < n; ++i) {
      window.clear();
      for (int j = std::max(0, i - height_half); j <= std::min(n - 1, i + height_half); ++j) {
        window.push_back(track.points[j].box.h);
      }
      std::nth_element(window.begin(), window.begin() + window.size() / 2, window.end());
      state->heights[i] = window[window.size() / 2];
    }
    if (options_.change_speed_h_s > 0) {
      state->changes = KinematicChangePoints(track, state->heights, options_.change_window_s, options_.change_speed_h_s);
    }
    state->spans = FindStillSpans(track, state->heights, options_.standing_window_s, options_.still_speed_h_s,
                                  options_.still_min_s, options_.still_max_s);
    last_needed_frame_ = std::max(last_needed_frame_, track.LastFrame());
    starts_[track.FirstFrame()].push_back(state.get());
    tracks_.push_back(std::move(state));
  }
}

TrackSegmenter::~TrackSegmenter() = default;

std::map<int64_t, std::vector<int64_t>> TrackSegmenter::change_frames() const {
  std::map<int64_t, std::vector<int64_t>> frames;
  for (const auto& t : tracks_) {
    std::vector<int64_t>& out = frames[t->track->local_id];
    for (int point : t->changes) out.push_back(t->track->points[point].frame_index);
  }
  return frames;
}

void TrackSegmenter::AddFrame(const cv::Mat& frame, int64_t frame_index) {
  VIDX_CHECK(!finished_) << "AddFrame after Finish";
  if (frame_index > last_needed_frame_ || frame_index % step_ != 0) return;
  extractor_.Update(frame);
  while (!starts_.empty() && starts_.begin()->first <= frame_index) {
    for (TrackState* t : starts_.begin()->second) active_.push_back(t);
    starts_.erase(starts_.begin());
  }
  const NormalizationOptions& norm = classifier_.model().options.normalization;
  for (TrackState* t : active_) {
    const std::vector<TrackPoint>& points = t->track->points;
    while (t->cursor < points.size() && points[t->cursor].frame_index < frame_index) ++t->cursor;
    if (t->cursor >= points.size() || points[t->cursor].frame_index != frame_index) continue;
    const int point = static_cast<int>(t->cursor);
    const double height = t->heights[point];
    if (!extractor_.ready() || !(height >= 2)) continue;
    // Size-normalised as it is cut (§4.2.1; the extractor was made with the size).
    const Eigen::VectorXf x = StackColumns(extractor_.Extract(points[point].box, height));
    // The standing test looks at the motion channel (the first plane).
    // Projected lazily, in the orientations its windows need (ClassifyWindow).
    t->ring.push_back(TrackState::Entry{point, x, classifier_.Measure(x),
                                        PeakEnergy(x.head(norm.PixelCount()), options_.standing_peak_share)});
    if (static_cast<int>(t->ring.size()) > window_frames_) t->ring.pop_front();
    ++t->feature_frames;
    ++t->since_window;
    if (static_cast<int>(t->ring.size()) == window_frames_ &&
        (t->windows.empty() || t->since_window >= stride_frames_)) {
      ClassifyWindow(t, static_cast<int>(t->ring.size()));
    }
  }
  // Tracks that have ended.
  auto ended = [&](TrackState* t) {
    if (t->track->LastFrame() > frame_index) return false;
    CloseTrack(t);
    return true;
  };
  active_.erase(std::remove_if(active_.begin(), active_.end(), ended), active_.end());
}

void TrackSegmenter::ClassifyWindow(TrackState* t, int size) {
  t->since_window = 0;
  if (size <= 0) return;
  const std::vector<TrackPoint>& points = t->track->points;
  std::vector<const WindowClassifier::FrameProjection*> frames;
  std::vector<BoxPx> boxes;
  double energy = 0, height = 0;
  const int first = static_cast<int>(t->ring.size()) - size;
  const int last = static_cast<int>(t->ring.size()) - 1;
  // The part of the window between the change points nearest its centre.
  int from = first, to = last;
  if (!t->changes.empty()) {
    const int centre_point = t->ring[first + (size - 1) / 2].point;
    auto next = std::upper_bound(t->changes.begin(), t->changes.end(), centre_point);
    if (next != t->changes.begin() && *std::prev(next) > t->ring[first].point) {
      while (t->ring[from].point < *std::prev(next)) ++from;
    }
    if (next != t->changes.end() && *next <= t->ring[last].point) {
      while (t->ring[to].point >= *next) --to;
    }
  }
  std::vector<double> heights;
  for (int i = from; i <= to; ++i) {
    const TrackState::Entry& e = t->ring[i];
    frames.push_back(&e.projection);
    boxes.push_back(points[e.point].box);
    energy += e.projection.energy;
    heights.push_back(t->heights[e.point]);
  }
  energy /= static_cast<double>(frames.size());
  std::nth_element(heights.begin(), heights.begin() + heights.size() / 2, heights.end());
  height = heights[heights.size() / 2];

  WindowResult w;
  w.first_point = t->ring[first].point;
  w.last_point = t->ring.back().point;
  w.first_frame = points[w.first_point].frame_index;
  w.last_frame = points[w.last_point].frame_index;
  w.energy = energy;
  // Box speed between two ring entries, person heights per s.
  auto speed = [&](int i, int j) {
    const TrackPoint& a = points[t->ring[i].point];
    const TrackPoint& b = points[t->ring[j].point];
    const double dt_s = (b.timestamp_ms - a.timestamp_ms) / 1000.0;
    const double travel_px = std::hypot(b.box.CenterX() - a.box.CenterX(), b.box.Bottom() - a.box.Bottom());
    return dt_s > 0 ? travel_px / height / dt_s : 0.0;
  };
  w.speed_h_s = speed(from, to);
  // Standing is judged on the window's centre (the frames the window owns
  // in SegmentsFromWindows), not on its whole length: a 2-s halt between
  // walks has few windows that are still from end to end.
  const int centre_frames =
      std::clamp(static_cast<int>(std::lround(options_.standing_window_s * sampled_fps_)), 2, size);
  const int c0 = first + (size - centre_frames) / 2, c1 = c0 + centre_frames - 1;
  double centre_energy = 0;
  for (int i = c0; i <= c1; ++i) {
    centre_energy += t->ring[i].projection.energy;
    w.peak_energy += t->ring[i].peak;
  }
  centre_energy /= centre_frames;
  w.peak_energy /= centre_frames;
  w.centre_speed_h_s = speed(c0, c1);

  const DirectionOptions& direction = classifier_.model().options.direction;
  w.travel_h = NetTravelH(boxes, height);
  const double duration_s = (points[t->ring[to].point].timestamp_ms - points[t->ring[from].point].timestamp_ms) / 1000.0;
  const bool leftward_fast = options_.mirror_min_speed_h_s > 0 && duration_s > 0 && w.travel_h < 0 &&
                             -w.travel_h / duration_s >= options_.mirror_min_speed_h_s;
  const bool mirrored = direction.mirror_leftward && (TravelDirectionOf(w.travel_h, direction) < 0 || leftward_fast);
  w.mirrored = mirrored;
  const int orientations = classifier_.OrientationsFor(mirrored);
  for (int i = from; i <= to; ++i) {
    TrackState::Entry& e = t->ring[i];
    for (int o = 0; o < 2; ++o) {
      if (orientations & (1 << o)) classifier_.Project(e.x, o, &e.projection);
    }
  }
  std::vector<RankedLabel> ranked = classifier_.Rank(frames, mirrored);
  w.nearest = ranked.front().label;
  // Kinematic gates: a label whose training samples all moved much faster
  // than this window (e.g. run for a stroll) is not a candidate, nor one
  // whose samples all moved much slower (e.g. bow for a walker):
  //   out if  v < speed_gate * v_10(label)  or  v > max(floor, fast_speed_gate * v_90(label)).
  ranked.erase(std::remove_if(ranked.begin(), ranked.end(),
                              [&](const RankedLabel& r) {
                                const double slow = classifier_.SlowSpeed(r.label);
                                const double fast = classifier_.FastSpeed(r.label);
                                if (options_.speed_gate > 0 && slow > 0 && w.speed_h_s < options_.speed_gate * slow) {
                                  return true;
                                }
                                return options_.fast_speed_gate > 0 && fast >= 0 &&
                                       w.speed_h_s > std::max(options_.fast_speed_floor_h_s,
                                                              options_.fast_speed_gate * fast);
                              }),
               ranked.end());
  if (!ranked.empty()) {
    const double d1 = ranked.front().distance;
    const double d2 = ranked.size() > 1 ? ranked[1].distance : reject_distance_;
    w.distance = d1;
    w.margin = d2 - d1;
    w.score = d2 > 0 ? std::clamp((d2 - d1) / d2, 0.0, 1.0) : 0.0;
  }
  w.candidates = ranked;
  if (w.centre_speed_h_s < options_.standing_speed_h_s && centre_energy < options_.standing_energy &&
      w.peak_energy < options_.standing_peak_energy) {
    w.label = kStandingLabel;
    w.score = options_.standing_peak_energy > 0 ? 1.0 - w.peak_energy / options_.standing_peak_energy : 1.0;
  } else if (ranked.empty() || w.distance > reject_distance_ || w.score < options_.min_margin) {
    w.label = kUnknownLabel;
  } else {
    w.label = ranked.front().label;
  }
  t->windows.push_back(std::move(w));
}

void TrackSegmenter::CloseTrack(TrackState* t) {
  // The track's tail (or its only window, if the track is shorter than one).
  const int needed = static_cast<int>(std::ceil(options_.min_window_fraction * window_frames_));
  const int have = static_cast<int>(t->ring.size());
  if (t->windows.empty() ? have >= std::max(1, needed) : 2 * t->since_window >= stride_frames_) {
    ClassifyWindow(t, have);
  }
}

std::vector<ActionSegment> TrackSegmenter::Finish() {
  VIDX_CHECK(!finished_) << "Finish called twice";
  finished_ = true;
  for (TrackState* t : active_) CloseTrack(t);
  active_.clear();
  std::vector<ActionSegment> segments;
  std::vector<TrackState*> ordered;
  for (auto& t : tracks_) ordered.push_back(t.get());
  std::sort(ordered.begin(), ordered.end(),
            [](const TrackState* a, const TrackState* b) { return a->track->local_id < b->track->local_id; });
  for (TrackState* t : ordered) {
    LabelStillSpans(*t->track, t->spans, options_, &t->windows);
    std::vector<ActionSegment> s = SegmentsFromWindows(*t->track, t->windows, options_);
    segments.insert(segments.end(), s.begin(), s.end());
    windows_[t->track->local_id] = std::move(t->windows);
  }
  return segments;
}

// ---------------------------------------------------------------------------
// Windows -> segments

namespace {

// LabelStillSpans on the windows [begin, end) of one still span.
void LabelStillWindows(const Track& track, const SegmenterOptions& options, size_t begin, size_t end,
                       std::vector<WindowResult>* windows) {
  std::vector<WindowResult>& w = *windows;
  if (begin >= end) return;
  auto centre_ms = [&](size_t k) {
    const int point = std::clamp((w[k].first_point + w[k].last_point) / 2, 0, static_cast<int>(track.points.size()) - 1);
    return track.points[point].timestamp_ms;
  };
  // The time windows [a, b) own, as in SegmentsFromWindows: up to the
  // midpoints with their neighbours, from the track's start or to its end.
  auto owned_ms = [&](size_t a, size_t b) {
    if (a >= b) return 0.0;
    const double from = a == 0 ? track.points.front().timestamp_ms : 0.5 * (centre_ms(a - 1) + centre_ms(a));
    const double to = b == w.size() ? track.points.back().timestamp_ms : 0.5 * (centre_ms(b - 1) + centre_ms(b));
    return to - from;
  };
  const double min_ms = 1000.0 * options.still_min_s;
  if (owned_ms(begin, end) < min_ms) return;  // Too short to be judged as a whole.
  // A long run of standing windows beside a long part that is not (a person
  // who stands, then waves) is two actions: the run stays standing and each
  // side is judged on its own.
  size_t run_begin = begin, run_end = begin;
  for (size_t k = begin; k < end;) {
    if (w[k].label != kStandingLabel) {
      ++k;
      continue;
    }
    size_t e = k;
    while (e < end && w[e].label == kStandingLabel) ++e;
    if (e - k > run_end - run_begin) run_begin = k, run_end = e;
    k = e;
  }
  if (owned_ms(run_begin, run_end) >= min_ms &&
      (owned_ms(begin, run_begin) >= min_ms || owned_ms(run_end, end) >= min_ms)) {
    LabelStillWindows(track, options, begin, run_begin, windows);
    LabelStillWindows(track, options, run_end, end, windows);
    return;
  }
  int standing = 0;
  std::map<std::string, std::pair<int, double>> votes;  // Label -> (windows, sum of scores).
  for (size_t k = begin; k < end; ++k) {
    if (w[k].label == kStandingLabel) {
      ++standing;
    } else {
      auto& v = votes[w[k].label];
      ++v.first;
      v.second += w[k].score;
    }
  }
  const int count = static_cast<int>(end - begin);
  std::string label = kStandingLabel;
  int agree = standing;
  if (standing < options.still_standing_share * count) {
    std::pair<int, double> best{-1, 0.0};
    for (const auto& [l, v] : votes) {
      if (v.first > best.first || (v.first == best.first && v.second > best.second)) {
        best = v;
        label = l;
      }
    }
    agree = best.first;
  }
  // The span's windows agree now; their score is the share that did before.
  for (size_t k = begin; k < end; ++k) {
    w[k].label = label;
    w[k].score = static_cast<double>(agree) / count;
  }
}

}  // namespace

void LabelStillSpans(const Track& track, const std::vector<StillSpan>& spans, const SegmenterOptions& options,
                     std::vector<WindowResult>* windows) {
  std::vector<WindowResult>& w = *windows;
  auto centre = [&](size_t k) { return (w[k].first_point + w[k].last_point) / 2; };
  size_t begin = 0;
  for (const StillSpan& span : spans) {
    while (begin < w.size() && centre(begin) < span.first_point) ++begin;
    size_t end = begin;
    while (end < w.size() && centre(end) <= span.last_point) ++end;
    LabelStillWindows(track, options, begin, end, windows);
    begin = end;
  }
}

std::vector<ActionSegment> SegmentsFromWindows(const Track& track, const std::vector<WindowResult>& windows,
                                               const SegmenterOptions& options) {
  std::vector<ActionSegment> segments;
  const int n = static_cast<int>(windows.size());
  if (n == 0 || track.points.empty()) return segments;
  const int last_point = static_cast<int>(track.points.size()) - 1;

  // Hysteresis: a new label takes over only after `h` consecutive windows.
  const int h = options.hysteresis_windows;
  auto stable_from = [&](int i) {
    int run = 0;
    while (i + run < n && run < h && windows[i + run].label == windows[i].label) ++run;
    return run >= h || i + run == n;
  };
  std::vector<std::string> label(n);
  std::string current = windows[0].label;
  for (int i = 0; i < n; ++i) {
    if (stable_from(i)) {
      current = windows[i].label;
      break;
    }
  }
  for (int i = 0; i < n; ++i) {
    if (windows[i].label != current && stable_from(i)) current = windows[i].label;
    label[i] = current;
  }

  // Each window owns the points up to the midpoints with its neighbours.
  struct Piece {
    std::string label;
    int first_point = 0;
    int last_point = 0;
    std::vector<int> windows;
  };
  std::vector<Piece> pieces;
  for (int i = 0; i < n; ++i) {
    const double centre = 0.5 * (windows[i].first_point + windows[i].last_point);
    int begin = 0, end = last_point;
    if (i > 0) {
      const double previous = 0.5 * (windows[i - 1].first_point + windows[i - 1].last_point);
      begin = static_cast<int>(std::floor(0.5 * (previous + centre))) + 1;
    }
    if (i + 1 < n) {
      const double next = 0.5 * (windows[i + 1].first_point + windows[i + 1].last_point);
      end = static_cast<int>(std::floor(0.5 * (centre + next)));
    }
    begin = std::clamp(begin, 0, last_point);
    end = std::clamp(end, begin, last_point);
    if (!pieces.empty() && pieces.back().label == label[i]) {
      pieces.back().last_point = end;
      pieces.back().windows.push_back(i);
    } else {
      pieces.push_back(Piece{label[i], begin, end, {i}});
    }
  }
  auto duration_s = [&](const Piece& p) {
    return (track.points[p.last_point].timestamp_ms - track.points[p.first_point].timestamp_ms) / 1000.0;
  };
  auto mean_score = [&](const Piece& p) {
    double sum = 0;
    int count = 0;
    for (int w : p.windows) {
      if (windows[w].label != p.label) continue;
      sum += windows[w].score;
      ++count;
    }
    return count > 0 ? sum / count : 0.0;
  };
  // Minimum duration: the shortest short piece joins its better neighbour.
  while (pieces.size() > 1) {
    int shortest = -1;
    for (int i = 0; i < static_cast<int>(pieces.size()); ++i) {
      if (duration_s(pieces[i]) >= options.min_segment_s) continue;
      if (shortest < 0 || duration_s(pieces[i]) < duration_s(pieces[shortest])) shortest = i;
    }
    if (shortest < 0) break;
    int into;
    if (shortest == 0) {
      into = 1;
    } else if (shortest + 1 == static_cast<int>(pieces.size())) {
      into = shortest - 1;
    } else {
      into = mean_score(pieces[shortest - 1]) >= mean_score(pieces[shortest + 1]) ? shortest - 1 : shortest + 1;
    }
    Piece& target = pieces[into];
    const Piece& gone = pieces[shortest];
    target.first_point = std::min(target.first_point, gone.first_point);
    target.last_point = std::max(target.last_point, gone.last_point);
    target.windows.insert(target.windows.end(), gone.windows.begin(), gone.windows.end());
    std::sort(target.windows.begin(), target.windows.end());
    pieces.erase(pieces.begin() + shortest);
    // Neighbours that now share a label merge.
    for (size_t i = 1; i < pieces.size();) {
      if (pieces[i].label == pieces[i - 1].label) {
        pieces[i - 1].last_point = pieces[i].last_point;
        pieces[i - 1].windows.insert(pieces[i - 1].windows.end(), pieces[i].windows.begin(),
                                     pieces[i].windows.end());
        pieces.erase(pieces.begin() + i);
      } else {
        ++i;
      }
    }
  }
  for (const Piece& p : pieces) {
    // A lone piece shorter than the minimum (a short track) is kept: it is all we know.
    ActionSegment s;
    s.track_local_id = track.local_id;
    s.label = p.label;
    s.start_frame = track.points[p.first_point].frame_index;
    s.end_frame = track.points[p.last_point].frame_index;
    s.start_ms = track.points[p.first_point].timestamp_ms;
    s.end_ms = track.points[p.last_point].timestamp_ms;
    double score = 0, margin = 0;
    int count = 0;
    for (int w : p.windows) {
      if (windows[w].label != p.label) continue;
      score += windows[w].score;
      margin += windows[w].margin;
      ++count;
    }
    s.score = count > 0 ? score / count : 0;
    s.margin = count > 0 ? margin / count : 0;
    segments.push_back(std::move(s));
  }
  return segments;
}

}  // namespace vidx
