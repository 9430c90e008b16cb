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
//    thesis's "slightly above the maximum fluctuation" exactly. The scale is
//    for colour pixels; for grey ones it is carried to the same false-alarm
//    rate under Gaussian noise (ScaleForChannels).
//  - Not in the thesis: before the difference, the background is scaled by the
//    frame's global brightness gain (median frame / background ratio over
//    pixels that were background), when it differs from 1 by more than
//    gain_tolerance, so that clouds and auto exposure do not turn the whole
//    scene into foreground.
//  - Apply(frame) returns the mask (CV_8UC1, 255 = foreground) after one erosion
//    and one dilation, and then updates the background slowly at background pixels.
//  - Small clusters are removed by the blob extractor (BlobParams::min_area_px).
//  - method "mog2"/"knn": OpenCV's adaptive subtractors replace the median
//    background and fixed threshold (Learn feeds them the training frames);
//    filtering, opening and the mask contract stay the same; ghost tests are
//    not available (BoundaryEdgeRatio returns 1, Absorb does nothing).
//  - Not thread-safe.
#pragma once

#include <atomic>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/video/background_segm.hpp>

#include "core/types.h"
#include "tracker/background_passes.h"
#include "tracker/gaussian_blur.h"
#include "tracker/tracker_params.h"

namespace vidx {

class BackgroundModel {
 public:
  explicit BackgroundModel(const BackgroundParams& params);

  // Learns background and threshold from the training frames (at least one).
  // Stops early, leaving the model unlearned, when `cancel` becomes true.
  void Learn(const std::vector<cv::Mat>& training_bgr, const std::atomic<bool>* cancel = nullptr);
  bool learned() const { return learned_; }

  // Difference image of one frame; requires learned(). Updates the background.
  // The returned mask shares memory with the model and is overwritten by the
  // next Apply (clone it to keep it).
  cv::Mat Apply(const cv::Mat& bgr);

  // Ghost test for one blob of the last Apply()ed frame (`labels` as from
  // ExtractBlobs, `label` = Blob::label): along the blob's boundary, the
  // mean gradient magnitude of the current frame divided by that of the
  // background. A moving object has its edges in the frame (ratio > 1 in
  // general); a "ghost" left where an object stood during training has them in
  // the background (ratio < 1).
  double BoundaryEdgeRatio(const cv::Mat& labels, int label, const BoxPx& box) const;
  // Copies the last Apply()ed frame into the background where `region` (CV_8UC1,
  // frame size) is non-zero: dissolves a ghost at once.
  void Absorb(const cv::Mat& region);

  // Brightness of the last Apply()ed frame relative to the background (1 =
  // the same light); the background was scaled by it before the difference.
  double gain() const { return gain_; }
  // The fixed threshold in grey levels (valid after Learn).
  double threshold_gray() const { return threshold_gray_; }
  // 3 for colour and for grey footage with its texture channels, 1 for grey
  // frames otherwise (use_color off, or grey_texture off); valid after Learn.
  int effective_channels() const { return effective_channels_; }
  // The current background, CV_32FC3 (colour, or grey with its texture
  // channels) or CV_32FC1 (use_color off), filtered.
  const cv::Mat& background() const { return background_; }

 private:
  // Low-pass filtered frame, CV_8UC3 (colour, or grey with its texture
  // channels) or CV_8UC1 (use_color off).
  void Filter(const cv::Mat& bgr, cv::Mat& out) const;
  // Global light change of the filtered frame against the background.
  double GlobalGain() const;
  // Grey footage: the intensity of `image` (channel 0) and its two gradients.
  void AddTextureChannels(cv::Mat& image) const;
  // A frame of texture channels divided by `gain` (the gradients about their zero).
  static void UndoTextureGain(double gain, cv::Mat& image);

  BackgroundParams params_;
  bool learned_ = false;
  double threshold_gray_ = 0;
  int effective_channels_ = 3;
  // Grey footage with options.grey_texture: the filtered frame's channels are
  // the intensity and its two gradients.
  bool texture_channels_ = false;
  // AddTextureChannels' buffers, reused from frame to frame.
  mutable cv::Mat texture_grey_, texture_dx_, texture_dy_, texture_gx_, texture_gy_;
  double gain_ = 1.0;
  cv::Mat background_;
  cv::Mat kernel_;
  std::optional<GaussianBlur8u> blur_;  // The low-pass filter; none when blur_sigma_px is 0.
  // Buffers reused frame after frame (no per-frame allocation).
  cv::Mat filtered_;
  cv::Mat raw_mask_;
  cv::Mat mask_;
  BackgroundUpdateState update_state_;  // AccumulateAtBackground's buffers.
  // The background rounded to 8 bits, when rounded_valid_ (left by the update).
  cv::Mat rounded_background_;
  bool rounded_valid_ = false;
  cv::Ptr<cv::BackgroundSubtractor> subtractor_;  // mog2/knn only.
};

}  // namespace vidx
