// What `vidx index` shows while it works: on a terminal, a progress bar
// (frames, fps, ETA, current file) redrawn in place with a line per finished
// video above it; otherwise one plain line per video.
#pragma once

#include <algorithm>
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
  void OnVideoStart(const std::string& path, int64_t frames_announced, int passes) override;
  void OnFrames(const std::string& path, int64_t frames_done, int pass) override;
  void OnVideoDone(const VideoOutcome& outcome) override;
  void OnNote(const std::string& message) override;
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
  int64_t processed_videos_ = 0;   // Done and actually decoded (for the frames-per-video estimate).
  int64_t frames_done_total_ = 0;  // Frames decoded for finished videos (all passes).
  // A video being decoded: `passes` decodings of `announced` frames (until
  // the first pass ends and tells the real count).
  struct Active {
    int64_t announced = 0;
    int passes = 1;
    int pass = 1;
    int64_t first_pass_frames = 0;  // Frames of pass 1, once it ended.
    int64_t done_in_pass = 0;
    int64_t Done() const { return (pass - 1) * first_pass_frames + done_in_pass; }
    int64_t Total() const {
      const int64_t per_pass = pass > 1 ? first_pass_frames : std::max(announced, done_in_pass);
      return std::max(Done(), per_pass * passes);
    }
  };
  std::map<std::string, Active> active_;
  std::string current_;
  bool drawn_ = false;
};

}  // namespace vidx
