#include "tracker/gaussian_blur.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "core/check.h"
#include "tracker/vector_clones.h"

namespace vidx {
namespace {

// The widest kernel handled: 2 x kMaxHalf + 1 taps (sigma up to about 2.4).
constexpr int kMaxHalf = 7;

// One row of column sums, split: for e < n, s = sum_t k[t] x rows[t][e]
// (k symmetric: k[t] = k[2H - t], given as k[0..H]); hi[e] = s >> 8,
// lo[e] = s & 255. The sum is at most 256 x 255 and exact in 16 bits.
template <int H>
[[gnu::always_inline]] inline void ColumnSums(const uint8_t* const* rows, const uint16_t* k, int n,
                                              uint8_t* __restrict hi, uint8_t* __restrict lo) {
  const uint8_t* r[2 * H + 1];
  uint16_t kk[H + 1];
  for (int t = 0; t <= 2 * H; ++t) r[t] = rows[t];
  for (int t = 0; t <= H; ++t) kk[t] = k[t];
  for (int e = 0; e < n; ++e) {
    uint16_t s = static_cast<uint16_t>(kk[H] * r[H][e]);
    for (int t = 0; t < H; ++t) s = static_cast<uint16_t>(s + kk[t] * static_cast<uint16_t>(r[t][e] + r[2 * H - t][e]));
    hi[e] = static_cast<uint8_t>(s >> 8);
    lo[e] = static_cast<uint8_t>(s & 255);
  }
}

// One output row from the split column sums (padded by H pixels of `cn`
// channels on either side): with A and B the row sums of hi and lo, the
// whole sum is S = 256 A + B, and (S + 2^15) >> 16 equals
// (A >> 8) + (((A & 255) + (B >> 8) + 128) >> 8), every term within 16 bits.
template <int H>
[[gnu::always_inline]] inline void RowSums(const uint8_t* __restrict hi, const uint8_t* __restrict lo, const uint16_t* k,
                                           int cn, int n, uint8_t* __restrict out) {
  uint16_t kk[H + 1];
  for (int t = 0; t <= H; ++t) kk[t] = k[t];
  const uint8_t* h = hi + H * cn;
  const uint8_t* l = lo + H * cn;
  for (int e = 0; e < n; ++e) {
    uint16_t a = static_cast<uint16_t>(kk[H] * h[e]);
    uint16_t b = static_cast<uint16_t>(kk[H] * l[e]);
    for (int t = 0; t < H; ++t) {
      const int d = (H - t) * cn;
      a = static_cast<uint16_t>(a + kk[t] * static_cast<uint16_t>(h[e - d] + h[e + d]));
      b = static_cast<uint16_t>(b + kk[t] * static_cast<uint16_t>(l[e - d] + l[e + d]));
    }
    out[e] = static_cast<uint8_t>((a >> 8) + (((a & 255) + (b >> 8) + 128) >> 8));
  }
}

using ColumnSumsFn = void (*)(const uint8_t* const*, const uint16_t*, int, uint8_t*, uint8_t*);
using RowSumsFn = void (*)(const uint8_t*, const uint8_t*, const uint16_t*, int, int, uint8_t*);

#define VIDX_GAUSSIAN_PASSES(H)                                                                                   \
  VIDX_VECTOR_CLONES void ColumnSums##H(const uint8_t* const* rows, const uint16_t* k, int n, uint8_t* hi,         \
                                        uint8_t* lo) {                                                            \
    ColumnSums<H>(rows, k, n, hi, lo);                                                                            \
  }                                                                                                               \
  VIDX_VECTOR_CLONES void RowSums##H(const uint8_t* hi, const uint8_t* lo, const uint16_t* k, int cn, int n,       \
                                     uint8_t* out) {                                                              \
    RowSums<H>(hi, lo, k, cn, n, out);                                                                            \
  }
VIDX_GAUSSIAN_PASSES(1)
VIDX_GAUSSIAN_PASSES(2)
VIDX_GAUSSIAN_PASSES(3)
VIDX_GAUSSIAN_PASSES(4)
VIDX_GAUSSIAN_PASSES(5)
VIDX_GAUSSIAN_PASSES(6)
VIDX_GAUSSIAN_PASSES(7)
#undef VIDX_GAUSSIAN_PASSES

const ColumnSumsFn kColumnSums[kMaxHalf + 1] = {nullptr,       ColumnSums1, ColumnSums2, ColumnSums3,
                                                ColumnSums4,   ColumnSums5, ColumnSums6, ColumnSums7};
const RowSumsFn kRowSums[kMaxHalf + 1] = {nullptr, RowSums1, RowSums2, RowSums3, RowSums4, RowSums5, RowSums6, RowSums7};

// OpenCV's fixed-point kernel for sigma, from its image of a vertical line of
// 255 (each output column is 255 x k / 256 rounded, which is k for k <= 128;
// the centre makes the sum 256); empty if it does not look like one.
std::vector<uint16_t> ProbeHalfKernel(double sigma) {
  const int reach = 2 * (static_cast<int>(std::ceil(3 * sigma)) + 2);
  const int width = 2 * reach + 1;
  cv::Mat line = cv::Mat::zeros(width, width, CV_8UC1), image;
  line.col(reach).setTo(255);
  cv::GaussianBlur(line, image, cv::Size(0, 0), sigma);
  const uchar* row = image.ptr<uchar>(reach);
  int half = 0, side = 0;
  for (int d = 1; d < reach; ++d) {
    if (row[reach - d] != row[reach + d]) return {};
    if (row[reach + d] > 0) half = d;
    side += row[reach + d];
  }
  if (half == 0 || half > kMaxHalf || 2 * side >= 256) return {};
  std::vector<uint16_t> k(static_cast<size_t>(half) + 1);
  for (int t = 0; t < half; ++t) k[static_cast<size_t>(t)] = row[reach + half - t];
  k[static_cast<size_t>(half)] = static_cast<uint16_t>(256 - 2 * side);
  return k;
}

// Rows [r0, r1) of the filtered image.
void FilterRows(const cv::Mat& src, cv::Mat& dst, const std::vector<uint16_t>& k, int r0, int r1) {
  const int half = static_cast<int>(k.size()) - 1;
  const int cn = src.channels(), cols = src.cols, n = cols * cn;
  std::vector<const uint8_t*> rows(static_cast<size_t>(2 * half + 1));
  std::vector<uint8_t> hi(static_cast<size_t>(n + 2 * half * cn)), lo(hi.size());
  uint8_t* h = hi.data() + half * cn;
  uint8_t* l = lo.data() + half * cn;
  for (int r = r0; r < r1; ++r) {
    for (int t = 0; t <= 2 * half; ++t) {
      rows[static_cast<size_t>(t)] = src.ptr<uint8_t>(cv::borderInterpolate(r + t - half, src.rows, cv::BORDER_REFLECT_101));
    }
    kColumnSums[half](rows.data(), k.data(), n, h, l);
    // The border columns, reflected about the first and the last (reflect 101).
    for (int p = 1; p <= half; ++p) {
      const int left = cv::borderInterpolate(-p, cols, cv::BORDER_REFLECT_101) * cn;
      const int right = cv::borderInterpolate(cols - 1 + p, cols, cv::BORDER_REFLECT_101) * cn;
      for (int c = 0; c < cn; ++c) {
        h[-p * cn + c] = h[left + c];
        l[-p * cn + c] = l[left + c];
        h[(cols - 1 + p) * cn + c] = h[right + c];
        l[(cols - 1 + p) * cn + c] = l[right + c];
      }
    }
    kRowSums[half](hi.data(), lo.data(), k.data(), cn, n, dst.ptr<uint8_t>(r));
  }
}

bool SameAsOpenCv(const GaussianBlur8u& blur, double sigma) {
  cv::RNG rng(20261225);
  for (int channels : {1, 3}) {
    cv::Mat image(47, 61, CV_MAKETYPE(CV_8U, channels)), ours, theirs;
    rng.fill(image, cv::RNG::UNIFORM, 0, 256);
    blur.Apply(image, ours);
    cv::GaussianBlur(image, theirs, cv::Size(0, 0), sigma);
    if (cv::norm(ours, theirs, cv::NORM_INF) != 0) return false;
  }
  return true;
}

}  // namespace

GaussianBlur8u::GaussianBlur8u(double sigma, Use use) : sigma_(sigma) {
  VIDX_CHECK(sigma > 0) << "Gaussian sigma must be positive";
  if (use == Use::kWhenFaster && !WidestVectorClones()) return;
  half_kernel_ = ProbeHalfKernel(sigma);
  own_ = !half_kernel_.empty();
  if (own_ && !SameAsOpenCv(*this, sigma)) own_ = false;
}

void GaussianBlur8u::Apply(const cv::Mat& src, cv::Mat& dst) const {
  VIDX_CHECK(src.depth() == CV_8U) << "GaussianBlur8u needs 8-bit images";
  const int half = static_cast<int>(half_kernel_.size()) - 1;
  // OpenCV filters a view with the pixels around it, and tiny images with
  // special cases: those stay OpenCV's.
  if (!own_ || src.isSubmatrix() || src.rows <= 2 * half || src.cols <= 2 * half) {
    cv::GaussianBlur(src, dst, cv::Size(0, 0), sigma_);
    return;
  }
  if (src.data == dst.data) {
    const cv::Mat copy = src.clone();
    Filter(copy, dst);
  } else {
    Filter(src, dst);
  }
}

void GaussianBlur8u::Filter(const cv::Mat& src, cv::Mat& dst) const {
  dst.create(src.size(), src.type());
  // Rows are independent: in stripes on OpenCV's threads, as its own filter runs.
  cv::parallel_for_(
      cv::Range(0, src.rows),
      [&](const cv::Range& range) { FilterRows(src, dst, half_kernel_, range.start, range.end); },
      std::max(1.0, src.rows / 64.0));
}

}  // namespace vidx
