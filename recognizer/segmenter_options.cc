#include "recognizer/segmenter_options.h"

#include <algorithm>

#include "core/options.h"

namespace vidx {

Status SegmenterOptions::Validate() const {
  VIDX_RETURN_IF_ERROR(CheckRange("window_s", window_s, 0.1, 60.0));
  VIDX_RETURN_IF_ERROR(CheckRange("stride_s", stride_s, 0.01, window_s));
  VIDX_RETURN_IF_ERROR(CheckRange("min_window_fraction", min_window_fraction, 0.0, 1.0));
  VIDX_RETURN_IF_ERROR(CheckRange("reject_distance", reject_distance, 0.0, 4.0));
  VIDX_RETURN_IF_ERROR(CheckRange("min_margin", min_margin, 0.0, 1.0));
  VIDX_RETURN_IF_ERROR(CheckRange("hysteresis_windows", hysteresis_windows, 1, 100));
  VIDX_RETURN_IF_ERROR(CheckRange("min_segment_s", min_segment_s, 0.0, 3600.0));
  VIDX_RETURN_IF_ERROR(CheckRange("standing_speed_h_s", standing_speed_h_s, 0.0, 100.0));
  VIDX_RETURN_IF_ERROR(CheckRange("standing_energy", standing_energy, 0.0, 1.0));
  VIDX_RETURN_IF_ERROR(CheckRange("standing_peak_share", standing_peak_share, 1e-6, 1.0));
  VIDX_RETURN_IF_ERROR(CheckRange("standing_peak_energy", standing_peak_energy, 0.0, 1.0));
  VIDX_RETURN_IF_ERROR(CheckRange("standing_window_s", standing_window_s, 0.0, window_s));
  VIDX_RETURN_IF_ERROR(CheckRange("height_window_s", height_window_s, 0.0, 60.0));
  VIDX_RETURN_IF_ERROR(CheckRange("max_fps_ratio", max_fps_ratio, 1.0, 100.0));
  VIDX_RETURN_IF_ERROR(CheckRange("speed_gate", speed_gate, 0.0, 10.0));
  VIDX_RETURN_IF_ERROR(CheckRange("fast_speed_gate", fast_speed_gate, 0.0, 100.0));
  VIDX_RETURN_IF_ERROR(CheckRange("travel_gate", travel_gate, -1.0, 1.0));
  VIDX_RETURN_IF_ERROR(CheckRange("person_height_m", person_height_m, 0.1, 10.0));
  VIDX_RETURN_IF_ERROR(CheckRange("fast_speed_floor_h_s", fast_speed_floor_h_s, 0.0, 100.0));
  VIDX_RETURN_IF_ERROR(CheckRange("change_speed_h_s", change_speed_h_s, 0.0, 100.0));
  VIDX_RETURN_IF_ERROR(CheckRange("change_window_s", change_window_s, 0.04, 60.0));
  VIDX_RETURN_IF_ERROR(CheckRange("still_speed_h_s", still_speed_h_s, 0.0, 100.0));
  VIDX_RETURN_IF_ERROR(CheckRange("still_min_s", still_min_s, 0.0, 3600.0));
  VIDX_RETURN_IF_ERROR(CheckRange("still_max_s", still_max_s, std::max(0.1, still_min_s), 3600.0));
  VIDX_RETURN_IF_ERROR(CheckRange("still_standing_share", still_standing_share, 0.0, 1.0));
  VIDX_RETURN_IF_ERROR(CheckRange("mirror_min_speed_h_s", mirror_min_speed_h_s, 0.0, 100.0));
  return Status::Ok();
}

}  // namespace vidx
