// What one track does in one place: visits of a zone and crossings of a line,
// read from its simplified path (core/track_path.h).
//
// Jitter is not counted: the track changes side only once its position is past
// the outline by the margin, and stays past it for the minimum time. A visit
// starts when the track has settled inside (or when it appears there) and ends
// when it has settled outside (or when it vanishes). A crossing is counted when
// the track settles on the line's other side and its path between the two sides
// touches the line (walking round a line's end is no crossing).
#pragma once

#include <cstdint>
#include <vector>

#include "analytics/place_geometry.h"
#include "core/status.h"
#include "core/track_path.h"

namespace vidx {

struct PlaceEventOptions {
  // Image zones: how far past the outline the foot point must be, in person
  // heights (the box height where the person is).
  double margin_person_h = 0.1;
  // Ground zones (units "m"): the same, in metres.
  double margin_m = 0.2;
  // How long the track must stay past the margin for the change to count, s.
  double min_time_s = 0.5;

  Status Validate() const;
};

struct ZoneVisit {
  double enter_ms = 0;
  double exit_ms = 0;
  bool appeared_inside = false;  // The track's first settled position was inside.
  bool vanished_inside = false;  // The track ended inside.
};

struct LineCrossing {
  double time_ms = 0;
  bool forward = true;  // Left to right (the line's first direction).
};

// The visits of `shape` (a zone) along `path`; `units` says whether the path's
// image or ground positions are compared. Ground positions missing from a
// point count as undecided.
std::vector<ZoneVisit> ZoneVisits(const PlaceShape& shape, PlaceUnits units, const std::vector<TrackPathPoint>& path,
                                  const PlaceEventOptions& options);
std::vector<LineCrossing> LineCrossings(const PlaceShape& shape, PlaceUnits units,
                                        const std::vector<TrackPathPoint>& path, const PlaceEventOptions& options);

}  // namespace vidx
