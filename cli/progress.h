// What `vidx index` shows while it works: on a terminal, a progress bar
// (frames, fps, ETA, current file) redrawn in place with a line per finished
// video above it; otherwise one plain line per video.
#pragma once

#include <chrono>
#include <map>
#include <mutex>
#include <ostream>
#include <string>

#include "indexer/indexer.h"

namespace vidx {

class IndexProgress : public IndexListener {
 public:
  // `bar`: draw the bar on `err` (use when `err` is a terminal).
  // `quiet`: print nothing per video.
  IndexProgress(std::ostream& out, std::ostream& err, bool bar, bool quiet);
  ~IndexProgress() override;

  void OnBatchStart(int64_t total) override;
  void OnVideoStart(const std::string& path, int64_t frames_announced) override;
  void OnFrames(const std::string& path, int64_t frames_done) override;
  void OnVideoDone(const VideoOutcome& outcome) override;
  // Removes the bar (before the final summary is printed).
  void Clear();

 private:
  void DrawLocked(bool force);

  std::ostream& out_;
  std::ostream& err_;
  const bool bar_;
  const bool quiet_;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  int64_t total_videos_ = 0;
  int64_t done_videos_ = 0;
  int64_t processed_videos_ = 0;  // Done and actually decoded (for the frames-per-video estimate).
  int64_t frames_done_total_ = 0;  // Frames of finished videos.
  struct Active {
    int64_t announced = 0;
    int64_t done = 0;
  };
  std::map<std::string, Active> active_;
  std::string current_;
  bool drawn_ = false;
};

}  // namespace vidx
