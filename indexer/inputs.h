// Turning what the user typed after `vidx index` into a list of video files:
// files, folders (recursive, by video extension), glob patterns and manifest
// files (one path a line).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/options.h"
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

// The most parts an input list can be cut into.
inline constexpr int kMaxShards = 100000;

// One of `count` parts of the expanded input list (`vidx index --shard K/N`),
// so that N machines or processes index one archive into N shard indexes
// that `vidx merge` folds into one.
struct ShardSpec {
  int index = 0;  // K: which part, 0-based (0..count-1), as Kubernetes' JOB_COMPLETION_INDEX.
  int count = 1;  // N: how many parts; 1 = the whole list.

  template <typename V>
  void VisitFields(V& v) {
    v.Field("count", count, "into how many parts the input list is cut (--shard K/N)", Range(1, kMaxShards));
    v.Field("index", index, "which part of the expanded input list this run indexes, 0-based (--shard K/N)",
            Range(0, count - 1));
  }
  Status Validate() const;
  bool active() const { return count > 1; }
};

// Parses "K/N" (0 <= K < N <= kMaxShards).
StatusOr<ShardSpec> ParseShard(const std::string& text);

// The part (0..count-1) of each entry of `files`, a pure function of the
// list and the sizes so that every shard, and a retry of one, computes the
// same partition. Entries whose size is known (`sizes[i]`) are balanced by
// bytes: largest first, each to the part with the fewest bytes so far (ties:
// the lower part), equal sizes ordered by a hash of the path. Entries of
// unknown size (an input error, a file that cannot be read) go by a 64-bit
// FNV-1a hash of the path (of what the user typed for an input error) modulo
// count, so exactly one part reports each of them.
std::vector<int> AssignShards(const std::vector<InputFile>& files, const std::vector<std::optional<int64_t>>& sizes,
                              int count);

// The entries of `files` in part `shard.index`, in their original order.
// Sizes are read with stat(); every shard must see the same files at the
// same paths with the same sizes (a file still being copied can move).
std::vector<InputFile> SelectShard(const std::vector<InputFile>& files, const ShardSpec& shard);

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
