// Options of every tracker level, nested as TrackerOptions. Every field has
// a default (from the thesis where it gives one), a unit in its name and a doc
// string used by `vidx index --help`. Validate() names the bad field.
#pragma once

#include <string>

#include "core/status.h"

namespace vidx {

// Image level, thesis §3.1.
struct BackgroundOptions {
  int training_frames = 50;  // Frames that make up the background training period.

  template <typename V>
  void VisitFields(V& v) {
    v.Field("training_frames", training_frames, "frames in the background training period (§3.1)");
  }
  Status Validate() const;
};

struct TrackerOptions {
  BackgroundOptions background;
  int min_track_frames = 5;  // Tracks seen in fewer frames are dropped at Finish().

  template <typename V>
  void VisitFields(V& v) {
    v.Group("background", background);
    v.Field("min_track_frames", min_track_frames, "tracks seen in fewer frames are dropped");
  }
  Status Validate() const;
};

}  // namespace vidx
