// The tracker's parameters for one video, in the pixels and frames of its
// working frame. Users set TrackerOptions (tracker_options.h) in seconds,
// metres and person-relative sizes; ResolveTrackerParams turns them into these
// once the working size and the frame interval are known, so that the levels
// of the tracker work with plain pixel and frame quantities. Each field means
// what the option of the same stem means (see tracker_options.h).
#pragma once

#include <string>

#include "tracker/tracker_options.h"

namespace vidx {

// Image level, §3.1.
struct BackgroundParams {
  BackgroundMethod method = BackgroundMethod::kThesis;
  int mog2_history_frames = 500;
  double mog2_var_threshold = 16;
  double knn_dist2_threshold = 400;
  bool detect_shadows = true;
  double blur_sigma_px = 1.0;  // 0 = no low-pass filter.
  bool use_color = true;
  double fluctuation_temporal_quantile = 0.5;
  double fluctuation_spatial_quantile = 0.99;
  double threshold_scale = 3.5;
  double threshold_margin_gray = 2.0;
  double min_threshold_gray = 10.0;
  double max_threshold_gray = 80.0;
  int morphology_kernel_px = 3;         // Odd side, or <= 1 for none.
  double update_rate = 0.005;           // Per frame, at background pixels.
  double foreground_update_rate = 0.0;  // Per frame, at foreground pixels.
  int ghost_min_age_frames = 10;        // 0 = no ghost test.
  double ghost_max_speed_px_s = 10.0;
  double ghost_edge_ratio = 0.8;
  double gain_tolerance = 0.03;  // >= 1: no gain compensation.
};

// Blob extraction, §3.2.1.
struct BlobParams {
  int min_area_px = 60;
  int connectivity = 8;
  double pixel_blur_fraction = 0.5;
};

// Pedestrian level, §3.3.
struct PedestrianParams {
  PedestrianModel model = PedestrianModel::k3D3D;
  ObjectKind kind = ObjectKind::kPedestrian;
  double object_height_m = 1.75;
  double object_width_m = 0.7;
  double fixed_width_px = 32;
  double fixed_height_px = 80;
  double acceleration_variance_px = 1000;  // (px/s^2)^2.
  double acceleration_variance_m = 0.5;    // (m/s^2)^2.
  double measurement_sigma_px = 3.0;
  double min_cover_for_sigma = 0.05;
  double measurement_gate_sq_3d = 30;
  double measurement_gate_sq_2d = 0;
  bool pixel_overlap = true;
  int relaxation_start_step_px = 64;
  int relaxation_end_step_px = 1;
  double release_fraction = 0.10;
  double acquire_fraction = 0.10;
  double reacquire_growth_px_per_s = 20;
  int min_blob_age_frames = 4;
  double create_cover_fraction = 0.30;
  bool group_split = true;
  double group_cover_fraction = 0.5;
  double duplicate_iou = 0.5;
  int duplicate_frames = 5;
  double duplicate_max_speed_px_s = 100;
  double appearance_max_overlap = 0.05;
  double appearance_rate = 0.1;  // Per cycle.
  int appearance_min_frames = 20;
  double duplicate_min_appearance_distance = 0.65;
  double appearance_swap_margin = 0.2;
  double appearance_change_distance = 0.6;
  int appearance_change_frames = 10;
  bool snap_isolated = true;
  double snap_min_height_ratio = 0.8;
  double snap_max_height_ratio = 1.25;
  double snap_min_width_ratio = 0.7;
  double snap_max_width_ratio = 1.6;
  double size_adaptation_rate = 0.1;  // Per cycle.
  double max_absence_ms = 2000;
  double min_inside_fraction = 0.5;
  double initial_position_sigma_px = 5;
  double initial_velocity_sigma_px = 40;  // px/s.
  double initial_position_sigma_m = 0.3;
  double initial_velocity_sigma_m = 1.0;  // m/s.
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
