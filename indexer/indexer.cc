// The batch: planning the jobs, the workers and the single writer, and the
// run's record (RunIndex). One video is indexer/index_video.cc.
#include "indexer/indexer.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "core/limits.h"
#include "core/options.h"
#include "indexer/camera_groups.h"
#include "indexer/index_video.h"
#include "indexer/inputs.h"
#include "indexer/options_json.h"

namespace vidx {
namespace {

using indexer_internal::Clock;
using indexer_internal::Job;
using indexer_internal::JobResult;
using indexer_internal::LoadedSetup;
using indexer_internal::SecondsSince;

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
    nlohmann::json calibration = {
        {"format", json ? "vidx-camera" : "tsai-xml"}, {"source", files.camera_path}, {json ? "json" : "xml", text}};
    VIDX_ASSIGN_OR_RETURN(std::string fingerprint, FingerprintFile(files.camera_path));
    VIDX_ASSIGN_OR_RETURN(int64_t id,
                          db->UpsertCamera(std::filesystem::path(files.camera_path).filename().string(),
                                           std::filesystem::absolute(files.camera_path).string(), camera.width_px(),
                                           camera.height_px(), calibration.dump(), fingerprint));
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
                          IndexListener* listener, std::deque<Job>* jobs, std::map<std::string, GroupCamera>* cameras) {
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
  if (listener)
    for (const std::string& n : notes) listener->OnNote(n);
  return Status::Ok();
}

// The options of an index run as recorded with it: the options, the camera
// and scene files, and the action model (or none, without its options).
nlohmann::json RunOptionsJson(const IndexOptions& options, const IndexSetupFiles& setup_files,
                              const LoadedSetup& setup) {
  nlohmann::json run_options = OptionsToJson(options);
  run_options["camera_file"] = setup_files.camera_path;
  run_options["scene_file"] = setup_files.scene_path;
  if (setup.model.classifier) {
    run_options["model"] = setup.model.description;
  } else {
    run_options.erase("actions");
    run_options["model"] = nullptr;
  }
  return run_options;
}

// Stores one video's result, with its estimated camera, and reports it. A
// failed write marks the video failed; the first such error is kept in
// `write_error`.
void StoreResult(IndexDb* db, JobResult r, IndexListener* listener, IndexReport* report, Summary* totals,
                 Status* write_error) {
  if (r.estimate) {
    const std::string json = CameraEstimateToJson(*r.estimate, r.data.info.path);
    auto camera_id =
        db->UpsertCamera("estimated: " + std::filesystem::path(r.data.info.path).filename().string(), r.data.info.path,
                         r.estimate->width_px, r.estimate->height_px, json, "estimate:" + r.data.info.fingerprint);
    if (camera_id.ok()) r.data.camera_id = *camera_id;
  }
  auto stored = db->StoreVideo(r.data);
  if (!stored.ok()) {
    r.outcome.kind = VideoOutcomeKind::kFailed;
    r.outcome.message = "could not write to the index: " + stored.status().message();
    if (write_error->ok()) *write_error = stored.status();
  }
  for (const auto& [key, value] : r.summary) (*totals)[key] += value;
  report->videos.push_back(r.outcome);
  if (listener) listener->OnVideoDone(r.outcome);
}

// Decodes and tracks the jobs on up to options.jobs worker threads while this
// thread, the single writer, stores each result as it comes. Returns the first
// write error (ok when every write succeeded).
Status RunJobs(IndexDb* db, std::deque<Job> jobs, const IndexOptions& options, const LoadedSetup& setup, int64_t run_id,
               IndexListener* listener, const std::atomic<bool>* cancel, IndexReport* report, Summary* totals) {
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

  // Results wait in a queue, so a worker never waits for the writer.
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
      report->interrupted = true;
      continue;
    }
    if (cancel && cancel->load()) report->interrupted = true;
    StoreResult(db, std::move(r), listener, report, totals, &write_error);
  }
  for (std::thread& t : threads) t.join();
  return write_error;
}

}  // namespace

const char* VideoOutcomeName(VideoOutcomeKind kind) {
  switch (kind) {
    case VideoOutcomeKind::kIndexed:
      return "indexed";
    case VideoOutcomeKind::kPartial:
      return "partial";
    case VideoOutcomeKind::kSkipped:
      return "skipped";
    case VideoOutcomeKind::kFailed:
      return "failed";
  }
  return "unknown";
}

Status CalibrationOptions::Validate() const {
  VIDX_RETURN_IF_ERROR(ValidateRanges(*this, "calibration."));
  if (!group.empty()) VIDX_RETURN_IF_ERROR(CheckLabel(group, "calibration.group"));
  return Status::Ok();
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
  VIDX_ASSIGN_OR_RETURN(const int64_t run_id, db->BeginRun("index", RunOptionsJson(options, setup_files, setup).dump(),
                                                           setup.model.model_id));

  IndexReport report;
  report.run_id = run_id;
  if (listener) listener->OnBatchStart(static_cast<int64_t>(files.size()));

  VIDX_ASSIGN_OR_RETURN(std::deque<Job> jobs, PlanJobs(db, files, options, run_id, listener, &report));
  std::map<std::string, GroupCamera> group_cameras;
  if (!setup.tracker.camera && options.calibration.self_calibrate) {
    VIDX_RETURN_IF_ERROR(AssignGroupCameras(db, options, cancel, listener, &jobs, &group_cameras));
  }
  Summary totals;
  const Status write_error = RunJobs(db, std::move(jobs), options, setup, run_id, listener, cancel, &report, &totals);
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
