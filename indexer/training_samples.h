// The index's training samples (`vidx samples`) as recognizer clips: each
// sample's stretch of its video, with the person's boxes when they are known.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/status.h"
#include "datasets/labelled_clip.h"
#include "db/index_db.h"

namespace vidx {

struct SampleClips {
  std::vector<LabelledClip> clips;
  std::vector<int64_t> ids;  // The sample id of each clip.
};

// Called for a sample that cannot be used, with its id and the reason.
using SkippedSampleFn = std::function<void(int64_t id, const std::string& reason)>;

// Reads every sample of the index at `db_path` (opened read-only). A sample
// that cannot be used (its video unreadable, a bad label or box stored by an
// older vidx) is skipped and handed to `on_skipped` (may be empty).
// kNotFound when the index has no samples, kInvalidArgument when none is
// usable, kAborted when `cancel` is set.
StatusOr<SampleClips> LoadSampleClips(const std::string& db_path, const SkippedSampleFn& on_skipped,
                                      const std::atomic<bool>* cancel = nullptr);

// Sets clip->boxes from a sample's stored boxes "[[frame, x, y, w, h], ...]"
// (frame -1 standing for all frames), one per clip frame, checked against
// the clip's frame size; `start_s` is where the clip starts in its video.
Status ApplySampleBoxes(const SampleRecord& sample, double start_s, LabelledClip* clip);

}  // namespace vidx
