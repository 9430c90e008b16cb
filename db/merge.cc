#include "db/merge.h"

#include <chrono>
#include <filesystem>
#include <functional>
#include <optional>

#include "db/schema.h"

namespace vidx {
namespace {

namespace fs = std::filesystem;

// The key of a run in every index it reaches: kept from an earlier merge,
// else made from where and when it ran and its id there.
std::string RunKey(const std::string& alias) {
  const std::string r = alias + ".";
  return "coalesce(" + r + "origin, coalesce(" + r + "host, '') || '|' || coalesce(" + r + "pid, 0) || '|' || " + r +
         "started_at || '|' || " + r + "id)";
}

// Checks the shard before anything touches OUT: a vidx index, not OUT
// itself, not newer than this binary; an older one is migrated in place.
Status CheckShard(IndexDb* out, const std::string& shard_path) {
  std::error_code ec;
  if (!fs::is_regular_file(shard_path, ec)) return Status::NotFound("no shard index at " + shard_path);
  if (out->path() != ":memory:" && fs::equivalent(out->path(), shard_path, ec)) {
    return Status::InvalidArgument("shard " + shard_path + " is the output index itself");
  }
  VIDX_ASSIGN_OR_RETURN(auto raw, Database::Open(shard_path, Database::Mode::kReadOnly));
  auto app_id = raw->QueryInt("PRAGMA application_id");
  if (!app_id.ok() || *app_id != kVidxApplicationId) {
    return Status::Corrupt("shard " + shard_path + " is not a vidx index");
  }
  VIDX_ASSIGN_OR_RETURN(const int64_t version, raw->QueryInt("PRAGMA user_version"));
  raw.reset();
  if (version > LatestSchemaVersion()) {
    return Status::Unsupported("shard " + shard_path + " has schema version " + std::to_string(version) +
                               ", newer than this vidx understands (up to " + std::to_string(LatestSchemaVersion()) +
                               "); merge with the vidx that wrote it");
  }
  if (version < LatestSchemaVersion()) {
    auto migrated = IndexDb::Open(shard_path, IndexDb::Mode::kReadWrite);
    if (!migrated.ok()) return migrated.status().WithContext("migrating shard " + shard_path);
  }
  return Status::Ok();
}

int CancelHandler(void* cancel) { return static_cast<const std::atomic<bool>*>(cancel)->load() ? 1 : 0; }

// ATTACHes the shard as `shard` and installs the cancellation check for as
// long as it lives (ATTACH and DETACH must run outside a transaction).
class AttachedShard {
 public:
  static StatusOr<std::unique_ptr<AttachedShard>> Attach(Database* db, const std::string& path,
                                                         const std::atomic<bool>* cancel) {
    VIDX_ASSIGN_OR_RETURN(auto attach, db->Prepare("ATTACH DATABASE ?1 AS shard"));
    attach->Bind(1, path);
    VIDX_RETURN_IF_ERROR(attach->Run().WithContext("attaching shard " + path));
    std::unique_ptr<AttachedShard> guard(new AttachedShard(db));
    if (cancel) sqlite3_progress_handler(db->handle(), 1000, CancelHandler, const_cast<std::atomic<bool>*>(cancel));
    return guard;
  }
  ~AttachedShard() {
    sqlite3_progress_handler(db_->handle(), 0, nullptr, nullptr);
    db_->Exec("DETACH DATABASE shard");
  }

 private:
  explicit AttachedShard(Database* db) : db_(db) {}
  Database* db_;
};

constexpr const char* kMapTables = R"sql(
DROP TABLE IF EXISTS temp.merge_models;
DROP TABLE IF EXISTS temp.merge_cameras;
DROP TABLE IF EXISTS temp.merge_runs;
DROP TABLE IF EXISTS temp.merge_videos;
CREATE TEMP TABLE merge_models (old_id INTEGER PRIMARY KEY, new_id INTEGER NOT NULL);
CREATE TEMP TABLE merge_cameras (old_id INTEGER PRIMARY KEY, new_id INTEGER NOT NULL);
CREATE TEMP TABLE merge_runs (old_id INTEGER PRIMARY KEY, new_id INTEGER NOT NULL);
CREATE TEMP TABLE merge_videos (old_id INTEGER PRIMARY KEY, new_id INTEGER NOT NULL, action TEXT NOT NULL);
)sql";

int64_t Changes(Database* db) { return sqlite3_changes64(db->handle()); }

// Models by content: a shard model whose bytes OUT holds maps to that row;
// another is added, under the next version of its name if OUT has that
// name and version with other bytes.
Status MapModels(Database* db, ShardMergeReport* report) {
  VIDX_ASSIGN_OR_RETURN(auto models, db->Prepare("SELECT id, name, version, labels_json, options_json, "
                                                 "provenance_json, data, created_at FROM shard.models ORDER BY id"));
  VIDX_ASSIGN_OR_RETURN(auto find, db->Prepare("SELECT id FROM main.models WHERE length(data) = ?1 AND data = ?2 "
                                               "ORDER BY name = ?3 DESC, id LIMIT 1"));
  VIDX_ASSIGN_OR_RETURN(auto version, db->Prepare("SELECT CASE WHEN EXISTS (SELECT 1 FROM main.models WHERE name = ?1 "
                                                  "AND version = ?2) THEN (SELECT max(version) + 1 FROM main.models "
                                                  "WHERE name = ?1) ELSE ?2 END"));
  VIDX_ASSIGN_OR_RETURN(auto insert,
                        db->Prepare("INSERT INTO main.models (name, version, labels_json, options_json, "
                                    "provenance_json, data, created_at) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)"));
  VIDX_ASSIGN_OR_RETURN(auto map, db->Prepare("INSERT INTO temp.merge_models VALUES (?1, ?2)"));
  while (true) {
    VIDX_ASSIGN_OR_RETURN(bool row, models->Step());
    if (!row) break;
    const std::string name = models->ColumnText(1);
    const std::string data = models->ColumnBlob(6);
    find->Bind(1, static_cast<int64_t>(data.size())).BindBlob(2, data).Bind(3, name);
    VIDX_ASSIGN_OR_RETURN(bool found, find->Step());
    int64_t new_id = found ? find->ColumnInt(0) : 0;
    find->Reset();
    if (!found) {
      version->Bind(1, name).Bind(2, models->ColumnInt(2));
      VIDX_ASSIGN_OR_RETURN(bool has_version, version->Step());
      const int64_t v = has_version ? version->ColumnInt(0) : models->ColumnInt(2);
      version->Reset();
      insert->Bind(1, name).Bind(2, v).Bind(3, models->ColumnText(3)).Bind(4, models->ColumnText(4));
      insert->Bind(5, models->ColumnText(5)).BindBlob(6, data).Bind(7, models->ColumnText(7));
      VIDX_RETURN_IF_ERROR(insert->Run());
      new_id = db->LastInsertRowId();
      ++report->models_added;
    }
    map->Bind(1, models->ColumnInt(0)).Bind(2, new_id);
    VIDX_RETURN_IF_ERROR(map->Run());
  }
  return Status::Ok();
}

// Cameras by fingerprint; runs by their key (a run merged again gets the
// shard's latest status and summary, nothing else changes). Only the runs
// that made rows are provenance: a re-run that skipped every video is not.
Status MapCamerasAndRuns(Database* db, const std::string& shard_path, ShardMergeReport* report) {
  VIDX_RETURN_IF_ERROR(
      db->Exec("INSERT INTO main.cameras (name, source_path, width, height, calibration_json, fingerprint, created_at) "
               "SELECT name, source_path, width, height, calibration_json, fingerprint, created_at FROM shard.cameras "
               "WHERE true ON CONFLICT (fingerprint) DO NOTHING"));
  report->cameras_added = Changes(db);
  VIDX_RETURN_IF_ERROR(
      db->Exec("INSERT INTO temp.merge_cameras SELECT c.id, m.id FROM shard.cameras c "
               "JOIN main.cameras m ON m.fingerprint = c.fingerprint"));
  VIDX_ASSIGN_OR_RETURN(
      auto runs,
      db->Prepare("INSERT INTO main.runs (command, software_version, options_json, model_id, started_at, "
                  "finished_at, status, pid, host, summary_json, origin, source_db, source_run_id, merged_at) "
                  "SELECT r.command, r.software_version, r.options_json, mm.new_id, r.started_at, r.finished_at, "
                  "r.status, r.pid, r.host, r.summary_json, " +
                  RunKey("r") +
                  ", coalesce(r.source_db, ?1), "
                  "coalesce(r.source_run_id, r.id), ?2 FROM shard.runs r "
                  "LEFT JOIN temp.merge_models mm ON mm.old_id = r.model_id WHERE r.id IN (SELECT run_id FROM "
                  "shard.videos UNION SELECT run_id FROM shard.tracks UNION SELECT run_id FROM shard.segments) "
                  "ON CONFLICT (origin) DO UPDATE SET finished_at = excluded.finished_at, status = excluded.status, "
                  "summary_json = excluded.summary_json WHERE finished_at IS NOT excluded.finished_at OR "
                  "status IS NOT excluded.status OR summary_json IS NOT excluded.summary_json"));
  runs->Bind(1, shard_path).Bind(2, UtcNowIso8601());
  VIDX_RETURN_IF_ERROR(runs->Run());
  VIDX_RETURN_IF_ERROR(
      db->Exec("INSERT INTO temp.merge_runs SELECT r.id, m.id FROM shard.runs r "
               "JOIN main.runs m ON m.origin = " +
               RunKey("r")));
  VIDX_ASSIGN_OR_RETURN(report->runs, db->QueryInt("SELECT count(*) FROM temp.merge_runs"));
  return Status::Ok();
}

// What OUT or the shard holds for one video path, for deciding which to keep.
struct VideoSide {
  int64_t id = 0;
  std::string status;
  std::string indexed_at;
  std::string run_key;
  std::optional<int64_t> model_id;  // In OUT's ids; the model of its segments, else of its run.
};

VideoSide ReadSide(const Statement& s, int first) {
  VideoSide v;
  v.id = s.ColumnInt(first);
  v.status = s.ColumnText(first + 1);
  v.indexed_at = s.ColumnText(first + 2);
  v.run_key = s.ColumnText(first + 3);
  if (!s.ColumnIsNull(first + 4)) v.model_id = s.ColumnInt(first + 4);
  return v;
}

StatusOr<bool> SameModel(Database* db, const std::optional<int64_t>& a, const std::optional<int64_t>& b) {
  if (a == b) return true;
  if (!a || !b) return false;
  VIDX_ASSIGN_OR_RETURN(auto s, db->Prepare("SELECT (SELECT data FROM main.models WHERE id = ?1) = "
                                            "(SELECT data FROM main.models WHERE id = ?2)"));
  s->Bind(1, *a).Bind(2, *b);
  VIDX_ASSIGN_OR_RETURN(bool row, s->Step());
  return row && s->ColumnInt(0) == 1;
}

std::string ModelName(Database* db, const std::optional<int64_t>& id) {
  if (!id) return "no model (tracks only)";
  auto s = db->Prepare("SELECT name || ' v' || version FROM main.models WHERE id = ?1");
  if (!s.ok()) return "model " + std::to_string(*id);
  (*s)->Bind(1, *id);
  auto row = (*s)->Step();
  return row.ok() && *row ? "model " + (*s)->ColumnText(0) : "model " + std::to_string(*id);
}

// Decides, for one path in both, whether the shard's copy replaces OUT's.
StatusOr<std::string> Decide(Database* db, const std::string& path, const VideoSide& shard, const VideoSide& out,
                             const MergeOptions& options, ShardMergeReport* report) {
  if (shard.run_key == out.run_key && shard.indexed_at == out.indexed_at) {
    ++report->videos_unchanged;
    return std::string("same");
  }
  VIDX_ASSIGN_OR_RETURN(bool same_model, SameModel(db, shard.model_id, out.model_id));
  if (!same_model && !options.replace) {
    return Status::InvalidArgument(path + " was recognised with " + ModelName(db, shard.model_id) + " in shard " +
                                   report->shard_path + " and with " + ModelName(db, out.model_id) +
                                   " in the output index; pass --replace to keep the newer run");
  }
  const bool shard_usable = shard.status != kVideoFailed;
  const bool out_usable = out.status != kVideoFailed;
  const bool take = shard_usable == out_usable ? shard.indexed_at > out.indexed_at : shard_usable;
  const std::string when = take ? shard.indexed_at + ", replacing the copy of " + out.indexed_at
                                : out.indexed_at + " already in the output, not the shard's of " + shard.indexed_at;
  report->notes.push_back(path + ": in two indexes; kept the " + (shard_usable == out_usable ? "newer" : "usable") +
                          " run (indexed " + when + ")");
  ++(take ? report->videos_replaced : report->videos_kept);
  return std::string(take ? "replace" : "keep");
}

// Fills temp.merge_videos: every shard video with its id in OUT and what to
// do with it (add, replace, keep, same).
Status PlanVideos(Database* db, const MergeOptions& options, ShardMergeReport* report) {
  VIDX_ASSIGN_OR_RETURN(
      auto shard,
      db->Prepare("SELECT v.path, v.id, v.status, v.indexed_at, " + RunKey("r") +
                  ", coalesce("
                  "(SELECT mm.new_id FROM shard.segments s JOIN temp.merge_models mm ON mm.old_id = s.model_id "
                  "WHERE s.video_id = v.id LIMIT 1), (SELECT mm.new_id FROM temp.merge_models mm "
                  "WHERE mm.old_id = r.model_id)) FROM shard.videos v LEFT JOIN shard.runs r ON r.id = v.run_id "
                  "ORDER BY v.id"));
  VIDX_ASSIGN_OR_RETURN(auto out,
                        db->Prepare("SELECT v.id, v.status, v.indexed_at, " + RunKey("r") +
                                    ", coalesce((SELECT s.model_id FROM "
                                    "main.segments s WHERE s.video_id = v.id LIMIT 1), r.model_id) FROM main.videos v "
                                    "LEFT JOIN main.runs r ON r.id = v.run_id WHERE v.path = ?1"));
  VIDX_ASSIGN_OR_RETURN(auto plan, db->Prepare("INSERT INTO temp.merge_videos VALUES (?1, ?2, ?3)"));
  VIDX_ASSIGN_OR_RETURN(const int64_t offset, db->QueryInt("SELECT coalesce(max(id), 0) FROM main.videos"));
  while (true) {
    VIDX_ASSIGN_OR_RETURN(bool row, shard->Step());
    if (!row) break;
    const std::string path = shard->ColumnText(0);
    const VideoSide mine = ReadSide(*shard, 1);
    out->Bind(1, path);
    VIDX_ASSIGN_OR_RETURN(bool in_out, out->Step());
    std::string action = "add";
    int64_t new_id = mine.id + offset;
    if (in_out) {
      const VideoSide theirs = ReadSide(*out, 0);
      new_id = theirs.id;
      VIDX_ASSIGN_OR_RETURN(action, Decide(db, path, mine, theirs, options, report));
    } else {
      ++report->videos_added;
    }
    out->Reset();
    plan->Bind(1, mine.id).Bind(2, new_id).Bind(3, action);
    VIDX_RETURN_IF_ERROR(plan->Run());
  }
  return Status::Ok();
}

constexpr const char* kVideoValues =
    "sv.size_bytes, sv.mtime_ns, sv.fingerprint, sv.fps, sv.frame_count, sv.width, sv.height, sv.duration_ms, "
    "sv.status, sv.error, sv.indexed_at, rm.new_id, cm.new_id FROM temp.merge_videos m "
    "JOIN shard.videos sv ON sv.id = m.old_id LEFT JOIN temp.merge_runs rm ON rm.old_id = sv.run_id "
    "LEFT JOIN temp.merge_cameras cm ON cm.old_id = sv.camera_id";

// The video rows: replaced ones lose their derived rows and take the
// shard's values under their OUT id; added ones get their offset id.
Status WriteVideos(Database* db) {
  for (const char* table : {"segments", "blob_events", "tracks"}) {
    VIDX_RETURN_IF_ERROR(
        db->Exec(std::string("DELETE FROM main.") + table +
                 " WHERE video_id IN (SELECT new_id FROM temp.merge_videos WHERE action = 'replace')"));
  }
  VIDX_RETURN_IF_ERROR(db->Exec(
      std::string("UPDATE main.videos AS tv SET (size_bytes, mtime_ns, fingerprint, fps, frame_count, width, height, "
                  "duration_ms, status, error, indexed_at, run_id, camera_id) = (SELECT ") +
      kVideoValues +
      " WHERE m.new_id = tv.id) WHERE tv.id IN (SELECT new_id FROM temp.merge_videos "
      "WHERE action = 'replace')"));
  return db->Exec(std::string("INSERT INTO main.videos (id, path, size_bytes, mtime_ns, fingerprint, fps, frame_count, "
                              "width, height, duration_ms, status, error, indexed_at, run_id, camera_id) "
                              "SELECT m.new_id, sv.path, ") +
                  kVideoValues + " WHERE m.action = 'add' ORDER BY m.new_id");
}

// Tracks, points, blob events and segments of the added and replaced
// videos, their ids offset past OUT's largest (ascending ids append).
Status CopyDerivedRows(Database* db, ShardMergeReport* report) {
  VIDX_ASSIGN_OR_RETURN(const int64_t t, db->QueryInt("SELECT coalesce(max(id), 0) FROM main.tracks"));
  VIDX_ASSIGN_OR_RETURN(const int64_t e, db->QueryInt("SELECT coalesce(max(id), 0) FROM main.blob_events"));
  VIDX_ASSIGN_OR_RETURN(const int64_t s, db->QueryInt("SELECT coalesce(max(id), 0) FROM main.segments"));
  const std::string toff = std::to_string(t), eoff = std::to_string(e), soff = std::to_string(s);
  const std::string copied = "JOIN temp.merge_videos m ON m.old_id = x.video_id AND m.action IN ('add', 'replace') ";
  const std::string run = "LEFT JOIN temp.merge_runs rm ON rm.old_id = x.run_id ";
  VIDX_RETURN_IF_ERROR(db->Exec(
      "INSERT INTO main.tracks (id, video_id, local_id, kind, first_frame, last_frame, start_ms, end_ms, num_points, "
      "path_length_px, path_length_m, mean_speed_mps, mean_width_px, mean_height_px, run_id) SELECT x.id + " +
      toff +
      ", m.new_id, x.local_id, x.kind, x.first_frame, x.last_frame, x.start_ms, x.end_ms, x.num_points, "
      "x.path_length_px, x.path_length_m, x.mean_speed_mps, x.mean_width_px, x.mean_height_px, rm.new_id "
      "FROM shard.tracks x " +
      copied + run + "ORDER BY x.id"));
  report->tracks = Changes(db);
  VIDX_RETURN_IF_ERROR(db->Exec(
      "INSERT INTO main.track_points (track_id, frame_index, time_ms, x_px, y_px, w_px, h_px, world_x_m, world_y_m, "
      "vx, vy, covered) SELECT p.track_id + " +
      toff +
      ", p.frame_index, p.time_ms, p.x_px, p.y_px, p.w_px, p.h_px, "
      "p.world_x_m, p.world_y_m, p.vx, p.vy, p.covered FROM shard.track_points p WHERE p.track_id IN "
      "(SELECT x.id FROM shard.tracks x " +
      copied + ") ORDER BY p.track_id, p.frame_index"));
  report->points = Changes(db);
  VIDX_RETURN_IF_ERROR(db->Exec("INSERT INTO main.track_paths (track_id, points) SELECT p.track_id + " + toff +
                                ", p.points "
                                "FROM shard.track_paths p WHERE p.track_id IN (SELECT x.id FROM shard.tracks x " +
                                copied + ")"));
  VIDX_RETURN_IF_ERROR(
      db->Exec("INSERT INTO main.blob_events (id, video_id, frame_index, time_ms, kind, x_px, y_px, w_px, h_px, parts, "
               "track_id) SELECT x.id + " +
               eoff +
               ", m.new_id, x.frame_index, x.time_ms, x.kind, x.x_px, x.y_px, x.w_px, "
               "x.h_px, x.parts, x.track_id + " +
               toff + " FROM shard.blob_events x " + copied + "ORDER BY x.id"));
  VIDX_RETURN_IF_ERROR(db->Exec(
      "INSERT INTO main.segments (id, video_id, track_id, label, start_frame, end_frame, start_ms, end_ms, score, "
      "margin, model_id, run_id) SELECT x.id + " +
      soff + ", m.new_id, x.track_id + " + toff +
      ", x.label, "
      "x.start_frame, x.end_frame, x.start_ms, x.end_ms, x.score, x.margin, mm.new_id, rm.new_id "
      "FROM shard.segments x " +
      copied + run +
      "LEFT JOIN temp.merge_models mm ON mm.old_id = x.model_id "
      "ORDER BY x.id"));
  report->segments = Changes(db);
  return Status::Ok();
}

// Samples not yet in OUT, linked to OUT's copy of their video and of their
// segment (found by track, first frame and label).
Status CopySamples(Database* db, ShardMergeReport* report) {
  VIDX_RETURN_IF_ERROR(db->Exec(
      "INSERT INTO main.samples (label, performer, source_kind, source_path, video_id, segment_id, track_local_id, "
      "start_ms, end_ms, boxes_json, original_label, created_at) SELECT s.label, s.performer, s.source_kind, "
      "s.source_path, m.new_id, (SELECT ms.id FROM shard.segments ss JOIN shard.tracks st ON st.id = ss.track_id "
      "JOIN main.segments ms ON ms.video_id = m.new_id AND ms.start_frame = ss.start_frame AND ms.label = ss.label "
      "JOIN main.tracks mt ON mt.id = ms.track_id AND mt.local_id = st.local_id WHERE ss.id = s.segment_id LIMIT 1), "
      "s.track_local_id, s.start_ms, s.end_ms, s.boxes_json, s.original_label, s.created_at FROM shard.samples s "
      "LEFT JOIN temp.merge_videos m ON m.old_id = s.video_id WHERE NOT EXISTS (SELECT 1 FROM main.samples x "
      "WHERE x.label = s.label AND x.source_kind = s.source_kind AND x.source_path = s.source_path AND "
      "x.created_at = s.created_at AND x.start_ms IS s.start_ms AND x.end_ms IS s.end_ms AND "
      "x.track_local_id IS s.track_local_id) ORDER BY s.id"));
  report->samples_added = Changes(db);
  return Status::Ok();
}

}  // namespace

StatusOr<ShardMergeReport> MergeShard(IndexDb* out, const std::string& shard_path, const MergeOptions& options,
                                      const std::atomic<bool>* cancel) {
  const auto start = std::chrono::steady_clock::now();
  std::error_code ec;
  const std::string path = fs::absolute(shard_path, ec).lexically_normal().string();
  VIDX_RETURN_IF_ERROR(CheckShard(out, path));
  Database* db = out->database();
  // Index pages of the segments' secondary indexes are touched at random,
  // by every shard: a larger page cache keeps them in memory, and a WAL
  // checkpointed every 64 MiB rather than every 4 MiB writes a page that
  // several shards change into the index once (this connection only).
  VIDX_RETURN_IF_ERROR(db->Exec("PRAGMA cache_size = -65536; PRAGMA wal_autocheckpoint = 16384"));
  VIDX_ASSIGN_OR_RETURN(auto attached, AttachedShard::Attach(db, path, cancel));
  ShardMergeReport report;
  report.shard_path = path;
  // The shard is only read: no write lock on it, so that a shard still
  // being indexed can be merged (what it has committed so far).
  VIDX_ASSIGN_OR_RETURN(auto txn, Transaction::BeginWritingMain(db, "DELETE FROM main.runs WHERE 0"));
  const std::function<Status()> steps[] = {
      [&] { return db->Exec(kMapTables); },
      [&] { return MapModels(db, &report); },
      [&] { return MapCamerasAndRuns(db, path, &report); },
      [&] { return PlanVideos(db, options, &report); },
      [&] { return WriteVideos(db); },
      [&] { return CopyDerivedRows(db, &report); },
      [&] { return CopySamples(db, &report); },
  };
  Status s;
  for (const auto& step : steps) {
    // Long statements are stopped by the progress handler; short ones here.
    if (cancel && cancel->load()) s = Status::Aborted("interrupted");
    if (s.ok()) s = step();
    if (!s.ok()) break;
  }
  if (s.ok()) s = txn->Commit();
  if (!s.ok()) {
    txn.reset();  // Roll back before the shard is detached.
    if (cancel && cancel->load()) return Status::Aborted("interrupted while merging " + path + "; it was not merged");
    return s.WithContext("merging " + path);
  }
  txn.reset();
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace vidx
