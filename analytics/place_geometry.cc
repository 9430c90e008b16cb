#include "analytics/place_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vidx {
namespace {

double Cross(double ax, double ay, double bx, double by) { return ax * by - ay * bx; }

double PointSegmentDistance(double px, double py, const PlacePoint& a, const PlacePoint& b) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? ((px - a.x) * dx + (py - a.y) * dy) / len2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(px - (a.x + t * dx), py - (a.y + t * dy));
}

bool SegmentsIntersect(const PlacePoint& p1, const PlacePoint& p2, const PlacePoint& q1, const PlacePoint& q2) {
  const double d1 = Cross(q2.x - q1.x, q2.y - q1.y, p1.x - q1.x, p1.y - q1.y);
  const double d2 = Cross(q2.x - q1.x, q2.y - q1.y, p2.x - q1.x, p2.y - q1.y);
  const double d3 = Cross(p2.x - p1.x, p2.y - p1.y, q1.x - p1.x, q1.y - p1.y);
  const double d4 = Cross(p2.x - p1.x, p2.y - p1.y, q2.x - p1.x, q2.y - p1.y);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  // Touching or collinear: an end point on the other segment.
  auto on = [](const PlacePoint& a, const PlacePoint& b, const PlacePoint& p) {
    return PointSegmentDistance(p.x, p.y, a, b) <= 1e-12;
  };
  return on(q1, q2, p1) || on(q1, q2, p2) || on(p1, p2, q1) || on(p1, p2, q2);
}

}  // namespace

PlaceShape::PlaceShape(const Place& place) : place_(&place), pts_(place.points), closed_(!place.is_line) {
  min_x_ = min_y_ = std::numeric_limits<double>::infinity();
  max_x_ = max_y_ = -std::numeric_limits<double>::infinity();
  for (const PlacePoint& p : pts_) {
    min_x_ = std::min(min_x_, p.x);
    min_y_ = std::min(min_y_, p.y);
    max_x_ = std::max(max_x_, p.x);
    max_y_ = std::max(max_y_, p.y);
  }
}

double PlaceShape::SignedDistance(double x, double y) const {
  double best = std::numeric_limits<double>::infinity();
  size_t best_edge = 0;
  bool inside = false;
  for (size_t i = 0; i < NumEdges(); ++i) {
    const PlacePoint& a = pts_[i];
    const PlacePoint& b = pts_[(i + 1) % pts_.size()];
    const double d = PointSegmentDistance(x, y, a, b);
    if (d < best) {
      best = d;
      best_edge = i;
    }
    // Crossing number (a ray to +x).
    if (closed_ && ((a.y > y) != (b.y > y)) && x < a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y)) inside = !inside;
  }
  if (closed_) return inside ? best : -best;
  const PlacePoint& a = pts_[best_edge];
  const PlacePoint& b = pts_[best_edge + 1];
  return Cross(b.x - a.x, b.y - a.y, x - a.x, y - a.y) >= 0 ? best : -best;
}

double PlaceShape::SegmentDistance(double ax, double ay, double bx, double by) const {
  // Quick answer when the segment's box is far from the outline's box.
  const double gap_x = std::max({0.0, min_x_ - std::max(ax, bx), std::min(ax, bx) - max_x_});
  const double gap_y = std::max({0.0, min_y_ - std::max(ay, by), std::min(ay, by) - max_y_});
  const double box_gap = std::hypot(gap_x, gap_y);
  if (box_gap > 0) return box_gap;  // A lower bound, which is all callers need.
  const PlacePoint p{ax, ay}, q{bx, by};
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < NumEdges(); ++i) {
    const PlacePoint& a = pts_[i];
    const PlacePoint& b = pts_[(i + 1) % pts_.size()];
    if (SegmentsIntersect(p, q, a, b)) return 0;
    best = std::min({best, PointSegmentDistance(p.x, p.y, a, b), PointSegmentDistance(q.x, q.y, a, b),
                     PointSegmentDistance(a.x, a.y, p, q), PointSegmentDistance(b.x, b.y, p, q)});
  }
  return best;
}

bool PlaceShape::SegmentTouches(double ax, double ay, double bx, double by) const {
  return SegmentDistance(ax, ay, bx, by) <= 0;
}

}  // namespace vidx
