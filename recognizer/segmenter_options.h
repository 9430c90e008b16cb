// Options and labels of the track segmenter (recognizer/track_segmenter.h):
// the sliding window, the standing and unknown decisions, the kinematic
// gates, change points and still spans, and the segment rules.
#pragma once

#include <algorithm>

#include "core/options.h"
#include "core/status.h"

namespace vidx {

inline constexpr const char* kUnknownLabel = "unknown";
inline constexpr const char* kStandingLabel = "standing";
// Rejection distance for models that recommend none: just above the window
// distances of mocap-trained models on the composite scenes (1.2-2.1).
inline constexpr double kDefaultRejectDistance = 2.6;

struct SegmenterOptions {
  double window_s = 1.5;             // Sliding window length, s (about one action cycle, Table 4.1).
  double stride_s = 0.25;            // Time between window ends, s.
  double min_window_fraction = 0.6;  // A track shorter than a window is classified once if it spans this share of one.
  // Best distance (4.10) above this: `unknown` (rejection).
  double reject_distance =
      0;  // 0: the model's recommendation (ActionModel::reject_distance), else kDefaultRejectDistance.
  // Relative margin (d2 - d1) / d2 below this: `unknown` (ambiguous); 0 = off
  // (on the composite scenes an ambiguous window's nearest label is mostly right).
  double min_margin = 0.0;
  int hysteresis_windows = 2;  // A label change needs this many consecutive windows of the new label.
  // Shorter segments are absorbed by their neighbours, s: a 1.1-s run piece
  // at the start of a walk is flicker, but the shortest real segments (a
  // 1.4-s burst of running, a 1.5-s walk back) must survive.
  // Sweeps: docs/experiments/.
  double min_segment_s = 1.25;
  // `standing`: over the window's central standing_window_s, box speed below
  // standing_speed_h_s (person heights per s), mean feature-image value below
  // standing_energy and peak energy (the mean of each feature image's largest
  // standing_peak_share values: a waving hand lights only a few per cent of
  // the image) below standing_peak_energy.
  double standing_speed_h_s = 0.15;
  double standing_energy = 0.006;
  double standing_peak_share = 0.03;
  // Low enough that held bows and raised arms are not standing.
  // Sweeps: docs/experiments/.
  double standing_peak_energy = 0.01;
  double standing_window_s = 0.8;
  double height_window_s = 1.0;  // The feature box height is the median box height over this centred window, s.
  double max_fps_ratio = 1.5;    // Footage faster than this times the model's fps is sampled down.
  // A window slower than this times a label's slow (10th percentile) training
  // speed cannot be it; 0 = off. Low enough that a slow walk (0.2 person
  // heights per s) stays a walk rather than a walk-back, high enough that a
  // stroll is not a run (sweeps: docs/experiments/).
  double speed_gate = 0.4;
  // A window travelling slower than travel_gate times a label's fast (90th
  // percentile) training speed cannot be it; < 0 = the model's recommendation
  // (RecognizerOptions::travel_gate), 0 = off. The travel speed is the larger
  // of the box speed and, when the track has ground positions, the ground
  // speed in person heights of person_height_m: the image understates travel
  // in depth.
  double travel_gate = -1;
  double person_height_m = 1.7;       // Height of a person, m: ground speeds in person heights per s.
  double fast_speed_gate = 2.0;       // A window faster than this times a label's fast training speed ...
  double fast_speed_floor_h_s = 0.2;  // ... and faster than this (person heights per s) cannot be it.
  // Kinematic change points: where the box velocity over the next change_window_s
  // differs from that over the last change_window_s by at least change_speed_h_s
  // (person heights per s; a walker stopping, turning back or breaking into a
  // run), at most one per change_window_s. A window is cut at the change points
  // nearest its centre so that it sees one side only. 0 = off. Lower values
  // find spurious changes in a walker's sway, higher ones miss quick stops.
  // Sweeps: docs/experiments/.
  double change_speed_h_s = 0.8;
  double change_window_s = 0.5;
  // Still spans: where the box moves slower than still_speed_h_s (person
  // heights per s, over a centred standing_window_s) for at least still_min_s,
  // the person does one thing, and every window of the span takes the
  // span's label: `standing` when at least still_standing_share of its
  // windows are, else the commonest label of its other windows. A 1.5-s
  // window sees part of a gesture (a bow's bend, its held pose, its rise; a
  // wave's first raise of the arms); the span sees all of it. Spans longer
  // than still_max_s are cut into equal parts. 0 = off.
  // Sweeps: docs/experiments/.
  double still_speed_h_s = 0.2;
  double still_min_s = 1.0;
  double still_max_s = 8.0;
  double still_standing_share = 0.3;
  // A window travelling left is mirrored (direction.mirror_leftward) when it
  // travels the model's direction.min_travel_h (person heights) or moves
  // left at least this fast (person heights per s; 0 = the distance alone).
  // 0.17 is min_travel_h (0.5) over a 3-s training clip: a slow walker covers
  // too little in one window to pass the distance test but must be mirrored.
  double mirror_min_speed_h_s = 0.17;
  // Frames are scaled to this many lines (square pixels) before feature
  // images are cut, as the tracker's working_height; 0 = the video's own.
  // Feature images are a few dozen pixels high, so larger frames only cost.
  int working_height = 576;

  template <typename V>
  void VisitFields(V& v) {
    v.Field("window_s", window_s, "sliding window length, s (about one action cycle, thesis Table 4.1)",
            Range(0.1, 60.0));
    v.Field("working_height", working_height,
            "frames scaled to this many lines before feature images are cut, 0 = native", Range(0, 8640));
    v.Field("stride_s", stride_s, "time between consecutive windows, s", Range(0.01, window_s));
    v.Field("min_window_fraction", min_window_fraction,
            "a track shorter than one window is classified once if it covers this share of a window", Range(0.0, 1.0));
    v.Field("reject_distance", reject_distance,
            "best manifold distance (4.10) above which a window is unknown; 0 = the model's recommended one (2.6 if it "
            "has none)",
            Range(0.0, 4.0));
    v.Field("min_margin", min_margin, "relative margin (d2-d1)/d2 over the runner-up below which a window is unknown",
            Range(0.0, 1.0));
    v.Field("hysteresis_windows", hysteresis_windows, "consecutive windows of a new label needed to change label",
            Range(1, 100));
    v.Field("min_segment_s", min_segment_s, "shortest segment kept, s; shorter ones join their neighbours",
            Range(0.0, 3600.0));
    v.Field("standing_speed_h_s", standing_speed_h_s,
            "box speed in person heights per s below which (with low motion energy) a window's centre is standing",
            Range(0.0, 100.0));
    v.Field("standing_energy", standing_energy,
            "mean feature-image value below which (with low speed and peak energy) a window's centre is standing",
            Range(0.0, 1.0));
    v.Field("standing_peak_share", standing_peak_share,
            "share of a feature image's largest values whose mean is its peak energy, (0, 1]", Range(1e-6, 1.0));
    v.Field("standing_peak_energy", standing_peak_energy,
            "peak energy below which (with low speed and energy) a window is standing", Range(0.0, 1.0));
    v.Field("standing_window_s", standing_window_s, "standing is judged on this central part of each window, s",
            Range(0.0, window_s));
    v.Field("height_window_s", height_window_s,
            "the feature box height is the median box height over this centred window, s", Range(0.0, 60.0));
    v.Field("max_fps_ratio", max_fps_ratio,
            "footage faster than this times the model's training fps is sampled down to it", Range(1.0, 100.0));
    v.Field("speed_gate", speed_gate,
            "a window moving slower than this times a label's slow (10th percentile) training speed cannot have that "
            "label; 0 = off",
            Range(0.0, 10.0));
    v.Field("travel_gate", travel_gate,
            "a window travelling (box or ground speed) slower than this times a label's fast (90th percentile) "
            "training speed cannot have that label; < 0 = the model's recommendation, 0 = off",
            Range(-1.0, 1.0));
    v.Field("person_height_m", person_height_m,
            "a person's height, m: ground speeds of calibrated tracks in person heights per s", Range(0.1, 10.0));
    v.Field("fast_speed_gate", fast_speed_gate,
            "a window moving faster than this times a label's fast (90th percentile) training speed, and faster than "
            "fast_speed_floor_h_s, cannot have that label (a walker is not bowing); 0 = off",
            Range(0.0, 100.0));
    v.Field("fast_speed_floor_h_s", fast_speed_floor_h_s,
            "speed in person heights per s below which the fast speed gate never rules a label out", Range(0.0, 100.0));
    v.Field("change_speed_h_s", change_speed_h_s,
            "a change of box velocity (person heights per s) between the change_window_s before and after a point "
            "above which the point is a kinematic change point; windows are cut at change points; 0 = off",
            Range(0.0, 100.0));
    v.Field("change_window_s", change_window_s,
            "time on each side of a point over which the velocity change is measured, s; also the least time between "
            "change points",
            Range(0.04, 60.0));
    v.Field("still_speed_h_s", still_speed_h_s,
            "where the box moves slower than this (person heights per s) for at least still_min_s, all windows of the "
            "still span take its commonest label; 0 = off",
            Range(0.0, 100.0));
    v.Field("still_min_s", still_min_s, "shortest still span labelled as a whole, s", Range(0.0, 3600.0));
    v.Field("still_max_s", still_max_s, "longer still spans are cut into equal parts of at most this, s",
            Range(std::max(0.1, still_min_s), 3600.0));
    v.Field("still_standing_share", still_standing_share,
            "a still span is standing when at least this share of its windows are standing", Range(0.0, 1.0));
    v.Field("mirror_min_speed_h_s", mirror_min_speed_h_s,
            "a window travelling left at least this fast (person heights per s), or as far as the model's "
            "direction.min_travel_h, is mirrored; 0 = the distance alone",
            Range(0.0, 100.0));
  }
  Status Validate() const;
};

}  // namespace vidx
