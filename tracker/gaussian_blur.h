// The low-pass filter of thesis §3.1 on 8-bit frames: cv::GaussianBlur with
// a kernel sized from sigma and the default border (reflect 101), bit for bit,
// in about half of OpenCV's time where the processor has AVX-512.
//
// OpenCV filters 8-bit images in fixed point: kernel coefficients in 1/256
// that sum to 256, exact integer sums over rows and columns, and one rounding,
// (sum + 2^15) >> 16. The same arithmetic is done here in 16-bit lanes: the
// column sums fit 16 bits, and the row sums over them are split into their
// high and low bytes, so that every sum fits 16 bits and the result is exact.
// The coefficients are read from OpenCV's own output (the image of a line),
// and OpenCV's output on test images is compared with this filter's when it
// is made; anything unusual (a kernel wider than 15, a mismatch, a view into
// a larger image, a tiny image) goes to cv::GaussianBlur.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace vidx {

class GaussianBlur8u {
 public:
  enum class Use {
    kWhenFaster,  // Own filter only where it is faster than OpenCV's (AVX-512).
    kAlways,      // Own filter wherever it applies (tests).
  };
  // sigma in pixels, > 0.
  explicit GaussianBlur8u(double sigma, Use use = Use::kWhenFaster);

  // dst = cv::GaussianBlur(src, Size(0, 0), sigma), src CV_8UC1..4; dst may be src.
  void Apply(const cv::Mat& src, cv::Mat& dst) const;

  // Whether Apply runs this filter (false: cv::GaussianBlur, for every image).
  bool own() const { return own_; }
  // The kernel, from its end to its centre, in 1/256 (valid when own()).
  const std::vector<uint16_t>& half_kernel() const { return half_kernel_; }

 private:
  void Filter(const cv::Mat& src, cv::Mat& dst) const;

  double sigma_;
  std::vector<uint16_t> half_kernel_;
  bool own_ = false;
};

}  // namespace vidx
