#include "indexer/index_video.h"

#include <memory>

#include <opencv2/core.hpp>

#include "core/limits.h"
#include "indexer/recognition.h"
#include "indexer/video_source.h"

namespace vidx {
namespace indexer_internal {
namespace {

// Decoding stopped this many frames short of what the container announced
// before we call the video partial (announced counts of AVI/MP4 are exact;
// a frame or two of slack covers rounding in the container's duration).
constexpr int64_t kAnnouncedFrameSlack = 2;

// The first pass of self-calibration: people who walk alone in the first
// period_s seconds, tracked without a camera.
StatusOr<CameraEstimate> EstimateCamera(VideoSource* source, const IndexOptions& options, TrackerSetup setup,
                                        const std::atomic<bool>* cancel) {
  setup.collect_people = true;
  setup.people_trim_fraction = options.calibration.silhouette_trim;
  setup.camera.reset();
  TrackerOptions tracker_options = options.tracker;
  tracker_options.background.morphology_kernel_person_h = options.calibration.morphology_kernel_person_h;
  Tracker tracker(tracker_options, setup);
  DecodedFrame frame;
  const double end_ms = 1000.0 * options.calibration.period_s;
  // A little under the interval, so that 10 frames/s footage at 0.2 s keeps every second frame.
  const double interval_ms = 900.0 * options.calibration.frame_interval_s;
  double last_ms = -1e300;
  while (source->Read(&frame) && frame.timestamp_ms <= end_ms) {
    if (cancel && cancel->load()) return Status::Aborted("interrupted");
    if (frame.bgr.size() != cv::Size(source->info().width, source->info().height)) break;
    if (frame.timestamp_ms - last_ms < interval_ms) continue;
    last_ms = frame.timestamp_ms;
    tracker.ProcessFrame(frame.bgr, frame.index, frame.timestamp_ms);
  }
  const TrackingResult result = tracker.Finish();
  SelfCalibrationOptions o;
  o.person_height_m = options.calibration.person_height_m;
  o.horizon_from_lean = options.calibration.horizon_from_lean;
  if (cancel && cancel->load()) return Status::Aborted("interrupted");
  return EstimateCameraFromPeople(result.people, result.working_size, o, cancel);
}

// Without a camera: estimates one from the start of the video into `setup`
// and `estimate` (or says in `note` why not), then reopens the video for the
// tracking pass. Aborted when cancelled; another error fails the video.
Status SelfCalibrate(const std::string& path, const IndexOptions& options, const std::atomic<bool>* cancel,
                     std::unique_ptr<VideoSource>* source, TrackerSetup* setup, std::optional<CameraEstimate>* estimate,
                     std::string* note) {
  try {
    auto found = EstimateCamera(source->get(), options, *setup, cancel);
    if (!found.ok() && found.status().code() == Status::Code::kAborted) return found.status();
    if (found.ok()) {
      setup->camera = found->ToCamera();
      *estimate = *found;
    } else {
      *note = "camera not estimated (" + found.status().message() + "); tracked without one";
    }
  } catch (const std::exception& e) {
    return Status::Internal(std::string("internal error while estimating the camera (please report): ") + e.what());
  }
  VIDX_ASSIGN_OR_RETURN(*source, VideoSource::Open(path, {kPipelineDecodeAheadFrames}));
  return Status::Ok();
}

// The group's shared camera for this video, unless it does not fit the
// video's size (then the video is self-calibrated alone, and `note` says why).
void UseGroupCamera(const GroupCamera& group, const IndexOptions& options, const VideoInfo& info, TrackerSetup* setup,
                    std::optional<int64_t>* camera_id, std::string* note) {
  auto camera = Camera::FromJson(group.calibration_json, "camera group");
  TrackerSetup with = *setup;
  if (camera.ok()) with.camera = std::move(camera).value();
  const Status fits =
      camera.ok() ? ValidateTrackerSetup(options.tracker, with, info.width, info.height) : camera.status();
  if (!fits.ok()) {
    *note = group.note + " not used: " + fits.message();
    return;
  }
  *setup = std::move(with);
  *camera_id = group.camera_id;
  *note = group.note;
}

// A result with the file facts of the job, before the video is opened.
JobResult StartResult(const Job& job, const LoadedSetup& setup, int64_t run_id) {
  JobResult r;
  r.data.run_id = run_id;
  r.data.camera_id = setup.camera_id;
  r.data.info.path = job.path;
  r.data.info.size_bytes = job.stat.size_bytes;
  r.data.info.mtime_ns = job.stat.mtime_ns;
  r.data.info.fingerprint = job.fingerprint;
  r.outcome.path = job.path;
  return r;
}

// `r` turned into a failed video: no tracks or events, `message` as the error.
JobResult Failed(JobResult r, const std::string& message, Clock::time_point start) {
  r.data.status = kVideoFailed;
  r.data.error = message;
  r.data.tracks.clear();
  r.data.events.clear();
  r.outcome.kind = VideoOutcomeKind::kFailed;
  r.outcome.message = message;
  r.outcome.seconds = SecondsSince(start);
  return r;
}

// Appends `note` to an outcome's message, after a "; " when it has one.
void AppendNote(const std::string& note, std::string* message) {
  if (!note.empty()) *message += (message->empty() ? "" : "; ") + note;
}

// The camera of a video that has none from the batch: its group's shared one,
// else (with self_calibrate) one estimated from its start, which reopens
// `source`. `note` says what was used or why not. Aborted when cancelled.
Status ChooseCamera(const Job& job, const IndexOptions& options, const VideoInfo& announced,
                    const std::atomic<bool>* cancel, std::unique_ptr<VideoSource>* source, TrackerSetup* setup,
                    JobResult* r, std::string* note) {
  if (!setup->camera && job.group_camera != nullptr) {
    UseGroupCamera(*job.group_camera, options, announced, setup, &r->data.camera_id, note);
  }
  if (!setup->camera && options.calibration.self_calibrate) {
    return SelfCalibrate(job.path, options, cancel, source, setup, &r->estimate, note);
  }
  return Status::Ok();
}

// Recognition in the tracking pass (ActionsWhileTracking). A failure in it
// keeps the tracks: the video goes on without segments, and Finish() says why.
class PassRecognition {
 public:
  PassRecognition(const IndexOptions& options, const ActionModelSetup& model, const VideoInfo& info) : model_(model) {
    if (!model.classifier) return;
    // The frames wait through the tracker's training period and the feature
    // box height's window, with a second to spare.
    const double max_lag_s = options.tracker.background.training_period_s + options.actions.height_window_s + 1.0;
    Guard([&] {
      actions_ = std::make_unique<ActionsWhileTracking>(*model.classifier, options.actions, info, max_lag_s);
    });
  }
  void AddFrame(const DecodedFrame& frame, Tracker* tracker) {
    if (actions_) Guard([&] { actions_->AddFrame(frame.bgr, frame.index, tracker); });
  }
  // The segments into r, after the tracker finished with `tracking`; the
  // warning, if any.
  std::string Finish(const TrackingResult& tracking, JobResult* r) {
    if (!model_.classifier) return "";
    if (actions_) {
      Guard([&] {
        RecognitionResult recognized = actions_->Finish(tracking);
        r->data.segments = std::move(recognized.segments);
        r->data.model_id = model_.model_id;
        warning_ = recognized.warning;
      });
    }
    r->outcome.segments = static_cast<int64_t>(r->data.segments.size());
    return warning_;
  }

 private:
  template <typename F>
  void Guard(F&& f) {
    try {
      f();
    } catch (const std::exception& e) {
      actions_.reset();
      warning_ = std::string("action recognition failed: ") + e.what() + " (tracks kept)";
    }
  }

  const ActionModelSetup& model_;
  std::unique_ptr<ActionsWhileTracking> actions_;
  std::string warning_;
};

// The outcome of a tracking pass that read `frames` frames: status, partial
// reason and counts into r.
void RecordPass(const VideoInfo& announced, int64_t frames, double last_ms, std::string stop_reason, JobResult* r) {
  r->data.info.frame_count = frames;
  r->data.info.duration_ms = frames > 0 ? last_ms + 1000.0 / announced.fps : 0;
  if (stop_reason.empty() && announced.frame_count > 0 && frames + kAnnouncedFrameSlack < announced.frame_count) {
    stop_reason = "decoding stopped after " + std::to_string(frames) + " of the " +
                  std::to_string(announced.frame_count) +
                  " frames the container announces (truncated or damaged file); indexed what decoded";
  }
  r->data.status = stop_reason.empty() ? kVideoIndexed : kVideoPartial;
  r->data.error = stop_reason;
  r->outcome.kind = stop_reason.empty() ? VideoOutcomeKind::kIndexed : VideoOutcomeKind::kPartial;
  r->outcome.message = stop_reason;
  r->outcome.frames = frames;
  r->outcome.tracks = static_cast<int64_t>(r->data.tracks.size());
  r->outcome.video_ms = r->data.info.duration_ms;
}

// The tracking pass over every frame of `source` into r: tracks, events,
// summary, frame count and duration, status and outcome, and with a model the
// segments, recognised from the same frames. Decoding that stops early (a
// frame of another size, fewer frames than announced) makes the video
// partial; `recognition_note` says what went wrong in recognition, if
// anything. False when cancelled.
bool TrackFrames(const Job& job, const IndexOptions& options, const TrackerSetup& tracker_setup,
                 const ActionModelSetup& model, const VideoInfo& announced, VideoSource* source,
                 IndexListener* listener, const std::atomic<bool>* cancel, JobResult* r,
                 std::string* recognition_note) {
  Tracker tracker(options.tracker, tracker_setup);
  PassRecognition recognition(options, model, announced);
  DecodedFrame frame;
  int64_t frames = 0;
  double last_ms = 0;
  std::string stop_reason;
  while (source->Read(&frame)) {
    if (cancel && cancel->load()) return false;
    if (frame.bgr.cols != announced.width || frame.bgr.rows != announced.height) {
      stop_reason = "frame " + std::to_string(frame.index) + " changes size to " + std::to_string(frame.bgr.cols) +
                    "x" + std::to_string(frame.bgr.rows) + "; indexed the frames before it";
      break;
    }
    tracker.ProcessFrame(frame.bgr, frame.index, frame.timestamp_ms);
    recognition.AddFrame(frame, &tracker);
    ++frames;
    last_ms = frame.timestamp_ms;
    if (listener && frames % 8 == 0) listener->OnFrames(job.path, frames, 1);
  }
  if (listener) listener->OnFrames(job.path, frames, 1);
  TrackingResult result = tracker.Finish();
  if (cancel && cancel->load()) return false;
  *recognition_note = recognition.Finish(result, r);
  r->data.tracks = std::move(result.tracks);
  r->data.events = std::move(result.events);
  r->summary = std::move(result.summary);
  RecordPass(announced, frames, last_ms, stop_reason, r);
  return true;
}

}  // namespace

JobResult ProcessVideo(const Job& job, const IndexOptions& options, const LoadedSetup& setup, int64_t run_id,
                       IndexListener* listener, const std::atomic<bool>* cancel) {
  const auto start = Clock::now();
  JobResult r = StartResult(job, setup, run_id);
  auto source_or = VideoSource::Open(job.path, {kPipelineDecodeAheadFrames});
  if (!source_or.ok()) return Failed(std::move(r), source_or.status().message(), start);
  std::unique_ptr<VideoSource> source = std::move(source_or).value();
  const VideoInfo announced = source->info();
  r.data.info.fps = announced.fps;
  r.data.info.width = announced.width;
  r.data.info.height = announced.height;
  TrackerSetup tracker_setup = setup.tracker;
  tracker_setup.pixel_aspect = announced.pixel_aspect;
  tracker_setup.cancel = cancel;
  Status fits = ValidateTrackerSetup(options.tracker, tracker_setup, announced.width, announced.height);
  if (!fits.ok()) return Failed(std::move(r), fits.message(), start);
  if (listener) listener->OnVideoStart(job.path, announced.frame_count, 1);
  std::string calibration_note;
  const Status camera = ChooseCamera(job, options, announced, cancel, &source, &tracker_setup, &r, &calibration_note);
  if (camera.code() == Status::Code::kAborted) {
    r.cancelled = true;
    return r;
  }
  if (!camera.ok()) return Failed(std::move(r), camera.message(), start);
  try {
    std::string recognition_note;
    if (!TrackFrames(job, options, tracker_setup, setup.model, announced, source.get(), listener, cancel, &r,
                     &recognition_note)) {
      r.cancelled = true;
      return r;
    }
    AppendNote(calibration_note, &r.outcome.message);
    AppendNote(recognition_note, &r.outcome.message);
  } catch (const std::exception& e) {
    return Failed(std::move(r), std::string("internal error while tracking (please report): ") + e.what(), start);
  }
  r.outcome.seconds = SecondsSince(start);
  return r;
}

}  // namespace indexer_internal

using indexer_internal::EstimateCamera;

StatusOr<CameraEstimate> EstimateVideoCamera(const std::string& path, const IndexOptions& options,
                                             const std::atomic<bool>* cancel) {
  VIDX_RETURN_IF_ERROR(options.Validate());
  VIDX_ASSIGN_OR_RETURN(std::unique_ptr<VideoSource> source, VideoSource::Open(path));
  TrackerSetup setup;
  setup.pixel_aspect = source->info().pixel_aspect;
  VIDX_RETURN_IF_ERROR(ValidateTrackerSetup(options.tracker, setup, source->info().width, source->info().height));
  return EstimateCamera(source.get(), options, setup, cancel);
}

}  // namespace vidx
