// The kinematics of a pedestrian track that the segmenter cuts and groups its
// windows by: kinematic change points (a stop, a turn, a break into a run)
// and still spans (the person stays in place). Pure functions of the track's
// boxes and times; no I/O.
#pragma once

#include <vector>

#include "core/types.h"

namespace vidx {

// Kinematic change points of a track (exposed for tests): the indices of the
// points where the velocity of the box's bottom centre over the next
// `window_s` differs from that over the last `window_s` by at least
// `min_change_h_s` person heights per s (`heights`: per point, px), local
// maxima at least `window_s` apart. Points within 80% of window_s of either
// end of the track are never change points.
std::vector<int> KinematicChangePoints(const Track& track, const std::vector<double>& heights, double window_s,
                                       double min_change_h_s);

// A still span of a track: its points first_point..last_point, inclusive.
struct StillSpan {
  int first_point = 0;
  int last_point = 0;
};

// The still spans of a track (exposed for tests): maximal runs of points
// whose box (bottom centre) moves slower than max_speed_h_s person heights
// per s (`heights`: per point, px) over a centred window of speed_window_s,
// lasting at least min_s; runs longer than max_s are cut into the fewest
// equal parts of at most max_s. None when max_speed_h_s is 0.
std::vector<StillSpan> FindStillSpans(const Track& track, const std::vector<double>& heights, double speed_window_s,
                                      double max_speed_h_s, double min_s, double max_s);

}  // namespace vidx
