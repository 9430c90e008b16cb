// The difference image of thesis §3.1 in one pass over the rows: for every
// pixel, max over channels of |I - round(gain x B)| > threshold. The same mask,
// bit for bit, as OpenCV's convertTo (to 8 bits, scaled by the gain), absdiff,
// split, max and threshold one after another, without their full-frame
// intermediate images.
#pragma once

#include <opencv2/core.hpp>

namespace vidx {

// `filtered`: CV_8UC1 or CV_8UC3; `background`: CV_32F with the same channels
// and size. `mask` (CV_8UC1, reallocated when needed) gets 255 where the
// largest channel difference exceeds floor(threshold_gray), 0 elsewhere.
void ThresholdedDifference(const cv::Mat& filtered, const cv::Mat& background, double gain, double threshold_gray,
                           cv::Mat& mask);

}  // namespace vidx
