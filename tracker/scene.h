// Scene knowledge, thesis §3.4: where pedestrians may appear (entry zones) and
// which image regions to ignore (e.g. a tree in the wind), as image polygons.
//
// JSON text form (the caller reads the file):
//   {"entry_zones": [[[x, y], [x, y], [x, y], ...], ...],
//    "ignore":      [[[x, y], ...], ...]}
// Coordinates are image pixels. Both keys are optional; an empty list of entry
// zones means "pedestrians may appear anywhere".
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/status.h"

namespace vidx {

struct SceneKnowledge {
  std::vector<std::vector<cv::Point2d>> entry_zones;
  std::vector<std::vector<cv::Point2d>> ignore_regions;

  // Whether a pedestrian may be created with its foot point at (x, y).
  bool AllowsEntryAt(double x_px, double y_px) const;
  // CV_8UC1 mask of the given size, 255 inside ignore regions.
  cv::Mat IgnoreMask(cv::Size size) const;
  // The same knowledge in an image scaled by (kx, ky).
  SceneKnowledge Scaled(double kx, double ky) const;
};

// Parses the JSON text; errors name `source` and the offending field.
StatusOr<SceneKnowledge> ParseSceneJson(const std::string& json_text, const std::string& source);

}  // namespace vidx
