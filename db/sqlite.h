// Thin RAII layer over the SQLite C API: a connection, prepared statements
// and a transaction that rolls back unless committed. Every SQLite return
// code goes through one function (SqliteStatus) that turns it into a Status
// carrying SQLite's own message.
//
// Thread-safety: a Database and its statements belong to one thread.
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "core/status.h"

namespace vidx {

// Converts an SQLite result code to a Status (ok for SQLITE_OK/ROW/DONE).
Status SqliteStatus(int rc, sqlite3* db, const std::string& context);

class Statement {
 public:
  Statement(sqlite3* db, sqlite3_stmt* stmt, std::string sql) : db_(db), stmt_(stmt), sql_(std::move(sql)) {}
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  // Binding is 1-based, as in SQLite. Each Bind* returns *this for chaining;
  // a bind error is reported by the next Step().
  Statement& Bind(int index, int64_t value);
  Statement& Bind(int index, int value) { return Bind(index, static_cast<int64_t>(value)); }
  Statement& Bind(int index, double value);
  Statement& Bind(int index, const std::string& value);
  Statement& Bind(int index, const char* value) { return Bind(index, std::string(value)); }
  Statement& BindBlob(int index, const std::string& bytes);
  Statement& BindNull(int index);
  Statement& Bind(int index, const std::optional<double>& value) {
    return value ? Bind(index, *value) : BindNull(index);
  }

  // Executes one step. Returns true when a row is available, false when
  // done, or an error.
  StatusOr<bool> Step();
  // Steps to completion (for statements that return no rows) and resets.
  Status Run();
  // Resets the statement and clears its bindings so it can be reused.
  void Reset();

  int ColumnCount() const { return sqlite3_column_count(stmt_); }
  int64_t ColumnInt(int col) const { return sqlite3_column_int64(stmt_, col); }
  double ColumnDouble(int col) const { return sqlite3_column_double(stmt_, col); }
  bool ColumnIsNull(int col) const { return sqlite3_column_type(stmt_, col) == SQLITE_NULL; }
  std::optional<double> ColumnOptionalDouble(int col) const {
    if (ColumnIsNull(col)) return std::nullopt;
    return ColumnDouble(col);
  }
  std::string ColumnText(int col) const;
  std::string ColumnBlob(int col) const;

 private:
  Status pending_;  // First bind error, reported by Step().
  sqlite3* db_;
  sqlite3_stmt* stmt_;
  std::string sql_;
};

class Database {
 public:
  // kReadOnly opens with mode=ro; kImmutable with immutable=1 as well, for a
  // file whose folder cannot be written (SQLite then takes no locks and makes
  // no -shm file, and assumes nobody changes the file meanwhile).
  enum class Mode { kReadWrite, kReadOnly, kImmutable };

  // Opens (and with kReadWrite creates) the file at `path`; ":memory:" works.
  static StatusOr<std::unique_ptr<Database>> Open(const std::string& path, Mode mode);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  // Executes one or more statements without results (schema, pragmas).
  Status Exec(const std::string& sql);
  // Prepares a new statement owned by the caller.
  StatusOr<std::unique_ptr<Statement>> Prepare(const std::string& sql);
  // Returns a statement prepared once and reused for the same SQL text; it is
  // reset before being handed out. Owned by the Database.
  StatusOr<Statement*> Cached(const std::string& sql);
  // Runs a query returning one integer (e.g. "PRAGMA user_version").
  StatusOr<int64_t> QueryInt(const std::string& sql);

  int64_t LastInsertRowId() const { return sqlite3_last_insert_rowid(db_); }
  sqlite3* handle() const { return db_; }
  const std::string& path() const { return path_; }

 private:
  Database(sqlite3* db, std::string path) : db_(db), path_(std::move(path)) {}
  sqlite3* db_;
  std::string path_;
  std::map<std::string, std::unique_ptr<Statement>> cache_;
};

// BEGIN IMMEDIATE on construction (via Begin); ROLLBACK in the destructor
// unless Commit() succeeded. Never commits on unwind.
class Transaction {
 public:
  static StatusOr<std::unique_ptr<Transaction>> Begin(Database* db);
  // BEGIN DEFERRED, then `first_write` (a statement that writes the main
  // database, taking its write lock at once). Unlike BEGIN IMMEDIATE this
  // takes no write lock on ATTACHed databases, which are only read.
  static StatusOr<std::unique_ptr<Transaction>> BeginWritingMain(Database* db, const std::string& first_write);
  ~Transaction();
  Status Commit();

 private:
  explicit Transaction(Database* db) : db_(db) {}
  Database* db_;
  bool done_ = false;
};

}  // namespace vidx
