// A track's path reduced to the points that matter for questions asked in
// places (zones, lines, heatmaps): the foot point, the person's image height
// and the ground position, kept where linear interpolation in time would
// otherwise miss the true position by more than a tolerance. A person walking
// straight at a steady pace keeps a few points per stretch, a person standing
// still keeps two, so the paths of 1,000 hours fit in memory and are read in
// seconds where the per-frame points would take minutes.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/status.h"
#include "core/types.h"

namespace vidx {

struct TrackPathPoint {
  double time_ms = 0;    // Presentation time of the frame.
  double foot_x_px = 0;  // Bottom centre of the box, image px.
  double foot_y_px = 0;
  double height_px = 0;             // Box height, image px.
  double speed = 0;                 // m/s when the track has ground positions, else px/s.
  std::optional<double> world_x_m;  // Ground position (calibrated or estimated camera).
  std::optional<double> world_y_m;
};

struct TrackPathOptions {
  // Largest distance between a dropped point and the path interpolated in time
  // through the kept ones, in person heights (the box height at that point).
  double tolerance_person_h = 0.03;
};

// The path points of `track` (every point when it has at most two), ordered
// by time. Synchronised-distance Douglas-Peucker over (time, foot point, height).
std::vector<TrackPathPoint> SimplifyTrackPath(const Track& track, const TrackPathOptions& options = {});

// The path at `time_ms`, linearly interpolated between the neighbouring points
// (clamped to the ends). `points` must not be empty.
TrackPathPoint InterpolatePath(const std::vector<TrackPathPoint>& points, double time_ms);

// The stored form of a path: little-endian records of float32 time offset from
// the first point (ms), foot x, foot y, height, speed, world x, world y (NaN when
// absent), after a float64 start time. DecodeTrackPath checks the size and that
// every value is finite where it must be.
std::string EncodeTrackPath(const std::vector<TrackPathPoint>& points);
StatusOr<std::vector<TrackPathPoint>> DecodeTrackPath(const std::string& bytes);

}  // namespace vidx
