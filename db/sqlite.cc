#include "db/sqlite.h"

#include <cstdio>

namespace vidx {

Status SqliteStatus(int rc, sqlite3* db, const std::string& context) {
  const int primary = rc & 0xff;
  if (primary == SQLITE_OK || primary == SQLITE_ROW || primary == SQLITE_DONE) return Status::Ok();
  std::string message = context + ": " + (db ? sqlite3_errmsg(db) : sqlite3_errstr(rc));
  switch (primary) {
    case SQLITE_NOTADB:
    case SQLITE_CORRUPT:
      return Status::Corrupt(message);
    case SQLITE_CANTOPEN:
    case SQLITE_IOERR:
    case SQLITE_READONLY:
    case SQLITE_FULL:
    case SQLITE_PERM:
      return Status::IoError(message);
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
      return Status::IoError(message + " (the index is locked by another process; try again)");
    case SQLITE_CONSTRAINT:
    case SQLITE_MISMATCH:
    case SQLITE_RANGE:
      return Status::InvalidArgument(message);
    case SQLITE_INTERRUPT:
      return Status::Aborted(message);
    default:
      return Status::Internal(message);
  }
}

Statement& Statement::Bind(int index, int64_t value) {
  if (pending_.ok()) pending_ = SqliteStatus(sqlite3_bind_int64(stmt_, index, value), db_, "bind");
  return *this;
}

Statement& Statement::Bind(int index, double value) {
  if (pending_.ok()) pending_ = SqliteStatus(sqlite3_bind_double(stmt_, index, value), db_, "bind");
  return *this;
}

Statement& Statement::Bind(int index, const std::string& value) {
  if (pending_.ok()) {
    pending_ = SqliteStatus(
        sqlite3_bind_text(stmt_, index, value.data(), static_cast<int>(value.size()), SQLITE_TRANSIENT), db_, "bind");
  }
  return *this;
}

Statement& Statement::BindBlob(int index, const std::string& bytes) {
  if (pending_.ok()) {
    pending_ =
        SqliteStatus(sqlite3_bind_blob64(stmt_, index, bytes.data(), bytes.size(), SQLITE_TRANSIENT), db_, "bind");
  }
  return *this;
}

Statement& Statement::BindNull(int index) {
  if (pending_.ok()) pending_ = SqliteStatus(sqlite3_bind_null(stmt_, index), db_, "bind");
  return *this;
}

StatusOr<bool> Statement::Step() {
  if (!pending_.ok()) {
    Status s = pending_;
    pending_ = Status::Ok();
    return s;
  }
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  return SqliteStatus(rc, db_, "executing \"" + sql_.substr(0, 60) + "\"");
}

Status Statement::Run() {
  while (true) {
    StatusOr<bool> row = Step();
    if (!row.ok()) {
      Reset();
      return row.status();
    }
    if (!*row) break;
  }
  Reset();
  return Status::Ok();
}

void Statement::Reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
  pending_ = Status::Ok();
}

std::string Statement::ColumnText(int col) const {
  const unsigned char* text = sqlite3_column_text(stmt_, col);
  if (text == nullptr) return {};
  return std::string(reinterpret_cast<const char*>(text), sqlite3_column_bytes(stmt_, col));
}

std::string Statement::ColumnBlob(int col) const {
  const void* data = sqlite3_column_blob(stmt_, col);
  if (data == nullptr) return {};
  return std::string(static_cast<const char*>(data), sqlite3_column_bytes(stmt_, col));
}

namespace {

// "file:" URI of a path, with the characters URIs reserve escaped.
std::string FileUri(const std::string& path, bool immutable) {
  std::string uri = "file:";
  for (unsigned char c : path) {
    if (c == '%' || c == '?' || c == '#' || c < 0x21 || c > 0x7e) {
      char hex[4];
      std::snprintf(hex, sizeof(hex), "%%%02X", c);
      uri += hex;
    } else {
      uri += static_cast<char>(c);
    }
  }
  return uri + (immutable ? "?mode=ro&immutable=1" : "?mode=ro");
}

}  // namespace

StatusOr<std::unique_ptr<Database>> Database::Open(const std::string& path, Mode mode) {
  sqlite3* handle = nullptr;
  const bool read_only = mode != Mode::kReadWrite && path != ":memory:";
  const int flags = read_only ? (SQLITE_OPEN_READONLY | SQLITE_OPEN_URI) : (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  const std::string name = read_only ? FileUri(path, mode == Mode::kImmutable) : path;
  const int rc = sqlite3_open_v2(name.c_str(), &handle, flags | SQLITE_OPEN_NOMUTEX, nullptr);
  if (rc != SQLITE_OK) {
    Status s = SqliteStatus(rc, handle, "cannot open index " + path);
    sqlite3_close(handle);
    return s;
  }
  sqlite3_extended_result_codes(handle, 1);
  return std::unique_ptr<Database>(new Database(handle, path));
}

Database::~Database() {
  cache_.clear();  // Finalize statements before closing.
  sqlite3_close(db_);
}

Status Database::Exec(const std::string& sql) {
  char* error = nullptr;
  const int rc = sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error);
  if (rc != SQLITE_OK) {
    std::string message = error ? error : sqlite3_errstr(rc);
    sqlite3_free(error);
    Status s = SqliteStatus(rc, nullptr, message);
    return s;
  }
  return Status::Ok();
}

StatusOr<std::unique_ptr<Statement>> Database::Prepare(const std::string& sql) {
  sqlite3_stmt* stmt = nullptr;
  const int rc = sqlite3_prepare_v2(db_, sql.c_str(), static_cast<int>(sql.size()), &stmt, nullptr);
  if (rc != SQLITE_OK) return SqliteStatus(rc, db_, "preparing \"" + sql.substr(0, 60) + "\"");
  return std::make_unique<Statement>(db_, stmt, sql);
}

StatusOr<Statement*> Database::Cached(const std::string& sql) {
  auto it = cache_.find(sql);
  if (it == cache_.end()) {
    VIDX_ASSIGN_OR_RETURN(auto stmt, Prepare(sql));
    it = cache_.emplace(sql, std::move(stmt)).first;
  }
  it->second->Reset();
  return it->second.get();
}

StatusOr<int64_t> Database::QueryInt(const std::string& sql) {
  VIDX_ASSIGN_OR_RETURN(auto stmt, Prepare(sql));
  VIDX_ASSIGN_OR_RETURN(bool row, stmt->Step());
  if (!row) return Status::Internal("query returned no row: " + sql);
  return stmt->ColumnInt(0);
}

StatusOr<std::unique_ptr<Transaction>> Transaction::Begin(Database* db) {
  VIDX_RETURN_IF_ERROR(db->Exec("BEGIN IMMEDIATE"));
  return std::unique_ptr<Transaction>(new Transaction(db));
}

StatusOr<std::unique_ptr<Transaction>> Transaction::BeginWritingMain(Database* db, const std::string& first_write) {
  VIDX_RETURN_IF_ERROR(db->Exec("BEGIN DEFERRED"));
  std::unique_ptr<Transaction> txn(new Transaction(db));
  VIDX_RETURN_IF_ERROR(db->Exec(first_write));
  return txn;
}

Transaction::~Transaction() {
  if (!done_) db_->Exec("ROLLBACK");
}

Status Transaction::Commit() {
  VIDX_CHECK(!done_) << "transaction already finished";
  Status s = db_->Exec("COMMIT");
  if (s.ok()) done_ = true;
  return s;
}

}  // namespace vidx
