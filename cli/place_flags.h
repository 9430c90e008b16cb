// Flags shared by the commands that ask questions in places (zones, lines,
// search --zone, heatmap): the zones file and the jitter rules.
#pragma once

#include <CLI/CLI.hpp>

#include "analytics/place_events.h"

namespace vidx {

inline void AddPlaceEventFlags(CLI::App* sub, PlaceEventOptions* o) {
  sub->add_option("--margin", o->margin_person_h,
                  "image zones: how far past an outline the foot point must be to count, in person heights")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 10.0));
  sub->add_option("--margin-m", o->margin_m, "ground zones (units \"m\"): the same, in metres")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  sub->add_option("--min-time", o->min_time_s, "how long a track must stay past the margin to count, seconds")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 3600.0));
}

}  // namespace vidx
