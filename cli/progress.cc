#include "cli/progress.h"

#include <algorithm>
#include <cstdio>

#include "cli/output.h"

namespace vidx {

namespace {
constexpr int kBarWidth = 28;
constexpr auto kRedrawInterval = std::chrono::milliseconds(100);
}  // namespace

IndexProgress::IndexProgress(std::ostream& out, std::ostream& err, bool bar, bool quiet)
    : out_(out), err_(err), bar_(bar), quiet_(quiet), start_(std::chrono::steady_clock::now()) {}

IndexProgress::~IndexProgress() { Clear(); }

void IndexProgress::OnBatchStart(int64_t total) {
  std::lock_guard<std::mutex> lock(mutex_);
  total_videos_ = total;
  start_ = std::chrono::steady_clock::now();
}

void IndexProgress::OnVideoStart(const std::string& path, int64_t frames_announced, int passes) {
  std::lock_guard<std::mutex> lock(mutex_);
  Active a;
  a.announced = frames_announced;
  a.passes = std::max(1, passes);
  active_[path] = a;
  current_ = path;
  DrawLocked(true);
}

void IndexProgress::OnFrames(const std::string& path, int64_t frames_done, int pass) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = active_.find(path);
  if (it != active_.end()) {
    Active& a = it->second;
    if (pass > a.pass) {
      if (a.pass == 1) a.first_pass_frames = a.done_in_pass;
      a.pass = std::min(pass, a.passes);
    }
    a.done_in_pass = frames_done;
  }
  DrawLocked(false);
}

void IndexProgress::OnNote(const std::string& message) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (bar_ && drawn_) err_ << "\r\033[K";
  drawn_ = false;
  if (!quiet_) err_ << "note    " << message << std::endl;
}

void IndexProgress::OnVideoDone(const VideoOutcome& o) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++done_videos_;
  const auto it = active_.find(o.path);
  const int64_t decoded = it != active_.end() ? std::max(it->second.Done(), o.frames) : o.frames;
  if (it != active_.end()) active_.erase(it);
  if (o.kind != VideoOutcomeKind::kSkipped) {
    frames_done_total_ += decoded;
    if (o.frames > 0) ++processed_videos_;
  }
  if (bar_ && drawn_) err_ << "\r\033[K";
  drawn_ = false;
  if (!quiet_) {
    std::string line = std::string(VideoOutcomeName(o.kind));
    line.resize(8, ' ');
    line += o.path;
    if (o.kind == VideoOutcomeKind::kIndexed || o.kind == VideoOutcomeKind::kPartial) {
      line += "  " + std::to_string(o.frames) + " frames, " + std::to_string(o.tracks) + " tracks, ";
      if (o.segments > 0) line += std::to_string(o.segments) + " segments, ";
      line += FormatFixed(o.seconds, 1) + " s";
    }
    if (!o.message.empty() && o.kind != VideoOutcomeKind::kSkipped) line += "\n        " + o.message;
    // Problems go to the error stream, so scripts reading stdout see only results.
    std::ostream& dest = (o.kind == VideoOutcomeKind::kFailed) ? err_ : out_;
    dest << line << std::endl;
  }
  DrawLocked(true);
}

void IndexProgress::Clear() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (bar_ && drawn_) err_ << "\r\033[K" << std::flush;
  drawn_ = false;
}

void IndexProgress::DrawLocked(bool force) {
  if (!bar_ || active_.empty()) return;
  const auto now = std::chrono::steady_clock::now();
  if (!force && now - last_draw_ < kRedrawInterval) return;
  last_draw_ = now;

  int64_t frames_active = 0;
  int64_t announced_active = 0;
  for (const auto& [path, a] : active_) {
    frames_active += a.Done();
    announced_active += a.Total();
  }
  const int64_t frames = frames_done_total_ + frames_active;
  const double seconds = std::chrono::duration<double>(now - start_).count();
  const double fps = seconds > 0 ? frames / seconds : 0;
  // Frames still to come: the rest of the active videos, and for videos not
  // started yet the average length of the videos seen so far.
  const int64_t waiting = std::max<int64_t>(0, total_videos_ - done_videos_ - static_cast<int64_t>(active_.size()));
  const double per_video = processed_videos_ > 0 ? static_cast<double>(frames_done_total_) / processed_videos_
                                                 : static_cast<double>(announced_active) / active_.size();
  const double remaining = (announced_active - frames_active) + waiting * per_video;
  const double total = frames + remaining;
  const double fraction = total > 0 ? std::clamp(frames / total, 0.0, 1.0) : 0.0;

  const int filled = static_cast<int>(fraction * kBarWidth);
  std::string bar(filled, '#');
  bar.resize(kBarWidth, '.');
  char line[512];
  const std::string eta = fps > 0 ? FormatHms(remaining / fps * 1000).substr(0, 8) : "--:--:--";
  // The pass of the current video, when it is decoded more than once.
  std::string phase;
  const auto current = active_.find(current_);
  if (current != active_.end() && current->second.passes > 1) {
    phase = current->second.pass == 1 ? " tracking" : " actions";
  }
  std::snprintf(line, sizeof(line), "\r\033[K[%s] %3d%%  %lld frames  %.0f fps  ETA %s  %s%s (%lld/%lld)", bar.c_str(),
                static_cast<int>(fraction * 100), static_cast<long long>(frames), fps, eta.c_str(),
                BaseName(current_).c_str(), phase.c_str(), static_cast<long long>(done_videos_ + 1),
                static_cast<long long>(total_videos_));
  err_ << line << std::flush;
  drawn_ = true;
}

}  // namespace vidx
