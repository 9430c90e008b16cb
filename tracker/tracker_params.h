// The tracker's parameters for one video, in the pixels and frames of its
// working frame. Users set TrackerOptions (tracker_options.h) in seconds,
// metres and person-relative sizes; ResolveTrackerParams turns them into these
// once the working size and the frame interval are known, so that the levels
// of the tracker work with plain pixel and frame quantities. Each Params
// struct holds its options as they are and adds the quantities derived from
// them; a derived field means what the option of the same stem means (see
// tracker_options.h).
#pragma once

#include <string>

#include "tracker/tracker_options.h"

namespace vidx {

// Image level, §3.1.
struct BackgroundParams {
  BackgroundOptions options;
  int mog2_history_frames = 500;
  double blur_sigma_px = 1.0;           // 0 = no low-pass filter.
  int morphology_kernel_px = 3;         // Odd side, or <= 1 for none.
  double update_rate = 0.005;           // Per frame, at background pixels.
  double foreground_update_rate = 0.0;  // Per frame, at foreground pixels.
  int ghost_min_age_frames = 10;        // 0 = no ghost test.
  double ghost_max_speed_px_s = 10.0;
};

// Blob extraction, §3.2.1.
struct BlobParams {
  BlobOptions options;
  int min_area_px = 60;
};

// Pedestrian level, §3.3.
struct PedestrianParams {
  PedestrianOptions options;
  double fixed_width_px = 32;
  double fixed_height_px = 80;
  double acceleration_variance_px = 1000;  // (px/s^2)^2.
  double measurement_sigma_px = 3.0;
  int relaxation_start_step_px = 64;
  int relaxation_end_step_px = 1;
  double reacquire_growth_px_per_s = 20;
  int min_blob_age_frames = 4;
  int duplicate_frames = 5;
  double duplicate_max_speed_px_s = 100;
  double appearance_rate = 0.1;  // Per cycle.
  int appearance_min_frames = 20;
  int appearance_change_frames = 10;
  double size_adaptation_rate = 0.1;  // Per cycle.
  double max_absence_ms = 2000;
  double initial_position_sigma_px = 5;
  double initial_velocity_sigma_px = 40;  // px/s.
};

// What the options are resolved against.
struct WorkingScale {
  int height_px = 576;            // Working frame height.
  double frame_interval_s = 0.1;  // Nominal time between frames (> 0).
  // Image height of a person, px: the unit of person-relative sizes.
  double PersonHeightPx(const PedestrianOptions& o) const { return o.person_height_frame_h * height_px; }
};

struct TrackerParams {
  BackgroundParams background;
  BlobParams blob;
  PedestrianParams pedestrian;
  int min_track_frames = 5;
  double camera_focal_px = 800;  // For CameraOptions (height_m > 0).
};

// Frames in `seconds` at `interval_s`, at least `min_frames`.
int FramesIn(double seconds, double interval_s, int min_frames = 1);

// Resolves validated options (TrackerOptions::Validate) for one working scale.
TrackerParams ResolveTrackerParams(const TrackerOptions& options, const WorkingScale& scale);

}  // namespace vidx
