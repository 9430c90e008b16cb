// From classified windows to action segments: still spans labelled as a
// whole, hysteresis, each window owning the points up to its neighbours, and
// a minimum segment duration. Pure functions; no I/O.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/types.h"
#include "recognizer/classifier.h"
#include "recognizer/segmenter_options.h"
#include "recognizer/track_kinematics.h"

namespace vidx {

// One classified window of a track.
struct WindowResult {
  int64_t first_frame = 0;  // Video frame indices, inclusive.
  int64_t last_frame = 0;
  int first_point = 0;  // Indices into the track's points.
  int last_point = 0;
  std::string label;    // Model label, kUnknownLabel or kStandingLabel.
  std::string nearest;  // The model's nearest label (also for unknown/standing windows).
  double distance = 0;  // Best distance (4.10); 0 for standing windows.
  double margin = 0;    // d2 - d1.
  double score = 0;     // Confidence in [0, 1]: (d2 - d1) / d2, or 1 - peak_energy / standing_peak_energy.
  double energy = 0;    // Mean feature-image value.
  double peak_energy =
      0;  // Over the central standing_window_s: mean of each feature image's largest standing_peak_share values.
  double centre_speed_h_s = 0;  // Box speed over the central standing_window_s, person heights per s.
  double speed_h_s = 0;         // Box speed, person heights per s.
  double travel_h_s = 0;  // The larger of speed_h_s and the ground speed (calibrated tracks), person heights per s.
  double travel_h = 0;    // Net horizontal travel over the window, person heights (+ = right).
  bool mirrored = false;  // The window was mirrored (travel to the left).
  std::vector<RankedLabel> candidates;  // Model labels that pass the kinematic gates, nearest first.
};

// Relabels the windows whose centre point lies in a still span (exposed for
// tests; window centre times from `track`): all `standing` when at least
// still_standing_share of them are standing, else all the commonest label of
// the others (ties: the higher mean score); each window's score becomes the
// share of the span's windows that had that label. A run of standing windows
// that owns at least still_min_s beside a part of at least still_min_s that
// is not (a person who stands, then waves) splits the span: the run stays
// standing and each side is judged alone. Windows that own less than
// still_min_s in all (as in SegmentsFromWindows: up to the midpoints with
// their neighbours) are left as they are. Windows are in time order.
void LabelStillSpans(const Track& track, const std::vector<StillSpan>& spans, const SegmenterOptions& options,
                     std::vector<WindowResult>* windows);

// Labels and windows into segments (exposed for tests): window labels are
// smoothed with hysteresis, each window owns the points between the
// midpoints of its neighbours' centres (the first and last reach the track's
// ends), runs of one label merge, and segments shorter than min_segment_s
// join the neighbour with the higher score.
std::vector<ActionSegment> SegmentsFromWindows(const Track& track, const std::vector<WindowResult>& windows,
                                               const SegmenterOptions& options);

}  // namespace vidx
