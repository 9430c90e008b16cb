#include "analytics/place_events.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace vidx {
namespace {

// Subdivision of a path segment near the outline: steps of at most this
// fraction of the margin, and at most this many per segment.
constexpr double kStepMarginFraction = 0.5;
constexpr int kMaxStepsPerSegment = 4096;

struct Position {
  bool known = false;
  double x = 0;
  double y = 0;
  double margin = 0;  // In the place's units, at this position.
};

Position PositionOf(const TrackPathPoint& p, PlaceUnits units, const PlaceEventOptions& o) {
  Position pos;
  if (units == PlaceUnits::kGroundM) {
    if (!p.world_x_m || !p.world_y_m) return pos;
    pos = {true, *p.world_x_m, *p.world_y_m, o.margin_m};
  } else {
    pos = {true, p.foot_x_px, p.foot_y_px, o.margin_person_h * std::max(1.0, p.height_px)};
  }
  return pos;
}

// The hysteresis over sides (+1, -1; 0 = within the margin or unknown): a side
// is settled once the samples have stayed on it for min_time.
class SideTracker {
 public:
  explicit SideTracker(double min_time_ms) : min_time_ms_(min_time_ms) {}

  // Returns the side newly settled at this sample (0 if none); the time it
  // was first reached is settled_since().
  int Feed(double t, int side) {
    if (side == 0) {
      pending_ = 0;
      return 0;
    }
    if (side == state_) {
      pending_ = 0;
      last_on_state_ms_ = t;
      return 0;
    }
    if (side != pending_) {
      pending_ = side;
      pending_since_ms_ = t;
    }
    if (t - pending_since_ms_ < min_time_ms_) return 0;
    previous_state_ = state_;
    previous_last_ms_ = last_on_state_ms_;
    state_ = side;
    pending_ = 0;
    last_on_state_ms_ = t;
    return side;
  }
  int state() const { return state_; }
  int previous_state() const { return previous_state_; }
  double settled_since() const { return pending_since_ms_; }
  // The last time the track was on its previous side (before the change).
  double previous_last_ms() const { return previous_last_ms_; }

 private:
  double min_time_ms_;
  int state_ = 0;
  int previous_state_ = 0;
  int pending_ = 0;
  double pending_since_ms_ = 0;
  double last_on_state_ms_ = 0;
  double previous_last_ms_ = 0;
};

// Walks the path, feeding the side at every path point and, where a segment
// comes within the margin of the outline, at steps along it. `on_settle` is
// called with each newly settled side.
template <typename OnSettle>
void WalkSides(const PlaceShape& shape, PlaceUnits units, const std::vector<TrackPathPoint>& path,
               const PlaceEventOptions& o, SideTracker* sides, OnSettle on_settle) {
  auto side_at = [&](const Position& p) {
    if (!p.known) return 0;
    const double d = shape.SignedDistance(p.x, p.y);
    return d >= p.margin ? 1 : (d <= -p.margin ? -1 : 0);
  };
  auto feed = [&](double t, int side) {
    if (sides->Feed(t, side) != 0) on_settle();
  };
  Position a = PositionOf(path.front(), units, o);
  feed(path.front().time_ms, side_at(a));
  for (size_t i = 1; i < path.size(); ++i) {
    const Position b = PositionOf(path[i], units, o);
    const double t0 = path[i - 1].time_ms, t1 = path[i].time_ms;
    const double margin = std::max(a.margin, b.margin);
    if (a.known && b.known && shape.SegmentDistance(a.x, a.y, b.x, b.y) < margin) {
      const double len = std::hypot(b.x - a.x, b.y - a.y);
      const double step = kStepMarginFraction * std::min(a.margin, b.margin);
      const int n = std::clamp(static_cast<int>(std::ceil(len / step)), 1, kMaxStepsPerSegment);
      for (int k = 1; k < n; ++k) {
        const TrackPathPoint p = InterpolatePath(path, t0 + (t1 - t0) * k / n);
        feed(p.time_ms, side_at(PositionOf(p, units, o)));
      }
    }
    feed(t1, side_at(b));
    a = b;
  }
}

// The options with margins above zero: a zero margin still needs a side, so
// that a point on the outline is undecided.
PlaceEventOptions WithPositiveMargins(PlaceEventOptions o) {
  o.margin_person_h = std::max(o.margin_person_h, 1e-6);
  o.margin_m = std::max(o.margin_m, 1e-6);
  return o;
}

}  // namespace

Status PlaceEventOptions::Validate() const {
  if (!(margin_person_h >= 0 && margin_person_h <= 10)) {
    return Status::InvalidArgument("--margin must be in [0, 10] person heights");
  }
  if (!(margin_m >= 0 && margin_m <= 100)) return Status::InvalidArgument("--margin-m must be in [0, 100] metres");
  if (!(min_time_s >= 0 && min_time_s <= 3600))
    return Status::InvalidArgument("--min-time must be in [0, 3600] seconds");
  return Status::Ok();
}

std::vector<ZoneVisit> ZoneVisits(const PlaceShape& shape, PlaceUnits units, const std::vector<TrackPathPoint>& path,
                                  const PlaceEventOptions& options) {
  std::vector<ZoneVisit> visits;
  if (path.empty()) return visits;
  const PlaceEventOptions o = WithPositiveMargins(options);
  SideTracker sides(1000.0 * o.min_time_s);
  std::optional<ZoneVisit> open;
  WalkSides(shape, units, path, o, &sides, [&] {
    if (sides.state() > 0) {
      open = ZoneVisit{sides.settled_since(), 0, sides.previous_state() == 0, false};
    } else if (open) {
      open->exit_ms = sides.settled_since();
      visits.push_back(*open);
      open.reset();
    }
  });
  if (open) {
    open->exit_ms = path.back().time_ms;
    open->vanished_inside = true;
    visits.push_back(*open);
  }
  return visits;
}

std::vector<LineCrossing> LineCrossings(const PlaceShape& shape, PlaceUnits units,
                                        const std::vector<TrackPathPoint>& path, const PlaceEventOptions& options) {
  std::vector<LineCrossing> crossings;
  if (path.empty()) return crossings;
  const PlaceEventOptions o = WithPositiveMargins(options);
  SideTracker sides(1000.0 * o.min_time_s);
  WalkSides(shape, units, path, o, &sides, [&] {
    if (sides.previous_state() == 0) return;
    // Did the path between the two sides touch the line?
    const double from = sides.previous_last_ms(), to = sides.settled_since();
    std::vector<TrackPathPoint> stretch = {InterpolatePath(path, from)};
    for (const TrackPathPoint& p : path) {
      if (p.time_ms > from && p.time_ms < to) stretch.push_back(p);
    }
    stretch.push_back(InterpolatePath(path, to));
    for (size_t i = 1; i < stretch.size(); ++i) {
      const Position a = PositionOf(stretch[i - 1], units, o), b = PositionOf(stretch[i], units, o);
      if (a.known && b.known && shape.SegmentTouches(a.x, a.y, b.x, b.y)) {
        crossings.push_back({to, sides.state() > 0});
        return;
      }
    }
  });
  return crossings;
}

}  // namespace vidx
