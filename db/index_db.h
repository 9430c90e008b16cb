// The vidx index: an SQLite file holding videos, runs (provenance), cameras,
// tracks and their points, blob events, action segments, models and
// training samples. See db/schema.cc for the tables.
//
// Open sequence (IndexDb::Open): foreign_keys=ON, journal_mode=WAL,
// synchronous=NORMAL, busy timeout, then the numbered migrations; an index
// whose schema is newer than this binary is refused.
//
// Writes: StoreVideo() replaces everything stored for one video in a single
// transaction, so a crash leaves either the old rows or the new ones.
// Thread-safety: one IndexDb per thread. Several processes may read while one
// writes (WAL).
//
// The methods live in index_db.cc (opening, runs, cameras), index_db_store.cc
// (writing a video), index_db_query.cc (reading videos, tracks, segments) and
// index_db_training.cc (models and samples).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/status.h"
#include "core/track_path.h"
#include "core/types.h"
#include "db/sqlite.h"

namespace vidx {

// Status of a video in the index.
inline constexpr const char* kVideoIndexed = "indexed";  // Decoded to the end.
inline constexpr const char* kVideoPartial =
    "partial";  // Decoding stopped early (e.g. truncated file); what decoded is stored.
inline constexpr const char* kVideoFailed = "failed";  // Nothing usable; `error` says why.

struct VideoRecord {
  int64_t id = 0;
  VideoInfo info;
  std::string status;
  std::string error;
  std::string indexed_at;
  int64_t run_id = 0;
  std::optional<int64_t> camera_id;
  int64_t num_tracks = 0;  // Filled by ListVideos.
  // Filled by ListVideos from the video's run: the part "K/N" it was indexed
  // in (`vidx index --shard`, empty otherwise), and for a video folded in by
  // `vidx merge` the shard index it came from and the run's id there.
  std::string shard;
  std::string source_db;
  int64_t source_run_id = 0;
};

// Everything produced for one video, written atomically by StoreVideo.
struct VideoIndexData {
  VideoInfo info;
  std::string status = kVideoIndexed;
  std::string error;
  int64_t run_id = 0;
  std::optional<int64_t> camera_id;
  std::vector<Track> tracks;
  std::vector<BlobEvent> events;
  std::vector<ActionSegment> segments;
  std::optional<int64_t> model_id;  // Model that produced the segments.
};

struct TrackRecord {
  int64_t id = 0;
  int64_t video_id = 0;
  std::string video_path;
  int64_t local_id = 0;
  std::string kind;
  int64_t first_frame = 0;
  int64_t last_frame = 0;
  double start_ms = 0;
  double end_ms = 0;
  int64_t num_points = 0;
  double path_length_px = 0;
  std::optional<double> path_length_m;
  std::optional<double> mean_speed_mps;
  double mean_width_px = 0;
  double mean_height_px = 0;

  double DurationMs() const { return end_ms - start_ms; }
};

struct TrackFilter {
  std::vector<int64_t> video_ids;  // Empty: all videos.
  double min_duration_ms = 0;      // Tracks shorter than this are left out.
  std::optional<double> from_ms;   // Tracks ending before this are left out.
  std::optional<double> to_ms;     // Tracks starting after this are left out.
  std::string kind;                // Empty: any kind.
  int64_t limit = -1;              // < 0: no limit.
};

// A track's simplified path (core/track_path.h) with what a query in places
// needs of its row.
struct TrackPathRecord {
  int64_t track_id = 0;
  int64_t video_id = 0;
  int64_t local_id = 0;
  double start_ms = 0;
  double end_ms = 0;
  std::vector<TrackPathPoint> points;  // Never empty.
};

// A stored action segment: the segment as the recognizer made it (core/types.h)
// and where it is stored.
struct SegmentRecord : ActionSegment {
  int64_t id = 0;
  int64_t video_id = 0;
  std::string video_path;
  int64_t track_id = 0;
  std::optional<int64_t> model_id;

  double DurationMs() const { return end_ms - start_ms; }
};

struct SegmentFilter {
  std::string label;               // Empty: any label.
  std::vector<int64_t> video_ids;  // Empty: all videos.
  double min_score = 0;
  double min_duration_ms = 0;
  std::optional<double> from_ms;  // Segments ending before this are left out.
  std::optional<double> to_ms;    // Segments starting after this are left out.
  int64_t limit = -1;             // < 0: no limit.
  bool best_first = true;         // Order by score (else by video and time).
};

struct LabelSummary {
  std::string label;
  int64_t segments = 0;
  double total_ms = 0;
  int64_t videos = 0;
};

// A training sample: a labelled stretch of footage, from a found segment or a
// clip the user gave, with where it came from.
struct SampleRecord {
  int64_t id = 0;
  std::string label;
  std::string performer;    // Group for leave-one-out; may be empty.
  std::string source_kind;  // "segment", "clip" or "dataset".
  std::string source_path;  // The video or clip file.
  std::optional<int64_t> video_id;
  std::optional<int64_t> segment_id;
  std::optional<int64_t> track_local_id;
  std::optional<double> start_ms;  // Within source_path; empty = from the start / to the end.
  std::optional<double> end_ms;
  std::string boxes_json;      // [[frame, x, y, w, h], ...] when the person's boxes are known.
  std::string original_label;  // What the model said, when the user relabelled it.
  std::string created_at;
};

// An action model version (recognizer/action_model.h) kept in the index.
struct ModelRecord {
  int64_t id = 0;
  std::string name;
  int64_t version = 0;  // 1, 2, ... per name; assigned by AddModel.
  std::vector<std::string> labels;
  std::string options_json;
  std::string provenance_json;  // How it was made: data, sample ids, software version.
  std::string data;             // The serialised model (empty unless loaded with data).
  std::string created_at;
};

struct RunRecord {
  int64_t id = 0;
  std::string command;
  std::string software_version;
  std::string options_json;
  std::string started_at;
  std::string finished_at;
  std::string status;
  int64_t pid = 0;
  std::string host;
  std::string summary_json;
};

class IndexDb {
 public:
  enum class Mode {
    kReadWrite,  // Creates the file if missing and migrates it to the latest schema.
    kReadOnly,   // The file must exist and be at the latest schema or older-but-compatible.
  };

  static StatusOr<std::unique_ptr<IndexDb>> Open(const std::string& path, Mode mode = Mode::kReadWrite);

  int schema_version() const { return schema_version_; }
  // True when a kReadOnly index was opened immutable because its folder
  // cannot be written (a read-only archive): it cannot be changed, and
  // writes another process makes meanwhile are not seen.
  bool immutable() const { return immutable_; }
  const std::string& path() const { return path_; }
  Database* database() { return db_.get(); }

  // Runs (provenance).
  StatusOr<int64_t> BeginRun(const std::string& command, const std::string& options_json,
                             std::optional<int64_t> model_id = std::nullopt);
  Status FinishRun(int64_t run_id, const std::string& status, const std::string& summary_json);
  StatusOr<std::vector<RunRecord>> ListRuns(const std::string& status_filter = "");

  // Videos.
  StatusOr<std::optional<VideoRecord>> FindVideo(const std::string& path);
  StatusOr<std::vector<VideoRecord>> ListVideos();
  // Ids of the videos whose camera was estimated from the footage (their
  // positions and speeds are approximate metres).
  StatusOr<std::set<int64_t>> VideosWithEstimatedCamera();
  // Ids of videos whose id equals `query`, whose path equals it, or whose path
  // ends with "/" + query (a file name or a trailing part of the path).
  StatusOr<std::vector<int64_t>> ResolveVideos(const std::string& query);
  // Replaces the video's row and everything derived from it in one
  // transaction; returns the video id (kept across re-indexing).
  StatusOr<int64_t> StoreVideo(const VideoIndexData& data);

  // Cameras: stored once per distinct calibration (keyed by its fingerprint);
  // returns the camera's id.
  StatusOr<int64_t> UpsertCamera(const std::string& name, const std::string& source_path, int width_px, int height_px,
                                 const std::string& calibration_json, const std::string& fingerprint);
  // The camera stored under `fingerprint`, if any: its id and calibration JSON.
  StatusOr<std::optional<std::pair<int64_t, std::string>>> FindCamera(const std::string& fingerprint);

  // Tracks.
  StatusOr<std::vector<TrackRecord>> ListTracks(const TrackFilter& filter);
  StatusOr<std::vector<TrackPoint>> LoadTrackPoints(int64_t track_id);
  // The tracks ListTracks selects, with all their points (local ids as stored).
  StatusOr<std::vector<Track>> LoadTracks(const TrackFilter& filter);

  // The simplified paths of the tracks ListTracks selects (filter.limit is
  // ignored), ordered by video and start time. Stored with the track since
  // schema version 3; simplified from the points for tracks stored earlier.
  StatusOr<std::vector<TrackPathRecord>> LoadTrackPaths(const TrackFilter& filter);
  // The calibration stored for a video's camera (as the indexer wrote it:
  // {"format", "source", "json"|"xml"} for a given camera, the vidx-camera
  // JSON itself for an estimated one), or nullopt without a camera.
  StatusOr<std::optional<std::string>> CameraCalibrationJson(int64_t video_id);

  // Action segments.
  StatusOr<std::vector<SegmentRecord>> SearchSegments(const SegmentFilter& filter);
  StatusOr<std::optional<SegmentRecord>> GetSegment(int64_t segment_id);
  // The segments most worth a person's look (`vidx review`): those labelled
  // `unknown_label` (longest first), then those of any other label but
  // `skip_label` whose score is below `max_score` (lowest score first).
  // `video_ids` empty: all videos.
  StatusOr<std::vector<SegmentRecord>> ReviewQueue(const std::string& unknown_label, const std::string& skip_label,
                                                   double max_score, const std::vector<int64_t>& video_ids,
                                                   int64_t limit);
  // Labels with their segment counts and total time, most time first.
  StatusOr<std::vector<LabelSummary>> ListLabels();

  // Replaces the segments of one video (all of its tracks) in one
  // transaction, e.g. after re-running recognition with another model
  // (`vidx rescore`). Segment track ids are the video's local track ids.
  // Samples made from the old segments keep their frames (segment_id is
  // cleared). kNotFound for an unknown video.
  Status ReplaceSegments(int64_t video_id, const std::vector<ActionSegment>& segments, std::optional<int64_t> model_id,
                         int64_t run_id);

  // Action models. AddModel stores a new version of `model.name` (one more
  // than the highest so far) and returns its id, setting model->version.
  // FindOrAddModel returns the id of a stored model with the same name and
  // identical bytes, or adds it.
  StatusOr<int64_t> AddModel(ModelRecord* model);
  StatusOr<int64_t> FindOrAddModel(ModelRecord* model);
  // A model by id (with its bytes when `with_data`), or nullopt.
  StatusOr<std::optional<ModelRecord>> GetModel(int64_t model_id, bool with_data = true);
  // Every model (without bytes), newest first.
  StatusOr<std::vector<ModelRecord>> ListModels();
  // The id of the highest version of `name`, or nullopt.
  StatusOr<std::optional<int64_t>> LatestModel(const std::string& name);

  // Training samples.
  StatusOr<int64_t> AddSample(const SampleRecord& sample);
  // Adds every sample in one transaction (all or none); returns their ids.
  StatusOr<std::vector<int64_t>> AddSamples(const std::vector<SampleRecord>& samples);
  StatusOr<std::vector<SampleRecord>> ListSamples(const std::string& label = "");
  // Returns false when there is no such sample.
  StatusOr<bool> RemoveSample(int64_t sample_id);

  // Counts rows of a table (for summaries and tests). `table` must be one of
  // the schema's tables.
  StatusOr<int64_t> CountRows(const std::string& table);

 private:
  IndexDb(std::unique_ptr<Database> db, std::string path) : db_(std::move(db)), path_(std::move(path)) {}
  Status Initialise(Mode mode);
  Status EnableWal();

  std::unique_ptr<Database> db_;
  std::string path_;
  int schema_version_ = 0;
  bool immutable_ = false;
};

// Current UTC time as ISO 8601 with milliseconds, e.g. "2026-12-13T22:47:11.123Z".
std::string UtcNowIso8601();

}  // namespace vidx
