#include "tracker/background_passes.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

#include "core/check.h"
#include "tracker/vector_clones.h"

namespace vidx {
namespace {

// diff[e] = |row[e] - saturate_u8(round_half_even(background[e] x gain))| for e < n:
// convertTo's rounding (float product, then the nearest integer, ties to even).
void AbsDifferenceRow(const uchar* row, const float* background, float gain, int n, uchar* diff) {
  int e = 0;
#if CV_SIMD
  const int lanes = cv::v_uint8::nlanes;
  const int step = cv::v_float32::nlanes;
  const cv::v_float32 g = cv::vx_setall_f32(gain);
  for (; e <= n - lanes; e += lanes) {
    const cv::v_int32 i0 = cv::v_round(cv::vx_load(background + e) * g);
    const cv::v_int32 i1 = cv::v_round(cv::vx_load(background + e + step) * g);
    const cv::v_int32 i2 = cv::v_round(cv::vx_load(background + e + 2 * step) * g);
    const cv::v_int32 i3 = cv::v_round(cv::vx_load(background + e + 3 * step) * g);
    const cv::v_uint8 b = cv::v_pack_u(cv::v_pack(i0, i1), cv::v_pack(i2, i3));
    cv::v_store(diff + e, cv::v_absdiff(cv::vx_load(row + e), b));
  }
#endif
  for (; e < n; ++e) {
    const int b = cv::saturate_cast<uchar>(background[e] * gain);
    diff[e] = static_cast<uchar>(std::abs(static_cast<int>(row[e]) - b));
  }
}

// diff[e] = |row[e] - background[e]| for e < n.
VIDX_VECTOR_CLONES void AbsDifferenceRow8u(const uchar* __restrict row, const uchar* __restrict background, int n,
                                           uchar* __restrict diff) {
  for (int e = 0; e < n; ++e) {
    diff[e] = static_cast<uchar>(std::max(row[e], background[e]) - std::min(row[e], background[e]));
  }
}

// mask[c] = 255 if max over 3 channels of diff[3c + k] > threshold, else 0.
VIDX_VECTOR_CLONES void ThresholdMaxOfThree(const uchar* __restrict diff, int cols, uchar threshold,
                                            uchar* __restrict mask) {
  for (int c = 0; c < cols; ++c) {
    const uchar m = std::max(std::max(diff[3 * c], diff[3 * c + 1]), diff[3 * c + 2]);
    mask[c] = m > threshold ? 255 : 0;
  }
}

VIDX_VECTOR_CLONES void ThresholdOne(const uchar* __restrict diff, int cols, uchar threshold, uchar* __restrict mask) {
  for (int c = 0; c < cols; ++c) mask[c] = diff[c] > threshold ? 255 : 0;
}

// Pixels that OpenCV's vector loops cover in whole vectors, for every vector
// width it dispatches to (at most 64 8-bit lanes): the update of a multiple
// of this many pixels never reaches its scalar remainder loop.
constexpr size_t kWholeVectorPixels = 64;

// The runs [runs[2k], runs[2k + 1]) of non-zero bytes of mask[0, n), skipping
// whole vectors of zero bytes at once (the foreground is sparse, and comes in
// runs along the rows).
void FindRuns(const uchar* mask, size_t n, std::vector<size_t>& runs) {
  runs.clear();
  size_t p = 0;
  while (p < n) {
#if CV_SIMD
    const size_t lanes = cv::v_uint8::nlanes;
    if (p + lanes <= n && !cv::v_check_any(cv::v_reinterpret_as_s8(cv::vx_load(mask + p) != cv::vx_setzero_u8()))) {
      p += lanes;
      continue;
    }
#endif
    if (mask[p] == 0) {
      ++p;
      continue;
    }
    runs.push_back(p);
    while (p < n && mask[p] != 0) ++p;
    runs.push_back(p);
  }
}

// convertTo's rounding of a float to 8 bits: to the nearest integer, ties to
// even (the processor's rounding, which nearbyint keeps), saturated: what
// cv::saturate_cast<uchar>(float) gives, in a form the compiler vectorises.
inline uchar RoundToU8(float v) { return static_cast<uchar>(std::clamp(static_cast<int>(std::nearbyint(v)), 0, 255)); }

// OpenCV's unmasked accumulateWeighted loop, B = fma(B, beta, I x alpha),
// with the result rounded to 8 bits too.
VIDX_VECTOR_CLONES void UpdateAndRound(const uchar* __restrict frame, float* __restrict background, float alpha,
                                       float beta, size_t n, uchar* __restrict rounded) {
  for (size_t e = 0; e < n; ++e) {
    const float v = std::fma(background[e], beta, static_cast<float>(frame[e]) * alpha);
    background[e] = v;
    rounded[e] = RoundToU8(v);
  }
}

// The weights as OpenCV's vector loop makes them from the rate.
float Alpha(double rate) { return static_cast<float>(rate); }
float Beta(double rate) { return static_cast<float>(1.0f - rate); }

// Whether UpdateAndRound gives cv::accumulateWeighted's values at `rate`,
// on a frame of whole vectors.
bool OwnUpdateMatchesOpenCv(double rate) {
  if (!WidestVectorClones()) return false;
  cv::RNG rng(2112);
  cv::Mat frame(16, 64, CV_8UC3), background(16, 64, CV_32FC3), rounded(16, 64, CV_8UC3);
  rng.fill(frame, cv::RNG::UNIFORM, 0, 256);
  rng.fill(background, cv::RNG::UNIFORM, -2, 258);
  cv::Mat expected = background.clone(), expected_rounded;
  cv::accumulateWeighted(frame, expected, rate);
  expected.convertTo(expected_rounded, CV_8U);
  UpdateAndRound(frame.ptr<uchar>(), background.ptr<float>(), Alpha(rate), Beta(rate), frame.total() * 3,
                 rounded.ptr<uchar>());
  const cv::Mat bits(background.rows, background.cols * 3, CV_32SC1, background.data);
  const cv::Mat expected_bits(expected.rows, expected.cols * 3, CV_32SC1, expected.data);
  return cv::countNonZero(bits != expected_bits) == 0 && cv::norm(rounded, expected_rounded, cv::NORM_INF) == 0;
}

}  // namespace

bool AccumulateAtBackground(const cv::Mat& frame, cv::Mat& background, double rate, const cv::Mat& foreground,
                            BackgroundUpdateState& state, cv::Mat* rounded) {
  const int channels = frame.channels();
  VIDX_CHECK(frame.depth() == CV_8U && background.type() == CV_MAKETYPE(CV_32F, channels) &&
             foreground.type() == CV_8UC1 && frame.size() == background.size() && frame.size() == foreground.size())
      << "background update needs an 8-bit frame, its float background and a CV_8UC1 mask of one size";
  if (!frame.isContinuous() || !background.isContinuous() || !foreground.isContinuous()) {
    cv::Mat at_background;
    cv::bitwise_not(foreground, at_background);
    cv::accumulateWeighted(frame, background, rate, at_background);
    return false;
  }
  if (state.checked_rate != rate) {
    state.own = OwnUpdateMatchesOpenCv(rate);
    state.checked_rate = rate;
  }
  const bool round = rounded != nullptr && state.own;
  if (round) rounded->create(frame.size(), frame.type());
  const size_t total = frame.total();
  const size_t whole = total / kWholeVectorPixels * kWholeVectorPixels;
  const uchar* mask = foreground.ptr<uchar>();
  float* values = background.ptr<float>();
  const size_t cn = static_cast<size_t>(channels);
  FindRuns(mask, whole, state.runs);
  state.values.clear();
  for (size_t k = 0; k < state.runs.size(); k += 2) {
    state.values.insert(state.values.end(), values + state.runs[k] * cn, values + state.runs[k + 1] * cn);
  }
  if (whole > 0 && round) {
    UpdateAndRound(frame.ptr<uchar>(), values, Alpha(rate), Beta(rate), whole * cn, rounded->ptr<uchar>());
  } else if (whole > 0) {
    const int n = static_cast<int>(whole);
    cv::Mat frame_part(1, n, frame.type(), frame.data);
    cv::Mat background_part(1, n, background.type(), background.data);
    cv::accumulateWeighted(frame_part, background_part, rate);
  }
  const float* next = state.values.data();
  for (size_t k = 0; k < state.runs.size(); k += 2) {
    const size_t begin = state.runs[k] * cn, count = (state.runs[k + 1] - state.runs[k]) * cn;
    std::copy(next, next + count, values + begin);
    if (round) std::transform(next, next + count, rounded->ptr<uchar>() + begin, [](float v) { return cv::saturate_cast<uchar>(v); });
    next += count;
  }
  if (whole < total) {
    // The last pixels, as one masked update of their own: it splits them into
    // whole vectors and a remainder exactly as the update of the whole frame does.
    const int n = static_cast<int>(total - whole);
    cv::Mat frame_part(1, n, frame.type(), frame.data + whole * cn);
    cv::Mat background_part(1, n, background.type(), values + whole * cn);
    cv::Mat at_background;
    cv::bitwise_not(cv::Mat(1, n, CV_8UC1, const_cast<uchar*>(mask) + whole), at_background);
    cv::accumulateWeighted(frame_part, background_part, rate, at_background);
    if (round) {
      std::transform(values + whole * cn, values + total * cn, rounded->ptr<uchar>() + whole * cn,
                     [](float v) { return cv::saturate_cast<uchar>(v); });
    }
  }
  return round;
}

namespace {

// The mask of the rows' largest channel differences, diff_row(r, diff) giving
// row r's differences.
template <typename DiffRow>
void ThresholdRows(const cv::Mat& filtered, double threshold_gray, cv::Mat& mask, DiffRow diff_row) {
  mask.create(filtered.size(), CV_8UC1);
  // cv::threshold on 8-bit data compares with the threshold rounded down:
  // below 0 every pixel is foreground, from 255 none is.
  const double t = std::floor(threshold_gray);
  if (t < 0 || t >= 255) {
    mask.setTo(t < 0 ? 255 : 0);
    return;
  }
  const uchar threshold = static_cast<uchar>(t);
  const int cols = filtered.cols;
  std::vector<uchar> diff(static_cast<size_t>(cols * filtered.channels()));
  for (int r = 0; r < filtered.rows; ++r) {
    diff_row(r, diff.data());
    if (filtered.channels() == 3) {
      ThresholdMaxOfThree(diff.data(), cols, threshold, mask.ptr<uchar>(r));
    } else {
      ThresholdOne(diff.data(), cols, threshold, mask.ptr<uchar>(r));
    }
  }
}

}  // namespace

void ThresholdedDifference(const cv::Mat& filtered, const cv::Mat& background, double gain, double threshold_gray,
                           cv::Mat& mask) {
  const int channels = filtered.channels();
  VIDX_CHECK(filtered.depth() == CV_8U && (channels == 1 || channels == 3)) << "filtered frame must be 8-bit";
  VIDX_CHECK(background.type() == CV_MAKETYPE(CV_32F, channels) && background.size() == filtered.size())
      << "background must be float with the frame's size and channels";
  // convertTo multiplies in float (the scale cast once); a scale of exactly 1
  // leaves the product unchanged, as its unscaled conversion does.
  const float g = static_cast<float>(gain);
  const int n = filtered.cols * channels;
  ThresholdRows(filtered, threshold_gray, mask, [&](int r, uchar* diff) {
    AbsDifferenceRow(filtered.ptr<uchar>(r), background.ptr<float>(r), g, n, diff);
  });
}

void ThresholdedDifference8u(const cv::Mat& filtered, const cv::Mat& rounded, double threshold_gray, cv::Mat& mask) {
  const int channels = filtered.channels();
  VIDX_CHECK(filtered.depth() == CV_8U && (channels == 1 || channels == 3)) << "filtered frame must be 8-bit";
  VIDX_CHECK(rounded.type() == filtered.type() && rounded.size() == filtered.size())
      << "the rounded background must have the frame's size and type";
  const int n = filtered.cols * channels;
  ThresholdRows(filtered, threshold_gray, mask, [&](int r, uchar* diff) {
    AbsDifferenceRow8u(filtered.ptr<uchar>(r), rounded.ptr<uchar>(r), n, diff);
  });
}

}  // namespace vidx
