#include "tracker/blob_extractor.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include <opencv2/imgproc.hpp>

#include "core/check.h"

namespace vidx {

namespace {

// The labels of `mask`'s components into `component` (CV_32SC1, mask size),
// with cv::connectedComponents run only on the foreground's bounding box: its
// pixels are labelled in the same order as in the whole frame (raster order,
// in OpenCV's 2 x 2 blocks for 8-connectivity, so the box starts on an even
// row and column), and everything around it is background. Returns the
// number of labels (background included) and the box.
int LabelComponents(const cv::Mat& mask, int connectivity, cv::Mat& component, cv::Rect* box) {
  component.create(mask.size(), CV_32SC1);
  cv::Rect b = cv::boundingRect(mask);
  if (b.empty()) {
    component.setTo(0);
    *box = b;
    return 1;
  }
  const int x0 = b.x & ~1, y0 = b.y & ~1;
  b = cv::Rect(x0, y0, b.br().x - x0, b.br().y - y0);
  component.rowRange(0, b.y).setTo(0);
  component.rowRange(b.br().y, mask.rows).setTo(0);
  component(cv::Rect(0, b.y, b.x, b.height)).setTo(0);
  component(cv::Rect(b.br().x, b.y, mask.cols - b.br().x, b.height)).setTo(0);
  cv::Mat inside = component(b);
  *box = b;
  return cv::connectedComponents(mask(b), inside, connectivity, CV_32S);
}

}  // namespace

std::vector<Blob> ExtractBlobs(const cv::Mat& mask, const BlobParams& params, cv::Mat* labels) {
  VIDX_CHECK(mask.type() == CV_8UC1) << "blob mask must be CV_8UC1";
  // §3.2.1 uses border following; OpenCV's raster-scan labelling gives the same
  // components (and also fills holes into the area, which §3.2.1 deems harmless).
  // The statistics are gathered in one pass here: OpenCV's WithStats variant is
  // several times slower on 768 x 576 frames.
  cv::Mat local;
  cv::Mat& component = labels != nullptr ? *labels : local;
  cv::Rect box;
  const int n = LabelComponents(mask, params.options.connectivity, component, &box);
  struct Stats {
    int64_t area = 0;
    int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
    double sum_x = 0, sum_y = 0;
  };
  std::vector<Stats> stats(static_cast<size_t>(n));
  // Foreground pixels are few: runs of eight background pixels of the mask
  // are skipped at once (the labels are non-zero exactly where the mask is).
  // A run of foreground pixels in a row is one component (neighbours in a row
  // are connected): it is added whole. The sums are of integers, exact in
  // double, so they do not depend on the order of the additions.
  for (int r = box.y; r < box.br().y; ++r) {
    const int* row = component.ptr<int>(r);
    const uchar* foreground = mask.ptr<uchar>(r);
    for (int c = box.x; c < box.br().x; ++c) {
      if (c + 8 <= box.br().x && ((c - box.x) & 7) == 0) {
        uint64_t eight;
        std::memcpy(&eight, foreground + c, sizeof(eight));
        if (eight == 0) {
          c += 7;
          continue;
        }
      }
      if (foreground[c] == 0) continue;
      const int first = c;
      while (c + 1 < box.br().x && foreground[c + 1] != 0) ++c;
      const int64_t length = c - first + 1;
      Stats& s = stats[static_cast<size_t>(row[first])];
      s.area += length;
      s.x0 = std::min(s.x0, first);
      s.x1 = std::max(s.x1, c);
      s.y0 = std::min(s.y0, r);
      s.y1 = std::max(s.y1, r);
      s.sum_x += static_cast<double>((first + c) * length / 2);
      s.sum_y += static_cast<double>(r * length);
    }
  }
  std::vector<Blob> blobs;
  for (int label = 1; label < n; ++label) {
    const Stats& s = stats[static_cast<size_t>(label)];
    if (s.area < params.min_area_px) continue;  // §3.1: small clusters are totally removed.
    Blob blob;
    blob.label = label;
    blob.area_px = static_cast<double>(s.area);
    blob.box = BoxPx{static_cast<double>(s.x0), static_cast<double>(s.y0), static_cast<double>(s.x1 - s.x0 + 1),
                     static_cast<double>(s.y1 - s.y0 + 1)};
    blob.density = blob.area_px / blob.box.Area();  // D(b) = A(b) / bounding box area.
    blob.centroid_x = s.sum_x / blob.area_px;
    blob.centroid_y = s.sum_y / blob.area_px;
    blob.index = static_cast<int>(blobs.size());
    // Its own pixels over its box (other components' pixels inside it are not
    // its), smoothed (BlobOptions::pixel_blur_fraction), then integrated.
    const cv::Rect rect(s.x0, s.y0, s.x1 - s.x0 + 1, s.y1 - s.y0 + 1);
    cv::Mat own;
    cv::compare(component(rect), label, own, cv::CMP_EQ);
    own.convertTo(own, CV_64F, 1.0 / 255.0);
    const double half = 0.5 * params.options.pixel_blur_fraction * std::min(rect.width, rect.height);
    const int side = 2 * static_cast<int>(std::lround(half)) + 1;  // Odd, centred.
    if (side > 1) cv::blur(own, own, cv::Size(side, side), cv::Point(-1, -1), cv::BORDER_CONSTANT);
    cv::integral(own, blob.pixel_integral, CV_64F);
    blobs.push_back(blob);
  }
  return blobs;
}

double Blob::AreaIn(const BoxPx& r, bool by_density) const {
  if (by_density || pixel_integral.empty()) return IntersectionArea(r, box) * density;
  // Box-local corners, clamped to the box.
  const double u0 = std::clamp(r.x - box.x, 0.0, box.w), u1 = std::clamp(r.Right() - box.x, 0.0, box.w);
  const double v0 = std::clamp(r.y - box.y, 0.0, box.h), v1 = std::clamp(r.Bottom() - box.y, 0.0, box.h);
  if (u1 <= u0 || v1 <= v0) return 0;
  // The integral image interpolated bilinearly between its grid points.
  auto at = [&](double u, double v) {
    const int c = std::min(static_cast<int>(u), pixel_integral.cols - 2);
    const int row = std::min(static_cast<int>(v), pixel_integral.rows - 2);
    const double fu = u - c, fv = v - row;
    const double* top = pixel_integral.ptr<double>(row);
    const double* bottom = pixel_integral.ptr<double>(row + 1);
    return (1 - fv) * ((1 - fu) * top[c] + fu * top[c + 1]) + fv * ((1 - fu) * bottom[c] + fu * bottom[c + 1]);
  };
  return at(u1, v1) - at(u0, v1) - at(u1, v0) + at(u0, v0);
}

Silhouette MeasureSilhouette(const cv::Mat& labels, const Blob& blob, double trim) {
  const cv::Rect r = cv::Rect(static_cast<int>(blob.box.x), static_cast<int>(blob.box.y), static_cast<int>(blob.box.w),
                              static_cast<int>(blob.box.h)) &
                     cv::Rect(0, 0, labels.cols, labels.rows);
  std::vector<int> counts(static_cast<size_t>(r.height), 0);
  double n = 0, sx = 0, sy = 0, sxy = 0, syy = 0;
  for (int y = 0; y < r.height; ++y) {
    const int* row = labels.ptr<int>(r.y + y) + r.x;
    for (int x = 0; x < r.width; ++x) {
      if (row[x] != blob.label) continue;
      ++counts[static_cast<size_t>(y)];
      sx += x;
      sxy += static_cast<double>(x) * y;
    }
    const double c = counts[static_cast<size_t>(y)];
    n += c;
    sy += c * y;
    syy += c * y * y;
  }
  Silhouette out{blob.box.y, blob.box.Bottom(), 0};
  if (n == 0) return out;
  const double var_y = syy / n - (sy / n) * (sy / n);
  if (var_y > 0) out.lean = (sxy / n - (sx / n) * (sy / n)) / var_y;
  if (trim <= 0) return out;
  // The row where the running count reaches `target`, with the fraction of that row it needs.
  auto row_at = [&](double target) {
    double before = 0;
    for (int y = 0; y < r.height; ++y) {
      const double c = counts[static_cast<size_t>(y)];
      if (c > 0 && before + c >= target) return r.y + y + (target - before) / c;
      before += c;
    }
    return static_cast<double>(r.y + r.height);
  };
  out.head = row_at(trim * n);
  out.foot = row_at((1 - trim) * n);
  return out;
}

}  // namespace vidx
