// The batch indexer: the one place where video decoding, the algorithms and
// the index meet (STYLE.md). It expands the inputs, skips videos that are
// indexed and unchanged, decodes and tracks up to `jobs` videos at once, and
// writes each video's results in one transaction from a single writer
// thread. A bad video never stops the batch.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "core/options.h"
#include "core/status.h"
#include "db/index_db.h"
#include "indexer/inputs.h"
#include "indexer/recognition.h"
#include "recognizer/track_segmenter.h"
#include "tracker/self_calibration.h"
#include "tracker/tracker_options.h"

namespace vidx {

// Self-calibration (tracker/self_calibration.h) of videos indexed without a
// camera: a first pass over the start of the video collects the people who
// walk alone, the camera is estimated from them, and the video is tracked
// with it (3-D shape and dynamics, positions in approximate metres).
struct CalibrationOptions {
  bool self_calibrate = true;    // Estimate a camera when none is given.
  double period_s = 120;         // Footage the first pass looks at, s (from the start).
  double frame_interval_s = 0;   // The first pass skips frames closer together than this (0 = none).
  double person_height_m = 1.7;  // Average height of the people seen, m.
  // The first pass's opening (as tracker.background.morphology_kernel_person_h):
  // a kernel of one size for the whole frame erodes the thin feet of far,
  // small people more than those of near ones, which tilts size against row.
  double morphology_kernel_person_h = 0;
  double silhouette_trim = 0.02;  // TrackerSetup::people_trim_fraction.
  bool horizon_from_lean = true;  // SelfCalibrationOptions::horizon_from_lean.
  std::string group;              // Camera group of every video of the run (indexer/camera_groups.h).
  bool group_by_folder = false;   // Videos in one folder are one camera group.
  int group_attempts = 3;         // Videos of a group tried in turn for its estimate.
  bool refresh_groups = false;    // Estimate stored group cameras again.

  template <typename V>
  void VisitFields(V& v) {
    v.Field("self_calibrate", self_calibrate,
            "without --camera, estimate the camera from the people walking through the view first");
    v.Field("period_s", period_s, "footage the self-calibration pass looks at, s from the start", Range(1.0, 1e6));
    v.Field("frame_interval_s", frame_interval_s, "the self-calibration pass skips frames closer together than this, s",
            Range(0.0, 10.0));
    v.Field("person_height_m", person_height_m, "average height of the people seen, m (self-calibration)",
            Range(0.5, 3.0));
    v.Field("morphology_kernel_person_h", morphology_kernel_person_h,
            "opening kernel of the self-calibration pass, person heights (0 = none: it erodes far people's feet)",
            Range(0.0, 0.5));
    v.Field("silhouette_trim", silhouette_trim,
            "fraction of a person's silhouette pixels left above the head row and below the foot row "
            "(self-calibration)",
            Range(0.0, 0.2));
    v.Field("horizon_from_lean", horizon_from_lean,
            "horizon from the vertical vanishing point of people's lean and their sizes, not their sizes alone "
            "(which put it too low when far people's edges blur)");
    v.Field("group", group,
            "camera group of every video given: they share one estimated camera, made once and kept in the index");
    v.Field("group_by_folder", group_by_folder, "the videos of one folder share one estimated camera");
    v.Field("group_attempts", group_attempts,
            "videos of a camera group tried in turn until one gives the group's estimate", Range(1, 1000));
    v.Field("refresh_groups", refresh_groups, "estimate the cameras of the groups again instead of reusing them");
  }
  Status Validate() const;
};

struct IndexOptions {
  TrackerOptions tracker;
  CalibrationOptions calibration;
  SegmenterOptions actions;  // Sliding-window recognition along each track (when a model is given).
  int jobs = 1;              // Videos decoded and tracked at once (one writer regardless).
  bool reindex = false;      // Re-index videos that are indexed and unchanged.
  bool retry_failed = true;  // Try again videos whose last attempt failed, even if unchanged.
  ShardSpec shard;           // Index only this part of the expanded inputs (indexer/inputs.h).

  template <typename V>
  void VisitFields(V& v) {
    v.Group("tracker", tracker);
    v.Group("calibration", calibration);
    v.Group("actions", actions);
    v.Field("jobs", jobs, "videos decoded and tracked at once, 1..64");
    v.Field("reindex", reindex, "re-index videos that are indexed and unchanged");
    v.Field("retry_failed", retry_failed, "retry unchanged videos whose last attempt failed");
    v.Group("shard", shard);
  }
  Status Validate() const;
};

// Files describing the scene, the same for every video of the batch (one
// camera): a Tsai calibration XML and a scene-knowledge JSON (§3.4: entry
// zones, ignore masks). Empty paths: none.
// `model`: the action model to recognise with (no classifier: tracking only).
struct IndexSetupFiles {
  std::string camera_path;
  std::string scene_path;
  ActionModelSetup model;
};

enum class VideoOutcomeKind { kIndexed, kPartial, kSkipped, kFailed };
const char* VideoOutcomeName(VideoOutcomeKind kind);

struct VideoOutcome {
  std::string path;  // As indexed (absolute), or as given when it never resolved.
  VideoOutcomeKind kind = VideoOutcomeKind::kFailed;
  std::string message;   // Why it failed / was partial / was skipped.
  int64_t frames = 0;    // Frames decoded.
  int64_t tracks = 0;    // Tracks stored.
  int64_t segments = 0;  // Action segments stored.
  double seconds = 0;    // Wall time spent on this video.
  double video_ms = 0;   // Duration of the decoded footage.
};

struct IndexReport {
  int64_t run_id = 0;
  std::vector<VideoOutcome> videos;
  double wall_seconds = 0;
  bool interrupted = false;

  int64_t Count(VideoOutcomeKind kind) const;
  int64_t TotalFrames() const;
};

// Receives progress from the indexer. Calls come from worker threads;
// implementations must be thread-safe.
class IndexListener {
 public:
  virtual ~IndexListener() = default;
  // The batch is known: `total` videos will be looked at.
  virtual void OnBatchStart(int64_t total) {}
  // A worker starts decoding `path`; `frames_announced` may be 0 (unknown).
  // `passes`: how often the video is decoded (2 = tracking, then action
  // recognition along the tracks).
  virtual void OnVideoStart(const std::string& path, int64_t frames_announced, int passes) {}
  // A worker decoded `frames_done` frames of `path` so far in pass `pass`
  // (1-based).
  virtual void OnFrames(const std::string& path, int64_t frames_done, int pass) {}
  // A video is finished (stored, skipped or failed).
  virtual void OnVideoDone(const VideoOutcome& outcome) {}
  // Something the user should know that concerns the batch, not one video.
  virtual void OnNote(const std::string& message) {}
};

// Indexes `inputs` (files, folders, globs) and the paths listed in
// `manifests` into `db`. Returns an error only when the batch cannot run at
// all (bad options, unreadable manifest, a malformed camera or scene file,
// index not writable); per-video
// failures are in the report. If `cancel` becomes true the workers stop, the
// videos in progress are not written, and the run is recorded as interrupted.
StatusOr<IndexReport> RunIndex(IndexDb* db, const std::vector<std::string>& inputs,
                               const std::vector<std::string>& manifests, const IndexOptions& options,
                               IndexListener* listener = nullptr, const std::atomic<bool>* cancel = nullptr,
                               const IndexSetupFiles& setup_files = {});

// The self-calibration pass on its own (`vidx calibrate`): the camera of the
// video at `path`, estimated from its first options.calibration.period_s
// seconds, in the pixels of the tracker's working frame.
StatusOr<CameraEstimate> EstimateVideoCamera(const std::string& path, const IndexOptions& options,
                                             const std::atomic<bool>* cancel = nullptr);

// Marks runs of this host whose process no longer exists as interrupted
// (their videos were never half-written: see StoreVideo). Returns how many.
StatusOr<int64_t> MarkAbandonedRuns(IndexDb* db);

}  // namespace vidx
