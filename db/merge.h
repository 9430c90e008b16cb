// Folding shard indexes into one (`vidx merge OUT.db SHARD.db...`): the
// indexes that `vidx index --shard K/N` wrote on N machines become one index.
//
// Each shard is folded in one transaction on OUT, with the shard ATTACHed and
// its rows copied by INSERT ... SELECT: videos, runs, cameras, tracks and
// their points, blob events, segments, models and samples. Ids are remapped
// (row ids are offset past OUT's; videos keep OUT's id when OUT has the
// path). A crash or a cancellation leaves OUT as it was before that shard.
//
// - Runs that made videos, tracks or segments keep their provenance: the
//   file they were merged from, their id there and a key unique across
//   indexes (schema version 3), so that `vidx videos --json` says which
//   shard and run each video came from.
// - Models are deduplicated by content (their bytes); cameras by their
//   fingerprint; samples by what they are (label, source, times, creation).
// - Idempotent: a video whose run and indexing time OUT already holds is
//   left alone, so merging a shard twice changes nothing.
// - A video (by path) in OUT and in the shard from different runs keeps the
//   newer (by indexed_at; a failed attempt never replaces a usable one), and
//   a note says which was kept. When the two were recognised with different
//   models the shard is refused, unless `replace`.
// - A shard whose schema is newer than this binary is refused; an older one
//   is migrated in place first (migrations only add).
//
// Thread-safety: as IndexDb (one thread).
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "core/status.h"
#include "db/index_db.h"

namespace vidx {

struct MergeOptions {
  // Accept a video recognised with another model than OUT's copy of it; the
  // newer run is kept as for any video in two indexes.
  bool replace = false;
};

struct ShardMergeReport {
  std::string shard_path;
  int64_t videos_added = 0;      // Paths OUT did not have.
  int64_t videos_replaced = 0;   // OUT's copy was older: replaced by the shard's.
  int64_t videos_kept = 0;       // OUT's copy was newer (or usable where the shard's failed): kept.
  int64_t videos_unchanged = 0;  // Already merged from the same run: nothing to do.
  int64_t runs = 0;              // Runs of the shard (new or already in OUT).
  int64_t tracks = 0;            // Rows copied.
  int64_t points = 0;
  int64_t segments = 0;
  int64_t models_added = 0;
  int64_t cameras_added = 0;
  int64_t samples_added = 0;
  std::vector<std::string> notes;  // One line per video in both, saying which run was kept.
  double seconds = 0;

  bool changed() const { return videos_added + videos_replaced + models_added + cameras_added + samples_added > 0; }
};

// Folds the index at `shard_path` into `out` in one transaction. Refusals
// (not a vidx index, a newer schema, the same file as OUT, a model conflict
// without `replace`) are errors that leave OUT unchanged. When `cancel`
// becomes true the transaction is abandoned within milliseconds (kAborted).
StatusOr<ShardMergeReport> MergeShard(IndexDb* out, const std::string& shard_path, const MergeOptions& options,
                                      const std::atomic<bool>* cancel = nullptr);

}  // namespace vidx
