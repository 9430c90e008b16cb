#include "tracker/tracker.h"

#include <algorithm>
#include <map>

#include "core/check.h"
#include "tracker/background_model.h"
#include "tracker/blob_extractor.h"
#include "tracker/blob_graph.h"

namespace vidx {

// Phase-1 wiring: image level (§3.1) -> blobs (§3.2.1) -> blob graph (§3.2.2),
// with tracks of kind "blob" that follow blob identities through the graph:
// a one-to-one edge continues the identity; on a split the largest child keeps
// it; on a merge the largest parent's identity continues and the others end.
class Tracker::Impl {
 public:
  explicit Impl(const TrackerOptions& options) : options_(options), background_(options.background) {
    const Status status = options_.Validate();
    VIDX_CHECK(status.ok()) << status.ToString();
  }

  void ProcessFrame(const cv::Mat& bgr, int64_t frame_index, double timestamp_ms) {
    VIDX_CHECK(!finished_) << "Tracker fed after Finish()";
    VIDX_CHECK(bgr.type() == CV_8UC3) << "frames must be CV_8UC3 BGR";
    VIDX_CHECK(frame_index > last_input_frame_) << "frames must arrive in increasing order";
    VIDX_CHECK(frame_size_.empty() || bgr.size() == frame_size_) << "frame size changed";
    frame_size_ = bgr.size();
    last_input_frame_ = frame_index;
    ++summary_["frames"];
    if (!background_.learned()) {
      training_.push_back({bgr.clone(), frame_index, timestamp_ms});
      if (static_cast<int>(training_.size()) >= options_.background.training_frames) {
        LearnAndReplay();
      }
      return;
    }
    Step(bgr, frame_index, timestamp_ms);
  }

  TrackingResult Finish() {
    VIDX_CHECK(!finished_) << "Finish() called twice";
    if (!background_.learned() && !training_.empty()) LearnAndReplay();
    finished_ = true;
    for (auto& [id, track] : open_) closed_.push_back(std::move(track));
    open_.clear();

    TrackingResult result;
    std::sort(closed_.begin(), closed_.end(), [](const Track& a, const Track& b) {
      return a.FirstFrame() != b.FirstFrame() ? a.FirstFrame() < b.FirstFrame()
                                              : a.local_id < b.local_id;
    });
    std::map<int64_t, int64_t> renumber;
    for (Track& track : closed_) {
      if (static_cast<int>(track.points.size()) < options_.min_track_frames) continue;
      const int64_t id = static_cast<int64_t>(result.tracks.size()) + 1;
      renumber[track.local_id] = id;
      track.local_id = id;
      result.tracks.push_back(std::move(track));
    }
    for (BlobEvent& event : events_) {
      auto it = renumber.find(event.track_local_id);
      event.track_local_id = it == renumber.end() ? 0 : it->second;
    }
    result.events = std::move(events_);
    summary_["tracks"] = static_cast<double>(result.tracks.size());
    summary_["background_threshold_gray"] = background_.threshold_gray();
    result.summary = summary_;
    return result;
  }

 private:
  struct BufferedFrame {
    cv::Mat bgr;
    int64_t frame_index;
    double timestamp_ms;
  };

  void LearnAndReplay() {
    std::vector<cv::Mat> frames;
    frames.reserve(training_.size());
    for (const BufferedFrame& f : training_) frames.push_back(f.bgr);
    background_.Learn(frames);
    if (options_.background.replay_training_frames) {
      for (const BufferedFrame& f : training_) Step(f.bgr, f.frame_index, f.timestamp_ms);
    }
    training_.clear();
  }

  int64_t NewTrack() {
    const int64_t id = next_id_++;
    Track track;
    track.local_id = id;
    track.kind = kTrackKindBlob;
    open_[id] = std::move(track);
    return id;
  }

  void CloseTrack(int64_t id) {
    auto it = open_.find(id);
    if (it == open_.end()) return;
    closed_.push_back(std::move(it->second));
    open_.erase(it);
  }

  void Step(const cv::Mat& bgr, int64_t frame_index, double timestamp_ms) {
    const cv::Mat mask = background_.Apply(bgr);
    std::vector<Blob> blobs = ExtractBlobs(mask, options_.blob);
    double dt_ms = timestamp_ms - last_timestamp_ms_;
    if (!has_previous_ || dt_ms <= 0) {
      dt_ms = options_.fallback_frame_interval_ms *
              static_cast<double>(has_previous_ ? frame_index - last_frame_index_ : 1);
    }
    const double dt_s = dt_ms / 1000.0;
    const BlobGraph graph = ComputeBlobGraph(previous_, blobs, dt_s, options_.blob_graph);
    UpdateBlobMotion(previous_, graph, dt_s, options_.blob_graph.velocity_beta, blobs);
    summary_["blobs"] += static_cast<double>(blobs.size());
    summary_["graph_components"] += graph.components;
    summary_["graph_enumerated"] += graph.enumerated_graphs;
    summary_["graph_bound_hits"] += graph.bound_hits;

    // Identities along the graph.
    std::vector<int64_t> ids(blobs.size(), 0);
    std::vector<bool> continued(previous_.size(), false);
    for (size_t v = 0; v < blobs.size(); ++v) {
      const std::vector<int>& parents = graph.current_neighbors[v];
      if (parents.empty()) continue;
      // The parent carrying the identity: the only one, or the largest of a merge.
      int u = parents.front();
      for (int p : parents) {
        if (previous_[static_cast<size_t>(p)].area_px > previous_[static_cast<size_t>(u)].area_px) u = p;
      }
      const std::vector<int>& siblings = graph.previous_neighbors[static_cast<size_t>(u)];
      int heir = siblings.front();  // On a split the largest child keeps the identity.
      for (int s : siblings) {
        if (blobs[static_cast<size_t>(s)].area_px > blobs[static_cast<size_t>(heir)].area_px) heir = s;
      }
      if (heir == static_cast<int>(v)) {
        ids[v] = previous_ids_[static_cast<size_t>(u)];
        continued[static_cast<size_t>(u)] = true;
      }
    }
    for (size_t u = 0; u < previous_.size(); ++u) {
      if (!continued[u]) CloseTrack(previous_ids_[u]);
    }
    for (size_t v = 0; v < blobs.size(); ++v) {
      if (ids[v] == 0) ids[v] = NewTrack();
      TrackPoint point;
      point.frame_index = frame_index;
      point.timestamp_ms = timestamp_ms;
      point.box = blobs[v].box;
      point.velocity_x = blobs[v].velocity_x;
      point.velocity_y = blobs[v].velocity_y;
      point.covered_fraction = 1.0;
      open_[ids[v]].points.push_back(point);
    }

    for (const BlobGraphEvent& e : BlobGraphEvents(graph)) {
      BlobEvent event;
      event.frame_index = frame_index;
      event.timestamp_ms = timestamp_ms;
      event.parts = e.parts;
      switch (e.change) {
        case BlobChange::kAppear:
          event.kind = BlobEventKind::kAppear;
          break;
        case BlobChange::kVanish:
          event.kind = BlobEventKind::kVanish;
          break;
        case BlobChange::kSplit:
          event.kind = BlobEventKind::kSplit;
          break;
        case BlobChange::kMerge:
          event.kind = BlobEventKind::kMerge;
          break;
      }
      if (e.previous_index >= 0) {
        event.box = previous_[static_cast<size_t>(e.previous_index)].box;
        event.track_local_id = previous_ids_[static_cast<size_t>(e.previous_index)];
      } else {
        event.box = blobs[static_cast<size_t>(e.current_index)].box;
        event.track_local_id = ids[static_cast<size_t>(e.current_index)];
      }
      summary_[std::string("events_") + BlobEventKindName(event.kind)] += 1;
      events_.push_back(event);
    }

    previous_ = std::move(blobs);
    previous_ids_ = std::move(ids);
    last_timestamp_ms_ = timestamp_ms;
    last_frame_index_ = frame_index;
    has_previous_ = true;
  }

  TrackerOptions options_;
  BackgroundModel background_;
  std::vector<BufferedFrame> training_;
  cv::Size frame_size_;
  int64_t last_input_frame_ = -1;
  bool finished_ = false;

  std::vector<Blob> previous_;
  std::vector<int64_t> previous_ids_;
  bool has_previous_ = false;
  double last_timestamp_ms_ = 0;
  int64_t last_frame_index_ = 0;

  int64_t next_id_ = 1;
  std::map<int64_t, Track> open_;
  std::vector<Track> closed_;
  std::vector<BlobEvent> events_;
  Summary summary_;
};

Tracker::Tracker(const TrackerOptions& options) : impl_(std::make_unique<Impl>(options)) {}
Tracker::~Tracker() = default;

void Tracker::ProcessFrame(const cv::Mat& bgr, int64_t frame_index, double timestamp_ms) {
  impl_->ProcessFrame(bgr, frame_index, timestamp_ms);
}

TrackingResult Tracker::Finish() { return impl_->Finish(); }

}  // namespace vidx
