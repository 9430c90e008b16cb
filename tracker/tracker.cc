#include "tracker/tracker.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include <opencv2/imgproc.hpp>

#include "core/check.h"
#include "tracker/background_model.h"
#include "tracker/blob_extractor.h"
#include "tracker/blob_graph.h"
#include "tracker/pedestrian_tracker.h"
#include "tracker/tracker_params.h"

namespace vidx {

namespace {

// Buffered training frames are capped so that memory stays bounded whatever
// the frame rate (at 576 lines, about 170 MB); a longer training period at a
// high frame rate learns from its first frames.
constexpr size_t kMaxTrainingFrames = 128;

// Self-calibration observations kept per video (a few minutes of people).
constexpr size_t kMaxPeopleObservations = 50000;

// Display aspect ratios closer than this are the same camera at another size.
constexpr double kAspectTolerance = 0.01;

// The stored event kind of a blob graph change.
BlobEventKind EventKindOf(BlobChange change) {
  switch (change) {
    case BlobChange::kAppear:
      return BlobEventKind::kAppear;
    case BlobChange::kVanish:
      return BlobEventKind::kVanish;
    case BlobChange::kSplit:
      return BlobEventKind::kSplit;
    case BlobChange::kMerge:
      return BlobEventKind::kMerge;
  }
  return BlobEventKind::kAppear;
}

}  // namespace

// INTER_AREA at a fractional factor costs six times as much as this (8.7
// against 1.4 ms a frame from 1440x1080 to 768x576), more than tracking the
// frame; the background model's low-pass filter follows the bilinear step.
void ResizeToWorking(const cv::Mat& src, cv::Size size, cv::Mat* scratch, cv::Mat* dst) {
  int k = std::min(src.cols / size.width, src.rows / size.height);
  while (k >= 2 && (src.cols % k != 0 || src.rows % k != 0)) --k;
  if (k < 2) {
    cv::resize(src, *dst, size, 0, 0, cv::INTER_LINEAR);
    return;
  }
  const cv::Size averaged(src.cols / k, src.rows / k);
  if (averaged == size) {
    cv::resize(src, *dst, size, 0, 0, cv::INTER_AREA);
    return;
  }
  cv::resize(src, *scratch, averaged, 0, 0, cv::INTER_AREA);
  cv::resize(*scratch, *dst, size, 0, 0, cv::INTER_LINEAR);
}

cv::Size WorkingSize(const TrackerOptions& options, int width_px, int height_px, double pixel_aspect) {
  return WorkingSize(options.working_height, width_px, height_px, pixel_aspect);
}

cv::Size WorkingSize(int working_height, int width_px, int height_px, double pixel_aspect) {
  const int height = working_height > 0 ? working_height : height_px;
  const double display_width = width_px * (pixel_aspect > 0 ? pixel_aspect : 1.0);
  const int width = std::max(1, static_cast<int>(std::lround(display_width * height / height_px)));
  return {width, height};
}

Status ValidateTrackerSetup(const TrackerOptions& options, const TrackerSetup& setup, int width_px, int height_px) {
  VIDX_RETURN_IF_ERROR(options.Validate());
  if (width_px < 1 || height_px < 1) return Status::InvalidArgument("the video has no frame size");
  if (!(setup.pixel_aspect > 0.05 && setup.pixel_aspect < 20)) {
    return Status::InvalidArgument("pixel aspect ratio " + std::to_string(setup.pixel_aspect) +
                                   " is out of range (0.05..20)");
  }
  if (setup.camera) {
    const double video_aspect = width_px * setup.pixel_aspect / height_px;
    const double camera_aspect = static_cast<double>(setup.camera->width_px()) / setup.camera->height_px();
    if (std::abs(video_aspect / camera_aspect - 1) > kAspectTolerance) {
      return Status::InvalidArgument(
          "the video is " + std::to_string(width_px) + "x" + std::to_string(height_px) + " (display aspect " +
          std::to_string(video_aspect) + ") but the camera calibration is for " +
          std::to_string(setup.camera->width_px()) + "x" + std::to_string(setup.camera->height_px()) + " (aspect " +
          std::to_string(camera_aspect) + "); a calibration carries over to other sizes of the same aspect only");
    }
  }
  return Status::Ok();
}

// Wiring of the three levels (thesis Figure 3.2): image level (§3.1) -> blobs
// (§3.2.1) -> blob graph (§3.2.2) -> pedestrians (§3.3). Blob tracks follow
// blob identities through the graph (a one-to-one edge continues the
// identity; on a split the largest child keeps it; on a merge the largest
// parent's identity continues); pedestrian tracks follow pedestrian ids.
// Everything runs on the working frame; tracks leave in the video's pixels.
class Tracker::Impl {
 public:
  Impl(const TrackerOptions& options, const TrackerSetup& setup) : options_(options), setup_(setup) {
    const Status status = options_.Validate();
    VIDX_CHECK(status.ok()) << status.ToString();
    output_pedestrians_ = options_.output == TrackerOutput::kPedestrian;
  }

  void ProcessFrame(const cv::Mat& bgr, int64_t frame_index, double timestamp_ms) {
    VIDX_CHECK(!finished_) << "Tracker fed after Finish()";
    VIDX_CHECK(bgr.type() == CV_8UC3) << "frames must be CV_8UC3 BGR";
    VIDX_CHECK(frame_index > last_input_frame_) << "frames must arrive in increasing order";
    VIDX_CHECK(native_size_.empty() || bgr.size() == native_size_) << "frame size changed";
    if (native_size_.empty()) Start(bgr.size());
    resized_last_ = false;
    if (cancelled_) return;
    last_input_frame_ = frame_index;
    summary_["frames"] += 1;
    const cv::Mat& frame = ToWorking(bgr);
    resized_last_ = &frame == &working_frame_;
    if (!background_) {
      training_.push_back({frame.clone(), frame_index, timestamp_ms});
      if (TrainingComplete()) LearnAndReplay();
      return;
    }
    Step(frame, frame_index, timestamp_ms);
  }

  TrackingResult Finish() {
    VIDX_CHECK(!finished_) << "Finish() called twice";
    if (!background_ && !training_.empty()) LearnAndReplay();
    finished_ = true;
    for (auto& [id, track] : open_) closed_.push_back(std::move(track));
    open_.clear();

    TrackingResult result;
    std::sort(closed_.begin(), closed_.end(), [](const Track& a, const Track& b) {
      return a.FirstFrame() != b.FirstFrame() ? a.FirstFrame() < b.FirstFrame() : a.local_id < b.local_id;
    });
    std::map<int64_t, int64_t> renumber;
    for (Track& track : closed_) {
      if (static_cast<int>(track.points.size()) < params_.min_track_frames) continue;
      const int64_t id = static_cast<int64_t>(result.tracks.size()) + 1;
      renumber[track.local_id] = id;
      result.running_ids.push_back(track.local_id);
      track.local_id = id;
      result.tracks.push_back(std::move(track));
    }
    for (BlobEvent& event : events_) {
      auto it = renumber.find(event.track_local_id);
      event.track_local_id = it == renumber.end() ? 0 : it->second;
    }
    result.events = std::move(events_);
    summary_["tracks"] = static_cast<double>(result.tracks.size());
    if (background_) {
      summary_["background_threshold_gray"] = background_->threshold_gray();
      summary_["background_channels"] = background_->effective_channels();
    }
    if (pedestrians_) {
      for (const auto& [key, value] : pedestrians_->counters()) summary_[key] = value;
      summary_["pedestrian_model_3d_dynamics"] = pedestrians_->model() == PedestrianModel::k3D3D ? 1.0 : 0.0;
      summary_["pedestrian_model_3d_shape"] = pedestrians_->model() != PedestrianModel::k2D2D ? 1.0 : 0.0;
    }
    result.summary = summary_;
    result.people = std::move(people_);
    result.working_size = working_size_;
    return result;
  }

  std::vector<TrackGrowth> TakeGrowth() {
    std::vector<TrackGrowth> growth;
    auto report = [&](const Track& track, bool closed) {
      size_t& reported = reported_points_[track.local_id];
      if (reported == track.points.size() && !closed) return;
      TrackGrowth g;
      g.running_id = track.local_id;
      g.kind = track.kind;
      g.points.assign(track.points.begin() + static_cast<std::ptrdiff_t>(reported), track.points.end());
      g.closed = closed;
      reported = track.points.size();
      growth.push_back(std::move(g));
    };
    for (; closed_reported_ < closed_.size(); ++closed_reported_) {
      report(closed_[closed_reported_], true);
      reported_points_.erase(closed_[closed_reported_].local_id);
    }
    for (const auto& [id, track] : open_) report(track, false);
    return growth;
  }

  int64_t last_output_frame() const { return has_previous_ ? last_frame_index_ : -1; }
  const cv::Mat* scaled_frame() const { return resized_last_ ? &working_frame_ : nullptr; }

 private:
  struct BufferedFrame {
    cv::Mat bgr;
    int64_t frame_index;
    double timestamp_ms;
  };

  // Fixes the working frame for this video and carries the camera and the
  // scene knowledge to it.
  void Start(cv::Size native) {
    native_size_ = native;
    const Status status = ValidateTrackerSetup(options_, setup_, native.width, native.height);
    VIDX_CHECK(status.ok()) << status.ToString();
    working_size_ = WorkingSize(options_, native.width, native.height, setup_.pixel_aspect);
    to_native_x_ = static_cast<double>(native.width) / working_size_.width;
    to_native_y_ = static_cast<double>(native.height) / working_size_.height;
    summary_["working_width"] = working_size_.width;
    summary_["working_height"] = working_size_.height;
    if (setup_.camera) setup_.camera = setup_.camera->Scaled(working_size_.width, working_size_.height);
    if (setup_.scene) setup_.scene = setup_.scene->Scaled(1 / to_native_x_, 1 / to_native_y_);
    if (setup_.scene && !setup_.scene->ignore_regions.empty()) {
      cv::bitwise_not(setup_.scene->IgnoreMask(working_size_), keep_mask_);
    }
  }

  // The frame at the working size; the video's own frame when it already is.
  const cv::Mat& ToWorking(const cv::Mat& bgr) {
    if (bgr.size() == working_size_) return bgr;
    ResizeToWorking(bgr, working_size_, &shrunk_frame_, &working_frame_);
    return working_frame_;
  }

  // Nominal frame interval, from the training frames' timestamps.
  double FrameIntervalS() const {
    const double fallback_s = options_.fallback_frame_interval_ms / 1000.0;
    if (training_.size() < 2) return fallback_s;
    const double span_ms = training_.back().timestamp_ms - training_.front().timestamp_ms;
    const double frames = static_cast<double>(training_.back().frame_index - training_.front().frame_index);
    return span_ms > 0 && frames > 0 ? span_ms / frames / 1000.0 : fallback_s;
  }

  bool TrainingComplete() const {
    if (training_.size() >= kMaxTrainingFrames) return true;
    if (training_.size() < 2) return false;
    const double interval_s = FrameIntervalS();
    return static_cast<int>(training_.size()) >= FramesIn(options_.background.training_period_s, interval_s);
  }

  // Ends the training period: the options become this video's pixel and frame
  // parameters, the background is learned and the levels are built.
  void LearnAndReplay() {
    const double interval_s = FrameIntervalS();
    params_ = ResolveTrackerParams(options_, WorkingScale{working_size_.height, interval_s});
    summary_["frame_interval_ms"] = 1000.0 * interval_s;
    background_.emplace(params_.background);
    std::vector<cv::Mat> frames;
    frames.reserve(training_.size());
    for (const BufferedFrame& f : training_) frames.push_back(f.bgr);
    background_->Learn(frames, setup_.cancel);
    if (!background_->learned()) {  // Cancelled: the caller abandons the video.
      cancelled_ = true;
      training_.clear();
      return;
    }
    if (!setup_.camera && options_.camera.height_m > 0) {
      HeightTiltCamera spec;
      spec.height_m = options_.camera.height_m;
      spec.tilt_deg = options_.camera.tilt_deg;
      spec.focal_px = params_.camera_focal_px;
      spec.width_px = working_size_.width;
      spec.height_px = working_size_.height;
      setup_.camera = Camera::FromHeightTilt(spec);
    }
    pedestrians_ = std::make_unique<PedestrianTracker>(params_.pedestrian, setup_.camera ? &*setup_.camera : nullptr,
                                                       setup_.scene ? &*setup_.scene : nullptr, working_size_);
    if (options_.background.replay_training_frames) {
      for (const BufferedFrame& f : training_) {
        if (setup_.cancel != nullptr && setup_.cancel->load()) break;
        Step(f.bgr, f.frame_index, f.timestamp_ms);
      }
    }
    training_.clear();
  }

  // Blobs that hold exactly one pedestrian, alone, upright and wholly in view.
  void CollectPeople(const std::vector<Blob>& blobs, const cv::Mat& labels, const std::map<int64_t, int64_t>& track_of,
                     double timestamp_ms) {
    if (people_.size() >= kMaxPeopleObservations) return;
    std::vector<int> holders(blobs.size(), 0);
    for (const Pedestrian& p : pedestrians_->pedestrians()) {
      for (int b : p.blobs) ++holders[static_cast<size_t>(b)];
    }
    const double margin = 0.01 * working_size_.height;
    for (const Pedestrian& p : pedestrians_->pedestrians()) {
      if (p.blobs.size() != 1 || holders[static_cast<size_t>(p.blobs.front())] != 1) continue;
      const Blob& blob = blobs[static_cast<size_t>(p.blobs.front())];
      const BoxPx& box = blob.box;
      const double aspect = box.h / std::max(1.0, box.w);
      if (aspect < 1.5 || aspect > 5 || box.x < margin || box.y < margin ||
          box.Right() > working_size_.width - margin || box.Bottom() > working_size_.height - margin) {
        continue;
      }
      const Silhouette sil = MeasureSilhouette(labels, blob, setup_.people_trim_fraction);
      people_.push_back({track_of.at(p.id), timestamp_ms, box.CenterX(), sil.foot, sil.head, sil.lean});
    }
  }

  BoxPx ToNative(const BoxPx& b) const {
    return {b.x * to_native_x_, b.y * to_native_y_, b.w * to_native_x_, b.h * to_native_y_};
  }

  // A track point from working-frame quantities; image velocities in the
  // video's px/s, ground ones unchanged.
  TrackPoint NativePoint(int64_t frame_index, double timestamp_ms, const BoxPx& box, double vx, double vy,
                         bool ground) const {
    TrackPoint point;
    point.frame_index = frame_index;
    point.timestamp_ms = timestamp_ms;
    point.box = ToNative(box);
    point.velocity_x = ground ? vx : vx * to_native_x_;
    point.velocity_y = ground ? vy : vy * to_native_y_;
    return point;
  }

  int64_t NewTrack(const std::string& kind) {
    const int64_t id = next_track_id_++;
    Track track;
    track.local_id = id;
    track.kind = kind;
    open_[id] = std::move(track);
    return id;
  }

  void CloseTrack(int64_t id) {
    auto it = open_.find(id);
    if (it == open_.end()) return;
    closed_.push_back(std::move(it->second));
    open_.erase(it);
  }

  // Blob identities along the graph; returns the blob-track id of each current blob.
  std::vector<int64_t> FollowBlobs(const BlobGraph& graph, const std::vector<Blob>& blobs) {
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
        ids[v] = previous_blob_ids_[static_cast<size_t>(u)];
        continued[static_cast<size_t>(u)] = true;
      }
    }
    for (size_t u = 0; u < previous_.size(); ++u) {
      if (!continued[u] && !output_pedestrians_) CloseTrack(previous_blob_ids_[u]);
    }
    for (size_t v = 0; v < blobs.size(); ++v) {
      if (ids[v] == 0) ids[v] = output_pedestrians_ ? next_blob_id_++ : NewTrack(kTrackKindBlob);
    }
    return ids;
  }

  // Absorbs still blobs whose edges belong to the background, not the frame
  // (objects that stood there during training). Their blobs stay in this
  // frame's graph and vanish in the next.
  void RemoveGhosts(const std::vector<Blob>& blobs, const cv::Mat& labels) {
    const BackgroundParams& o = params_.background;
    if (o.ghost_min_age_frames <= 0) return;
    cv::Mat region;
    for (const Blob& b : blobs) {
      if (b.age_frames < o.ghost_min_age_frames || b.age_frames % o.ghost_min_age_frames != 0) continue;
      if (std::hypot(b.velocity_x, b.velocity_y) > o.ghost_max_speed_px_s) continue;
      if (background_->BoundaryEdgeRatio(labels, b.label, b.box) >= o.options.ghost_edge_ratio) continue;
      if (region.empty()) region = cv::Mat::zeros(labels.size(), CV_8UC1);
      region.setTo(255, labels == b.label);
      summary_["ghosts_absorbed"] += 1;
    }
    if (!region.empty()) {
      cv::dilate(region, region, cv::Mat(), cv::Point(-1, -1), 2);
      background_->Absorb(region);
    }
  }

  // Time since the previous frame, ms: from the timestamps, or the fallback
  // interval per frame when they do not increase.
  double FrameIntervalMs(int64_t frame_index, double timestamp_ms) const {
    const double dt_ms = timestamp_ms - last_timestamp_ms_;
    if (has_previous_ && dt_ms > 0) return dt_ms;
    return options_.fallback_frame_interval_ms *
           static_cast<double>(has_previous_ ? frame_index - last_frame_index_ : 1);
  }

  // Track id of the pedestrian owning each previous blob (0: none), before
  // the pedestrians are updated.
  std::vector<int64_t> PreviousPedestrianOwners() const {
    std::vector<int64_t> owner(previous_.size(), 0);
    for (const Pedestrian& p : pedestrians_->pedestrians()) {
      for (int b : p.blobs) {
        if (static_cast<size_t>(b) < owner.size() && owner[static_cast<size_t>(b)] == 0) {
          owner[static_cast<size_t>(b)] = track_of_pedestrian_.at(p.id);
        }
      }
    }
    return owner;
  }

  // Pedestrian output (§3.3): updates the pedestrians on this frame's blobs,
  // adds a point to each one's track and closes the tracks of those gone.
  // Returns the track id owning each blob (0: none).
  std::vector<int64_t> OutputPedestrians(const cv::Mat& bgr, const cv::Mat& mask, const cv::Mat& labels,
                                         const std::vector<Blob>& blobs, const BlobGraph& graph, double dt_s,
                                         int64_t frame_index, double timestamp_ms) {
    pedestrians_->Update(blobs, graph, dt_s, bgr.type() == CV_8UC3 ? bgr : cv::Mat(), mask);
    std::vector<int64_t> owner(blobs.size(), 0);
    std::map<int64_t, int64_t> alive;
    for (const Pedestrian& p : pedestrians_->pedestrians()) {
      auto it = track_of_pedestrian_.find(p.id);
      const int64_t track_id =
          it != track_of_pedestrian_.end() ? it->second : NewTrack(NameOf(options_.pedestrian.kind));
      track_of_pedestrian_[p.id] = track_id;
      alive[p.id] = track_id;
      TrackPoint point =
          NativePoint(frame_index, timestamp_ms, p.box, p.velocity.x(), p.velocity.y(), p.ground_m.has_value());
      if (p.ground_m) {
        point.world_x_m = p.ground_m->x();
        point.world_y_m = p.ground_m->y();
      }
      point.covered_fraction = p.covered_fraction;
      open_[track_id].points.push_back(point);
      for (int b : p.blobs) {
        if (owner[static_cast<size_t>(b)] == 0) owner[static_cast<size_t>(b)] = track_id;
      }
    }
    for (const auto& [pedestrian_id, track_id] : track_of_pedestrian_) {
      if (!alive.count(pedestrian_id)) CloseTrack(track_id);
    }
    if (setup_.collect_people) CollectPeople(blobs, labels, alive, timestamp_ms);
    track_of_pedestrian_ = std::move(alive);
    return owner;
  }

  // Blob output (§3.2): a point on each blob's track.
  void OutputBlobs(const std::vector<Blob>& blobs, const std::vector<int64_t>& blob_ids, int64_t frame_index,
                   double timestamp_ms) {
    for (size_t v = 0; v < blobs.size(); ++v) {
      TrackPoint point =
          NativePoint(frame_index, timestamp_ms, blobs[v].box, blobs[v].velocity_x, blobs[v].velocity_y, false);
      point.covered_fraction = blobs[v].density;
      open_[blob_ids[v]].points.push_back(point);
    }
  }

  // The blob graph's appear, vanish, split and merge events (§3.2.2), each
  // with the box and track of the blob it concerns: the previous one where
  // there is one, else the current one.
  void RecordEvents(const BlobGraph& graph, const std::vector<Blob>& blobs, const std::vector<int64_t>& previous_owner,
                    const std::vector<int64_t>& owner, int64_t frame_index, double timestamp_ms) {
    for (const BlobGraphEvent& e : BlobGraphEvents(graph)) {
      BlobEvent event;
      event.frame_index = frame_index;
      event.timestamp_ms = timestamp_ms;
      event.parts = e.parts;
      event.kind = EventKindOf(e.change);
      if (e.previous_index >= 0) {
        event.box = ToNative(previous_[static_cast<size_t>(e.previous_index)].box);
        event.track_local_id = previous_owner[static_cast<size_t>(e.previous_index)];
      } else {
        event.box = ToNative(blobs[static_cast<size_t>(e.current_index)].box);
        event.track_local_id = owner[static_cast<size_t>(e.current_index)];
      }
      summary_[std::string("events_") + BlobEventKindName(event.kind)] += 1;
      events_.push_back(event);
    }
  }

  void Step(const cv::Mat& bgr, int64_t frame_index, double timestamp_ms) {
    cv::Mat mask = background_->Apply(bgr);
    if (!keep_mask_.empty()) cv::bitwise_and(mask, keep_mask_, mask);  // §3.4 ignore regions.
    cv::Mat labels;
    std::vector<Blob> blobs = ExtractBlobs(mask, params_.blob, &labels);
    const double dt_s = FrameIntervalMs(frame_index, timestamp_ms) / 1000.0;
    const BlobGraph graph = ComputeBlobGraph(previous_, blobs, dt_s, options_.blob_graph);
    const double beta = 1 - std::pow(0.5, dt_s / options_.blob_graph.velocity_half_life_s);
    UpdateBlobMotion(previous_, graph, dt_s, beta, blobs);
    RemoveGhosts(blobs, labels);
    summary_["blobs"] += static_cast<double>(blobs.size());
    summary_["graph_components"] += graph.components;
    summary_["graph_enumerated"] += graph.enumerated_graphs;
    summary_["graph_bound_hits"] += graph.bound_hits;

    // Track ids of the previous and of the current blobs, for the events.
    const std::vector<int64_t> previous_owner = output_pedestrians_ ? PreviousPedestrianOwners() : previous_blob_ids_;
    const std::vector<int64_t> blob_ids = FollowBlobs(graph, blobs);
    std::vector<int64_t> owner = blob_ids;
    if (output_pedestrians_) {
      owner = OutputPedestrians(bgr, mask, labels, blobs, graph, dt_s, frame_index, timestamp_ms);
    } else {
      OutputBlobs(blobs, blob_ids, frame_index, timestamp_ms);
    }
    summary_["pedestrian_frames"] += output_pedestrians_ ? pedestrians_->pedestrians().size() : 0;
    RecordEvents(graph, blobs, previous_owner, owner, frame_index, timestamp_ms);

    previous_ = std::move(blobs);
    previous_blob_ids_ = blob_ids;
    last_timestamp_ms_ = timestamp_ms;
    last_frame_index_ = frame_index;
    has_previous_ = true;
  }

  TrackerOptions options_;
  TrackerSetup setup_;
  TrackerParams params_;                       // Resolved at the end of the training period.
  std::optional<BackgroundModel> background_;  // Learned at the end of the training period.
  bool output_pedestrians_ = true;
  std::unique_ptr<PedestrianTracker> pedestrians_;
  cv::Mat keep_mask_;
  std::vector<BufferedFrame> training_;
  cv::Size native_size_;
  cv::Size working_size_;
  double to_native_x_ = 1;  // Video px per working px.
  double to_native_y_ = 1;
  cv::Mat working_frame_;      // Reused resize buffer.
  cv::Mat shrunk_frame_;       // ResizeToWorking's whole-factor step.
  bool resized_last_ = false;  // working_frame_ holds the last frame fed.
  int64_t last_input_frame_ = -1;
  bool finished_ = false;
  bool cancelled_ = false;  // setup_.cancel was seen during the training period.

  std::vector<Blob> previous_;
  std::vector<int64_t> previous_blob_ids_;
  bool has_previous_ = false;
  double last_timestamp_ms_ = 0;
  int64_t last_frame_index_ = 0;

  int64_t next_track_id_ = 1;
  int64_t next_blob_id_ = 1;
  std::map<int64_t, int64_t> track_of_pedestrian_;  // Pedestrian id -> open track id.
  std::map<int64_t, Track> open_;
  std::vector<Track> closed_;
  size_t closed_reported_ = 0;                 // closed_[0, this) have been reported closed by TakeGrowth.
  std::map<int64_t, size_t> reported_points_;  // Open track id -> points TakeGrowth has reported.
  std::vector<BlobEvent> events_;
  std::vector<PersonObservation> people_;
  Summary summary_;
};

Tracker::Tracker(const TrackerOptions& options) : impl_(std::make_unique<Impl>(options, TrackerSetup{})) {}
Tracker::Tracker(const TrackerOptions& options, const TrackerSetup& setup)
    : impl_(std::make_unique<Impl>(options, setup)) {}
Tracker::~Tracker() = default;

void Tracker::ProcessFrame(const cv::Mat& bgr, int64_t frame_index, double timestamp_ms) {
  impl_->ProcessFrame(bgr, frame_index, timestamp_ms);
}

std::vector<TrackGrowth> Tracker::TakeGrowth() { return impl_->TakeGrowth(); }
int64_t Tracker::last_output_frame() const { return impl_->last_output_frame(); }
const cv::Mat* Tracker::scaled_frame() const { return impl_->scaled_frame(); }
TrackingResult Tracker::Finish() { return impl_->Finish(); }

}  // namespace vidx
