// Decodes a video file frame by frame through OpenCV's VideoCapture with the
// FFmpeg backend, with the stream's presentation timestamps. Optionally in a
// thread of its own, a few frames ahead of the reader (a pipeline: decoding
// overlaps with the work on the frames before).
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include "core/status.h"
#include "core/types.h"

namespace vidx {

struct DecodedFrame {
  cv::Mat bgr;              // CV_8UC3.
  int64_t index = 0;        // 0-based.
  double timestamp_ms = 0;  // Stream time; index * 1000 / fps when the stream has none.
};

struct VideoSourceOptions {
  // Frames decoded ahead of Read() by a decoding thread (0: Read() decodes).
  // Memory grows by this many frames. The frames and their order are the same
  // either way.
  int decode_ahead_frames = 0;
};

// What the indexer's pipelines decode ahead: enough to smooth out the frames
// that cost more than others, a few frames of memory.
constexpr int kPipelineDecodeAheadFrames = 4;

class VideoSource {
 public:
  // Opens `path` and decodes its first frame (kept for the first Read), so a
  // file that opens but holds no decodable picture fails here. Errors say
  // what is wrong with the file (missing, empty, not a video, no frames)
  // without repeating the path, which the caller reports.
  static StatusOr<std::unique_ptr<VideoSource>> Open(const std::string& path, const VideoSourceOptions& options = {});
  ~VideoSource();
  VideoSource(const VideoSource&) = delete;
  VideoSource& operator=(const VideoSource&) = delete;

  // Stream facts as the container announces them (frame_count may be 0 or
  // wrong for damaged files; Read() is the truth).
  const VideoInfo& info() const { return info_; }

  // The next frame; false at the end of the stream. `frame` may keep its
  // previous buffer: a frame returned earlier must be cloned to be kept.
  bool Read(DecodedFrame* frame);

 private:
  VideoSource() = default;
  // Decodes the next frame in the calling thread.
  bool Decode(DecodedFrame* frame);
  void DecodeLoop();

  cv::VideoCapture capture_;
  VideoInfo info_;
  DecodedFrame first_;
  bool has_first_ = false;
  int64_t next_index_ = 0;
  double last_timestamp_ms_ = -1;

  // The decoding thread (decode_ahead_frames > 0): it fills `ahead_` up to
  // `capacity_` frames; the reader hands back its used buffers in `spare_`.
  size_t capacity_ = 0;
  std::thread decoder_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<DecodedFrame> ahead_;
  std::deque<cv::Mat> spare_;
  bool ended_ = false;
  bool stop_ = false;
};

// File names (lower-case extensions) that folder expansion treats as video.
bool HasVideoExtension(const std::string& path);

}  // namespace vidx
