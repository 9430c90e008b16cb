#include "tracker/silhouette.h"

#include <vector>

namespace vidx {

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
