#include "indexer/recognition.h"

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <exception>
#include <map>
#include <mutex>
#include <thread>

#include <opencv2/imgproc.hpp>

#include "indexer/video_source.h"
#include "tracker/tracker.h"

namespace vidx {
namespace {

// `points` with their boxes in the pixels of frames scaled by (sx, sy) (image
// velocities too; ground ones stay in m/s).
void ScalePoints(double sx, double sy, std::vector<TrackPoint>* points) {
  if (sx == 1 && sy == 1) return;
  for (TrackPoint& p : *points) {
    p.box = {p.box.x * sx, p.box.y * sy, p.box.w * sx, p.box.h * sy};
    if (!p.world_x_m) {
      p.velocity_x *= sx;
      p.velocity_y *= sy;
    }
  }
}

// The pedestrians of `tracks`, scaled as ScalePoints.
std::vector<Track> ScaledPedestrians(const std::vector<Track>& tracks, double sx, double sy) {
  std::vector<Track> out;
  for (const Track& t : tracks) {
    if (t.kind != kTrackKindPedestrian || t.points.empty()) continue;
    out.push_back(t);
    ScalePoints(sx, sy, &out.back().points);
  }
  return out;
}

// The frame size recognition works at: options.working_height lines, square
// pixels; the video's own size when that is 0 or the same.
cv::Size RecognitionSize(const SegmenterOptions& options, const VideoInfo& info) {
  if (options.working_height <= 0 || info.height <= 0) return {info.width, info.height};
  return WorkingSize(options.working_height, info.width, info.height, info.pixel_aspect);
}

double VideoFps(const VideoInfo& info) { return info.fps > 0 ? info.fps : 25.0; }

}  // namespace

struct ActionsWhileTracking::Impl {
  struct Waiting {
    cv::Mat gray;
    int64_t index = -1;  // -1: no frame.
  };
  // What one tracker frame brings: the tracks' growth, the frame (if used), and the last frame out.
  struct Step {
    std::vector<TrackGrowth> growth;
    Waiting frame;
    int64_t output_frame = -1;
  };
  // Steps handed to the worker thread wait in a queue of at most this many.
  static constexpr size_t kMaxQueuedSteps = 8;

  Impl(const WindowClassifier& classifier, const SegmenterOptions& options, const VideoInfo& info, double max_lag_s,
       bool threaded)
      : segmenter(classifier, options, VideoFps(info)), size(RecognitionSize(options, info)), threaded(threaded) {
    scaled = size != cv::Size(info.width, info.height);
    sx = scaled ? 1.0 * size.width / info.width : 1.0;
    sy = scaled ? 1.0 * size.height / info.height : 1.0;
    capacity = std::max<size_t>(2, static_cast<size_t>(std::ceil(max_lag_s * VideoFps(info) / segmenter.frame_step())));
  }

  ~Impl() { Stop(); }

  void Add(int64_t running_id, std::vector<TrackPoint> points, bool closed) {
    given[running_id] += points.size();
    ScalePoints(sx, sy, &points);
    segmenter.AddTrackPoints(running_id, points, closed);
  }

  // Feeds the waiting frames that are ready (all of them with `all`), and the
  // oldest beyond the capacity whether ready or not.
  void Feed(int64_t output_frame, bool all) {
    while (!waiting.empty()) {
      const Waiting& w = waiting.front();
      const bool ready = all || (w.index <= output_frame && segmenter.ReadyFor(w.index));
      if (!ready && waiting.size() <= capacity) break;
      if (!ready) ++forced;
      segmenter.AddFrame(w.gray, w.index);
      waiting.pop_front();
    }
  }

  void Process(Step step) {
    for (TrackGrowth& g : step.growth) Add(g.running_id, std::move(g.points), g.closed);
    if (step.frame.index >= 0) waiting.push_back(std::move(step.frame));
    Feed(step.output_frame, false);
  }

  // In the worker thread: the queued steps in order, until stopped.
  void Work() {
    for (;;) {
      Step step;
      {
        std::unique_lock<std::mutex> lock(mutex);
        changed.wait(lock, [&] { return stop || !queue.empty(); });
        if (queue.empty() || abandon) return;
        step = std::move(queue.front());
        queue.pop_front();
      }
      changed.notify_all();
      if (error) continue;
      try {
        Process(std::move(step));
      } catch (...) {
        error = std::current_exception();
      }
    }
  }

  void Enqueue(Step step) {
    if (!worker.joinable()) worker = std::thread(&Impl::Work, this);
    std::unique_lock<std::mutex> lock(mutex);
    changed.wait(lock, [&] { return queue.size() < kMaxQueuedSteps; });
    queue.push_back(std::move(step));
    changed.notify_all();
  }

  // Waits for the worker to finish the queue (with `drop`, to stop at once);
  // what it threw is then in `error`.
  void Stop(bool drop = true) {
    if (worker.joinable()) {
      {
        std::lock_guard<std::mutex> lock(mutex);
        stop = true;
        abandon = drop;
      }
      changed.notify_all();
      worker.join();
    }
  }

  TrackSegmenter segmenter;
  cv::Size size;
  const bool threaded;  // Steps go to the worker thread.
  bool scaled = false;
  double sx = 1, sy = 1;
  size_t capacity = 2;
  std::deque<Waiting> waiting;
  std::map<int64_t, size_t> given;  // Running track id -> points given to the segmenter.
  cv::Mat scratch, working;
  int64_t decoded = 0;
  int64_t forced = 0;

  std::thread worker;
  std::mutex mutex;
  std::condition_variable changed;
  std::deque<Step> queue;
  bool stop = false;
  bool abandon = false;
  std::exception_ptr error;  // Set by the worker; read after it has stopped.
};

ActionsWhileTracking::ActionsWhileTracking(const WindowClassifier& classifier, const SegmenterOptions& options,
                                           const VideoInfo& info, double max_lag_s, bool threaded)
    : impl_(std::make_unique<Impl>(classifier, options, info, max_lag_s, threaded)) {}

ActionsWhileTracking::~ActionsWhileTracking() = default;

void ActionsWhileTracking::AddFrame(const cv::Mat& bgr, int64_t frame_index, Tracker* tracker) {
  Impl& m = *impl_;
  Impl::Step step;
  for (TrackGrowth& g : tracker->TakeGrowth()) {
    if (g.kind == kTrackKindPedestrian) step.growth.push_back(std::move(g));
  }
  step.output_frame = tracker->last_output_frame();
  ++m.decoded;
  if (m.segmenter.Uses(frame_index)) {
    const cv::Mat* frame = &bgr;
    if (m.scaled) {
      // The tracker's own scaled frame when it is at the recognition size.
      const cv::Mat* scaled = tracker->scaled_frame();
      if (scaled == nullptr || scaled->size() != m.size) {
        ResizeToWorking(bgr, m.size, &m.scratch, &m.working);
        scaled = &m.working;
      }
      frame = scaled;
    }
    step.frame.index = frame_index;
    if (frame->channels() == 3) {
      cv::cvtColor(*frame, step.frame.gray, cv::COLOR_BGR2GRAY);
    } else {
      step.frame.gray = frame->clone();
    }
  }
  if (!m.threaded) {
    m.Process(std::move(step));
    return;
  }
  m.Enqueue(std::move(step));
}

RecognitionResult ActionsWhileTracking::Finish(const TrackingResult& tracking) {
  Impl& m = *impl_;
  m.Stop(false);
  if (m.error) std::rethrow_exception(m.error);
  std::map<int64_t, int64_t> final_id;  // Running id -> the result's local id.
  for (size_t i = 0; i < tracking.tracks.size(); ++i) {
    const Track& t = tracking.tracks[i];
    if (t.kind != kTrackKindPedestrian || i >= tracking.running_ids.size()) continue;
    const int64_t running = tracking.running_ids[i];
    final_id[running] = t.local_id;
    const size_t given = m.given[running];
    if (given < t.points.size()) {
      m.Add(running, std::vector<TrackPoint>(t.points.begin() + static_cast<std::ptrdiff_t>(given), t.points.end()),
            true);
    }
  }
  m.Feed(0, true);
  RecognitionResult result;
  result.frames_decoded = m.decoded;
  for (ActionSegment& s : m.segmenter.Finish()) {
    auto it = final_id.find(s.track_local_id);
    if (it == final_id.end()) continue;  // A track the tracker dropped (too short).
    s.track_local_id = it->second;
    result.segments.push_back(std::move(s));
  }
  std::stable_sort(result.segments.begin(), result.segments.end(),
                   [](const ActionSegment& a, const ActionSegment& b) { return a.track_local_id < b.track_local_id; });
  if (m.forced > 0) {
    result.warning = std::to_string(m.forced) + " frames were recognised before their tracks were final";
  }
  return result;
}

StatusOr<RecognitionResult> RecognizeVideoActions(const std::string& path, const std::vector<Track>& tracks,
                                                  const WindowClassifier& classifier, const SegmenterOptions& options,
                                                  const std::atomic<bool>* cancel,
                                                  const std::function<void(int64_t)>& progress) {
  VIDX_RETURN_IF_ERROR(options.Validate());
  RecognitionResult result;
  const bool any = std::any_of(tracks.begin(), tracks.end(),
                               [](const Track& t) { return t.kind == kTrackKindPedestrian && !t.points.empty(); });
  if (!any) return result;
  VIDX_ASSIGN_OR_RETURN(std::unique_ptr<VideoSource> source, VideoSource::Open(path, {kPipelineDecodeAheadFrames}));
  const VideoInfo& info = source->info();
  const double fps = VideoFps(info);
  const cv::Size size = RecognitionSize(options, info);
  const bool scaled = size != cv::Size(info.width, info.height);
  const std::vector<Track> pedestrians = ScaledPedestrians(tracks, scaled ? 1.0 * size.width / info.width : 1.0,
                                                           scaled ? 1.0 * size.height / info.height : 1.0);
  TrackSegmenter segmenter(classifier, options, pedestrians, fps);
  DecodedFrame frame;
  cv::Mat scratch, working;
  const int64_t last = segmenter.last_needed_frame();
  int64_t decoded = 0;
  while (decoded <= last && source->Read(&frame)) {
    if (cancel && cancel->load()) return Status::Aborted("recognition interrupted");
    if (scaled) ResizeToWorking(frame.bgr, size, &scratch, &working);
    segmenter.AddFrame(scaled ? working : frame.bgr, frame.index);
    ++decoded;
    if (progress && decoded % 16 == 0) progress(decoded);
  }
  if (progress) progress(decoded);
  if (decoded <= last) {
    result.warning = "decoding stopped at frame " + std::to_string(decoded) + " before the tracks' last frame " +
                     std::to_string(last) + "; actions recognised in what decoded";
  }
  result.frames_decoded = decoded;
  result.segments = segmenter.Finish();
  return result;
}

}  // namespace vidx
