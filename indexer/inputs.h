// Turning what the user typed after `vidx index` into a list of video files:
// files, folders (recursive, by video extension), glob patterns and manifest
// files (one path a line).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/status.h"

namespace vidx {

struct InputFile {
  std::string path;   // Absolute, lexically normal; empty when `error` is set.
  std::string given;  // What the user wrote (for messages).
  std::string error;  // Why this input yields no file (missing path, empty glob, ...).
};

// Expands `args` and the lines of each manifest in `manifests` (relative
// lines are relative to the manifest's folder; blank lines and lines starting
// with '#' are ignored). Files named explicitly are kept whatever their
// extension; folders contribute files with a video extension. Duplicates are
// removed, first occurrence wins. An unreadable manifest is an error.
StatusOr<std::vector<InputFile>> ExpandInputs(const std::vector<std::string>& args,
                                              const std::vector<std::string>& manifests);

// Content fingerprint of a file: 64-bit FNV-1a over its size and three
// 256 KiB samples (start, middle, end), as 16 hex digits. Cheap enough to run
// on every file of an archive, and changes when the content is replaced or
// truncated.
StatusOr<std::string> FingerprintFile(const std::string& path);

// File size and modification time (ns since the epoch).
struct FileStat {
  int64_t size_bytes = 0;
  int64_t mtime_ns = 0;
};
StatusOr<FileStat> StatFile(const std::string& path);

}  // namespace vidx
