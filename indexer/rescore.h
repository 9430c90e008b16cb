// Rescoring: action recognition run again on the stored tracks of indexed
// videos with another model or other segmenter options (`vidx rescore`),
// without re-tracking. Each video's segments are replaced in one transaction:
// a video that fails or is interrupted keeps its old segments.
#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/status.h"
#include "db/index_db.h"
#include "indexer/indexer.h"
#include "indexer/recognition.h"
#include "recognizer/segmenter_options.h"

namespace vidx {

struct RescoreOptions {
  SegmenterOptions actions;  // Sliding-window recognition along each track.

  template <typename V>
  void VisitFields(V& v) {
    v.Group("actions", actions);
  }
  // Names the bad field as "actions.<name>".
  Status Validate() const;
};

struct RescoreReport {
  int64_t run_id = 0;
  std::vector<VideoOutcome> videos;             // kIndexed (rescored) or kFailed, in order.
  std::map<std::string, int64_t> label_counts;  // Segments stored per label.
  int64_t failed = 0;
  bool interrupted = false;  // The video in progress kept its old segments.
  std::string warning;       // Set when the run could not be recorded as finished.

  int64_t Segments() const;
};

// The videos to rescore: those matching `queries` (id, path or file name, as
// `vidx videos` lists them; each video once, in the order given), or every
// video that did not fail when `queries` is empty. kNotFound naming a query
// that matches nothing.
StatusOr<std::vector<VideoRecord>> SelectVideosToRescore(IndexDb* db, const std::vector<std::string>& queries);

// Recognises the actions along the stored pedestrian tracks of each video
// with `model` (which must have a classifier) and replaces the video's
// segments, as one run "rescore" in the index. A video whose file is gone
// or changed since it was indexed, or that fails to decode, is a failed
// outcome and the batch goes on. `listener` (may be null) sees the same
// calls as during indexing, one pass per video. Returns an error only when
// the run cannot be recorded at all.
StatusOr<RescoreReport> RescoreVideos(IndexDb* db, const std::vector<VideoRecord>& videos,
                                      const ActionModelSetup& model, const RescoreOptions& options,
                                      IndexListener* listener = nullptr, const std::atomic<bool>* cancel = nullptr);

}  // namespace vidx
