#include "tracker/background_model.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <opencv2/imgproc.hpp>

#include "core/check.h"
#include "tracker/background_passes.h"
#include "tracker/vector_clones.h"

namespace vidx {
namespace {

// Learn filters the training frames this many rows at a time.
constexpr int kLearnBandRows = 32;

// out[c] = max over channels k of |row[c, k] - median[c, k]|, for `cols` pixels.
void MaxChannelDeviation(const uchar* row, const uchar* median, int cols, int channels, uchar* out) {
  for (int c = 0; c < cols; ++c) {
    int m = 0;
    for (int k = 0; k < channels; ++k) {
      const int e = c * channels + k;
      m = std::max(m, std::abs(static_cast<int>(row[e]) - static_cast<int>(median[e])));
    }
    out[c] = static_cast<uchar>(m);
  }
}

// The value of rank `rank` (0-based) in a 256-bin histogram of 8-bit values.
int HistogramRank(const std::vector<int64_t>& histogram, size_t rank) {
  int value = 0;
  for (int64_t below = 0; value < 255; ++value) {
    below += histogram[static_cast<size_t>(value)];
    if (below > static_cast<int64_t>(rank)) break;
  }
  return value;
}

// Index of quantile q in [0, 1] among n sorted values (nearest rank:
// q = 1 -> the maximum, q = 0 -> the minimum, q = 0.5 -> the lower median).
size_t QuantileRank(size_t n, double q) {
  if (q <= 0) return 0;
  const double rank = std::ceil(q * static_cast<double>(n)) - 1;
  return std::min(n - 1, static_cast<size_t>(std::max(0.0, rank)));
}

// The rank-th smallest (0-based) of samples[t][e] over t < n, for every
// element e < width, into out[e]: a binary search on the 8 bits of the value,
// counting the samples below each candidate in `count` (width entries). Loops
// over whole rows of 8-bit values, which the compiler vectorises; the counts
// fit in Count (n < its range).
template <typename Count>
[[gnu::always_inline]] inline void RankPerElementBody(const std::vector<const uchar*>& samples, int width, size_t rank,
                                                      Count* count, uchar* out) {
  std::fill(out, out + width, uchar{0});
  for (int bit = 128; bit > 0; bit >>= 1) {
    std::fill(count, count + width, Count{0});
    for (const uchar* row : samples) {
      for (int e = 0; e < width; ++e) count[e] += row[e] < (out[e] | bit) ? 1 : 0;
    }
    // The largest value with at most `rank` samples below it is the rank-th smallest.
    for (int e = 0; e < width; ++e) {
      if (count[e] <= rank) out[e] = static_cast<uchar>(out[e] | bit);
    }
  }
}

VIDX_VECTOR_CLONES void RankPerElement8(const std::vector<const uchar*>& samples, int width, size_t rank, uchar* count,
                                        uchar* out) {
  RankPerElementBody(samples, width, rank, count, out);
}

VIDX_VECTOR_CLONES void RankPerElement32(const std::vector<const uchar*>& samples, int width, size_t rank,
                                         uint32_t* count, uchar* out) {
  RankPerElementBody(samples, width, rank, count, out);
}

void RankPerElement(const std::vector<const uchar*>& samples, int width, size_t rank, uchar* out) {
  if (samples.size() < 255) {
    std::vector<uchar> counts(static_cast<size_t>(width));
    RankPerElement8(samples, width, rank, counts.data(), out);
  } else {
    std::vector<uint32_t> counts(static_cast<size_t>(width));
    RankPerElement32(samples, width, rank, counts.data(), out);
  }
}

// The root of the increasing function f in [lo, hi] where f = target (bisection).
template <typename F>
double SolveIncreasing(F f, double target, double lo, double hi) {
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) < target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// P(max over `channels` independent channels of |n| <= z) for standard normal n.
double MaxDeviationCdf(double z, int channels) { return std::pow(std::erf(z / std::sqrt(2.0)), channels); }

// The quantile q of max over `channels` of |n|, in standard deviations.
double MaxDeviationQuantile(double q, int channels) {
  return SolveIncreasing([channels](double z) { return MaxDeviationCdf(z, channels); }, q, 0.0, 40.0);
}

// threshold_scale is in fluctuations of a colour pixel (the temporal quantile
// q of the largest of three channels' deviations). A pixel of one channel
// fluctuates less for the same sensor noise, so the scale that gives the same
// false-alarm rate under Gaussian noise is larger (6.2 for 3.5 at q = 0.5).
double ScaleForChannels(double colour_scale, double q, int channels) {
  if (channels == 3 || q <= 0 || q >= 1) return colour_scale;
  const double colour_z = colour_scale * MaxDeviationQuantile(q, 3);
  const double false_alarm = 1 - MaxDeviationCdf(colour_z, 3);
  const double z =
      SolveIncreasing([channels](double t) { return MaxDeviationCdf(t, channels); }, 1 - false_alarm, 0.0, 40.0);
  return z / MaxDeviationQuantile(q, channels);
}

// Texture channels of grey footage: Sobel's 3x3 response times this is the
// central difference I(x+1) - I(x-1) (smoothed across), in grey levels,
// stored about kTextureZero.
constexpr double kTextureScale = 0.25;
constexpr double kTextureZero = 128;

// Whether a BGR frame has no colour: its channels differ by less than one
// grey level on average (grey footage decoded to BGR, a camera in night mode).
bool IsGreyFrame(const cv::Mat& bgr) {
  cv::Mat channels[3];
  cv::split(bgr, channels);
  const double differences =
      cv::norm(channels[0], channels[1], cv::NORM_L1) + cv::norm(channels[1], channels[2], cv::NORM_L1);
  return differences < static_cast<double>(bgr.total());
}

}  // namespace

BackgroundModel::BackgroundModel(const BackgroundParams& params) : params_(params) {
  if (params_.blur_sigma_px > 0) blur_.emplace(params_.blur_sigma_px);
  if (params_.morphology_kernel_px > 1) {
    kernel_ =
        cv::getStructuringElement(cv::MORPH_RECT, cv::Size(params_.morphology_kernel_px, params_.morphology_kernel_px));
  }
  if (params_.options.method == BackgroundMethod::kMog2) {
    subtractor_ = cv::createBackgroundSubtractorMOG2(params_.mog2_history_frames, params_.options.mog2_var_threshold,
                                                     params_.options.detect_shadows);
  } else if (params_.options.method == BackgroundMethod::kKnn) {
    subtractor_ = cv::createBackgroundSubtractorKNN(params_.mog2_history_frames, params_.options.knn_dist2_threshold,
                                                    params_.options.detect_shadows);
  }
}

void BackgroundModel::Filter(const cv::Mat& bgr, cv::Mat& out) const {
  VIDX_CHECK(bgr.type() == CV_8UC3) << "frames must be CV_8UC3 BGR";
  const cv::Mat* source = &bgr;
  if (!params_.options.use_color) {
    cv::cvtColor(bgr, out, cv::COLOR_BGR2GRAY);
    source = &out;
  }
  // §3.1: "images are first low pass filtered to reduce the effect of noise".
  if (blur_) {
    blur_->Apply(*source, out);
  } else if (source != &out) {
    source->copyTo(out);
  }
  if (texture_channels_) AddTextureChannels(out);
}

void BackgroundModel::UndoTextureGain(double gain, cv::Mat& image) {
  const float inverse = static_cast<float>(1.0 / gain), zero = static_cast<float>(kTextureZero);
  for (int r = 0; r < image.rows; ++r) {
    uchar* p = image.ptr<uchar>(r);
    for (int c = 0; c < image.cols; ++c, p += 3) {
      p[0] = cv::saturate_cast<uchar>(p[0] * inverse);
      p[1] = cv::saturate_cast<uchar>(zero + (p[1] - zero) * inverse);
      p[2] = cv::saturate_cast<uchar>(zero + (p[2] - zero) * inverse);
    }
  }
}

void BackgroundModel::AddTextureChannels(cv::Mat& image) const {
  cv::extractChannel(image, texture_grey_, 0);
  cv::Sobel(texture_grey_, texture_dx_, CV_16S, 1, 0, 3);
  cv::Sobel(texture_grey_, texture_dy_, CV_16S, 0, 1, 3);
  texture_dx_.convertTo(texture_gx_, CV_8U, kTextureScale, kTextureZero);
  texture_dy_.convertTo(texture_gy_, CV_8U, kTextureScale, kTextureZero);
  const cv::Mat parts[] = {texture_grey_, texture_gx_, texture_gy_};
  cv::merge(parts, 3, image);
}

void BackgroundModel::Learn(const std::vector<cv::Mat>& training_bgr, const std::atomic<bool>* cancel) {
  VIDX_CHECK(!training_bgr.empty()) << "background training needs at least one frame";
  rounded_valid_ = false;  // A new background.
  for (const cv::Mat& frame : training_bgr) {
    VIDX_CHECK(frame.size() == training_bgr.front().size()) << "training frames differ in size";
  }
  const int channels = params_.options.use_color ? 3 : 1;
  // Channels that carry information: one for grey footage, whatever its format.
  effective_channels_ = channels == 3 && IsGreyFrame(training_bgr.front()) ? 1 : channels;
  // Grey footage in BGR frames carries its gradients in the two spare channels.
  texture_channels_ = channels == 3 && effective_channels_ == 1 && params_.options.grey_texture;
  if (texture_channels_) effective_channels_ = 3;
  if (subtractor_) {
    cv::Mat filtered, ignored;
    for (const cv::Mat& frame : training_bgr) {
      Filter(frame, filtered);
      subtractor_->apply(filtered, ignored);
    }
    threshold_gray_ = 0;
    learned_ = true;
    return;
  }
  const int rows = training_bgr.front().rows;
  const int cols = training_bgr.front().cols;
  const size_t n = training_bgr.size();
  const int width = cols * channels;

  // Background B = per-pixel, per-channel temporal median of the training
  // period (robust to people passing); fluctuation of a pixel = temporal
  // quantile of max_channel |I_t - B| (quantile 1: the maximum of §3.1);
  // the threshold comes from a spatial quantile of the fluctuations.
  // The frames are filtered a band of rows at a time, each band with a margin
  // wider than the filter's reach so that its rows are those of the whole
  // filtered frame: memory for a band of every frame, not a copy of them all.
  background_.create(rows, cols, CV_MAKETYPE(CV_32F, channels));
  const int margin = static_cast<int>(std::ceil(4 * params_.blur_sigma_px)) + 2;
  std::vector<cv::Mat> band(n);
  cv::Mat rows_copy;
  std::vector<const uchar*> row_ptr(n);
  std::vector<const uchar*> deviation_ptr(n);
  std::vector<uchar> median(static_cast<size_t>(width));
  std::vector<uchar> deviation(n * static_cast<size_t>(cols));
  std::vector<uchar> fluctuation_row(static_cast<size_t>(cols));
  std::vector<int64_t> histogram(256, 0);  // Of the per-pixel fluctuations.
  const size_t median_rank = QuantileRank(n, 0.5);
  const size_t temporal_rank = QuantileRank(n, params_.options.fluctuation_temporal_quantile);
  for (int r0 = 0; r0 < rows; r0 += kLearnBandRows) {
    if (cancel != nullptr && cancel->load()) return;
    const int r1 = std::min(rows, r0 + kLearnBandRows);
    const int e0 = std::max(0, r0 - margin), e1 = std::min(rows, r1 + margin);
    for (size_t t = 0; t < n; ++t) {
      // A copy, not a view: OpenCV filters a view of a larger image with other borders.
      training_bgr[t].rowRange(e0, e1).copyTo(rows_copy);
      Filter(rows_copy, band[t]);
    }
    for (int r = r0; r < r1; ++r) {
      for (size_t t = 0; t < n; ++t) row_ptr[t] = band[t].ptr<uchar>(r - e0);
      RankPerElement(row_ptr, width, median_rank, median.data());
      float* out = background_.ptr<float>(r);
      for (int e = 0; e < width; ++e) out[e] = static_cast<float>(median[static_cast<size_t>(e)]);
      for (size_t t = 0; t < n; ++t) {
        uchar* d = deviation.data() + t * static_cast<size_t>(cols);
        MaxChannelDeviation(row_ptr[t], median.data(), cols, channels, d);
        deviation_ptr[t] = d;
      }
      RankPerElement(deviation_ptr, cols, temporal_rank, fluctuation_row.data());
      for (uchar f : fluctuation_row) ++histogram[f];
    }
  }
  const size_t spatial_rank =
      QuantileRank(static_cast<size_t>(rows) * static_cast<size_t>(cols), params_.options.fluctuation_spatial_quantile);
  const int fluctuation = HistogramRank(histogram, spatial_rank);
  // "The threshold is set to be slightly above that value" (§3.1).
  const double scale = ScaleForChannels(params_.options.threshold_scale, params_.options.fluctuation_temporal_quantile,
                                        effective_channels_);
  threshold_gray_ = std::clamp(scale * fluctuation + params_.options.threshold_margin_gray,
                               params_.options.min_threshold_gray, params_.options.max_threshold_gray);
  learned_ = true;
}

cv::Mat BackgroundModel::Apply(const cv::Mat& bgr) {
  VIDX_CHECK(learned_) << "BackgroundModel::Apply before Learn";
  Filter(bgr, filtered_);
  if (subtractor_) {
    subtractor_->apply(filtered_, raw_mask_);
    // 255 = foreground, 127 = shadow (dropped), 0 = background.
    cv::threshold(raw_mask_, raw_mask_, 200, 255, cv::THRESH_BINARY);
    if (!kernel_.empty()) {
      cv::erode(raw_mask_, mask_, kernel_);
      cv::dilate(mask_, raw_mask_, kernel_);
    }
    std::swap(mask_, raw_mask_);
    return mask_;
  }
  VIDX_CHECK(filtered_.size() == background_.size()) << "frame size differs from the background";
  // Difference image: max over channels of |I - B| > threshold (§3.1), against
  // the background rounded to 8 bits after scaling by the frame's gain.
  gain_ = params_.options.gain_tolerance < 1 ? GlobalGain() : 1.0;
  double background_gain = gain_;
  if (texture_channels_ && gain_ != 1.0) {
    // Gradients sit about kTextureZero: the frame is brought to the
    // background's light instead of the background to the frame's.
    UndoTextureGain(gain_, filtered_);
    background_gain = 1.0;
  }
  if (background_gain == 1.0 && rounded_valid_) {
    ThresholdedDifference8u(filtered_, rounded_background_, threshold_gray_, raw_mask_);
  } else {
    ThresholdedDifference(filtered_, background_, background_gain, threshold_gray_, raw_mask_);
  }
  // §3.1: "a single step of erosion followed by a step of dilation".
  if (!kernel_.empty()) {
    cv::erode(raw_mask_, mask_, kernel_);
    cv::dilate(mask_, raw_mask_, kernel_);
  }
  std::swap(mask_, raw_mask_);
  // §3.1: very slow recursive update, B <- (1 - a) B + a I, at background pixels
  // (and with the usually zero foreground_update_rate at foreground pixels).
  // The update may leave the background rounded to 8 bits for the next
  // frame's difference.
  rounded_valid_ = false;
  if (params_.update_rate > 0) {
    rounded_valid_ =
        AccumulateAtBackground(filtered_, background_, params_.update_rate, mask_, update_state_, &rounded_background_);
  }
  if (params_.foreground_update_rate > 0) {
    cv::accumulateWeighted(filtered_, background_, params_.foreground_update_rate, mask_);
    rounded_valid_ = false;
  }
  return mask_;
}

double BackgroundModel::GlobalGain() const {
  // Median of frame / background brightness over a grid of pixels that were
  // background in the last mask: a global light change (clouds, auto
  // exposure) scales them all alike, people and ghosts do not.
  const int channels = filtered_.channels();
  const int light_channels = texture_channels_ ? 1 : channels;  // Not the gradients.
  const int step = std::max(1, std::min(filtered_.rows, filtered_.cols) / 96);
  const bool have_mask = mask_.size() == filtered_.size();
  std::vector<float> ratios;
  ratios.reserve(static_cast<size_t>(filtered_.rows / step + 1) * static_cast<size_t>(filtered_.cols / step + 1));
  for (int r = 0; r < filtered_.rows; r += step) {
    const uchar* f = filtered_.ptr<uchar>(r);
    const float* b = background_.ptr<float>(r);
    const uchar* m = have_mask ? mask_.ptr<uchar>(r) : nullptr;
    for (int c = 0; c < filtered_.cols; c += step) {
      if (m != nullptr && m[c] != 0) continue;
      float fi = 0, bi = 0;
      for (int k = 0; k < light_channels; ++k) {
        fi += f[c * channels + k];
        bi += b[c * channels + k];
      }
      if (bi > 16.0f * light_channels) ratios.push_back(fi / bi);
    }
  }
  if (ratios.size() < 64) return 1.0;
  // The median counts only when it is out of tolerance; whether it is follows
  // from counting the ratios out of tolerance on either side, so the
  // selection runs only on frames whose light changed.
  const size_t k = ratios.size() / 2;
  auto out_of_tolerance = [this](double ratio) { return std::abs(ratio - 1) > params_.options.gain_tolerance; };
  size_t below = 0, above = 0;
  for (float ratio : ratios) {
    if (out_of_tolerance(ratio)) ++(ratio < 1 ? below : above);
  }
  if (below <= k && above < ratios.size() - k) return 1.0;
  auto middle = ratios.begin() + static_cast<std::ptrdiff_t>(k);
  std::nth_element(ratios.begin(), middle, ratios.end());
  const double gain = *middle;
  return out_of_tolerance(gain) ? gain : 1.0;
}

double BackgroundModel::BoundaryEdgeRatio(const cv::Mat& labels, int label, const BoxPx& box) const {
  VIDX_CHECK(learned_ && !filtered_.empty()) << "BoundaryEdgeRatio before Apply";
  if (subtractor_) return 1.0;
  const cv::Rect roi = cv::Rect(static_cast<int>(box.x) - 1, static_cast<int>(box.y) - 1, static_cast<int>(box.w) + 2,
                                static_cast<int>(box.h) + 2) &
                       cv::Rect(0, 0, labels.cols, labels.rows);
  cv::Mat blob = labels(roi) == label;
  cv::Mat inner;
  cv::erode(blob, inner, cv::Mat());
  const cv::Mat boundary = blob & ~inner;
  auto mean_gradient = [&](const cv::Mat& image) {
    cv::Mat grey;
    if (texture_channels_) {
      cv::extractChannel(image, grey, 0);
    } else if (image.channels() == 3) {
      cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
    } else {
      grey = image;
    }
    grey.convertTo(grey, CV_32F);
    cv::Mat gx, gy, magnitude;
    cv::Sobel(grey, gx, CV_32F, 1, 0);
    cv::Sobel(grey, gy, CV_32F, 0, 1);
    cv::magnitude(gx, gy, magnitude);
    return cv::mean(magnitude, boundary)[0];
  };
  cv::Mat background_8u;
  background_(roi).convertTo(background_8u, CV_8U);
  const double frame_edges = mean_gradient(filtered_(roi));
  const double background_edges = mean_gradient(background_8u);
  return frame_edges / std::max(1e-6, background_edges);
}

void BackgroundModel::Absorb(const cv::Mat& region) {
  VIDX_CHECK(learned_ && !filtered_.empty()) << "Absorb before Apply";
  if (subtractor_) return;
  VIDX_CHECK(region.type() == CV_8UC1 && region.size() == background_.size());
  cv::Mat frame;
  filtered_.convertTo(frame, background_.type());
  frame.copyTo(background_, region);
  rounded_valid_ = false;
}

}  // namespace vidx
