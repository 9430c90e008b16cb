#include "indexer/indexer.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "core/limits.h"
#include "core/options.h"
#include "indexer/camera_groups.h"
#include "indexer/inputs.h"
#include "indexer/options_json.h"
#include "indexer/video_source.h"
#include "tracker/tracker.h"

namespace vidx {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// A video to decode, with the file facts gathered before the work started.
struct Job {
  std::string path;
  FileStat stat;
  std::string fingerprint;
  const GroupCamera* group_camera = nullptr;  // The camera its group shares, if any.
};

struct JobResult {
  VideoIndexData data;
  std::optional<CameraEstimate> estimate;  // Self-calibrated camera (working-frame pixels).
  VideoOutcome outcome;
  Summary summary;
  bool cancelled = false;
};

// Decoding stopped this many frames short of what the container announced
// before we call the video partial (announced counts of AVI/MP4 are exact;
// a frame or two of slack covers rounding in the container's duration).
constexpr int64_t kAnnouncedFrameSlack = 2;

// What the batch knows about the scene, loaded once before any video.
struct LoadedSetup {
  TrackerSetup tracker;
  std::optional<int64_t> camera_id;
  ActionModelSetup model;
};

StatusOr<std::string> ReadWholeFile(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::NotFound(std::string("cannot read ") + what + " file " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

StatusOr<LoadedSetup> LoadSetup(IndexDb* db, const IndexSetupFiles& files) {
  LoadedSetup setup;
  setup.model = files.model;
  if (!files.camera_path.empty()) {
    VIDX_ASSIGN_OR_RETURN(std::string text, ReadWholeFile(files.camera_path, "camera"));
    VIDX_ASSIGN_OR_RETURN(Camera camera, Camera::FromText(text, files.camera_path));
    const bool json = Camera::IsJsonText(text);
    nlohmann::json calibration = {{"format", json ? "vidx-camera" : "tsai-xml"},
                                  {"source", files.camera_path},
                                  {json ? "json" : "xml", text}};
    VIDX_ASSIGN_OR_RETURN(std::string fingerprint, FingerprintFile(files.camera_path));
    VIDX_ASSIGN_OR_RETURN(int64_t id, db->UpsertCamera(std::filesystem::path(files.camera_path).filename().string(),
                                                       std::filesystem::absolute(files.camera_path).string(),
                                                       camera.width_px(), camera.height_px(), calibration.dump(),
                                                       fingerprint));
    setup.camera_id = id;
    setup.tracker.camera = std::move(camera);
  }
  if (!files.scene_path.empty()) {
    VIDX_ASSIGN_OR_RETURN(std::string json, ReadWholeFile(files.scene_path, "scene"));
    VIDX_ASSIGN_OR_RETURN(SceneKnowledge scene, ParseSceneJson(json, files.scene_path));
    setup.tracker.scene = std::move(scene);
  }
  return setup;
}

// The first pass of self-calibration: people who walk alone in the first
// period_s seconds, tracked without a camera.
StatusOr<CameraEstimate> EstimateCamera(VideoSource* source, const IndexOptions& options, TrackerSetup setup,
                                        const std::atomic<bool>* cancel) {
  setup.collect_people = true;
  setup.camera.reset();
  Tracker tracker(options.tracker, setup);
  DecodedFrame frame;
  const double end_ms = 1000.0 * options.calibration.period_s;
  // A little under the interval, so that 10 frames/s footage at 0.2 s keeps every second frame.
  // Every frame by default: at 5 frames/s PETS gave fewer good observations (horizon error 6.8%
  // against 4.0%).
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
  if (cancel && cancel->load()) return Status::Aborted("interrupted");
  return EstimateCameraFromPeople(result.people, result.working_size, o, cancel);
}

// Without a camera: estimates one from the start of the video into `setup`
// and `estimate` (or says in `note` why not), then reopens the video for the
// tracking pass. Aborted when cancelled; another error fails the video.
Status SelfCalibrate(const std::string& path, const IndexOptions& options, const std::atomic<bool>* cancel,
                     std::unique_ptr<VideoSource>* source, TrackerSetup* setup,
                     std::optional<CameraEstimate>* estimate, std::string* note) {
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
void UseGroupCamera(const GroupCamera& group, const IndexOptions& options, const VideoInfo& info,
                    TrackerSetup* setup, std::optional<int64_t>* camera_id, std::string* note) {
  auto camera = Camera::FromJson(group.calibration_json, "camera group");
  TrackerSetup with = *setup;
  if (camera.ok()) with.camera = std::move(camera).value();
  const Status fits = camera.ok() ? ValidateTrackerSetup(options.tracker, with, info.width, info.height)
                                  : camera.status();
  if (!fits.ok()) {
    *note = group.note + " not used: " + fits.message();
    return;
  }
  *setup = std::move(with);
  *camera_id = group.camera_id;
  *note = group.note;
}

JobResult ProcessVideo(const Job& job, const IndexOptions& options, const LoadedSetup& setup, int64_t run_id,
                       IndexListener* listener, const std::atomic<bool>* cancel) {
  const auto start = Clock::now();
  JobResult r;
  r.data.run_id = run_id;
  r.data.camera_id = setup.camera_id;
  r.data.info.path = job.path;
  r.data.info.size_bytes = job.stat.size_bytes;
  r.data.info.mtime_ns = job.stat.mtime_ns;
  r.data.info.fingerprint = job.fingerprint;
  r.outcome.path = job.path;

  auto fail = [&](const std::string& message) {
    r.data.status = kVideoFailed;
    r.data.error = message;
    r.data.tracks.clear();
    r.data.events.clear();
    r.outcome.kind = VideoOutcomeKind::kFailed;
    r.outcome.message = message;
    r.outcome.seconds = SecondsSince(start);
    return r;
  };

  auto source_or = VideoSource::Open(job.path, {kPipelineDecodeAheadFrames});
  if (!source_or.ok()) return fail(source_or.status().message());
  std::unique_ptr<VideoSource> source = std::move(source_or).value();
  const VideoInfo announced = source->info();
  r.data.info.fps = announced.fps;
  r.data.info.width = announced.width;
  r.data.info.height = announced.height;
  TrackerSetup tracker_setup = setup.tracker;
  tracker_setup.pixel_aspect = announced.pixel_aspect;
  tracker_setup.cancel = cancel;
  Status fits = ValidateTrackerSetup(options.tracker, tracker_setup, announced.width, announced.height);
  if (!fits.ok()) return fail(fits.message());
  if (listener) listener->OnVideoStart(job.path, announced.frame_count, setup.model.classifier ? 2 : 1);
  std::string calibration_note;
  if (!tracker_setup.camera && job.group_camera != nullptr) {
    UseGroupCamera(*job.group_camera, options, announced, &tracker_setup, &r.data.camera_id, &calibration_note);
  }
  if (!tracker_setup.camera && options.calibration.self_calibrate) {
    const Status calibrated =
        SelfCalibrate(job.path, options, cancel, &source, &tracker_setup, &r.estimate, &calibration_note);
    if (calibrated.code() == Status::Code::kAborted) {
      r.cancelled = true;
      return r;
    }
    if (!calibrated.ok()) return fail(calibrated.message());
  }

  try {
    Tracker tracker(options.tracker, tracker_setup);
    DecodedFrame frame;
    int64_t frames = 0;
    double last_ms = 0;
    std::string stop_reason;
    while (source->Read(&frame)) {
      if (cancel && cancel->load()) {
        r.cancelled = true;
        return r;
      }
      if (frame.bgr.cols != announced.width || frame.bgr.rows != announced.height) {
        stop_reason = "frame " + std::to_string(frame.index) + " changes size to " +
                      std::to_string(frame.bgr.cols) + "x" + std::to_string(frame.bgr.rows) +
                      "; indexed the frames before it";
        break;
      }
      tracker.ProcessFrame(frame.bgr, frame.index, frame.timestamp_ms);
      ++frames;
      last_ms = frame.timestamp_ms;
      if (listener && frames % 8 == 0) listener->OnFrames(job.path, frames, 1);
    }
    if (listener) listener->OnFrames(job.path, frames, 1);
    TrackingResult result = tracker.Finish();
    r.data.tracks = std::move(result.tracks);
    r.data.events = std::move(result.events);
    r.summary = std::move(result.summary);
    r.data.info.frame_count = frames;
    r.data.info.duration_ms = frames > 0 ? last_ms + 1000.0 / announced.fps : 0;
    if (stop_reason.empty() && announced.frame_count > 0 && frames + kAnnouncedFrameSlack < announced.frame_count) {
      stop_reason = "decoding stopped after " + std::to_string(frames) + " of the " +
                    std::to_string(announced.frame_count) +
                    " frames the container announces (truncated or damaged file); indexed what decoded";
    }
    r.data.status = stop_reason.empty() ? kVideoIndexed : kVideoPartial;
    r.data.error = stop_reason;
    r.outcome.kind = stop_reason.empty() ? VideoOutcomeKind::kIndexed : VideoOutcomeKind::kPartial;
    r.outcome.message = stop_reason;
    if (!calibration_note.empty()) {
      r.outcome.message += (r.outcome.message.empty() ? "" : "; ") + calibration_note;
    }
    r.outcome.frames = frames;
    r.outcome.tracks = static_cast<int64_t>(r.data.tracks.size());
    r.outcome.video_ms = r.data.info.duration_ms;
    if (setup.model.classifier) {
      // Second pass: sliding-window recognition along the finished tracks
      // (the same code as `vidx rescore`).
      auto recognized = RecognizeVideoActions(job.path, r.data.tracks, *setup.model.classifier, options.actions, cancel,
                                              [&](int64_t decoded) {
                                                if (listener) listener->OnFrames(job.path, decoded, 2);
                                              });
      if (!recognized.ok() && recognized.status().code() == Status::Code::kAborted) {
        r.cancelled = true;
        return r;
      }
      std::string warning;
      if (!recognized.ok()) {
        warning = "action recognition failed: " + recognized.status().message() + " (tracks kept)";
      } else {
        r.data.segments = std::move(recognized->segments);
        r.data.model_id = setup.model.model_id;
        warning = recognized->warning;
      }
      if (!warning.empty()) {
        r.outcome.message += (r.outcome.message.empty() ? "" : "; ") + warning;
      }
      r.outcome.segments = static_cast<int64_t>(r.data.segments.size());
    }
  } catch (const std::exception& e) {
    return fail(std::string("internal error while tracking (please report): ") + e.what());
  }
  r.outcome.seconds = SecondsSince(start);
  return r;
}

bool ProcessAlive(int64_t pid) {
  if (pid <= 0) return false;
  return kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

std::string ThisHost() {
  char buffer[256] = {0};
  if (gethostname(buffer, sizeof(buffer) - 1) != 0) return "unknown";
  return buffer;
}

// Decides what needs work: the jobs, in input order. Everything else (input
// errors, unreadable files, videos indexed and unchanged) is reported at once.
StatusOr<std::deque<Job>> PlanJobs(IndexDb* db, const std::vector<InputFile>& files, const IndexOptions& options,
                                   int64_t run_id, IndexListener* listener, IndexReport* report) {
  std::deque<Job> jobs;
  for (const InputFile& f : files) {
    VideoOutcome skip;
    skip.path = f.path.empty() ? f.given : f.path;
    if (!f.error.empty()) {
      skip.kind = VideoOutcomeKind::kFailed;
      skip.message = f.error;
    } else {
      auto st = StatFile(f.path);
      auto fp = st.ok() ? FingerprintFile(f.path) : StatusOr<std::string>(st.status());
      if (!fp.ok()) {
        skip.kind = VideoOutcomeKind::kFailed;
        skip.message = fp.status().message();
        // An unreadable file (permission, a link loop, a FIFO) is recorded
        // as failed with the reason, as a video that does not decode is.
        VideoIndexData failed;
        failed.run_id = run_id;
        failed.info.path = f.path;
        failed.status = kVideoFailed;
        failed.error = skip.message;
        VIDX_RETURN_IF_ERROR(db->StoreVideo(failed).status());
      } else {
        VIDX_ASSIGN_OR_RETURN(auto existing, db->FindVideo(f.path));
        const bool unchanged = existing && existing->info.size_bytes == st->size_bytes &&
                               existing->info.mtime_ns == st->mtime_ns && existing->info.fingerprint == *fp;
        const bool done_before = existing && existing->status != kVideoFailed;
        if (unchanged && !options.reindex && (done_before || !options.retry_failed)) {
          skip.kind = VideoOutcomeKind::kSkipped;
          skip.message = "already indexed and unchanged (use --reindex to index again)";
          skip.frames = 0;
        } else {
          jobs.push_back(Job{f.path, *st, *fp});
          continue;
        }
      }
    }
    report->videos.push_back(skip);
    if (listener) listener->OnVideoDone(skip);
  }

  return jobs;
}

// Without a camera: the shared camera of each job's camera group
// (indexer/camera_groups.h) into `cameras`, and each job pointing at its own.
// Interrupted: no jobs left.
Status AssignGroupCameras(IndexDb* db, const IndexOptions& options, const std::atomic<bool>* cancel,
                          IndexListener* listener, std::deque<Job>* jobs,
                          std::map<std::string, GroupCamera>* cameras) {
  std::vector<std::string> paths;
  for (const Job& j : *jobs) paths.push_back(j.path);
  std::vector<std::string> notes;
  auto groups = ResolveGroupCameras(db, paths, options, cancel, &notes);
  if (!groups.ok() && groups.status().code() != Status::Code::kAborted) return groups.status();
  if (groups.ok()) *cameras = std::move(groups).value();
  if (!groups.ok()) jobs->clear();  // Interrupted: nothing to do; the run is recorded as interrupted.
  for (Job& j : *jobs) {
    auto it = cameras->find(CameraGroupOf(j.path, options.calibration));
    if (it != cameras->end()) j.group_camera = &it->second;
  }
  if (listener) for (const std::string& n : notes) listener->OnNote(n);
  return Status::Ok();
}

}  // namespace

const char* VideoOutcomeName(VideoOutcomeKind kind) {
  switch (kind) {
    case VideoOutcomeKind::kIndexed: return "indexed";
    case VideoOutcomeKind::kPartial: return "partial";
    case VideoOutcomeKind::kSkipped: return "skipped";
    case VideoOutcomeKind::kFailed: return "failed";
  }
  return "unknown";
}

Status CalibrationOptions::Validate() const {
  VIDX_RETURN_IF_ERROR(ValidateRanges(*this, "calibration."));
  if (!group.empty()) VIDX_RETURN_IF_ERROR(CheckLabel(group, "calibration.group"));
  return Status::Ok();
}

StatusOr<CameraEstimate> EstimateVideoCamera(const std::string& path, const IndexOptions& options,
                                             const std::atomic<bool>* cancel) {
  VIDX_RETURN_IF_ERROR(options.Validate());
  VIDX_ASSIGN_OR_RETURN(std::unique_ptr<VideoSource> source, VideoSource::Open(path));
  TrackerSetup setup;
  setup.pixel_aspect = source->info().pixel_aspect;
  VIDX_RETURN_IF_ERROR(
      ValidateTrackerSetup(options.tracker, setup, source->info().width, source->info().height));
  return EstimateCamera(source.get(), options, setup, cancel);
}

Status IndexOptions::Validate() const {
  if (jobs < 1 || jobs > 64) return Status::InvalidArgument("jobs must be in 1..64, got " + std::to_string(jobs));
  VIDX_RETURN_IF_ERROR(shard.Validate());
  const Status c = calibration.Validate();
  if (!c.ok()) return c;
  const Status a = actions.Validate();
  if (!a.ok()) return Status::InvalidArgument("actions." + a.message());
  return tracker.Validate();
}

int64_t IndexReport::Count(VideoOutcomeKind kind) const {
  int64_t n = 0;
  for (const VideoOutcome& v : videos) n += v.kind == kind;
  return n;
}

int64_t IndexReport::TotalFrames() const {
  int64_t n = 0;
  for (const VideoOutcome& v : videos) n += v.frames;
  return n;
}

StatusOr<int64_t> MarkAbandonedRuns(IndexDb* db) {
  VIDX_ASSIGN_OR_RETURN(auto runs, db->ListRuns("running"));
  const std::string host = ThisHost();
  int64_t marked = 0;
  for (const RunRecord& run : runs) {
    if (run.host != host || ProcessAlive(run.pid)) continue;
    VIDX_RETURN_IF_ERROR(db->FinishRun(run.id, "interrupted", run.summary_json.empty() ? "{}" : run.summary_json));
    ++marked;
  }
  return marked;
}

StatusOr<IndexReport> RunIndex(IndexDb* db, const std::vector<std::string>& inputs,
                               const std::vector<std::string>& manifests, const IndexOptions& options,
                               IndexListener* listener, const std::atomic<bool>* cancel,
                               const IndexSetupFiles& setup_files) {
  VIDX_RETURN_IF_ERROR(options.Validate());
  VIDX_ASSIGN_OR_RETURN(const LoadedSetup setup, LoadSetup(db, setup_files));
  const auto start = Clock::now();
  VIDX_ASSIGN_OR_RETURN(std::vector<InputFile> all_files, ExpandInputs(inputs, manifests));
  const std::vector<InputFile> files = SelectShard(all_files, options.shard);
  VIDX_RETURN_IF_ERROR(MarkAbandonedRuns(db).status());
  nlohmann::json run_options = OptionsToJson(options);
  run_options["camera_file"] = setup_files.camera_path;
  run_options["scene_file"] = setup_files.scene_path;
  if (setup.model.classifier) {
    run_options["model"] = setup.model.description;
  } else {
    run_options.erase("actions");
    run_options["model"] = nullptr;
  }
  VIDX_ASSIGN_OR_RETURN(const int64_t run_id, db->BeginRun("index", run_options.dump(), setup.model.model_id));

  IndexReport report;
  report.run_id = run_id;
  if (listener) listener->OnBatchStart(static_cast<int64_t>(files.size()));

  VIDX_ASSIGN_OR_RETURN(std::deque<Job> jobs, PlanJobs(db, files, options, run_id, listener, &report));
  std::map<std::string, GroupCamera> group_cameras;
  if (!setup.tracker.camera && options.calibration.self_calibrate) {
    VIDX_RETURN_IF_ERROR(AssignGroupCameras(db, options, cancel, listener, &jobs, &group_cameras));
  }

  // Several at once: the longest first (by file size), so that a long video
  // does not run alone at the end while the other cores idle.
  if (options.jobs > 1) {
    std::stable_sort(jobs.begin(), jobs.end(),
                     [](const Job& a, const Job& b) { return a.stat.size_bytes > b.stat.size_bytes; });
  }
  // Each video single-threaded inside OpenCV when several run at once (no
  // more threads than cores); OpenCV's setting is restored at the end.
  struct OpenCvThreads {
    int saved = cv::getNumThreads();
    explicit OpenCvThreads(int jobs) {
      if (jobs > 1) cv::setNumThreads(1);
    }
    ~OpenCvThreads() { cv::setNumThreads(saved); }
  } opencv_threads(std::min<int>(options.jobs, static_cast<int>(jobs.size())));

  // Workers decode and track; this thread is the single writer. Results wait
  // in a queue, so a worker never waits for the writer.
  std::mutex mutex;
  std::condition_variable results_ready;
  std::deque<JobResult> results;
  const size_t total_jobs = jobs.size();
  auto worker = [&]() {
    while (true) {
      Job job;
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (jobs.empty()) return;
        job = jobs.front();
        jobs.pop_front();
      }
      JobResult r = ProcessVideo(job, options, setup, run_id, listener, cancel);
      {
        std::lock_guard<std::mutex> lock(mutex);
        results.push_back(std::move(r));
      }
      results_ready.notify_one();
    }
  };
  std::vector<std::thread> threads;
  const int num_threads = static_cast<int>(std::min<size_t>(options.jobs, total_jobs));
  for (int i = 0; i < num_threads; ++i) threads.emplace_back(worker);

  Summary totals;
  Status write_error;
  for (size_t handled = 0; handled < total_jobs; ++handled) {
    JobResult r;
    {
      std::unique_lock<std::mutex> lock(mutex);
      results_ready.wait(lock, [&] { return !results.empty(); });
      r = std::move(results.front());
      results.pop_front();
    }
    if (r.cancelled) {
      report.interrupted = true;
      continue;
    }
    if (cancel && cancel->load()) report.interrupted = true;
    if (r.estimate) {
      const std::string json = CameraEstimateToJson(*r.estimate, r.data.info.path);
      auto camera_id = db->UpsertCamera("estimated: " + std::filesystem::path(r.data.info.path).filename().string(),
                                        r.data.info.path, r.estimate->width_px, r.estimate->height_px, json,
                                        "estimate:" + r.data.info.fingerprint);
      if (camera_id.ok()) r.data.camera_id = *camera_id;
    }
    auto stored = db->StoreVideo(r.data);
    if (!stored.ok()) {
      r.outcome.kind = VideoOutcomeKind::kFailed;
      r.outcome.message = "could not write to the index: " + stored.status().message();
      if (write_error.ok()) write_error = stored.status();
    }
    for (const auto& [key, value] : r.summary) totals[key] += value;
    report.videos.push_back(r.outcome);
    if (listener) listener->OnVideoDone(r.outcome);
  }
  for (std::thread& t : threads) t.join();
  if (cancel && cancel->load()) report.interrupted = true;

  report.wall_seconds = SecondsSince(start);
  nlohmann::json summary = {
      {"videos", report.videos.size()},
      {"indexed", report.Count(VideoOutcomeKind::kIndexed)},
      {"partial", report.Count(VideoOutcomeKind::kPartial)},
      {"skipped", report.Count(VideoOutcomeKind::kSkipped)},
      {"failed", report.Count(VideoOutcomeKind::kFailed)},
      {"frames", report.TotalFrames()},
      {"wall_seconds", report.wall_seconds},
      {"tracker", totals},
  };
  const char* run_status = report.interrupted ? "interrupted" : (write_error.ok() ? "finished" : "failed");
  VIDX_RETURN_IF_ERROR(db->FinishRun(run_id, run_status, summary.dump()));
  return report;
}

}  // namespace vidx
