// Renders motion capture (a BvhMotion) as grayscale video of a solid human
// figure seen by a virtual camera, with the person's full-body box per frame.
//
// Beyond the thesis: its §5.3.3 proposes adding views as classes; here the
// default view reproduces its recording set-up (§4.3.2: "a single stationary
// monochrome CCD camera mounted in such a way that the actions are performed
// parallel to the image plane"), i.e. the camera looks perpendicular to the
// direction of travel (the hips' horizontal displacement from the motion's
// first to its last frame, whatever window is rendered):
//   - forward / backward motion (walk, run, walk-back): a side view, by
//     default from the person's right, so walking forward goes left-to-right;
//   - side-stepping (travel more than side_step_angle_deg off the facing
//     axis): a front view (walk-left then moves left-to-right in the image);
//   - in place (displacement below in_place_max_displacement_cm): a front view
//     (or a side view with in_place_side_view).
//
// The figure: body parts are 3-D capsules between joints (tapered, radii in
// cm from FigureAppearance), torso and pelvis are convex hulls of spheres at
// the shoulder/chest/spine/hip joints (so the torso is wide from the front and
// narrow from the side), the head an ellipse. Each projected part is filled
// with its intensity (upper body, lower body, skin), far-side limbs a little
// darker or lighter, drawn far to near (painter's order). Then optional blur
// and Gaussian camera noise.
//
// World frame: the motion's (mocap-bandai: centimetres, Y up). Image frame:
// pixels, origin top-left, x right, y down. Thread-safety: a FigureRenderer is
// immutable after construction; Render() may be called concurrently.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/options.h"
#include "core/status.h"
#include "core/types.h"
#include "synth/bvh.h"

namespace vidx {

// Names of the motion's joints the figure is built from (defaults: the
// mocap-bandai skeleton). Every name must exist in the motion.
struct FigureSkeleton {
  std::string hips = "Hips", spine = "Spine", chest = "Chest", neck = "Neck", head = "Head";
  std::string shoulder_l = "Shoulder_L", upper_arm_l = "UpperArm_L", lower_arm_l = "LowerArm_L", hand_l = "Hand_L";
  std::string shoulder_r = "Shoulder_R", upper_arm_r = "UpperArm_R", lower_arm_r = "LowerArm_R", hand_r = "Hand_R";
  std::string upper_leg_l = "UpperLeg_L", lower_leg_l = "LowerLeg_L", foot_l = "Foot_L", toes_l = "Toes_L";
  std::string upper_leg_r = "UpperLeg_R", lower_leg_r = "LowerLeg_R", foot_r = "Foot_R", toes_r = "Toes_R";
};

// Camera, image and timing. Everything here is the same for every sample of a
// data set; what varies per sample is in FigureAppearance.
struct FigureRendererOptions {
  int image_width_px = 320;        // Output frame width.
  int image_height_px = 240;       // Output frame height.
  double figure_height_px = 100;   // Standing height of the figure (feet to top of head) at the look-at depth.
  bool fit_width_to_path = false;  // Fixed camera: widen the image so the whole path is in view.
  int max_image_width_px = 1280;   // Upper bound of that widening.
  // Fixed camera: make the image taller so that the whole path stays in view
  // when travel in depth moves the person up or down the frame (an elevated
  // camera, view_elevation_deg > 0, and travel not parallel to the image).
  bool fit_height_to_path = false;
  int max_image_height_px = 1024;      // Upper bound of that heightening.
  double ground_margin_px = 20;        // Image rows between the ground line and the bottom edge.
  double camera_height_cm = 100;       // Height of the look-at point above the ground (perspective horizon).
  bool perspective = false;            // Pinhole camera instead of orthographic.
  double camera_distance_m = 8;        // Camera to look-at point (perspective; also depth order).
  bool follow = false;                 // Camera pans with the hips; false: fixed on the path's midpoint.
  double follow_smoothing_s = 0.5;     // Moving-average window of the follow pan.
  double view_azimuth_offset_deg = 0;  // Camera rotated about the vertical from the automatic view.
  double view_elevation_deg = 0;       // Camera raised above the horizontal, looking down.
  // World-fixed camera (default off): one view direction for every take, as a
  // static camera in the capture room would have, instead of the automatic
  // view. The camera sits on the horizontal direction world_view_azimuth_deg
  // from the look-at point (0 = on +Z looking along -Z, 90 = on +X looking
  // along -X); view_azimuth_offset_deg and view_elevation_deg still apply.
  bool world_view = false;
  double world_view_azimuth_deg = 0;          // Direction to the camera, degrees from +Z towards +X.
  bool side_view_from_right = true;           // Side views from the person's right (false: left).
  bool in_place_side_view = false;            // In-place motions seen from the side instead of the front.
  double in_place_max_displacement_cm = 100;  // Below this hips displacement a take is "in place".
  double side_step_angle_deg = 60;            // Travel this far off the facing axis counts as side-stepping.
  bool mirror = false;                        // Flip every frame (and box) left-right.
  double fps = 0;                             // Output frame rate; 0 = the motion's. Joint positions are interpolated.
  double start_s = 0;                         // Start of the rendered window in the motion.
  double duration_s = 0;                      // Length of the window; 0 = to the end.
  double far_limb_delta_gray = 25;            // Intensity step of limbs behind the torso (depth cue).
  double blur_sigma_px = 0.5;                 // Gaussian blur of the rendered frame (optics); 0 = none.

  template <typename V>
  void VisitFields(V& v) {
    v.Field("image_width_px", image_width_px, "output frame width, px", Range(16, 8192));
    v.Field("image_height_px", image_height_px, "output frame height, px", Range(16, 8192));
    v.Field("figure_height_px", figure_height_px, "standing height of the figure, px (the h of thesis §4.1)");
    v.Field("fit_width_to_path", fit_width_to_path, "fixed camera: widen frames so the whole path is in view");
    v.Field("max_image_width_px", max_image_width_px, "largest frame width when fitting the path, px",
            Range(image_width_px, 8192));
    v.Field("fit_height_to_path", fit_height_to_path,
            "fixed camera: make frames taller so the whole path is in view (elevated views of travel in depth)");
    v.Field("max_image_height_px", max_image_height_px, "largest frame height when fitting the path, px",
            Range(image_height_px, 8192));
    v.Field("ground_margin_px", ground_margin_px, "rows between the ground line and the bottom edge, px");
    v.Field("camera_height_cm", camera_height_cm, "height of the camera's look-at point above the ground, cm",
            Range(0, 1000));
    v.Field("perspective", perspective, "pinhole camera instead of orthographic");
    v.Field("camera_distance_m", camera_distance_m, "camera distance to the look-at point, m", Range(1, 1000));
    v.Field("follow", follow, "camera pans with the person (false: fixed, the person crosses, thesis §4.3.2)");
    v.Field("follow_smoothing_s", follow_smoothing_s, "moving-average window of the follow pan, s", Range(0, 10));
    v.Field("view_azimuth_offset_deg", view_azimuth_offset_deg,
            "camera rotation about the vertical from the automatic view, degrees (thesis §5.3.3 views)",
            Range(-360, 360));
    v.Field("view_elevation_deg", view_elevation_deg, "camera elevation above horizontal, degrees", Range(-80, 80));
    v.Field("world_view", world_view,
            "world-fixed camera: the same view direction for every take (not the automatic one)");
    v.Field("world_view_azimuth_deg", world_view_azimuth_deg,
            "world-fixed camera's direction from the look-at point, degrees from +Z towards +X", Range(-360, 360));
    v.Field("side_view_from_right", side_view_from_right, "side views from the person's right side");
    v.Field("in_place_side_view", in_place_side_view, "in-place motions from the side instead of the front");
    v.Field("in_place_max_displacement_cm", in_place_max_displacement_cm,
            "hips displacement below which a take is in place, cm");
    v.Field("side_step_angle_deg", side_step_angle_deg,
            "travel this far off the facing axis is side-stepping (front view), degrees", Range(0, 90));
    v.Field("mirror", mirror, "flip frames and boxes left-right");
    v.Field("fps", fps, "output frame rate, Hz; 0 = the motion's", Range(0, 1000));
    v.Field("start_s", start_s, "start of the rendered window, s");
    v.Field("duration_s", duration_s, "length of the rendered window, s; 0 = to the end");
    v.Field("far_limb_delta_gray", far_limb_delta_gray, "intensity step of limbs behind the torso, gray levels",
            Range(0, 128));
    v.Field("blur_sigma_px", blur_sigma_px, "Gaussian blur of each frame, px; 0 = none", Range(0, 20));
  }
  Status Validate() const;
};

enum class BackgroundKind { kPlain, kNoise, kPlate };
const char* BackgroundKindName(BackgroundKind kind);

// What one sample looks like: body widths, clothing, background, noise.
struct FigureAppearance {
  double width_scale = 1.0;        // Multiplies every limb and head radius.
  double torso_width_scale = 1.0;  // Multiplies the torso and pelvis radii.
  double height_scale = 1.0;       // Multiplies figure_height_px (person size / distance).
  // Radii at the default scale, cm.
  double upper_arm_radius_cm = 5.0, lower_arm_radius_cm = 4.0, hand_radius_cm = 4.0;
  double thigh_radius_cm = 8.0, shin_radius_cm = 5.5, foot_radius_cm = 4.0;
  double chest_radius_cm = 11.0, waist_radius_cm = 10.0, hip_radius_cm = 9.0, shoulder_radius_cm = 6.0;
  double neck_radius_cm = 5.0, head_width_cm = 17.0, head_height_cm = 23.0;
  // Gray levels 0..255.
  double upper_gray = 60;  // Shirt: torso and upper arms.
  double lower_gray = 40;  // Trousers: pelvis and legs.
  double skin_gray = 170;  // Head, neck, forearms, hands.
  double shoe_gray = 30;   // Feet.
  BackgroundKind background = BackgroundKind::kPlain;
  double background_gray = 180;       // Plain level, or the mean of the noise texture.
  double texture_contrast_gray = 25;  // Standard deviation of the noise texture.
  double texture_scale_px = 6;        // Blob size of the noise texture.
  // Plate crop: plate_h is the crop's share of the plate height (the width
  // follows from the frame's aspect ratio); plate_x, plate_y in [0, 1] place
  // the crop in the room left over (0 = left/top, 1 = right/bottom).
  double plate_x = 0.5, plate_y = 0.5, plate_h = 1;
  double noise_sigma_gray = 3;  // Camera noise, standard deviation.
  uint64_t noise_seed = 1;      // Seeds the texture and the camera noise.
};

// Ranges from which SampleAppearance draws (uniformly unless stated).
struct AppearanceRanges {
  double width_scale_min = 0.85, width_scale_max = 1.2;   // Limb widths.
  double torso_scale_min = 0.85, torso_scale_max = 1.25;  // Torso widths.
  double height_scale_min = 0.9, height_scale_max = 1.1;  // Figure size.
  double min_contrast_gray = 35;                          // Least |clothing - background| for shirt or trousers.
  double plain_probability = 0.3;  // Background kinds; the rest is plate when plates exist, else noise.
  double noise_probability = 0.4;
  double texture_contrast_max_gray = 30;
  double noise_sigma_min_gray = 1, noise_sigma_max_gray = 6;

  template <typename V>
  void VisitFields(V& v) {
    v.Field("width_scale_min", width_scale_min, "smallest limb width scale");
    v.Field("width_scale_max", width_scale_max, "largest limb width scale");
    v.Field("torso_scale_min", torso_scale_min, "smallest torso width scale");
    v.Field("torso_scale_max", torso_scale_max, "largest torso width scale");
    v.Field("height_scale_min", height_scale_min, "smallest figure size scale");
    v.Field("height_scale_max", height_scale_max, "largest figure size scale");
    v.Field("min_contrast_gray", min_contrast_gray, "least clothing/background contrast, gray levels", Range(0, 120));
    v.Field("plain_probability", plain_probability, "probability of a plain background");
    v.Field("noise_probability", noise_probability, "probability of a noise-texture background");
    v.Field("texture_contrast_max_gray", texture_contrast_max_gray, "largest texture standard deviation, gray levels",
            Range(0, 100));
    v.Field("noise_sigma_min_gray", noise_sigma_min_gray, "least camera noise, gray levels");
    v.Field("noise_sigma_max_gray", noise_sigma_max_gray, "most camera noise, gray levels");
  }
  Status Validate() const;
};

// Draws an appearance from `seed` (deterministic). `have_plates` allows kPlate.
FigureAppearance SampleAppearance(uint64_t seed, const AppearanceRanges& ranges, bool have_plates);

// How the camera was placed for a clip (for reports and tests).
struct CameraView {
  std::string kind;  // "side", "front", "in-place-front" / "in-place-side", or "world" (world_view).
  Eigen::Vector3d look_direction = Eigen::Vector3d::UnitZ();  // Unit viewing direction, world.
  double travel_cm = 0;      // Horizontal hips displacement, first to last frame of the motion.
  double pixels_per_cm = 0;  // Scale at the look-at depth.
};

struct RenderedFigureClip {
  // CV_8UC1, image_height_px rows (or more, fit_height_to_path); image_width_px
  // columns (or more, fit_width_to_path).
  std::vector<cv::Mat> frames;
  std::vector<BoxPx> boxes;  // Full-body box per frame, clipped to the image (w = h = 0 if outside).
  double fps = 0;
  // The figure's standing height (options.figure_height_px * height_scale) and
  // the image row of the ground under the look-at point: the thesis's known h
  // and base line (§4.1, §4.3.2). Boxes are taller when the arms go up.
  double figure_height_px = 0;
  double baseline_y_px = 0;
  CameraView view;
};

class FigureRenderer {
 public:
  // VIDX_CHECK: options.Validate() is ok.
  explicit FigureRenderer(FigureRendererOptions options, FigureSkeleton skeleton = {});

  // Renders `motion` over the options' window. `plate` (any type/size, gray or
  // BGR) is required when appearance.background is kPlate. Fails with
  // kNotFound when a skeleton joint is missing from the motion, kInvalidArgument
  // when the window is empty or a plate is needed but empty.
  StatusOr<RenderedFigureClip> Render(const BvhMotion& motion, const FigureAppearance& appearance,
                                      const cv::Mat& plate = cv::Mat()) const;

  const FigureRendererOptions& options() const { return options_; }

 private:
  FigureRendererOptions options_;
  FigureSkeleton skeleton_;
};

// Joint positions of `motion` at times start_s + k / fps (k = 0, 1, ...) up to
// start_s + duration_s (duration 0: the end), linearly interpolated between
// frames. Empty if the window holds no frame.
std::vector<std::vector<Eigen::Vector3d>> SampleJointPositions(const BvhMotion& motion, double fps, double start_s,
                                                               double duration_s);

}  // namespace vidx
