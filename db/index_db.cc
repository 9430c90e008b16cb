// Opening the index (checks, pragmas, migrations), runs and cameras.
#include "db/index_db.h"

#include <unistd.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <set>
#include <thread>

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

const std::set<std::string>& KnownTables() {
  static const std::set<std::string> tables = {"runs",        "cameras", "videos",   "tracks",  "track_points",
                                               "blob_events", "models",  "segments", "samples", "label_stats"};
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
  std::snprintf(buffer, sizeof(buffer), "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1,
                tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(ms));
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
  if (model_id)
    s->Bind(4, *model_id);
  else
    s->BindNull(4);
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
  VIDX_ASSIGN_OR_RETURN(Statement * s, db_->Cached("SELECT id, calibration_json FROM cameras WHERE fingerprint = ?1"));
  s->Bind(1, fingerprint);
  VIDX_ASSIGN_OR_RETURN(bool row, s->Step());
  std::optional<std::pair<int64_t, std::string>> found;
  if (row) found = std::make_pair(s->ColumnInt(0), s->ColumnText(1));
  s->Reset();
  return found;
}

StatusOr<int64_t> IndexDb::CountRows(const std::string& table) {
  VIDX_CHECK(KnownTables().count(table)) << "unknown table " << table;
  return db_->QueryInt("SELECT count(*) FROM " + table);
}

}  // namespace vidx
