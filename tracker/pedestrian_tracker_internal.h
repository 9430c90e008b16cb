// Helpers shared by the parts of PedestrianTracker (pedestrian_tracker.cc,
// pedestrian_relaxation.cc, pedestrian_appearance.cc).
#pragma once

#include <opencv2/core.hpp>

#include "core/types.h"

namespace vidx {
namespace pedestrian_internal {

// Whether (x, y) lies in the box (right and bottom edges excluded).
inline bool Contains(const BoxPx& b, double x, double y) {
  return x >= b.x && x < b.Right() && y >= b.y && y < b.Bottom();
}

// Share of the box inside the image.
inline double InsideFraction(const BoxPx& box, cv::Size size) {
  if (box.Area() <= 0) return 0;
  const BoxPx image{0, 0, static_cast<double>(size.width), static_cast<double>(size.height)};
  return IntersectionArea(box, image) / box.Area();
}

}  // namespace pedestrian_internal
}  // namespace vidx
