// Whole-frame passes of the background model (thesis §3.1), each giving bit
// for bit what a sequence of OpenCV operations gives, with less work.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

namespace vidx {

// The difference image in one pass over the rows: for every pixel, max over
// channels of |I - round(gain x B)| > threshold. The same mask as OpenCV's
// convertTo (to 8 bits, scaled by the gain), absdiff, split, max and threshold
// one after another, without their full-frame intermediate images.
// `filtered`: CV_8UC1 or CV_8UC3; `background`: CV_32F with the same channels
// and size. `mask` (CV_8UC1, reallocated when needed) gets 255 where the
// largest channel difference exceeds floor(threshold_gray), 0 elsewhere.
void ThresholdedDifference(const cv::Mat& filtered, const cv::Mat& background, double gain, double threshold_gray,
                           cv::Mat& mask);

// The same difference against a background already rounded to 8 bits
// (`rounded`, CV_8U with the frame's channels): ThresholdedDifference with
// gain 1, without reading the float background.
void ThresholdedDifference8u(const cv::Mat& filtered, const cv::Mat& rounded, double threshold_gray, cv::Mat& mask);

// Buffers and checked arithmetic of AccumulateAtBackground, reused from call
// to call.
struct BackgroundUpdateState {
  std::vector<size_t> runs;   // The foreground's runs: begin, end pairs of pixel indices.
  std::vector<float> values;  // The background under them before the update.
  double checked_rate = -1;   // The rate the own update was compared with OpenCV's at,
  bool own = false;           // and whether it gave OpenCV's values.
};

// B <- (1 - rate) B + rate I where `foreground` (CV_8UC1) is zero: the same
// values as cv::accumulateWeighted(frame, background, rate, ~foreground).
// OpenCV's unmasked update is several times faster than its masked one on
// colour frames, and the foreground is a small part of the frame, so the
// update runs unmasked and the foreground pixels are put back. The
// arithmetic of the two is the same in their vector loops; the frame's last
// pixels, where they would differ, get the masked update.
// The unmasked update is OpenCV's, or, where it gives the same values on a
// test frame (OpenCV's fused multiply-add; the processor runs the wide
// copies), an own loop that also rounds the result to 8 bits into `rounded`
// (when given; CV_8U, the frame's channels, as convertTo rounds): returns
// whether it did.
bool AccumulateAtBackground(const cv::Mat& frame, cv::Mat& background, double rate, const cv::Mat& foreground,
                            BackgroundUpdateState& state, cv::Mat* rounded = nullptr);

}  // namespace vidx
