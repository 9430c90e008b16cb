// Blob extraction, thesis §3.2.1: connected components of the difference image
// with their area, bounding box and density. Velocity and age are filled in by
// the blob graph (§3.2.2), which knows the previous frame.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "core/types.h"
#include "tracker/tracker_params.h"

namespace vidx {

struct Blob {
  int index = 0;          // Position in the frame's blob vector.
  int label = 0;          // Its component id in the label image (ExtractBlobs' `labels`).
  double area_px = 0;     // A(b): number of foreground pixels.
  BoxPx box;              // Smallest rectangle around the blob, px (x, y = top-left pixel).
  double density = 0;     // D(b) = A(b) / box area, in (0, 1].
  double centroid_x = 0;  // Mean pixel position, px.
  double centroid_y = 0;
  double velocity_x = 0;  // V(b), px/s (set by the blob graph).
  double velocity_y = 0;
  double age_ms = 0;   // Time the blob has been tracked, ms (set by the blob graph).
  int age_frames = 0;  // Frames the blob has been tracked before this one.
  // Integral image (CV_64FC1, (box.h + 1) x (box.w + 1)) of the blob's own
  // pixels over its box, smoothed by BlobOptions::pixel_blur_fraction: entry (r, c)
  // sums them over the box's first r rows and c columns. Set by ExtractBlobs;
  // empty on blobs made by hand.
  cv::Mat pixel_integral;

  // The blob's foreground area inside `r`, px^2. On its own pixels when
  // pixel_integral is set and `by_density` is false (bilinear between pixel
  // corners, so it is continuous in r), else |r ∩ BB(b)| x D(b) as in
  // §3.3.2.3, which spreads the blob's pixels evenly over its box.
  double AreaIn(const BoxPx& r, bool by_density = false) const;
};

// Extracts blobs from a CV_8UC1 mask (non-zero = foreground). Components with
// fewer than params.min_area_px pixels are dropped. Blobs are ordered by their
// first pixel in raster order (top row first, then left), velocity and age 0.
// When `labels` is non-null it receives the CV_32SC1 component image: 0 for
// background, a component id elsewhere (Blob::label; removed small clusters
// keep ids that no Blob has).
std::vector<Blob> ExtractBlobs(const cv::Mat& mask, const BlobParams& params, cv::Mat* labels = nullptr);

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
