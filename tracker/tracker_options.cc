#include "tracker/tracker_options.h"

#include <algorithm>
#include <cmath>

#include "core/options.h"
#include "tracker/tracker_params.h"

namespace vidx {

Status BackgroundOptions::Validate() const { return ValidateRanges(*this, "background."); }

Status BlobOptions::Validate() const {
  VIDX_RETURN_IF_ERROR(ValidateRanges(*this, "blob."));
  if (connectivity != 4 && connectivity != 8) {
    return Status::InvalidArgument("blob.connectivity must be 4 or 8, got " + std::to_string(connectivity));
  }
  return Status::Ok();
}

Status BlobGraphOptions::Validate() const { return ValidateRanges(*this, "blob_graph."); }

Status CameraOptions::Validate() const { return ValidateRanges(*this, "camera."); }

namespace {

// Update weight per frame of a recursive average with this time constant.
double RatePerFrame(double time_constant_s, double interval_s) {
  return time_constant_s > 0 ? std::min(1.0, interval_s / time_constant_s) : 0.0;
}

int OddKernel(double side_px) { return side_px < 1.5 ? 1 : 2 * static_cast<int>(std::lround((side_px - 1) / 2)) + 1; }

int StepPx(double person_h, double px_per_person_h) {
  return std::max(1, static_cast<int>(std::lround(person_h * px_per_person_h)));
}

BackgroundParams ResolveBackground(const BackgroundOptions& o, double person_px, double interval_s) {
  BackgroundParams p;
  p.options = o;
  p.mog2_history_frames = FramesIn(o.mog2_history_s, interval_s);
  p.blur_sigma_px = o.blur_sigma_person_h * person_px;
  p.morphology_kernel_px = OddKernel(o.morphology_kernel_person_h * person_px);
  p.update_rate = RatePerFrame(o.update_time_s, interval_s);
  p.foreground_update_rate = RatePerFrame(o.foreground_update_time_s, interval_s);
  p.ghost_min_age_frames = o.ghost_min_age_s > 0 ? FramesIn(o.ghost_min_age_s, interval_s) : 0;
  p.ghost_max_speed_px_s = o.ghost_max_speed_person_h_s * person_px;
  return p;
}

PedestrianParams ResolvePedestrian(const PedestrianOptions& o, double person_px, double interval_s) {
  PedestrianParams p;
  p.options = o;
  p.fixed_height_px = person_px;
  p.fixed_width_px = o.person_width_ratio * person_px;
  p.acceleration_variance_px = o.dynamics.acceleration_variance_person_h * person_px * person_px;
  p.measurement_sigma_px = o.dynamics.measurement_sigma_person_h * person_px;
  p.initial_position_sigma_px = o.dynamics.initial_position_sigma_person_h * person_px;
  p.initial_velocity_sigma_px = o.dynamics.initial_velocity_sigma_person_h_s * person_px;
  p.relaxation_start_step_px = StepPx(o.relaxation.start_step_person_h, person_px);
  p.relaxation_end_step_px = std::min(p.relaxation_start_step_px, StepPx(o.relaxation.end_step_person_h, person_px));
  p.size_adaptation_rate = RatePerFrame(o.relaxation.size_adaptation_time_s, interval_s);
  const PedestrianRefinementOptions& r = o.refinement;
  p.reacquire_growth_px_per_s = r.reacquire_growth_person_h_s * person_px;
  p.min_blob_age_frames = FramesIn(r.min_blob_age_s, interval_s, 0);
  p.max_absence_ms = 1000.0 * r.max_absence_s;
  p.duplicate_frames = FramesIn(r.duplicate_s, interval_s);
  p.duplicate_max_speed_px_s = r.duplicate_max_speed_person_h_s * person_px;
  const PedestrianAppearanceOptions& a = o.appearance;
  p.appearance_rate = RatePerFrame(a.time_s, interval_s);
  p.appearance_min_frames = FramesIn(a.min_s, interval_s);
  p.appearance_change_frames = FramesIn(a.change_s, interval_s);
  return p;
}

}  // namespace

Status PedestrianOptions::Validate() const {
  VIDX_RETURN_IF_ERROR(ValidateRanges(*this, "pedestrian."));
  VIDX_RETURN_IF_ERROR(ValidateRanges(dynamics, "pedestrian.dynamics."));
  VIDX_RETURN_IF_ERROR(ValidateRanges(relaxation, "pedestrian.relaxation."));
  VIDX_RETURN_IF_ERROR(ValidateRanges(refinement, "pedestrian.refinement."));
  return ValidateRanges(appearance, "pedestrian.appearance.");
}

Status TrackerOptions::Validate() const {
  for (const Status& status :
       {background.Validate(), blob.Validate(), blob_graph.Validate(), camera.Validate(), pedestrian.Validate()}) {
    if (!status.ok()) return Status::InvalidArgument("tracker." + status.message());
  }
  VIDX_RETURN_IF_ERROR(ValidateRanges(*this, "tracker."));
  if (working_height != 0 && working_height < 64) {
    return Status::InvalidArgument("tracker.working_height must be 0 (native) or at least 64 lines, got " +
                                   std::to_string(working_height));
  }
  return Status::Ok();
}

int FramesIn(double seconds, double interval_s, int min_frames) {
  const double frames = seconds / interval_s;
  if (!(frames < 1e9)) return 1000000000;
  return std::max(min_frames, static_cast<int>(std::lround(frames)));
}

TrackerParams ResolveTrackerParams(const TrackerOptions& options, const WorkingScale& scale) {
  const double person_px = scale.PersonHeightPx(options.pedestrian);
  const double interval_s = scale.frame_interval_s;
  TrackerParams params;
  params.background = ResolveBackground(options.background, person_px, interval_s);
  params.blob.options = options.blob;
  params.blob.min_area_px =
      std::max(1, static_cast<int>(std::lround(options.blob.min_area_person_area * person_px * person_px *
                                               options.pedestrian.person_width_ratio)));
  params.pedestrian = ResolvePedestrian(options.pedestrian, person_px, interval_s);
  params.min_track_frames = FramesIn(options.min_track_s, interval_s);
  params.camera_focal_px = options.camera.focal_frame_h * scale.height_px;
  return params;
}

}  // namespace vidx

namespace vidx {

TrackerOptions TrackerPresetOptions(TrackerPreset preset) {
  TrackerOptions options;
  switch (preset) {
    case TrackerPreset::kDefault:
      break;
    case TrackerPreset::kCausal:
      options.background.replay_training_frames = false;
      options.min_track_s = 0;
      break;
    case TrackerPreset::kVehicle:
      options = VehicleTrackerOptions();
      break;
  }
  return options;
}

TrackerOptions VehicleTrackerOptions() {
  TrackerOptions options;
  PedestrianOptions& p = options.pedestrian;
  p.kind = ObjectKind::kVehicle;
  p.object_height_m = 1.5;               // A car seen from behind or ahead: 1.5 m high,
  p.object_width_m = 1.8;                // 1.8 m wide.
  p.person_height_frame_h = 50.0 / 576;  // The 2-D patch: 60 x 50 px in 576 lines.
  p.person_width_ratio = 1.2;
  p.dynamics.acceleration_variance_m = 4.0;  // Cars brake and accelerate harder than walkers.
  p.dynamics.acceleration_variance_person_h = 8.0;
  p.refinement.group_split = false;  // One blob, one vehicle unless it splits.
  p.relaxation.snap_max_height_ratio = 1.6;
  p.relaxation.snap_max_width_ratio = 2.5;
  options.blob.min_area_person_area = 0.05;  // 150 px at 576 lines.
  return options;
}

}  // namespace vidx
