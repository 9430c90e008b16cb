// Geometry of a zone or line prepared for many queries: signed distances,
// distances from a path segment to the outline, and intersection tests.
#pragma once

#include <vector>

#include "analytics/zones_file.h"

namespace vidx {

class PlaceShape {
 public:
  explicit PlaceShape(const Place& place);

  const Place& place() const { return *place_; }
  // Zones: distance to the outline, positive inside. Lines: distance to the
  // line, positive on its right (the first direction ends there), with the
  // side of the nearest edge.
  double SignedDistance(double x, double y) const;
  // Distance from the segment a-b to the outline (0 when they touch); when
  // the segment's bounding box is apart from the outline's, the gap between
  // the boxes (a lower bound), which is all a margin test needs.
  double SegmentDistance(double ax, double ay, double bx, double by) const;
  // Whether the segment a-b touches the outline.
  bool SegmentTouches(double ax, double ay, double bx, double by) const;

 private:
  size_t NumEdges() const { return closed_ ? pts_.size() : pts_.size() - 1; }

  const Place* place_;
  std::vector<PlacePoint> pts_;
  bool closed_;
  double min_x_, min_y_, max_x_, max_y_;  // Bounding box of the outline.
};

}  // namespace vidx
