#include "db/index_db.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <map>
#include <set>
#include <thread>

#include <nlohmann/json.hpp>

#include "core/version.h"
#include "db/schema.h"
#include "db/track_paths.h"

namespace vidx {
namespace {

constexpr int kBusyTimeoutMs = 10000;

std::string HostName() {
  char buffer[256] = {0};
  if (gethostname(buffer, sizeof(buffer) - 1) != 0) return "unknown";
  return buffer;
}

// Summary figures of a track, stored with it so that listing and filtering
// never has to read the points.
struct TrackFigures {
  double path_length_px = 0;
  std::optional<double> path_length_m;
  std::optional<double> mean_speed_mps;
  double mean_width_px = 0;
  double mean_height_px = 0;
};

TrackFigures ComputeFigures(const Track& track) {
  TrackFigures f;
  double world_length = 0;
  bool all_world = !track.points.empty();
  for (size_t i = 0; i < track.points.size(); ++i) {
    const TrackPoint& p = track.points[i];
    f.mean_width_px += p.box.w;
    f.mean_height_px += p.box.h;
    if (!p.world_x_m || !p.world_y_m) all_world = false;
    if (i == 0) continue;
    const TrackPoint& q = track.points[i - 1];
    // The foot point (bottom centre) is where the object touches the ground.
    f.path_length_px += std::hypot(p.box.CenterX() - q.box.CenterX(), p.box.Bottom() - q.box.Bottom());
    if (all_world) world_length += std::hypot(*p.world_x_m - *q.world_x_m, *p.world_y_m - *q.world_y_m);
  }
  if (!track.points.empty()) {
    f.mean_width_px /= track.points.size();
    f.mean_height_px /= track.points.size();
  }
  if (all_world) {
    f.path_length_m = world_length;
    const double seconds = track.DurationMs() / 1000.0;
    if (seconds > 0) f.mean_speed_mps = world_length / seconds;
  }
  return f;
}

VideoRecord ReadVideoRow(const Statement& s) {
  VideoRecord v;
  v.id = s.ColumnInt(0);
  v.info.path = s.ColumnText(1);
  v.info.size_bytes = s.ColumnInt(2);
  v.info.mtime_ns = s.ColumnInt(3);
  v.info.fingerprint = s.ColumnText(4);
  v.info.fps = s.ColumnDouble(5);
  v.info.frame_count = s.ColumnInt(6);
  v.info.width = static_cast<int>(s.ColumnInt(7));
  v.info.height = static_cast<int>(s.ColumnInt(8));
  v.info.duration_ms = s.ColumnDouble(9);
  v.status = s.ColumnText(10);
  v.error = s.ColumnText(11);
  v.indexed_at = s.ColumnText(12);
  v.run_id = s.ColumnInt(13);
  if (!s.ColumnIsNull(14)) v.camera_id = s.ColumnInt(14);
  return v;
}

constexpr const char* kVideoColumns =
    "v.id, v.path, v.size_bytes, v.mtime_ns, v.fingerprint, v.fps, v.frame_count, v.width, v.height, "
    "v.duration_ms, v.status, v.error, v.indexed_at, v.run_id, v.camera_id";

const std::set<std::string>& KnownTables() {
  static const std::set<std::string> tables = {"runs",        "cameras",  "videos", "tracks",
                                               "track_points", "blob_events", "models", "segments",
                                               "samples", "label_stats"};
  return tables;
}

}  // namespace

std::string IdsJson(const std::vector<int64_t>& ids) {
  std::string json = "[";
  for (size_t i = 0; i < ids.size(); ++i) {
    if (i) json += ",";
    json += std::to_string(ids[i]);
  }
  return json + "]";
}

std::string UtcNowIso8601() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t seconds = std::chrono::system_clock::to_time_t(now);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  gmtime_r(&seconds, &tm);
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900,
                tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(ms));
  return buffer;
}

StatusOr<std::unique_ptr<IndexDb>> IndexDb::Open(const std::string& path, Mode mode) {
  namespace fs = std::filesystem;
  const bool in_memory = path == ":memory:";
  if (!in_memory) {
    std::error_code ec;
    if (mode == Mode::kReadOnly && !fs::exists(path, ec)) {
      return Status::NotFound("no index at " + path + " (create one with `vidx index VIDEO...`, or pass --db PATH)");
    }
    if (fs::exists(path, ec) && fs::is_directory(path, ec)) {
      return Status::InvalidArgument("index path " + path + " is a directory; give a file name such as " +
                                     (fs::path(path) / "vidx.db").string());
    }
    if (mode == Mode::kReadWrite) {
      const fs::path parent = fs::absolute(path, ec).parent_path();
      if (!fs::exists(parent, ec)) {
        return Status::NotFound("cannot create index " + path + ": folder " + parent.string() + " does not exist");
      }
      const bool exists = fs::exists(path, ec);
      if ((exists && access(path.c_str(), W_OK) != 0) || (!exists && access(parent.c_str(), W_OK) != 0)) {
        return Status::IoError("cannot write index " + path + ": permission denied (choose another --db PATH)");
      }
    }
  }
  // A read-only index in a folder that cannot be written (a read-only
  // archive) cannot get its -shm file: it is opened immutable.
  bool immutable = false;
  if (!in_memory && mode == Mode::kReadOnly) {
    std::error_code ec;
    const std::string parent = fs::absolute(path, ec).parent_path().string();
    immutable = access(parent.c_str(), W_OK) != 0;
  }
  const Database::Mode db_mode = mode == Mode::kReadWrite ? Database::Mode::kReadWrite
                                 : immutable              ? Database::Mode::kImmutable
                                                          : Database::Mode::kReadOnly;
  VIDX_ASSIGN_OR_RETURN(auto db, Database::Open(path, db_mode));
  std::unique_ptr<IndexDb> index(new IndexDb(std::move(db), path));
  index->immutable_ = immutable;
  Status s = index->Initialise(mode);
  if (!s.ok()) {
    if (s.code() == Status::Code::kCorrupt) {
      return Status::Corrupt(path + " is not a vidx index (" + s.message() +
                             "); pass another --db PATH or move the file away");
    }
    return s.WithContext("opening index " + path);
  }
  return index;
}

Status IndexDb::Initialise(Mode mode) {
  sqlite3_busy_timeout(db_->handle(), kBusyTimeoutMs);
  VIDX_RETURN_IF_ERROR(db_->Exec("PRAGMA foreign_keys = ON"));
  // Reading the schema is the first access to the file: a file that is not
  // SQLite fails here with SQLITE_NOTADB.
  // The three values from one snapshot: another process may be migrating
  // the new index between them.
  VIDX_RETURN_IF_ERROR(db_->Exec("BEGIN"));
  auto app_id_or = db_->QueryInt("PRAGMA application_id");
  auto user_version_or = db_->QueryInt("PRAGMA user_version");
  auto num_objects_or = db_->QueryInt("SELECT count(*) FROM sqlite_master");
  db_->Exec("COMMIT");
  VIDX_ASSIGN_OR_RETURN(const int64_t app_id, std::move(app_id_or));
  VIDX_ASSIGN_OR_RETURN(const int64_t user_version, std::move(user_version_or));
  VIDX_ASSIGN_OR_RETURN(const int64_t num_objects, std::move(num_objects_or));
  if (app_id != kVidxApplicationId && (app_id != 0 || num_objects > 0)) {
    return Status::Corrupt("an SQLite database of another application");
  }
  if (user_version > LatestSchemaVersion()) {
    return Status::Unsupported("the index has schema version " + std::to_string(user_version) +
                               ", newer than this vidx " + kVersion + " understands (up to " +
                               std::to_string(LatestSchemaVersion()) + "); upgrade vidx");
  }
  schema_version_ = static_cast<int>(user_version);
  if (mode == Mode::kReadOnly) {
    if (user_version < LatestSchemaVersion()) {
      return Status::Unsupported("the index has schema version " + std::to_string(user_version) +
                                 " and needs migrating to " + std::to_string(LatestSchemaVersion()) +
                                 "; run any writing command (e.g. `vidx index`) once");
    }
    return Status::Ok();
  }
  if (path_ != ":memory:") VIDX_RETURN_IF_ERROR(EnableWal());
  VIDX_RETURN_IF_ERROR(db_->Exec("PRAGMA synchronous = NORMAL"));
  for (const Migration& m : IndexMigrations()) {
    if (m.version <= schema_version_) continue;
    // The write lock first, then the version again: another process may
    // have migrated the index since it was read above.
    VIDX_ASSIGN_OR_RETURN(auto txn, Transaction::Begin(db_.get()));
    VIDX_ASSIGN_OR_RETURN(const int64_t current, db_->QueryInt("PRAGMA user_version"));
    if (current >= m.version) {
      schema_version_ = static_cast<int>(current);
      continue;
    }
    Status s = db_->Exec(m.sql);
    if (!s.ok()) return s.WithContext("schema migration " + std::to_string(m.version));
    VIDX_RETURN_IF_ERROR(db_->Exec("PRAGMA application_id = " + std::to_string(kVidxApplicationId)));
    VIDX_RETURN_IF_ERROR(db_->Exec("PRAGMA user_version = " + std::to_string(m.version)));
    VIDX_RETURN_IF_ERROR(txn->Commit());
    schema_version_ = m.version;
  }
  return Status::Ok();
}

Status IndexDb::EnableWal() {
  // Changing the journal mode needs the file to itself, and SQLite does not
  // wait on its busy handler for that: a second process opening the same new
  // index at the same moment gets SQLITE_BUSY, so this retries until the busy
  // timeout.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(kBusyTimeoutMs);
  while (true) {
    VIDX_ASSIGN_OR_RETURN(auto stmt, db_->Prepare("PRAGMA journal_mode = WAL"));
    auto row = stmt->Step();
    if (row.ok()) return Status::Ok();
    const int rc = sqlite3_errcode(db_->handle()) & 0xff;
    if ((rc != SQLITE_BUSY && rc != SQLITE_LOCKED) || std::chrono::steady_clock::now() >= deadline) {
      return row.status();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

StatusOr<int64_t> IndexDb::BeginRun(const std::string& command, const std::string& options_json,
                                    std::optional<int64_t> model_id) {
  VIDX_ASSIGN_OR_RETURN(Statement * s,
                        db_->Cached("INSERT INTO runs (command, software_version, options_json, model_id, "
                                    "started_at, status, pid, host) VALUES (?1, ?2, ?3, ?4, ?5, 'running', ?6, ?7)"));
  s->Bind(1, command).Bind(2, std::string(kVersion)).Bind(3, options_json);
  if (model_id) s->Bind(4, *model_id); else s->BindNull(4);
  s->Bind(5, UtcNowIso8601()).Bind(6, static_cast<int64_t>(getpid())).Bind(7, HostName());
  VIDX_RETURN_IF_ERROR(s->Run());
  return db_->LastInsertRowId();
}

Status IndexDb::FinishRun(int64_t run_id, const std::string& status, const std::string& summary_json) {
  VIDX_ASSIGN_OR_RETURN(Statement * s, db_->Cached("UPDATE runs SET status = ?1, finished_at = ?2, "
                                                   "summary_json = ?3 WHERE id = ?4"));
  s->Bind(1, status).Bind(2, UtcNowIso8601()).Bind(3, summary_json).Bind(4, run_id);
  return s->Run();
}

StatusOr<std::vector<RunRecord>> IndexDb::ListRuns(const std::string& status_filter) {
  VIDX_ASSIGN_OR_RETURN(Statement * s,
                        db_->Cached("SELECT id, command, software_version, options_json, started_at, "
                                    "coalesce(finished_at, ''), status, coalesce(pid, 0), coalesce(host, ''), "
                                    "coalesce(summary_json, '') FROM runs WHERE ?1 = '' OR status = ?1 ORDER BY id"));
  s->Bind(1, status_filter);
  std::vector<RunRecord> runs;
  while (true) {
    VIDX_ASSIGN_OR_RETURN(bool row, s->Step());
    if (!row) break;
    RunRecord r;
    r.id = s->ColumnInt(0);
    r.command = s->ColumnText(1);
    r.software_version = s->ColumnText(2);
    r.options_json = s->ColumnText(3);
    r.started_at = s->ColumnText(4);
    r.finished_at = s->ColumnText(5);
    r.status = s->ColumnText(6);
    r.pid = s->ColumnInt(7);
    r.host = s->ColumnText(8);
    r.summary_json = s->ColumnText(9);
    runs.push_back(std::move(r));
  }
  s->Reset();
  return runs;
}

StatusOr<std::optional<VideoRecord>> IndexDb::FindVideo(const std::string& path) {
  VIDX_ASSIGN_OR_RETURN(Statement * s,
                        db_->Cached(std::string("SELECT ") + kVideoColumns + " FROM videos v WHERE v.path = ?1"));
  s->Bind(1, path);
  VIDX_ASSIGN_OR_RETURN(bool row, s->Step());
  std::optional<VideoRecord> result;
  if (row) result = ReadVideoRow(*s);
  s->Reset();
  return result;
}

StatusOr<std::set<int64_t>> IndexDb::VideosWithEstimatedCamera() {
  VIDX_ASSIGN_OR_RETURN(Statement * s,
                        db_->Cached("SELECT v.id FROM videos v JOIN cameras c ON c.id = v.camera_id "
                                    "WHERE json_valid(c.calibration_json) AND "
                                    "json_extract(c.calibration_json, '$.provenance.kind') = 'estimated'"));
  std::set<int64_t> ids;
  while (true) {
    VIDX_ASSIGN_OR_RETURN(bool row, s->Step());
    if (!row) break;
    ids.insert(s->ColumnInt(0));
  }
  s->Reset();
  return ids;
}

StatusOr<std::vector<VideoRecord>> IndexDb::ListVideos() {
  VIDX_ASSIGN_OR_RETURN(
      Statement * s,
      db_->Cached(std::string("SELECT ") + kVideoColumns +
                  ", (SELECT count(*) FROM tracks t WHERE t.video_id = v.id), "
                  "CASE WHEN json_valid(r.options_json) AND json_extract(r.options_json, '$.shard.count') > 1 "
                  "THEN json_extract(r.options_json, '$.shard.index') || '/' || "
                  "json_extract(r.options_json, '$.shard.count') ELSE '' END, "
                  "coalesce(r.source_db, ''), coalesce(r.source_run_id, 0) "
                  "FROM videos v LEFT JOIN runs r ON r.id = v.run_id ORDER BY v.path"));
  std::vector<VideoRecord> videos;
  while (true) {
    VIDX_ASSIGN_OR_RETURN(bool row, s->Step());
    if (!row) break;
    VideoRecord v = ReadVideoRow(*s);
    v.num_tracks = s->ColumnInt(15);
    v.shard = s->ColumnText(16);
    v.source_db = s->ColumnText(17);
    v.source_run_id = s->ColumnInt(18);
    videos.push_back(std::move(v));
  }
  s->Reset();
  return videos;
}

StatusOr<std::vector<int64_t>> IndexDb::ResolveVideos(const std::string& query) {
  // Suffix matching is done here rather than with LIKE so that '%' and '_'
  // in a user's file name are plain characters.
  VIDX_ASSIGN_OR_RETURN(Statement * s, db_->Cached("SELECT id, path FROM videos ORDER BY path"));
  std::vector<int64_t> ids;
  const std::string suffix = "/" + query;
  while (true) {
    VIDX_ASSIGN_OR_RETURN(bool row, s->Step());
    if (!row) break;
    const int64_t id = s->ColumnInt(0);
    const std::string path = s->ColumnText(1);
    const bool id_match = std::to_string(id) == query;
    const bool suffix_match =
        path.size() >= suffix.size() && path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0;
    if (id_match || path == query || suffix_match) ids.push_back(id);
  }
  s->Reset();
  return ids;
}

StatusOr<int64_t> IndexDb::StoreVideo(const VideoIndexData& data) {
  VIDX_ASSIGN_OR_RETURN(auto txn, Transaction::Begin(db_.get()));
  const VideoInfo& info = data.info;
  VIDX_ASSIGN_OR_RETURN(
      Statement * upsert,
      db_->Cached("INSERT INTO videos (path, size_bytes, mtime_ns, fingerprint, fps, frame_count, width, height, "
                  "duration_ms, status, error, indexed_at, run_id, camera_id) "
                  "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14) "
                  "ON CONFLICT (path) DO UPDATE SET size_bytes = excluded.size_bytes, mtime_ns = excluded.mtime_ns, "
                  "fingerprint = excluded.fingerprint, fps = excluded.fps, frame_count = excluded.frame_count, "
                  "width = excluded.width, height = excluded.height, duration_ms = excluded.duration_ms, "
                  "status = excluded.status, error = excluded.error, indexed_at = excluded.indexed_at, "
                  "run_id = excluded.run_id, camera_id = excluded.camera_id RETURNING id"));
  upsert->Bind(1, info.path).Bind(2, info.size_bytes).Bind(3, info.mtime_ns).Bind(4, info.fingerprint);
  upsert->Bind(5, info.fps).Bind(6, info.frame_count).Bind(7, info.width).Bind(8, info.height);
  upsert->Bind(9, info.duration_ms).Bind(10, data.status);
  if (data.error.empty()) upsert->BindNull(11); else upsert->Bind(11, data.error);
  upsert->Bind(12, UtcNowIso8601());
  if (data.run_id > 0) upsert->Bind(13, data.run_id); else upsert->BindNull(13);
  if (data.camera_id) upsert->Bind(14, *data.camera_id); else upsert->BindNull(14);
  VIDX_ASSIGN_OR_RETURN(bool row, upsert->Step());
  if (!row) return Status::Internal("upsert of video returned no id");
  const int64_t video_id = upsert->ColumnInt(0);
  upsert->Reset();

  // Derived rows are replaced whole (points cascade from tracks).
  for (const char* table : {"segments", "blob_events", "tracks"}) {
    VIDX_ASSIGN_OR_RETURN(Statement * del,
                          db_->Cached(std::string("DELETE FROM ") + table + " WHERE video_id = ?1"));
    del->Bind(1, video_id);
    VIDX_RETURN_IF_ERROR(del->Run());
  }

  VIDX_ASSIGN_OR_RETURN(
      Statement * ins_track,
      db_->Cached("INSERT INTO tracks (video_id, local_id, kind, first_frame, last_frame, start_ms, end_ms, "
                  "num_points, path_length_px, path_length_m, mean_speed_mps, mean_width_px, mean_height_px, run_id) "
                  "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14)"));
  VIDX_ASSIGN_OR_RETURN(
      Statement * ins_point,
      db_->Cached("INSERT INTO track_points (track_id, frame_index, time_ms, x_px, y_px, w_px, h_px, world_x_m, "
                  "world_y_m, vx, vy, covered) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12)"));
  std::map<int64_t, int64_t> track_ids;  // local id -> row id
  for (const Track& track : data.tracks) {
    if (track.points.empty()) return Status::InvalidArgument("track " + std::to_string(track.local_id) + " has no points");
    const TrackFigures f = ComputeFigures(track);
    ins_track->Bind(1, video_id).Bind(2, track.local_id).Bind(3, track.kind);
    ins_track->Bind(4, track.FirstFrame()).Bind(5, track.LastFrame());
    ins_track->Bind(6, track.points.front().timestamp_ms).Bind(7, track.points.back().timestamp_ms);
    ins_track->Bind(8, static_cast<int64_t>(track.points.size())).Bind(9, f.path_length_px);
    ins_track->Bind(10, f.path_length_m).Bind(11, f.mean_speed_mps);
    ins_track->Bind(12, f.mean_width_px).Bind(13, f.mean_height_px);
    if (data.run_id > 0) ins_track->Bind(14, data.run_id); else ins_track->BindNull(14);
    VIDX_RETURN_IF_ERROR(ins_track->Run().WithContext("storing track " + std::to_string(track.local_id)));
    const int64_t track_id = db_->LastInsertRowId();
    track_ids[track.local_id] = track_id;
    VIDX_RETURN_IF_ERROR(StoreTrackPath(db_.get(), track_id, track));
    for (const TrackPoint& p : track.points) {
      ins_point->Bind(1, track_id).Bind(2, p.frame_index).Bind(3, p.timestamp_ms);
      ins_point->Bind(4, p.box.x).Bind(5, p.box.y).Bind(6, p.box.w).Bind(7, p.box.h);
      ins_point->Bind(8, p.world_x_m).Bind(9, p.world_y_m);
      ins_point->Bind(10, p.velocity_x).Bind(11, p.velocity_y).Bind(12, p.covered_fraction);
      VIDX_RETURN_IF_ERROR(ins_point->Run().WithContext("storing a point of track " + std::to_string(track.local_id)));
    }
  }

  VIDX_ASSIGN_OR_RETURN(
      Statement * ins_event,
      db_->Cached("INSERT INTO blob_events (video_id, frame_index, time_ms, kind, x_px, y_px, w_px, h_px, parts, "
                  "track_id) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10)"));
  for (const BlobEvent& e : data.events) {
    ins_event->Bind(1, video_id).Bind(2, e.frame_index).Bind(3, e.timestamp_ms);
    ins_event->Bind(4, std::string(BlobEventKindName(e.kind)));
    ins_event->Bind(5, e.box.x).Bind(6, e.box.y).Bind(7, e.box.w).Bind(8, e.box.h).Bind(9, e.parts);
    auto it = track_ids.find(e.track_local_id);
    if (it != track_ids.end()) ins_event->Bind(10, it->second); else ins_event->BindNull(10);
    VIDX_RETURN_IF_ERROR(ins_event->Run());
  }

  VIDX_ASSIGN_OR_RETURN(
      Statement * ins_segment,
      db_->Cached("INSERT INTO segments (video_id, track_id, label, start_frame, end_frame, start_ms, end_ms, "
                  "score, margin, model_id, run_id) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11)"));
  for (const ActionSegment& seg : data.segments) {
    auto it = track_ids.find(seg.track_local_id);
    if (it == track_ids.end()) {
      return Status::InvalidArgument("segment '" + seg.label + "' refers to track " +
                                     std::to_string(seg.track_local_id) + ", which is not in this video");
    }
    ins_segment->Bind(1, video_id).Bind(2, it->second).Bind(3, seg.label);
    ins_segment->Bind(4, seg.start_frame).Bind(5, seg.end_frame).Bind(6, seg.start_ms).Bind(7, seg.end_ms);
    ins_segment->Bind(8, seg.score).Bind(9, seg.margin);
    if (data.model_id) ins_segment->Bind(10, *data.model_id); else ins_segment->BindNull(10);
    if (data.run_id > 0) ins_segment->Bind(11, data.run_id); else ins_segment->BindNull(11);
    VIDX_RETURN_IF_ERROR(ins_segment->Run());
  }

  VIDX_RETURN_IF_ERROR(txn->Commit());
  return video_id;
}

Status IndexDb::ReplaceSegments(int64_t video_id, const std::vector<ActionSegment>& segments,
                                std::optional<int64_t> model_id, int64_t run_id) {
  VIDX_ASSIGN_OR_RETURN(auto txn, Transaction::Begin(db_.get()));
  VIDX_ASSIGN_OR_RETURN(Statement * tracks, db_->Cached("SELECT local_id, id FROM tracks WHERE video_id = ?1"));
  tracks->Bind(1, video_id);
  std::map<int64_t, int64_t> track_ids;
  while (true) {
    VIDX_ASSIGN_OR_RETURN(bool row, tracks->Step());
    if (!row) break;
    track_ids[tracks->ColumnInt(0)] = tracks->ColumnInt(1);
  }
  tracks->Reset();
  VIDX_ASSIGN_OR_RETURN(Statement * exists, db_->Cached("SELECT 1 FROM videos WHERE id = ?1"));
  exists->Bind(1, video_id);
  VIDX_ASSIGN_OR_RETURN(bool found, exists->Step());
  exists->Reset();
  if (!found) return Status::NotFound("no video with id " + std::to_string(video_id) + " in the index");
  VIDX_ASSIGN_OR_RETURN(Statement * del, db_->Cached("DELETE FROM segments WHERE video_id = ?1"));
  del->Bind(1, video_id);
  VIDX_RETURN_IF_ERROR(del->Run());
  VIDX_ASSIGN_OR_RETURN(
      Statement * ins,
      db_->Cached("INSERT INTO segments (video_id, track_id, label, start_frame, end_frame, start_ms, end_ms, "
                  "score, margin, model_id, run_id) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11)"));
  for (const ActionSegment& seg : segments) {
    auto it = track_ids.find(seg.track_local_id);
    if (it == track_ids.end()) {
      return Status::InvalidArgument("segment '" + seg.label + "' refers to track " +
                                     std::to_string(seg.track_local_id) + ", which is not in video " +
                                     std::to_string(video_id));
    }
    ins->Bind(1, video_id).Bind(2, it->second).Bind(3, seg.label);
    ins->Bind(4, seg.start_frame).Bind(5, seg.end_frame).Bind(6, seg.start_ms).Bind(7, seg.end_ms);
    ins->Bind(8, seg.score).Bind(9, seg.margin);
    if (model_id) ins->Bind(10, *model_id); else ins->BindNull(10);
    if (run_id > 0) ins->Bind(11, run_id); else ins->BindNull(11);
    VIDX_RETURN_IF_ERROR(ins->Run());
  }
  return txn->Commit();
}

namespace {

ModelRecord ReadModelRow(const Statement& s, bool with_data) {
  ModelRecord m;
  m.id = s.ColumnInt(0);
  m.name = s.ColumnText(1);
  m.version = s.ColumnInt(2);
  const nlohmann::json labels = nlohmann::json::parse(s.ColumnText(3), nullptr, false);
  if (labels.is_array()) {
    for (const auto& l : labels) {
      if (l.is_string()) m.labels.push_back(l.get<std::string>());
    }
  }
  m.options_json = s.ColumnText(4);
  m.provenance_json = s.ColumnText(5);
  m.created_at = s.ColumnText(6);
  if (with_data) m.data = s.ColumnBlob(7);
  return m;
}

constexpr const char* kModelColumns =
    "id, name, version, labels_json, options_json, provenance_json, created_at";

}  // namespace

StatusOr<int64_t> IndexDb::AddModel(ModelRecord* model) {
  VIDX_ASSIGN_OR_RETURN(auto txn, Transaction::Begin(db_.get()));
  VIDX_ASSIGN_OR_RETURN(Statement * max, db_->Cached("SELECT coalesce(max(version), 0) FROM models WHERE name = ?1"));
  max->Bind(1, model->name);
  VIDX_ASSIGN_OR_RETURN(bool row, max->Step());
  model->version = row ? max->ColumnInt(0) + 1 : 1;
  max->Reset();
  model->created_at = UtcNowIso8601();
  VIDX_ASSIGN_OR_RETURN(Statement * ins,
                        db_->Cached("INSERT INTO models (name, version, labels_json, options_json, provenance_json, "
                                    "data, created_at) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)"));
  ins->Bind(1, model->name).Bind(2, model->version).Bind(3, nlohmann::json(model->labels).dump());
  ins->Bind(4, model->options_json.empty() ? std::string("{}") : model->options_json);
  ins->Bind(5, model->provenance_json.empty() ? std::string("{}") : model->provenance_json);
  ins->BindBlob(6, model->data).Bind(7, model->created_at);
  VIDX_RETURN_IF_ERROR(ins->Run());
  model->id = db_->LastInsertRowId();
  VIDX_RETURN_IF_ERROR(txn->Commit());
  return model->id;
}

StatusOr<int64_t> IndexDb::FindOrAddModel(ModelRecord* model) {
  VIDX_ASSIGN_OR_RETURN(Statement * s,
                        db_->Cached("SELECT id, version FROM models WHERE name = ?1 AND length(data) = ?2 AND data = ?3 "
                                    "ORDER BY version DESC LIMIT 1"));
  s->Bind(1, model->name).Bind(2, static_cast<int64_t>(model->data.size())).BindBlob(3, model->data);
  VIDX_ASSIGN_OR_RETURN(bool row, s->Step());
  if (row) {
    model->id = s->ColumnInt(0);
    model->version = s->ColumnInt(1);
    s->Reset();
    return model->id;
  }
  s->Reset();
  return AddModel(model);
}

StatusOr<std::optional<ModelRecord>> IndexDb::GetModel(int64_t model_id, bool with_data) {
  VIDX_ASSIGN_OR_RETURN(Statement * s, db_->Cached(std::string("SELECT ") + kModelColumns +
                                                   ", data FROM models WHERE id = ?1"));
  s->Bind(1, model_id);
  VIDX_ASSIGN_OR_RETURN(bool row, s->Step());
  std::optional<ModelRecord> m;
  if (row) m = ReadModelRow(*s, with_data);
  s->Reset();
  return m;
}

StatusOr<std::vector<ModelRecord>> IndexDb::ListModels() {
  VIDX_ASSIGN_OR_RETURN(Statement * s, db_->Cached(std::string("SELECT ") + kModelColumns +
                                                   " FROM models ORDER BY id DESC"));
  std::vector<ModelRecord> out;
  while (true) {
    VIDX_ASSIGN_OR_RETURN(bool row, s->Step());
    if (!row) break;
    out.push_back(ReadModelRow(*s, false));
  }
  s->Reset();
  return out;
}

StatusOr<std::optional<int64_t>> IndexDb::LatestModel(const std::string& name) {
  VIDX_ASSIGN_OR_RETURN(Statement * s,
                        db_->Cached("SELECT id FROM models WHERE name = ?1 ORDER BY version DESC LIMIT 1"));
  s->Bind(1, name);
  VIDX_ASSIGN_OR_RETURN(bool row, s->Step());
  std::optional<int64_t> id;
  if (row) id = s->ColumnInt(0);
  s->Reset();
  return id;
}

StatusOr<int64_t> IndexDb::UpsertCamera(const std::string& name, const std::string& source_path, int width_px,
                                        int height_px, const std::string& calibration_json,
                                        const std::string& fingerprint) {
  VIDX_ASSIGN_OR_RETURN(
      Statement * s,
      db_->Cached("INSERT INTO cameras (name, source_path, width, height, calibration_json, fingerprint, created_at) "
                  "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7) ON CONFLICT (fingerprint) DO UPDATE SET "
                  "name = excluded.name, source_path = excluded.source_path, width = excluded.width, "
                  "height = excluded.height, calibration_json = excluded.calibration_json RETURNING id"));
  s->Bind(1, name).Bind(2, source_path).Bind(3, width_px).Bind(4, height_px).Bind(5, calibration_json);
  s->Bind(6, fingerprint).Bind(7, UtcNowIso8601());
  VIDX_ASSIGN_OR_RETURN(bool row, s->Step());
  if (!row) return Status::Internal("camera upsert returned no id");
  const int64_t id = s->ColumnInt(0);
  s->Reset();
  return id;
}

StatusOr<std::optional<std::pair<int64_t, std::string>>> IndexDb::FindCamera(const std::string& fingerprint) {
  VIDX_ASSIGN_OR_RETURN(Statement * s,
                        db_->Cached("SELECT id, calibration_json FROM cameras WHERE fingerprint = ?1"));
  s->Bind(1, fingerprint);
  VIDX_ASSIGN_OR_RETURN(bool row, s->Step());
  std::optional<std::pair<int64_t, std::string>> found;
  if (row) found = std::make_pair(s->ColumnInt(0), s->ColumnText(1));
  s->Reset();
  return found;
}

StatusOr<std::vector<TrackRecord>> IndexDb::ListTracks(const TrackFilter& filter) {
  // Fixed fragments per filter that is set (see SearchSegments); all values bound.
  std::string sql =
      "SELECT t.id, t.video_id, v.path, t.local_id, t.kind, t.first_frame, t.last_frame, t.start_ms, "
      "t.end_ms, t.num_points, t.path_length_px, t.path_length_m, t.mean_speed_mps, t.mean_width_px, "
      "t.mean_height_px FROM tracks t JOIN videos v ON v.id = t.video_id WHERE 1";
  AppendTrackFilterSql(filter, &sql);
  sql += " ORDER BY v.path, t.start_ms, t.local_id LIMIT ?6";
  VIDX_ASSIGN_OR_RETURN(Statement * s, db_->Cached(sql));
  BindTrackFilter(filter, s);
  s->Bind(6, filter.limit);
  std::vector<TrackRecord> tracks;
  while (true) {
    VIDX_ASSIGN_OR_RETURN(bool row, s->Step());
    if (!row) break;
    TrackRecord t;
    t.id = s->ColumnInt(0);
    t.video_id = s->ColumnInt(1);
    t.video_path = s->ColumnText(2);
    t.local_id = s->ColumnInt(3);
    t.kind = s->ColumnText(4);
    t.first_frame = s->ColumnInt(5);
    t.last_frame = s->ColumnInt(6);
    t.start_ms = s->ColumnDouble(7);
    t.end_ms = s->ColumnDouble(8);
    t.num_points = s->ColumnInt(9);
    t.path_length_px = s->ColumnDouble(10);
    t.path_length_m = s->ColumnOptionalDouble(11);
    t.mean_speed_mps = s->ColumnOptionalDouble(12);
    t.mean_width_px = s->ColumnDouble(13);
    t.mean_height_px = s->ColumnDouble(14);
    tracks.push_back(std::move(t));
  }
  s->Reset();
  return tracks;
}

StatusOr<std::vector<TrackPoint>> IndexDb::LoadTrackPoints(int64_t track_id) {
  VIDX_ASSIGN_OR_RETURN(Statement * s,
                        db_->Cached("SELECT frame_index, time_ms, x_px, y_px, w_px, h_px, world_x_m, world_y_m, "
                                    "vx, vy, covered FROM track_points WHERE track_id = ?1 ORDER BY frame_index"));
  s->Bind(1, track_id);
  std::vector<TrackPoint> points;
  while (true) {
    VIDX_ASSIGN_OR_RETURN(bool row, s->Step());
    if (!row) break;
    TrackPoint p;
    p.frame_index = s->ColumnInt(0);
    p.timestamp_ms = s->ColumnDouble(1);
    p.box = BoxPx{s->ColumnDouble(2), s->ColumnDouble(3), s->ColumnDouble(4), s->ColumnDouble(5)};
    p.world_x_m = s->ColumnOptionalDouble(6);
    p.world_y_m = s->ColumnOptionalDouble(7);
    p.velocity_x = s->ColumnDouble(8);
    p.velocity_y = s->ColumnDouble(9);
    p.covered_fraction = s->ColumnDouble(10);
    points.push_back(p);
  }
  s->Reset();
  return points;
}

namespace {

constexpr const char* kSegmentColumns =
    "s.id, s.video_id, v.path, s.track_id, t.local_id, s.label, s.start_frame, s.end_frame, s.start_ms, "
    "s.end_ms, s.score, s.margin, s.model_id FROM segments s JOIN videos v ON v.id = s.video_id "
    "JOIN tracks t ON t.id = s.track_id";

SegmentRecord ReadSegmentRow(const Statement& s) {
  SegmentRecord r;
  r.id = s.ColumnInt(0);
  r.video_id = s.ColumnInt(1);
  r.video_path = s.ColumnText(2);
  r.track_id = s.ColumnInt(3);
  r.track_local_id = s.ColumnInt(4);
  r.label = s.ColumnText(5);
  r.start_frame = s.ColumnInt(6);
  r.end_frame = s.ColumnInt(7);
  r.start_ms = s.ColumnDouble(8);
  r.end_ms = s.ColumnDouble(9);
  r.score = s.ColumnDouble(10);
  r.margin = s.ColumnDouble(11);
  if (!s.ColumnIsNull(12)) r.model_id = s.ColumnInt(12);
  return r;
}

}  // namespace

namespace {

// Every row of a statement selecting kSegmentColumns; resets it.
StatusOr<std::vector<SegmentRecord>> CollectSegments(Statement* s) {
  std::vector<SegmentRecord> out;
  while (true) {
    VIDX_ASSIGN_OR_RETURN(bool row, s->Step());
    if (!row) break;
    out.push_back(ReadSegmentRow(*s));
  }
  s->Reset();
  return out;
}

}  // namespace

StatusOr<std::vector<SegmentRecord>> IndexDb::SearchSegments(const SegmentFilter& filter) {
  // The statement is assembled from fixed fragments, one per filter that is
  // set, so that SQLite can use the (label, score DESC, ...) index (a
  // condition like "?1 = '' OR label = ?1" would defeat it). Every value is
  // bound; no user text reaches the SQL. Each combination is prepared once.
  std::string sql = std::string("SELECT ") + kSegmentColumns + " WHERE 1";
  if (!filter.label.empty()) sql += " AND s.label = ?1";
  if (!filter.video_ids.empty()) sql += " AND s.video_id IN (SELECT value FROM json_each(?2))";
  if (filter.min_score > 0) sql += " AND s.score >= ?3";
  if (filter.min_duration_ms > 0) sql += " AND (s.end_ms - s.start_ms) >= ?4";
  if (filter.from_ms) sql += " AND s.end_ms >= ?5";
  if (filter.to_ms) sql += " AND s.start_ms <= ?6";
  sql += filter.best_first ? " ORDER BY s.score DESC, s.id" : " ORDER BY v.path, s.start_ms, s.id";
  sql += " LIMIT ?7";
  VIDX_ASSIGN_OR_RETURN(Statement * s, db_->Cached(sql));
  if (!filter.label.empty()) s->Bind(1, filter.label);
  if (!filter.video_ids.empty()) s->Bind(2, IdsJson(filter.video_ids));
  if (filter.min_score > 0) s->Bind(3, filter.min_score);
  if (filter.min_duration_ms > 0) s->Bind(4, filter.min_duration_ms);
  if (filter.from_ms) s->Bind(5, *filter.from_ms);
  if (filter.to_ms) s->Bind(6, *filter.to_ms);
  s->Bind(7, filter.limit);
  return CollectSegments(s);
}

StatusOr<std::vector<Track>> IndexDb::LoadTracks(const TrackFilter& filter) {
  VIDX_ASSIGN_OR_RETURN(const std::vector<TrackRecord> records, ListTracks(filter));
  std::vector<Track> tracks;
  tracks.reserve(records.size());
  for (const TrackRecord& r : records) {
    Track t;
    t.local_id = r.local_id;
    t.kind = r.kind;
    VIDX_ASSIGN_OR_RETURN(t.points, LoadTrackPoints(r.id));
    tracks.push_back(std::move(t));
  }
  return tracks;
}

StatusOr<std::vector<SegmentRecord>> IndexDb::ReviewQueue(const std::string& unknown_label,
                                                          const std::string& skip_label, double max_score,
                                                          const std::vector<int64_t>& video_ids, int64_t limit) {
  std::string sql = std::string("SELECT ") + kSegmentColumns +
                    " WHERE (s.label = ?1 OR (s.label <> ?2 AND s.score < ?3))";
  if (!video_ids.empty()) sql += " AND s.video_id IN (SELECT value FROM json_each(?4))";
  sql += " ORDER BY CASE WHEN s.label = ?1 THEN 0 ELSE 1 END, "
         "CASE WHEN s.label = ?1 THEN s.start_ms - s.end_ms ELSE s.score END, s.id LIMIT ?5";
  VIDX_ASSIGN_OR_RETURN(Statement * s, db_->Cached(sql));
  s->Bind(1, unknown_label).Bind(2, skip_label).Bind(3, max_score);
  if (!video_ids.empty()) s->Bind(4, IdsJson(video_ids));
  s->Bind(5, limit);
  return CollectSegments(s);
}

StatusOr<std::optional<SegmentRecord>> IndexDb::GetSegment(int64_t segment_id) {
  VIDX_ASSIGN_OR_RETURN(Statement * s, db_->Cached(std::string("SELECT ") + kSegmentColumns + " WHERE s.id = ?1"));
  s->Bind(1, segment_id);
  VIDX_ASSIGN_OR_RETURN(bool row, s->Step());
  std::optional<SegmentRecord> r;
  if (row) r = ReadSegmentRow(*s);
  s->Reset();
  return r;
}

StatusOr<std::vector<LabelSummary>> IndexDb::ListLabels() {
  VIDX_ASSIGN_OR_RETURN(Statement * s,
                        db_->Cached("SELECT label, sum(segments), sum(total_ms), count(*) FROM label_stats "
                                    "GROUP BY label ORDER BY sum(total_ms) DESC, label"));
  std::vector<LabelSummary> out;
  while (true) {
    VIDX_ASSIGN_OR_RETURN(bool row, s->Step());
    if (!row) break;
    out.push_back({s->ColumnText(0), s->ColumnInt(1), s->ColumnDouble(2), s->ColumnInt(3)});
  }
  s->Reset();
  return out;
}

StatusOr<int64_t> IndexDb::AddSample(const SampleRecord& r) {
  VIDX_ASSIGN_OR_RETURN(
      Statement * s,
      db_->Cached("INSERT INTO samples (label, performer, source_kind, source_path, video_id, segment_id, "
                  "track_local_id, start_ms, end_ms, boxes_json, original_label, created_at) "
                  "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12)"));
  s->Bind(1, r.label);
  if (r.performer.empty()) s->BindNull(2); else s->Bind(2, r.performer);
  s->Bind(3, r.source_kind).Bind(4, r.source_path);
  if (r.video_id) s->Bind(5, *r.video_id); else s->BindNull(5);
  if (r.segment_id) s->Bind(6, *r.segment_id); else s->BindNull(6);
  if (r.track_local_id) s->Bind(7, *r.track_local_id); else s->BindNull(7);
  s->Bind(8, r.start_ms).Bind(9, r.end_ms);
  if (r.boxes_json.empty()) s->BindNull(10); else s->Bind(10, r.boxes_json);
  if (r.original_label.empty()) s->BindNull(11); else s->Bind(11, r.original_label);
  s->Bind(12, UtcNowIso8601());
  VIDX_RETURN_IF_ERROR(s->Run());
  return db_->LastInsertRowId();
}

StatusOr<std::vector<int64_t>> IndexDb::AddSamples(const std::vector<SampleRecord>& samples) {
  VIDX_ASSIGN_OR_RETURN(auto txn, Transaction::Begin(db_.get()));
  std::vector<int64_t> ids;
  for (const SampleRecord& r : samples) {
    VIDX_ASSIGN_OR_RETURN(int64_t id, AddSample(r));
    ids.push_back(id);
  }
  VIDX_RETURN_IF_ERROR(txn->Commit());
  return ids;
}

StatusOr<std::vector<SampleRecord>> IndexDb::ListSamples(const std::string& label) {
  std::string sql =
      "SELECT id, label, coalesce(performer, ''), source_kind, source_path, video_id, segment_id, track_local_id, "
      "start_ms, end_ms, coalesce(boxes_json, ''), coalesce(original_label, ''), created_at FROM samples";
  if (!label.empty()) sql += " WHERE label = ?1";
  sql += " ORDER BY label, id";
  VIDX_ASSIGN_OR_RETURN(Statement * s, db_->Cached(sql));
  if (!label.empty()) s->Bind(1, label);
  std::vector<SampleRecord> out;
  while (true) {
    VIDX_ASSIGN_OR_RETURN(bool row, s->Step());
    if (!row) break;
    SampleRecord r;
    r.id = s->ColumnInt(0);
    r.label = s->ColumnText(1);
    r.performer = s->ColumnText(2);
    r.source_kind = s->ColumnText(3);
    r.source_path = s->ColumnText(4);
    if (!s->ColumnIsNull(5)) r.video_id = s->ColumnInt(5);
    if (!s->ColumnIsNull(6)) r.segment_id = s->ColumnInt(6);
    if (!s->ColumnIsNull(7)) r.track_local_id = s->ColumnInt(7);
    r.start_ms = s->ColumnOptionalDouble(8);
    r.end_ms = s->ColumnOptionalDouble(9);
    r.boxes_json = s->ColumnText(10);
    r.original_label = s->ColumnText(11);
    r.created_at = s->ColumnText(12);
    out.push_back(std::move(r));
  }
  s->Reset();
  return out;
}

StatusOr<bool> IndexDb::RemoveSample(int64_t sample_id) {
  VIDX_ASSIGN_OR_RETURN(Statement * s, db_->Cached("DELETE FROM samples WHERE id = ?1"));
  s->Bind(1, sample_id);
  VIDX_RETURN_IF_ERROR(s->Run());
  return sqlite3_changes(db_->handle()) > 0;
}

StatusOr<int64_t> IndexDb::CountRows(const std::string& table) {
  VIDX_CHECK(KnownTables().count(table)) << "unknown table " << table;
  return db_->QueryInt("SELECT count(*) FROM " + table);
}

}  // namespace vidx
