// Image level of the tracker, thesis §3.1: background subtraction giving the
// "difference image" (a binary foreground mask).
//
// Contract:
//  - Frames are CV_8UC3 BGR, all of one size; a violation throws (VIDX_CHECK).
//  - Learn(training) builds the background from the training period: the
//    per-pixel temporal median of the low-pass filtered frames (robust when people
//    walk through the training period), and one fixed threshold: a spatial
//    quantile over pixels of each pixel's temporal quantile of |frame - median|,
//    plus a margin, clamped to [min, max]. With both quantiles at 1 this is the
//    thesis's "slightly above the maximum fluctuation" exactly.
//  - Apply(frame) returns the mask (CV_8UC1, 255 = foreground) after one erosion
//    and one dilation, and then updates the background slowly at background pixels.
//  - Small clusters are removed by the blob extractor (BlobOptions::min_area_px).
//  - Not thread-safe.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "tracker/tracker_options.h"

namespace vidx {

class BackgroundModel {
 public:
  explicit BackgroundModel(const BackgroundOptions& options);

  // Learns background and threshold from the training frames (at least one).
  void Learn(const std::vector<cv::Mat>& training_bgr);
  bool learned() const { return learned_; }

  // Difference image of one frame; requires learned(). Updates the background.
  // The returned mask shares memory with the model and is overwritten by the
  // next Apply (clone it to keep it).
  cv::Mat Apply(const cv::Mat& bgr);

  // The fixed threshold in grey levels (valid after Learn).
  double threshold_gray() const { return threshold_gray_; }
  // The current background, CV_32FC3 (colour) or CV_32FC1 (grey), filtered.
  const cv::Mat& background() const { return background_; }

 private:
  // Low-pass filtered frame, CV_8UC3 (colour) or CV_8UC1 (grey) per options.
  void Filter(const cv::Mat& bgr, cv::Mat& out) const;

  BackgroundOptions options_;
  bool learned_ = false;
  double threshold_gray_ = 0;
  cv::Mat background_;
  cv::Mat kernel_;
  // Buffers reused frame after frame (no per-frame allocation).
  cv::Mat filtered_;
  cv::Mat raw_mask_;
  cv::Mat mask_;
};

}  // namespace vidx
