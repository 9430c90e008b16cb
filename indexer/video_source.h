// Decodes a video file frame by frame through OpenCV's VideoCapture with the
// FFmpeg backend, with the stream's presentation timestamps.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include "core/status.h"
#include "core/types.h"

namespace vidx {

struct DecodedFrame {
  cv::Mat bgr;               // CV_8UC3.
  int64_t index = 0;         // 0-based.
  double timestamp_ms = 0;   // Stream time; index * 1000 / fps when the stream has none.
};

class VideoSource {
 public:
  // Opens `path` and decodes its first frame (kept for the first Read), so a
  // file that opens but holds no decodable picture fails here. Errors say
  // what is wrong with the file (missing, empty, not a video, no frames)
  // without repeating the path, which the caller reports.
  static StatusOr<std::unique_ptr<VideoSource>> Open(const std::string& path);

  // Stream facts as the container announces them (frame_count may be 0 or
  // wrong for damaged files; Read() is the truth).
  const VideoInfo& info() const { return info_; }

  // Decodes the next frame; returns false at the end of the stream.
  bool Read(DecodedFrame* frame);

 private:
  VideoSource() = default;
  cv::VideoCapture capture_;
  VideoInfo info_;
  DecodedFrame first_;
  bool has_first_ = false;
  int64_t next_index_ = 0;
  double last_timestamp_ms_ = -1;
};

// File names (lower-case extensions) that folder expansion treats as video.
bool HasVideoExtension(const std::string& path);

}  // namespace vidx
