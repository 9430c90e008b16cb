#include "tracker/blob_extractor.h"

#include <opencv2/imgproc.hpp>

#include "core/check.h"

namespace vidx {

std::vector<Blob> ExtractBlobs(const cv::Mat& mask, const BlobOptions& options, cv::Mat* labels) {
  VIDX_CHECK(mask.type() == CV_8UC1) << "blob mask must be CV_8UC1";
  // §3.2.1 uses border following; OpenCV's raster-scan labelling gives the same
  // components (and also fills holes into the area, which §3.2.1 deems harmless).
  cv::Mat component_labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, component_labels, stats, centroids,
                                                 options.connectivity, CV_32S);
  std::vector<Blob> blobs;
  std::vector<int> new_index(static_cast<size_t>(n), -1);
  for (int label = 1; label < n; ++label) {
    const int area = stats.at<int>(label, cv::CC_STAT_AREA);
    if (area < options.min_area_px) continue;  // §3.1: small clusters are totally removed.
    Blob blob;
    blob.area_px = area;
    blob.box = BoxPx{static_cast<double>(stats.at<int>(label, cv::CC_STAT_LEFT)),
                     static_cast<double>(stats.at<int>(label, cv::CC_STAT_TOP)),
                     static_cast<double>(stats.at<int>(label, cv::CC_STAT_WIDTH)),
                     static_cast<double>(stats.at<int>(label, cv::CC_STAT_HEIGHT))};
    blob.density = blob.area_px / blob.box.Area();  // D(b) = A(b) / bounding box area.
    blob.centroid_x = centroids.at<double>(label, 0);
    blob.centroid_y = centroids.at<double>(label, 1);
    new_index[static_cast<size_t>(label)] = static_cast<int>(blobs.size());
    blob.index = static_cast<int>(blobs.size());
    blobs.push_back(blob);
  }
  if (labels != nullptr) {
    labels->create(mask.size(), CV_32SC1);
    for (int r = 0; r < mask.rows; ++r) {
      const int* in = component_labels.ptr<int>(r);
      int* out = labels->ptr<int>(r);
      for (int c = 0; c < mask.cols; ++c) out[c] = new_index[static_cast<size_t>(in[c])] + 1;
    }
  }
  return blobs;
}

}  // namespace vidx
