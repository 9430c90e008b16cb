// Motion feature images, thesis §4.1.
//
// A recursive (IIR) filter keeps a weighted average of the past frames,
//   M_i = alpha * I_{i-1} + (1 - alpha) * M_{i-1},            (4.1)
// and the feature image is F_i = |M_i - I_i|: recent motion is bright, older
// motion fades like a capacitor discharge (Figure 4.2). F is taken in a box
// 0.9h wide and 1.1h tall (h = the person's height) whose bottom is the
// person's base line and whose centre is the person's mid line (Figure 4.4),
// normalised to [0, 1], thresholded (0.05) and low-pass filtered.
//
// Coordinates: image pixels, origin top-left, x right, y down (core/types.h).
// Parts of the feature box outside the frame are 0.
#pragma once

#include <algorithm>
#include <vector>

#include <opencv2/core.hpp>

#include "core/types.h"
#include "recognizer/recognizer_options.h"

namespace vidx {

// The feature box of §4.1 for a person box: width box_width_h * h, height
// box_height_h * h, bottom at person.Bottom(), centred on person.CenterX().
// `height_px` overrides the person's height (e.g. the clip's maximum height,
// §4.3.2); <= 0 uses person.h.
BoxPx FeatureBox(const BoxPx& person, const FeatureImageOptions& options, double height_px = 0);

// Online feature-image extractor for one person in one video. Fed frame by
// frame; keeps the filter state M over the whole frame, because motion trails
// live in image coordinates, not in the (moving) person's box.
//
// Contract: frames are CV_8UC1 (CV_8UC3 BGR is converted to gray), all of one
// size, in temporal order; violations throw vidx::CheckError. Not thread-safe.
class FeatureImageExtractor {
 public:
  // `output_size` empty: every F_i has its feature box's size. Otherwise F_i
  // comes size-normalised to output_size (§4.2.1; the motion channel has
  // exactly ResizeFeatureImage's values), and flow channels are resampled
  // straight from the flow's own scale (flow_height_px) to it, never through
  // the person's full size: the model's features, at a fraction of the cost.
  explicit FeatureImageExtractor(const FeatureImageOptions& options, cv::Size output_size = cv::Size());

  // Feeds frame I_i with the person's box. Returns F_i inside the feature box
  // (CV_32FC1, values in [0, 1], size = the feature box rounded to pixels, or
  // output_size), or an empty Mat during the first `warmup_frames` frames.
  // With options.channels "motion+flow" F_i is CV_32FC(kFlowFeatureChannels):
  // channel 0 is |M - I|, channels 1-4 the optical flow from I_{i-1} to I_i
  // (computed with the person scaled to flow_height_px) rectified into +x,
  // -x, +y (down), -y (up), times flow_gain per person height per frame,
  // weighted by the share of each pixel where |M - I| is above the threshold
  // (so 0 where nothing moves). `height_px` as in FeatureBox().
  cv::Mat Feed(const cv::Mat& frame, const BoxPx& person, double height_px = 0);

  // The two halves of Feed, for several people in one video (the filter
  // state M is a property of the image, not of the person): Update() feeds
  // frame I_i; Extract() cuts F_i for one person from the last frame fed, or
  // returns an empty Mat while ready() is false (filter warm-up).
  void Update(const cv::Mat& frame);
  // (Flow channels need two frames, whatever warmup_frames says.)
  bool ready() const { return frames_seen_ > std::max(options_.warmup_frames, options_.ChannelCount() > 1 ? 1 : 0); }
  cv::Mat Extract(const BoxPx& person, double height_px = 0) const;

  // Forgets the filter state; the next frame starts a new sequence.
  void Reset();

  // M_i after the last Feed (CV_32FC1, gray levels), empty before the first.
  const cv::Mat& weighted_average() const { return average_; }
  int frames_seen() const { return frames_seen_; }

 private:
  // The four rectified flow channels of F_i at `size` (CV_32FC4). `padded`
  // is the feature box with a margin, in frame pixels; `patch_center` the
  // box's centre in it (getRectSubPix's convention); `motion` the motion
  // channel at the feature box's size.
  cv::Mat FlowChannels(const cv::Rect& padded, const cv::Point2f& patch_center, double h, const cv::Mat& motion,
                       const cv::Size& size) const;

  FeatureImageOptions options_;
  cv::Size output_size_;
  cv::Mat average_;  // M_i, CV_32FC1.
  // The last frame fed (I_i; I_{i-1} of the next update) and, with flow
  // channels, the one before it (I_{i-1}), CV_8UC1.
  cv::Mat gray_, before_;
  int frames_seen_ = 0;
};

// Whole clip: feature images of every frame after the warm-up, in order.
// `boxes` has one person box per frame; `height_px` as in FeatureBox().
// The returned images all have the size of their frame's feature box, or
// `output_size` when it is not empty (see FeatureImageExtractor).
// Returns the index of the frame each image belongs to in `frame_indices`
// when it is not null.
std::vector<cv::Mat> ComputeFeatureImages(const std::vector<cv::Mat>& frames, const std::vector<BoxPx>& boxes,
                                          const FeatureImageOptions& options, double height_px = 0,
                                          std::vector<int>* frame_indices = nullptr, cv::Size output_size = cv::Size());

}  // namespace vidx
