// The footage with what the index knows drawn over it: each person's box,
// identity, a short trail of foot points and the current action label, for
// review and for showing others (`vidx render`).
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "core/status.h"
#include "db/index_db.h"

namespace vidx {

struct RenderOptions {
  std::optional<double> from_ms;          // First frame shown (video time); empty = the start.
  std::optional<double> to_ms;            // Last frame shown; empty = the end.
  std::optional<int64_t> track_local_id;  // Only this person.
  double trail_s = 2.0;                   // Length of the foot-point trail, seconds.

  Status Validate() const;
};

// Decodes `video`, draws, and encodes MPEG-4 (mp4v) to `output_path` at the
// video's frame rate, then reads it back (the encoder reports no write
// errors). Returns the frames written. Stops with kAborted when `cancel`
// is set. The caller writes to a temporary file and renames it.
StatusOr<int64_t> RenderTracksVideo(IndexDb* db, const VideoRecord& video, const RenderOptions& options,
                                    const std::string& output_path, const std::atomic<bool>* cancel);

// Frames that decode from a written video: encoders report no write errors
// (a full disk leaves a file without its index), so outputs are read back.
int64_t DecodableFrames(const std::string& path);

// A colour per identity (evenly spread hues), BGR.
cv::Scalar IdentityColor(int64_t id);

}  // namespace vidx
