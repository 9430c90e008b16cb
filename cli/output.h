// Output for people (aligned tables, human times and sizes) and for scripts
// (CSV with proper quoting; JSON via nlohmann-json), and parsing of times the
// user types.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "core/status.h"

namespace vidx {

// A table printed with columns padded to their widest cell. Numeric columns
// (set with RightAlign) are right-aligned.
class Table {
 public:
  explicit Table(std::vector<std::string> header) : header_(std::move(header)), right_(header_.size(), false) {}
  void RightAlign(size_t column) { right_.at(column) = true; }
  void AddRow(std::vector<std::string> row) { rows_.push_back(std::move(row)); }
  size_t size() const { return rows_.size(); }
  void Print(std::ostream& out) const;

 private:
  std::vector<std::string> header_;
  std::vector<bool> right_;
  std::vector<std::vector<std::string>> rows_;
};

// What `-o PATH` may write over.
struct OutputPolicy {
  // --force: replace an existing regular file, write to a symbolic link's
  // target (the link stays), write to a device or FIFO in place.
  bool force = false;
  // Never written, even with --force: the index in use (with its -wal, -shm
  // and -journal files) and the source videos it lists.
  std::string index_path;
  std::vector<std::string> source_videos;
};

// Where an output goes once checked.
struct OutputTarget {
  std::string path;       // The file to replace (a symbolic link resolved).
  bool in_place = false;  // A device or FIFO (with --force): written directly, no rename.
};

// Checks `path` before any work is done. InvalidArgument naming the reason
// for a directory, a protected file, and (without --force) an existing file,
// a symbolic link or a device; NotFound if its folder does not exist.
StatusOr<OutputTarget> CheckOutputPath(const std::string& path, const OutputPolicy& policy);

// A new empty file beside `path` (same folder, a unique name ending in
// `suffix`), created exclusively so that nothing already there is followed or
// truncated. Its permissions are those the target will have.
StatusOr<std::string> CreateTempBeside(const std::string& path, const std::string& suffix);

// Renames `tmp` over `target`; removes `tmp` on failure.
Status ReplaceWithTemp(const std::string& tmp, const std::string& target);

// Writes the target through a temporary file beside it and a rename, so that
// an existing file is never left half-written and a failed write (including
// the final flush and close) leaves nothing behind; in place for a device.
Status WriteFileAtomically(const OutputTarget& target, const std::function<Status(std::ostream&)>& write);
// The same with `bytes` as the content.
Status WriteFileAtomically(const OutputTarget& target, std::string_view bytes);

// Writes one CSV record (RFC 4180 quoting) and a line end.
void WriteCsvRow(std::ostream& out, const std::vector<std::string>& cells);

// "01:02:03.456" from milliseconds (hours grow beyond 99 if needed).
std::string FormatHms(double ms);
// "1.5 s", "2 min 05 s", "1 h 02 min".
std::string FormatDuration(double ms);
// "8.1 MB".
std::string FormatBytes(int64_t bytes);
// Fixed-point number with `decimals` digits.
std::string FormatFixed(double value, int decimals);

// Parses a time the user typed: seconds ("75", "75.5"), "MM:SS[.mmm]" or
// "HH:MM:SS[.mmm]". Returns milliseconds.
StatusOr<double> ParseTimeMs(const std::string& text);

// The last path component, for compact tables.
std::string BaseName(const std::string& path);

}  // namespace vidx
