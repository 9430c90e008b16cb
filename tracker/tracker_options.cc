#include "tracker/tracker_options.h"

#include "core/options.h"

namespace vidx {

Status BackgroundOptions::Validate() const {
  if (method != "thesis" && method != "mog2" && method != "knn") {
    return Status::InvalidArgument("background.method must be thesis, mog2 or knn, got '" + method + "'");
  }
  VIDX_RETURN_IF_ERROR(CheckRange("background.mog2_history_frames", mog2_history_frames, 1, 1000000));
  VIDX_RETURN_IF_ERROR(CheckRange("background.mog2_var_threshold", mog2_var_threshold, 0.0, 1e6));
  VIDX_RETURN_IF_ERROR(CheckRange("background.knn_dist2_threshold", knn_dist2_threshold, 0.0, 1e9));
  VIDX_RETURN_IF_ERROR(CheckRange("background.training_frames", training_frames, 1, 10000));
  VIDX_RETURN_IF_ERROR(CheckRange("background.blur_sigma_px", blur_sigma_px, 0.0, 20.0));
  VIDX_RETURN_IF_ERROR(CheckRange("background.fluctuation_temporal_quantile",
                                  fluctuation_temporal_quantile, 0.0, 1.0));
  VIDX_RETURN_IF_ERROR(CheckRange("background.fluctuation_spatial_quantile",
                                  fluctuation_spatial_quantile, 0.0, 1.0));
  VIDX_RETURN_IF_ERROR(CheckRange("background.threshold_scale", threshold_scale, 0.0, 100.0));
  VIDX_RETURN_IF_ERROR(
      CheckRange("background.threshold_margin_gray", threshold_margin_gray, 0.0, 255.0));
  VIDX_RETURN_IF_ERROR(CheckRange("background.min_threshold_gray", min_threshold_gray, 0.0, 255.0));
  VIDX_RETURN_IF_ERROR(
      CheckRange("background.max_threshold_gray", max_threshold_gray, min_threshold_gray, 255.0));
  VIDX_RETURN_IF_ERROR(CheckRange("background.morphology_kernel_px", morphology_kernel_px, 0, 31));
  VIDX_RETURN_IF_ERROR(CheckRange("background.update_rate", update_rate, 0.0, 1.0));
  VIDX_RETURN_IF_ERROR(
      CheckRange("background.foreground_update_rate", foreground_update_rate, 0.0, 1.0));
  VIDX_RETURN_IF_ERROR(CheckRange("background.ghost_min_age_frames", ghost_min_age_frames, 0, 1000000));
  VIDX_RETURN_IF_ERROR(CheckRange("background.ghost_max_speed_px_s", ghost_max_speed_px_s, 0.0, 1e6));
  VIDX_RETURN_IF_ERROR(CheckRange("background.ghost_edge_ratio", ghost_edge_ratio, 0.0, 100.0));
  return Status::Ok();
}

Status BlobOptions::Validate() const {
  VIDX_RETURN_IF_ERROR(CheckRange("blob.min_area_px", min_area_px, 1, 1000000));
  if (connectivity != 4 && connectivity != 8) {
    return Status::InvalidArgument("blob.connectivity must be 4 or 8, got " +
                                   std::to_string(connectivity));
  }
  VIDX_RETURN_IF_ERROR(CheckRange("blob.pixel_blur_fraction", pixel_blur_fraction, 0.0, 4.0));
  return Status::Ok();
}

Status BlobGraphOptions::Validate() const {
  VIDX_RETURN_IF_ERROR(
      CheckRange("blob_graph.min_overlap_fraction", min_overlap_fraction, 0.0, 1.0));
  VIDX_RETURN_IF_ERROR(CheckRange("blob_graph.velocity_beta", velocity_beta, 0.0, 1.0));
  VIDX_RETURN_IF_ERROR(CheckRange("blob_graph.max_search_nodes", max_search_nodes, 1, 100000000));
  return Status::Ok();
}

Status CameraOptions::Validate() const {
  VIDX_RETURN_IF_ERROR(CheckRange("camera.height_m", height_m, 0.0, 10000.0));
  VIDX_RETURN_IF_ERROR(CheckRange("camera.tilt_deg", tilt_deg, 0.5, 90.0));
  VIDX_RETURN_IF_ERROR(CheckRange("camera.focal_px", focal_px, 1.0, 1e6));
  return Status::Ok();
}

Status PedestrianOptions::Validate() const {
  if (model != "2d2d" && model != "2d3d" && model != "3d3d") {
    return Status::InvalidArgument("pedestrian.model must be 2d2d, 2d3d or 3d3d, got '" + model + "'");
  }
  if (kind != "pedestrian" && kind != "vehicle") {
    return Status::InvalidArgument("pedestrian.kind must be pedestrian or vehicle, got '" + kind + "'");
  }
  VIDX_RETURN_IF_ERROR(CheckRange("pedestrian.object_height_m", object_height_m, 0.01, 100.0));
  VIDX_RETURN_IF_ERROR(CheckRange("pedestrian.object_width_m", object_width_m, 0.01, 100.0));
  VIDX_RETURN_IF_ERROR(CheckRange("pedestrian.fixed_width_px", fixed_width_px, 1.0, 10000.0));
  VIDX_RETURN_IF_ERROR(CheckRange("pedestrian.fixed_height_px", fixed_height_px, 1.0, 10000.0));
  VIDX_RETURN_IF_ERROR(
      CheckRange("pedestrian.acceleration_variance_px", acceleration_variance_px, 0.0, 1e9));
  VIDX_RETURN_IF_ERROR(CheckRange("pedestrian.acceleration_variance_m", acceleration_variance_m, 0.0, 1e6));
  VIDX_RETURN_IF_ERROR(CheckRange("pedestrian.measurement_sigma_px", measurement_sigma_px, 1e-3, 1e4));
  VIDX_RETURN_IF_ERROR(CheckRange("pedestrian.min_cover_for_sigma", min_cover_for_sigma, 1e-4, 1.0));
  VIDX_RETURN_IF_ERROR(
      CheckRange("pedestrian.relaxation_start_step_px", relaxation_start_step_px, 1, 1024));
  VIDX_RETURN_IF_ERROR(CheckRange("pedestrian.relaxation_end_step_px", relaxation_end_step_px, 1,
                                  relaxation_start_step_px));
  VIDX_RETURN_IF_ERROR(CheckRange("pedestrian.release_fraction", release_fraction, 0.0, 1.0));
  VIDX_RETURN_IF_ERROR(CheckRange("pedestrian.acquire_fraction", acquire_fraction, 0.0, 1.0));
  VIDX_RETURN_IF_ERROR(
      CheckRange("pedestrian.reacquire_growth_px_per_s", reacquire_growth_px_per_s, 0.0, 1e4));
  VIDX_RETURN_IF_ERROR(CheckRange("pedestrian.min_blob_age_frames", min_blob_age_frames, 0, 100000));
  VIDX_RETURN_IF_ERROR(CheckRange("pedestrian.create_cover_fraction", create_cover_fraction, 0.0, 1.0));
  VIDX_RETURN_IF_ERROR(CheckRange("pedestrian.group_cover_fraction", group_cover_fraction, 0.0, 1.0));
  VIDX_RETURN_IF_ERROR(CheckRange("pedestrian.duplicate_iou", duplicate_iou, 0.0, 1.0));
  VIDX_RETURN_IF_ERROR(CheckRange("pedestrian.duplicate_frames", duplicate_frames, 1, 1000000));
  VIDX_RETURN_IF_ERROR(
      CheckRange("pedestrian.duplicate_max_speed_px_s", duplicate_max_speed_px_s, 0.0, 1e6));
  VIDX_RETURN_IF_ERROR(CheckRange("pedestrian.measurement_gate_sq_3d", measurement_gate_sq_3d, 0.0, 1e9));
  VIDX_RETURN_IF_ERROR(CheckRange("pedestrian.measurement_gate_sq_2d", measurement_gate_sq_2d, 0.0, 1e9));
  VIDX_RETURN_IF_ERROR(CheckRange("pedestrian.appearance_max_overlap", appearance_max_overlap, 0.0, 1.0));
  VIDX_RETURN_IF_ERROR(CheckRange("pedestrian.appearance_rate", appearance_rate, 0.001, 1.0));
  VIDX_RETURN_IF_ERROR(CheckRange("pedestrian.appearance_min_frames", appearance_min_frames, 1, 1000000));
  VIDX_RETURN_IF_ERROR(CheckRange("pedestrian.duplicate_min_appearance_distance",
                                  duplicate_min_appearance_distance, 0.0, 1.0));
  VIDX_RETURN_IF_ERROR(CheckRange("pedestrian.appearance_swap_margin", appearance_swap_margin, 0.0, 2.0));
  VIDX_RETURN_IF_ERROR(CheckRange("pedestrian.appearance_change_distance", appearance_change_distance, 0.0, 1.0));
  VIDX_RETURN_IF_ERROR(CheckRange("pedestrian.appearance_change_frames", appearance_change_frames, 1, 1000000));
  VIDX_RETURN_IF_ERROR(CheckRange("pedestrian.snap_min_height_ratio", snap_min_height_ratio, 0.0, 10.0));
  VIDX_RETURN_IF_ERROR(CheckRange("pedestrian.snap_max_height_ratio", snap_max_height_ratio,
                                  snap_min_height_ratio, 10.0));
  VIDX_RETURN_IF_ERROR(CheckRange("pedestrian.snap_min_width_ratio", snap_min_width_ratio, 0.0, 10.0));
  VIDX_RETURN_IF_ERROR(CheckRange("pedestrian.snap_max_width_ratio", snap_max_width_ratio,
                                  snap_min_width_ratio, 10.0));
  VIDX_RETURN_IF_ERROR(CheckRange("pedestrian.size_adaptation_rate", size_adaptation_rate, 0.0, 1.0));
  VIDX_RETURN_IF_ERROR(CheckRange("pedestrian.max_absence_ms", max_absence_ms, 0.0, 1e9));
  VIDX_RETURN_IF_ERROR(CheckRange("pedestrian.min_inside_fraction", min_inside_fraction, 0.0, 1.0));
  VIDX_RETURN_IF_ERROR(
      CheckRange("pedestrian.initial_position_sigma_px", initial_position_sigma_px, 1e-6, 1e6));
  VIDX_RETURN_IF_ERROR(
      CheckRange("pedestrian.initial_velocity_sigma_px", initial_velocity_sigma_px, 1e-6, 1e6));
  VIDX_RETURN_IF_ERROR(
      CheckRange("pedestrian.initial_position_sigma_m", initial_position_sigma_m, 1e-6, 1e6));
  VIDX_RETURN_IF_ERROR(
      CheckRange("pedestrian.initial_velocity_sigma_m", initial_velocity_sigma_m, 1e-6, 1e6));
  return Status::Ok();
}

Status TrackerOptions::Validate() const {
  for (const Status& status : {background.Validate(), blob.Validate(), blob_graph.Validate(),
                               camera.Validate(), pedestrian.Validate()}) {
    if (!status.ok()) return Status::InvalidArgument("tracker." + status.message());
  }
  if (output != "pedestrian" && output != "blob") {
    return Status::InvalidArgument("tracker.output must be pedestrian or blob, got '" + output + "'");
  }
  VIDX_RETURN_IF_ERROR(CheckRange("tracker.min_track_frames", min_track_frames, 1, 1000000));
  VIDX_RETURN_IF_ERROR(CheckRange("tracker.fallback_frame_interval_ms", fallback_frame_interval_ms,
                                  1e-3, 1e6));
  return Status::Ok();
}

}  // namespace vidx

namespace vidx {

TrackerOptions VehicleTrackerOptions() {
  TrackerOptions options;
  PedestrianOptions& p = options.pedestrian;
  p.kind = "vehicle";
  p.object_height_m = 1.5;   // A car seen from behind or ahead: 1.5 m high,
  p.object_width_m = 1.8;    // 1.8 m wide.
  p.fixed_width_px = 60;
  p.fixed_height_px = 50;
  p.acceleration_variance_m = 4.0;       // Cars brake and accelerate harder than walkers.
  p.acceleration_variance_px = 20000;
  p.group_split = false;                 // One blob, one vehicle unless it splits.
  p.snap_max_height_ratio = 1.6;
  p.snap_max_width_ratio = 2.5;
  options.blob.min_area_px = 150;
  return options;
}

}  // namespace vidx
