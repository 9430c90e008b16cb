// Indexing one video, the workers' part of RunIndex (indexer.cc): open and
// check it, choose its camera (the batch's, its group's or a self-calibrated
// one), track it, recognise actions along its tracks. Internal to indexer/.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include "core/types.h"
#include "db/index_db.h"
#include "indexer/camera_groups.h"
#include "indexer/indexer.h"
#include "indexer/inputs.h"
#include "indexer/recognition.h"
#include "tracker/self_calibration.h"
#include "tracker/tracker.h"

namespace vidx {
namespace indexer_internal {

using Clock = std::chrono::steady_clock;

inline double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// A video to decode, with the file facts gathered before the work started.
struct Job {
  std::string path;
  FileStat stat;
  std::string fingerprint;
  const GroupCamera* group_camera = nullptr;  // The camera its group shares, if any.
};

struct JobResult {
  VideoIndexData data;
  std::optional<CameraEstimate> estimate;  // Self-calibrated camera (working-frame pixels).
  VideoOutcome outcome;
  Summary summary;
  bool cancelled = false;
};

// What the batch knows about the scene, loaded once before any video.
struct LoadedSetup {
  TrackerSetup tracker;
  std::optional<int64_t> camera_id;
  ActionModelSetup model;
};

// Opens, tracks and (with a model) recognises one video. A video that cannot
// be used gives a failed result with the reason; an interrupted one is marked
// cancelled.
JobResult ProcessVideo(const Job& job, const IndexOptions& options, const LoadedSetup& setup, int64_t run_id,
                       IndexListener* listener, const std::atomic<bool>* cancel);

}  // namespace indexer_internal
}  // namespace vidx
