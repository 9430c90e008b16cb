#include "indexer/video_source.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <filesystem>

#include <opencv2/imgproc.hpp>

#include "core/limits.h"

namespace vidx {

bool HasVideoExtension(const std::string& path) {
  static const std::array<const char*, 16> kExtensions = {".avi",  ".mp4", ".mkv", ".mov",  ".m4v",  ".mpg",
                                                          ".mpeg", ".ts",  ".mts", ".m2ts", ".webm", ".wmv",
                                                          ".flv",  ".3gp", ".ogv", ".mjpeg"};
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return std::find(kExtensions.begin(), kExtensions.end(), ext) != kExtensions.end();
}

StatusOr<std::unique_ptr<VideoSource>> VideoSource::Open(const std::string& path, const VideoSourceOptions& options) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) return Status::NotFound("no such file");
  if (!fs::is_regular_file(path, ec)) return Status::InvalidArgument("not a regular file");
  if (fs::file_size(path, ec) == 0) return Status::Corrupt("empty file (0 bytes)");

  std::unique_ptr<VideoSource> source(new VideoSource());
  if (!source->capture_.open(path, cv::CAP_FFMPEG) || !source->capture_.isOpened()) {
    return Status::Corrupt("not a video FFmpeg can open (unknown container or damaged header)");
  }
  VideoInfo& info = source->info_;
  info.path = path;
  info.fps = source->capture_.get(cv::CAP_PROP_FPS);
  if (!(info.fps > 0 && info.fps < 1000)) info.fps = 25.0;  // Some streams announce none; 25 is the common default.
  info.frame_count = static_cast<int64_t>(std::max(0.0, source->capture_.get(cv::CAP_PROP_FRAME_COUNT)));
  info.width = static_cast<int>(source->capture_.get(cv::CAP_PROP_FRAME_WIDTH));
  info.height = static_cast<int>(source->capture_.get(cv::CAP_PROP_FRAME_HEIGHT));
  info.duration_ms = info.frame_count > 0 ? info.frame_count * 1000.0 / info.fps : 0;
  // Checked before the first frame is decoded: a header may claim any size.
  if (info.width > 0 || info.height > 0) VIDX_RETURN_IF_ERROR(CheckFrameSize(info.width, info.height, "the video"));
  // Non-square pixels (CIF, anamorphic DV): the stream's sample aspect ratio.
  const double sar_num = source->capture_.get(cv::CAP_PROP_SAR_NUM);
  const double sar_den = source->capture_.get(cv::CAP_PROP_SAR_DEN);
  if (sar_num > 0 && sar_den > 0 && sar_num / sar_den > 0.1 && sar_num / sar_den < 10) {
    info.pixel_aspect = sar_num / sar_den;
  }

  if (!source->Decode(&source->first_)) {
    return Status::Corrupt("no decodable frame (damaged file or unsupported codec)");
  }
  info.width = source->first_.bgr.cols;
  info.height = source->first_.bgr.rows;
  source->has_first_ = true;
  if (options.decode_ahead_frames > 0) {
    source->capacity_ = static_cast<size_t>(options.decode_ahead_frames);
    source->decoder_ = std::thread(&VideoSource::DecodeLoop, source.get());
  }
  return source;
}

VideoSource::~VideoSource() {
  if (decoder_.joinable()) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    changed_.notify_all();
    decoder_.join();
  }
}

void VideoSource::DecodeLoop() {
  while (true) {
    DecodedFrame frame;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [&] { return stop_ || ahead_.size() < capacity_; });
      if (stop_) return;
      if (!spare_.empty()) {
        frame.bgr = std::move(spare_.front());
        spare_.pop_front();
      }
    }
    bool decoded = false;
    try {
      decoded = Decode(&frame);
    } catch (const std::exception&) {
      decoded = false;  // As a damaged stream: the frames before it stand.
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (decoded)
        ahead_.push_back(std::move(frame));
      else
        ended_ = true;
    }
    changed_.notify_all();
    if (!decoded) return;
  }
}

bool VideoSource::Read(DecodedFrame* frame) {
  if (has_first_) {
    *frame = first_;
    has_first_ = false;
    first_ = DecodedFrame();
    return true;
  }
  if (!decoder_.joinable()) return Decode(frame);
  std::unique_lock<std::mutex> lock(mutex_);
  // The caller's previous buffer, when nothing else holds it, is decoded into again.
  if (frame->bgr.u != nullptr && frame->bgr.u->refcount == 1 && spare_.size() <= capacity_) {
    spare_.push_back(std::move(frame->bgr));
  }
  frame->bgr = cv::Mat();
  changed_.wait(lock, [&] { return !ahead_.empty() || ended_; });
  if (ahead_.empty()) return false;
  *frame = std::move(ahead_.front());
  ahead_.pop_front();
  lock.unlock();
  changed_.notify_all();
  return true;
}

bool VideoSource::Decode(DecodedFrame* frame) {
  // Decoded into the frame's own buffer when nothing else holds it (no
  // allocation per frame); a buffer the caller shares is left alone.
  cv::Mat image;
  if (frame->bgr.u != nullptr && frame->bgr.u->refcount == 1) image = std::move(frame->bgr);
  frame->bgr = cv::Mat();
  if (!capture_.read(image) || image.empty()) return false;
  if (image.type() != CV_8UC3) {
    if (image.channels() == 1)
      cv::cvtColor(image, image, cv::COLOR_GRAY2BGR);
    else if (image.channels() == 4)
      cv::cvtColor(image, image, cv::COLOR_BGRA2BGR);
    else
      return false;
  }
  frame->bgr = image;
  frame->index = next_index_++;
  // The stream's time of this frame. Containers without timestamps report 0
  // or repeat a value; fall back to the nominal frame time then.
  double ts = capture_.get(cv::CAP_PROP_POS_MSEC);
  const double nominal = frame->index * 1000.0 / info_.fps;
  if (!(ts >= 0) || ts <= last_timestamp_ms_ || (frame->index > 0 && ts == 0)) ts = nominal;
  frame->timestamp_ms = ts;
  last_timestamp_ms_ = ts;
  return true;
}

}  // namespace vidx
