// A blob's silhouette as self-calibration reads it: head and foot rows and
// the lean of the body's axis.
#pragma once
#include <opencv2/core.hpp>

#include "tracker/blob_extractor.h"

namespace vidx {

// What self-calibration measures of a blob's silhouette (its pixels in
// `labels`, as from ExtractBlobs): the head and foot rows, with a `trim`
// fraction of the pixels above the head row and as many below the foot row,
// interpolated within a row (the box's top and bottom when trim is 0); and
// the lean of its vertical axis, the slope dx/dy of x regressed on y over its
// pixels (a person's vertical points at the vertical vanishing point).
struct Silhouette {
  double head = 0;
  double foot = 0;
  double lean = 0;
};
Silhouette MeasureSilhouette(const cv::Mat& labels, const Blob& blob, double trim);

}  // namespace vidx
