#include "tracker/background_model.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <opencv2/imgproc.hpp>

#include "core/check.h"

namespace vidx {
namespace {

// Index of quantile q in [0, 1] among n sorted values (nearest rank:
// q = 1 -> the maximum, q = 0 -> the minimum, q = 0.5 -> the lower median).
size_t QuantileRank(size_t n, double q) {
  if (q <= 0) return 0;
  const double rank = std::ceil(q * static_cast<double>(n)) - 1;
  return std::min(n - 1, static_cast<size_t>(std::max(0.0, rank)));
}

template <typename T>
T Quantile(std::vector<T>& values, double q) {
  VIDX_CHECK(!values.empty());
  const auto k = static_cast<std::ptrdiff_t>(QuantileRank(values.size(), q));
  std::nth_element(values.begin(), values.begin() + k, values.end());
  return values[static_cast<size_t>(k)];
}

}  // namespace

BackgroundModel::BackgroundModel(const BackgroundOptions& options) : options_(options) {
  const Status status = options_.Validate();
  VIDX_CHECK(status.ok()) << status.ToString();
  if (options_.morphology_kernel_px > 1) {
    kernel_ = cv::getStructuringElement(
        cv::MORPH_RECT, cv::Size(options_.morphology_kernel_px, options_.morphology_kernel_px));
  }
}

void BackgroundModel::Filter(const cv::Mat& bgr, cv::Mat& out) const {
  VIDX_CHECK(bgr.type() == CV_8UC3) << "frames must be CV_8UC3 BGR";
  const cv::Mat* source = &bgr;
  if (!options_.use_color) {
    cv::cvtColor(bgr, out, cv::COLOR_BGR2GRAY);
    source = &out;
  }
  // §3.1: "images are first low pass filtered to reduce the effect of noise".
  if (options_.blur_sigma_px > 0) {
    cv::GaussianBlur(*source, out, cv::Size(0, 0), options_.blur_sigma_px);
  } else if (source != &out) {
    source->copyTo(out);
  }
}

void BackgroundModel::Learn(const std::vector<cv::Mat>& training_bgr) {
  VIDX_CHECK(!training_bgr.empty()) << "background training needs at least one frame";
  std::vector<cv::Mat> filtered(training_bgr.size());
  for (size_t t = 0; t < training_bgr.size(); ++t) {
    VIDX_CHECK(training_bgr[t].size() == training_bgr.front().size())
        << "training frames differ in size";
    Filter(training_bgr[t], filtered[t]);
  }
  const int channels = filtered.front().channels();
  const int rows = filtered.front().rows;
  const int cols = filtered.front().cols;
  const size_t n = filtered.size();

  // Background B = per-pixel, per-channel temporal median of the training
  // period (robust to people passing); fluctuation of a pixel = temporal
  // quantile of max_channel |I_t - B| (quantile 1: the maximum of §3.1).
  background_.create(rows, cols, CV_MAKETYPE(CV_32F, channels));
  std::vector<uchar> samples(n);
  std::vector<int> deviation(n);
  std::vector<int> per_pixel;
  per_pixel.reserve(static_cast<size_t>(rows) * static_cast<size_t>(cols));
  std::vector<const uchar*> row_ptr(n);
  for (int r = 0; r < rows; ++r) {
    for (size_t t = 0; t < n; ++t) row_ptr[t] = filtered[t].ptr<uchar>(r);
    float* out = background_.ptr<float>(r);
    for (int c = 0; c < cols; ++c) {
      std::fill(deviation.begin(), deviation.end(), 0);
      for (int k = 0; k < channels; ++k) {
        const int offset = c * channels + k;
        for (size_t t = 0; t < n; ++t) samples[t] = row_ptr[t][offset];
        const int median = Quantile(samples, 0.5);
        out[offset] = static_cast<float>(median);
        for (size_t t = 0; t < n; ++t) {
          deviation[t] = std::max(deviation[t], std::abs(static_cast<int>(row_ptr[t][offset]) - median));
        }
      }
      per_pixel.push_back(Quantile(deviation, options_.fluctuation_temporal_quantile));
    }
  }
  const double fluctuation = Quantile(per_pixel, options_.fluctuation_spatial_quantile);
  // "The threshold is set to be slightly above that value" (§3.1).
  threshold_gray_ = std::clamp(options_.threshold_scale * fluctuation + options_.threshold_margin_gray,
                               options_.min_threshold_gray, options_.max_threshold_gray);
  learned_ = true;
}

cv::Mat BackgroundModel::Apply(const cv::Mat& bgr) {
  VIDX_CHECK(learned_) << "BackgroundModel::Apply before Learn";
  Filter(bgr, filtered_);
  VIDX_CHECK(filtered_.size() == background_.size()) << "frame size differs from the background";
  const int channels = filtered_.channels();
  const float threshold = static_cast<float>(threshold_gray_);
  raw_mask_.create(filtered_.size(), CV_8UC1);
  // Difference image: max over channels of |I - B| > threshold (§3.1).
  for (int r = 0; r < filtered_.rows; ++r) {
    const uchar* in = filtered_.ptr<uchar>(r);
    const float* bg = background_.ptr<float>(r);
    uchar* out = raw_mask_.ptr<uchar>(r);
    for (int c = 0; c < filtered_.cols; ++c) {
      float d = 0;
      for (int k = 0; k < channels; ++k) {
        d = std::max(d, std::abs(static_cast<float>(in[c * channels + k]) - bg[c * channels + k]));
      }
      out[c] = d > threshold ? 255 : 0;
    }
  }
  // §3.1: "a single step of erosion followed by a step of dilation".
  if (!kernel_.empty()) {
    cv::erode(raw_mask_, mask_, kernel_);
    cv::dilate(mask_, raw_mask_, kernel_);
  }
  std::swap(mask_, raw_mask_);
  // §3.1: very slow recursive update, B <- B + a (I - B), at background pixels
  // (and with the usually zero foreground_update_rate at foreground pixels).
  const float a_background = static_cast<float>(options_.update_rate);
  const float a_foreground = static_cast<float>(options_.foreground_update_rate);
  if (a_background > 0 || a_foreground > 0) {
    for (int r = 0; r < filtered_.rows; ++r) {
      const uchar* in = filtered_.ptr<uchar>(r);
      const uchar* m = mask_.ptr<uchar>(r);
      float* bg = background_.ptr<float>(r);
      for (int c = 0; c < filtered_.cols; ++c) {
        const float a = m[c] != 0 ? a_foreground : a_background;
        if (a <= 0) continue;
        for (int k = 0; k < channels; ++k) {
          float& b = bg[c * channels + k];
          b += a * (static_cast<float>(in[c * channels + k]) - b);
        }
      }
    }
  }
  return mask_;
}

}  // namespace vidx
