// Options of every tracker level, nested as TrackerOptions. Every field has a
// default (from the thesis where it gives one), a unit in its name and a doc
// string used by `vidx index --help`. Validate() names the bad field.
//
// Units. Footage comes at every size and frame rate, so no option is in the
// pixels or frames of one video:
//  - times are in seconds (`_s`); per-frame rates are time constants (`_time_s`:
//    the update weight per frame is frame interval / time constant);
//  - image sizes are in person heights (`_person_h`): the expected image height
//    of a person, pedestrian.person_height_frame_h of the working frame height;
//    areas are fractions of a person's box (`_person_area`);
//  - image speeds are in person heights per second, ground speeds in m/s.
// The tracker works on frames scaled to `working_height` lines with square
// pixels; tracks come back in the video's own pixels. tracker_params.h holds
// the same quantities resolved to the working frame's pixels and frames.
#pragma once

#include <string>

#include "core/options.h"
#include "core/status.h"
#include "core/types.h"

namespace vidx {

// The background model of §3.1, or OpenCV's adaptive ones.
enum class BackgroundMethod { kThesis, kMog2, kKnn };
template <>
struct EnumNames<BackgroundMethod> {
  static constexpr EnumName<BackgroundMethod> kTable[] = {
      {BackgroundMethod::kThesis, "thesis"}, {BackgroundMethod::kMog2, "mog2"}, {BackgroundMethod::kKnn, "knn"}};
};

// The pedestrian models of §3.3.1: 2-D or 3-D dynamics, 2-D or 3-D shape.
enum class PedestrianModel { k2D2D, k2D3D, k3D3D };
template <>
struct EnumNames<PedestrianModel> {
  static constexpr EnumName<PedestrianModel> kTable[] = {
      {PedestrianModel::k2D2D, "2d2d"}, {PedestrianModel::k2D3D, "2d3d"}, {PedestrianModel::k3D3D, "3d3d"}};
};

// The kind of object a pedestrian-level track follows (§3.4.1); the names
// are the track kinds stored in the index (core/types.h).
enum class ObjectKind { kPedestrian, kVehicle };
template <>
struct EnumNames<ObjectKind> {
  static constexpr EnumName<ObjectKind> kTable[] = {{ObjectKind::kPedestrian, kTrackKindPedestrian},
                                                    {ObjectKind::kVehicle, kTrackKindVehicle}};
};

// The tracks a tracker outputs: pedestrians (§3.3) or blobs (§3.2).
enum class TrackerOutput { kPedestrian, kBlob };
template <>
struct EnumNames<TrackerOutput> {
  static constexpr EnumName<TrackerOutput> kTable[] = {{TrackerOutput::kPedestrian, kTrackKindPedestrian},
                                                       {TrackerOutput::kBlob, kTrackKindBlob}};
};

// Image level, thesis §3.1: low-pass filter, subtraction from a learned
// background, a fixed threshold slightly above the largest fluctuation seen in
// the training period, one erosion then one dilation, slow recursive update.
struct BackgroundOptions {
  // thesis (§3.1, below), or OpenCV's adaptive models mog2 / knn behind the
  // same interface (their own thresholds; shadows are dropped).
  BackgroundMethod method = BackgroundMethod::kThesis;
  double mog2_history_s = 50;        // MOG2/KNN history length, s.
  double mog2_var_threshold = 16;    // MOG2 squared Mahalanobis threshold.
  double knn_dist2_threshold = 400;  // KNN squared distance threshold.
  bool detect_shadows = true;        // MOG2/KNN shadow labelling (shadows are not foreground).
  // Length of the background training period (§3.1), s.
  double training_period_s = 5.0;
  // true: the training frames are buffered, the background is learned from all
  // of them, then they are replayed through the tracker, so they get output too
  // (their output then depends on the whole training period). false: strictly
  // causal; no output (empty foreground) until the training period is over.
  bool replay_training_frames = true;
  // Standard deviation of the Gaussian low-pass filter (§3.1); 0 = off.
  double blur_sigma_person_h = 0.0125;
  // true: colour difference (largest of the B, G, R differences); false: grey.
  bool use_color = true;
  // Per pixel, the temporal quantile of |frame - background| over the training
  // period that counts as that pixel's "fluctuation"; 1.0 = the thesis's maximum,
  // exact for an empty training period; lower values ignore passing people.
  double fluctuation_temporal_quantile = 0.5;
  // Spatial quantile over pixels of the per-pixel fluctuation that gives the one
  // fixed threshold; 1.0 = the maximum over the image as in the thesis.
  double fluctuation_spatial_quantile = 0.99;
  // Threshold = scale * fluctuation + margin (thesis: "slightly above" the
  // maximum fluctuation, i.e. scale 1 and a small margin). The median-based
  // fluctuation is well below the maximum, hence the larger scale. The scale is
  // for colour; grey footage gets the one of the same false-alarm rate.
  double threshold_scale = 3.5;
  double threshold_margin_gray = 2.0;
  // Bounds of the learned threshold, grey levels.
  double min_threshold_gray = 10.0;
  double max_threshold_gray = 80.0;
  // Side of the square structuring element of the single erosion and dilation
  // (rounded to an odd number of pixels).
  double morphology_kernel_person_h = 0.0375;
  // Time constant of the very slow recursive background update
  // B <- (1 - a) B + a I at background pixels (§3.1), a = frame interval / this.
  double update_time_s = 20;
  // The same update at foreground pixels; 0 = none (the thesis). A slow one
  // dissolves "ghosts" left by people who stood still during training, at the
  // price of absorbing people who stand still much longer.
  double foreground_update_time_s = 0;
  // Ghosts: a blob tracked for at least ghost_min_age_s that moves slower than
  // ghost_max_speed_person_h_s and whose boundary edges are weaker in the frame
  // than in the background (ratio below ghost_edge_ratio) is absorbed into the
  // background (it is where something stood during training). 0 s = off.
  double ghost_min_age_s = 1.0;
  double ghost_max_speed_person_h_s = 0.125;
  double ghost_edge_ratio = 0.8;
  // Not in the thesis: global light changes. The background is scaled by the
  // frame's brightness relative to it (median ratio over background pixels)
  // when that differs from 1 by more than this; 1 = off.
  double gain_tolerance = 0.03;
  // Not in the thesis: on grey footage the difference is also taken over the
  // filtered intensity's two gradients, so that people are told from a
  // background of the same grey by their texture and outline (colour footage
  // has three channels of its own).
  bool grey_texture = true;

  template <typename V>
  void VisitFields(V& v) {
    v.Field("method", method, "background model: thesis (§3.1), mog2 or knn (OpenCV)");
    v.Field("mog2_history_s", mog2_history_s, "MOG2/KNN history, s", Range(0.01, 1e6));
    v.Field("mog2_var_threshold", mog2_var_threshold, "MOG2 variance threshold", Range(0.0, 1e6));
    v.Field("knn_dist2_threshold", knn_dist2_threshold, "KNN squared distance threshold", Range(0.0, 1e9));
    v.Field("detect_shadows", detect_shadows, "MOG2/KNN: detect shadows and drop them");
    v.Field("training_period_s", training_period_s, "length of the background training period, s (§3.1)",
            Range(0.01, 3600.0));
    v.Field("replay_training_frames", replay_training_frames,
            "buffer the training frames, learn, then replay them so they get output too (§3.1)");
    v.Field("blur_sigma_person_h", blur_sigma_person_h,
            "Gaussian low-pass filter sigma, person heights; 0 = off (§3.1)", Range(0.0, 0.5));
    v.Field("use_color", use_color, "colour difference (max over B,G,R) instead of grey (§3.1)");
    v.Field("fluctuation_temporal_quantile", fluctuation_temporal_quantile,
            "per-pixel temporal quantile of the training deviation; 1 = thesis maximum (§3.1)", Range(0.0, 1.0));
    v.Field("fluctuation_spatial_quantile", fluctuation_spatial_quantile,
            "quantile over pixels giving the fixed threshold; 1 = maximum (§3.1)", Range(0.0, 1.0));
    v.Field("threshold_scale", threshold_scale,
            "threshold = scale * fluctuation + margin, for colour; grey footage gets the same false-alarm rate (§3.1 "
            "'slightly above': 1)",
            Range(0.0, 100.0));
    v.Field("threshold_margin_gray", threshold_margin_gray,
            "threshold = scale * fluctuation + this margin, grey levels (§3.1)", Range(0.0, 255.0));
    v.Field("min_threshold_gray", min_threshold_gray, "lower bound of the threshold, grey levels", Range(0.0, 255.0));
    v.Field("max_threshold_gray", max_threshold_gray, "upper bound of the threshold, grey levels",
            Range(min_threshold_gray, 255.0));
    v.Field("morphology_kernel_person_h", morphology_kernel_person_h,
            "square kernel side of the one erosion and one dilation, person heights (§3.1)", Range(0.0, 0.5));
    v.Field("update_time_s", update_time_s,
            "time constant of the recursive background update at background pixels, s (§3.1)", Range(0.0, 1e6));
    v.Field("foreground_update_time_s", foreground_update_time_s,
            "the same at foreground pixels (dissolves training ghosts), s; 0 = none (thesis)", Range(0.0, 1e6));
    v.Field("ghost_min_age_s", ghost_min_age_s,
            "age before a still blob is tested for being a training ghost, s; 0 = off", Range(0.0, 1e6));
    v.Field("ghost_max_speed_person_h_s", ghost_max_speed_person_h_s, "only blobs slower than this, person heights/s",
            Range(0.0, 1e3));
    v.Field("ghost_edge_ratio", ghost_edge_ratio, "ghost if frame/background boundary edge ratio is below this",
            Range(0.0, 100.0));
    v.Field("gain_tolerance", gain_tolerance,
            "compensate global light changes whose gain differs from 1 by more than this; 1 = off (not in thesis)",
            Range(0.0, 1.0));
    v.Field("grey_texture", grey_texture,
            "grey footage: difference also over the intensity's two gradients (not in thesis)");
  }
  Status Validate() const;
};

// Blob extraction, thesis §3.2.1.
struct BlobOptions {
  // Smaller connected components are removed (§3.1 "small clusters").
  double min_area_person_area = 0.0234375;
  int connectivity = 8;  // Pixel connectivity of the components, 4 or 8.
  // Not in the thesis: a blob's pixels are smoothed inside its bounding box by
  // a box filter whose side is this fraction of the box's smaller side (0 =
  // none) before their integral image (Blob::pixel_integral) is taken; the
  // pedestrian level's pixel_overlap counts the smoothed pixels, so a blob's
  // interior weighs more than its ragged edges. A filter as wide as a person's
  // raised arms smears two stacked people back into one even blob.
  double pixel_blur_fraction = 0.5;

  template <typename V>
  void VisitFields(V& v) {
    v.Field("min_area_person_area", min_area_person_area,
            "smallest blob kept, fraction of a person's box area; smaller clusters removed (§3.1)", Range(0.0, 10.0));
    v.Field("connectivity", connectivity, "pixel connectivity of blobs, 4 or 8 (§3.2.1)");
    v.Field("pixel_blur_fraction", pixel_blur_fraction,
            "side of the box filter smoothing a blob's pixels for pixel overlaps, as a fraction of the blob box's "
            "smaller side; 0 = none (not in thesis)",
            Range(0.0, 4.0));
  }
  Status Validate() const;
};

// Blob graph between consecutive frames, thesis §3.2.2.
struct BlobGraphOptions {
  // Locality constraint: boxes are connected if their overlap is at least this
  // fraction of the smaller box, using the predicted box. The thesis's one half
  // relies on "a relatively high frame rate"; 0.3 keeps the blobs of people
  // connected down to 5 frames/s (docs/RESULTS.md, option choices).
  double min_overlap_fraction = 0.3;
  // Velocity weight beta of (3.3) (thesis: 0.5 per frame, found empirically),
  // as the half-life of the old velocity's weight: beta = 1 - 0.5^(dt / this),
  // 0.5 at 10 frames/s, so that the smoothing spans the same time at any rate.
  double velocity_half_life_s = 0.1;
  // Search nodes allowed per connected component when enumerating dense valid
  // graphs; when hit, the component falls back to a greedy graph and the run
  // summary counts it ("graph_bound_hits").
  int max_search_nodes = 20000;

  template <typename V>
  void VisitFields(V& v) {
    v.Field("min_overlap_fraction", min_overlap_fraction,
            "locality: box overlap >= this fraction of the smaller box (§3.2.2; thesis 0.5)", Range(0.0, 1.0));
    v.Field("velocity_half_life_s", velocity_half_life_s,
            "half-life of the old velocity in the blob velocity update (3.3), s; beta = 0.5 at 10 frames/s",
            Range(1e-4, 100.0));
    v.Field("max_search_nodes", max_search_nodes,
            "enumeration bound per graph component; greedy fallback when hit (§3.2.2)", Range(1, 100000000));
  }
  Status Validate() const;
};

// Camera from the thesis's parameters (§1.5); used when height_m > 0 and no
// calibration file is given to the Tracker.
struct CameraOptions {
  double height_m = 0;            // Optical centre above the ground, m; 0 = no camera.
  double tilt_deg = 30;           // Pitch below the horizon, degrees.
  double focal_frame_h = 1.3889;  // Focal length in frame heights; principal point at the centre.

  template <typename V>
  void VisitFields(V& v) {
    v.Field("height_m", height_m, "camera height above the ground, m; 0 = no camera (§1.5)", Range(0.0, 10000.0));
    v.Field("tilt_deg", tilt_deg, "camera tilt below the horizon, degrees (§1.5)", Range(0.5, 90.0));
    v.Field("focal_frame_h", focal_frame_h, "focal length, frame heights (§1.5)", Range(0.01, 1000.0));
  }
  Status Validate() const;
};

// Pedestrian level, thesis §3.3: the Kalman filter's dynamics and measurements.
struct PedestrianDynamicsOptions {
  // Acceleration variance q of Q (§3.3.1): (person heights/s^2)^2 for 2-D
  // dynamics, (m/s^2)^2 for 3-D.
  double acceleration_variance_person_h = 0.15625;
  double acceleration_variance_m = 0.5;
  // Measurement sigma at full cover; sigma / covered fraction (§3.3.2.3).
  double measurement_sigma_person_h = 0.0375;
  double min_cover_for_sigma = 0.05;  // Covered fractions below this count as this.
  // Not in the thesis: validation gate. A measured position whose squared
  // Mahalanobis distance to the prediction exceeds the gate is not used (the
  // pedestrian coasts on its prediction), e.g. when the relaxation pulls a
  // pedestrian onto somebody it passes. Wider than the chi-square 99.9% point
  // (13.8) because relaxed positions are not Gaussian; the 2-D dynamics gain
  // nothing from a gate. 0 = no gate.
  double measurement_gate_sq_3d = 30;
  double measurement_gate_sq_2d = 0;
  // Initial uncertainty of a new pedestrian: position and velocity standard
  // deviations (2-D dynamics in person heights, 3-D in metres; per second for velocity).
  double initial_position_sigma_person_h = 0.0625;
  double initial_velocity_sigma_person_h_s = 0.5;
  double initial_position_sigma_m = 0.3;
  double initial_velocity_sigma_m = 1.0;

  template <typename V>
  void VisitFields(V& v) {
    v.Field("acceleration_variance_person_h", acceleration_variance_person_h,
            "q of Q for 2-D dynamics, (person heights/s^2)^2 (§3.3.1)", Range(0.0, 1e6));
    v.Field("acceleration_variance_m", acceleration_variance_m, "q of Q for 3-D dynamics, (m/s^2)^2 (§3.3.1)",
            Range(0.0, 1e6));
    v.Field("measurement_sigma_person_h", measurement_sigma_person_h,
            "measurement sigma at full cover, person heights; divided by the covered fraction (§3.3.2.3)",
            Range(1e-5, 100.0));
    v.Field("min_cover_for_sigma", min_cover_for_sigma, "floor of the covered fraction in sigma", Range(1e-4, 1.0));
    v.Field("measurement_gate_sq_3d", measurement_gate_sq_3d,
            "3-D dynamics: squared Mahalanobis distance above which a measurement is not used; 0 = no gate (not "
            "in thesis)",
            Range(0.0, 1e9));
    v.Field("measurement_gate_sq_2d", measurement_gate_sq_2d, "the same for the 2-D dynamics models", Range(0.0, 1e9));
    v.Field("initial_position_sigma_person_h", initial_position_sigma_person_h,
            "initial position sigma (2-D), person heights", Range(1e-6, 1e4));
    v.Field("initial_velocity_sigma_person_h_s", initial_velocity_sigma_person_h_s,
            "initial velocity sigma (2-D), person heights/s", Range(1e-6, 1e4));
    v.Field("initial_position_sigma_m", initial_position_sigma_m, "initial position sigma (3-D), m", Range(1e-6, 1e6));
    v.Field("initial_velocity_sigma_m", initial_velocity_sigma_m, "initial velocity sigma (3-D), m/s",
            Range(1e-6, 1e6));
  }
};

// Where a pedestrian is measured: the relaxation of §3.3.2.3, or the box of
// the blobs of a pedestrian alone.
struct PedestrianRelaxationOptions {
  // Not in the thesis: overlaps (relaxation, cover, rules a-d) count the
  // blob's own foreground pixels inside a box (an integral image per blob)
  // instead of §3.3.2.3's box intersection x blob density, which spreads a
  // blob's pixels evenly over its bounding box: in a merged blob of two people
  // one above the other, a box slid down onto the nearer person grows with
  // perspective and would score more there. false = the thesis's density.
  bool pixel_overlap = true;
  // Start step, halved down to the end step (thesis: 64 px down to 1 px for
  // people about 80 px tall).
  double start_step_person_h = 0.8;
  double end_step_person_h = 0.0125;
  // Not in the thesis: a pedestrian alone on its blobs whose joint box has a
  // person's size (height and width ratios to the model size within the
  // bounds below) is measured at that box's bottom centre instead of the
  // relaxed position, and its size adapts to the box height with time
  // constant size_adaptation_time_s.
  bool snap_isolated = true;
  double snap_min_height_ratio = 0.8;
  double snap_max_height_ratio = 1.25;
  double snap_min_width_ratio = 0.7;
  double snap_max_width_ratio = 1.6;
  double size_adaptation_time_s = 1.0;

  template <typename V>
  void VisitFields(V& v) {
    v.Field("pixel_overlap", pixel_overlap,
            "overlaps count the blob's own pixels in a box, not box intersection x blob density (not in thesis)");
    v.Field("start_step_person_h", start_step_person_h,
            "first relaxation step, person heights (§3.3.2.3, thesis 64 px)", Range(1e-4, 10.0));
    v.Field("end_step_person_h", end_step_person_h,
            "last relaxation step, person heights, at least 1 px (§3.3.2.3, thesis 1 px)",
            Range(1e-4, start_step_person_h));
    v.Field("snap_isolated", snap_isolated,
            "measure a pedestrian alone on person-sized blobs at their box (not in thesis)");
    v.Field("snap_min_height_ratio", snap_min_height_ratio, "blob/model height ratio, lower bound", Range(0.0, 10.0));
    v.Field("snap_max_height_ratio", snap_max_height_ratio, "blob/model height ratio, upper bound",
            Range(snap_min_height_ratio, 10.0));
    v.Field("snap_min_width_ratio", snap_min_width_ratio, "blob/model width ratio, lower bound", Range(0.0, 10.0));
    v.Field("snap_max_width_ratio", snap_max_width_ratio, "blob/model width ratio, upper bound",
            Range(snap_min_width_ratio, 10.0));
    v.Field("size_adaptation_time_s", size_adaptation_time_s, "time constant of the size adaptation, s",
            Range(0.0, 1e6));
  }
};

// Refinement (§3.3.2.5): blobs released and acquired (rules a, b),
// pedestrians created (c, d) and deleted (e), and duplicates merged.
struct PedestrianRefinementOptions {
  double release_fraction = 0.10;  // (a) overlap below this share of both sizes: blob released.
  double acquire_fraction = 0.10;  // (b) overlap above this share of either: blob acquired.
  // (b) extension: a pedestrian without blobs for t s tests rule b with its box
  // grown by this much per second on every side (its prediction grows uncertain).
  double reacquire_growth_person_h_s = 0.5;
  double min_blob_age_s = 0.4;          // (c) blobs tracked this long may create pedestrians.
  double create_cover_fraction = 0.30;  // (c, d) a new pedestrian must be this much covered.
  bool group_split = true;              // (d) extra pedestrians in a group blob.
  // (d) cover by the free part of the group blob an extra pedestrian needs.
  double group_cover_fraction = 0.5;
  double max_absence_s = 2.0;        // (e) deleted after this long without blobs, s.
  double min_inside_fraction = 0.5;  // (e) deleted when less of its box than this is in view.
  // Not in the thesis: two pedestrians whose boxes overlap with IoU above
  // duplicate_iou for duplicate_s in a row are one; the younger is deleted.
  // Only when their image velocities differ by less than
  // duplicate_max_speed_person_h_s: people who cross each other move apart.
  double duplicate_iou = 0.5;
  double duplicate_s = 0.7;
  double duplicate_max_speed_person_h_s = 1.25;

  template <typename V>
  void VisitFields(V& v) {
    v.Field("release_fraction", release_fraction, "(a) release a blob below this overlap share (§3.3.2.5)",
            Range(0.0, 1.0));
    v.Field("acquire_fraction", acquire_fraction, "(b) acquire a free blob above this overlap share", Range(0.0, 1.0));
    v.Field("reacquire_growth_person_h_s", reacquire_growth_person_h_s,
            "(b) box growth per second without blobs when re-acquiring, person heights/s (not in thesis)",
            Range(0.0, 100.0));
    v.Field("min_blob_age_s", min_blob_age_s, "(c) blob age needed to create a pedestrian, s", Range(0.0, 1e4));
    v.Field("create_cover_fraction", create_cover_fraction,
            "(c, d) cover a new pedestrian needs (§3.3.2.5, thesis 0.3)", Range(0.0, 1.0));
    v.Field("group_split", group_split, "(d) create extra pedestrians in group blobs");
    v.Field("group_cover_fraction", group_cover_fraction,
            "(d) cover by the free part of a group blob an extra pedestrian needs", Range(0.0, 1.0));
    v.Field("max_absence_s", max_absence_s, "(e) delete after this long without blobs, s", Range(0.0, 1e6));
    v.Field("min_inside_fraction", min_inside_fraction, "(e) delete when less of the box is in view", Range(0.0, 1.0));
    v.Field("duplicate_iou", duplicate_iou, "boxes overlapping above this IoU ... (not in thesis)", Range(0.0, 1.0));
    v.Field("duplicate_s", duplicate_s, "... for this long, s: the younger is deleted", Range(0.0, 1e4));
    v.Field("duplicate_max_speed_person_h_s", duplicate_max_speed_person_h_s,
            "... if their image velocities differ by less than this, person heights/s", Range(0.0, 1e4));
  }
};

// Not in the thesis: appearance. While a pedestrian's box overlaps no other
// pedestrian's by more than max_overlap of its area, the colour histogram
// (HSV, 8x4x4 bins) of the foreground pixels in its box is averaged with time
// constant time_s. Two pedestrians that were both learnt for at least min_s
// and whose histograms are further apart than duplicate_min_distance
// (Bhattacharyya, [0, 1]) are two people standing together, never a
// duplicate (1 = appearance unused). A box half off its person sees other
// colours too, so the distance is set above what such boxes differ by.
//
// Identity by appearance, for boxes wholly in view:
//  - Two pedestrians whose boxes overlapped, and that are both alone again,
//    exchange identities (id, appearance, age) when the frame's histograms
//    match each other's learnt appearances better than their own, by more
//    than swap_margin (a sum of two Bhattacharyya distances): people who
//    crossed and whose boxes came out on the wrong person. 2 = off.
//  - A pedestrian alone whose frame histogram is further than
//    change_distance from its learnt appearance for change_s in a row (not
//    learnt meanwhile) is another person: its track ends and a new one begins
//    (a box left on someone else when its person walked out of a group or out
//    of view). 1 = off.
struct PedestrianAppearanceOptions {
  double max_overlap = 0.05;
  double time_s = 1.0;
  double min_s = 2.0;
  double duplicate_min_distance = 0.65;
  double swap_margin = 0.2;
  double change_distance = 0.6;
  double change_s = 1.0;

  template <typename V>
  void VisitFields(V& v) {
    v.Field("max_overlap", max_overlap,
            "appearance is learnt while other boxes cover at most this share of the box (not in thesis)",
            Range(0.0, 1.0));
    v.Field("time_s", time_s, "time constant of the colour histogram's average, s", Range(1e-3, 1e4));
    v.Field("min_s", min_s, "learning time before the appearance is used, s", Range(0.0, 1e6));
    v.Field("duplicate_min_distance", duplicate_min_distance,
            "pedestrians whose appearances differ by more (Bhattacharyya) are never duplicates; 1 = off",
            Range(0.0, 1.0));
    v.Field("swap_margin", swap_margin,
            "two pedestrians apart again after their boxes overlapped swap identities when the swapped "
            "appearance distances are smaller by more than this (sum of two Bhattacharyya distances); 2 = off",
            Range(0.0, 2.0));
    v.Field("change_distance", change_distance,
            "a pedestrian alone whose histogram is further than this from its learnt appearance for "
            "change_s gets a new identity (track); 1 = off",
            Range(0.0, 1.0));
    v.Field("change_s", change_s, "time in a row of a changed appearance before a pedestrian gets a new identity, s",
            Range(0.0, 1e6));
  }
};

// Pedestrian level, thesis §3.3: the model and the size of the object, and
// the options of each stage.
struct PedestrianOptions {
  // Pedestrian model (§3.3.1): 2d2d = 2-D dynamics + 2-D shape, 2d3d = 2-D
  // dynamics + 3-D shape, 3d3d = 3-D dynamics + 3-D shape (EKF). The 3-D
  // ones need a camera; without one the tracker runs 2d2d.
  PedestrianModel model = PedestrianModel::k3D3D;
  // Object kind written on the tracks (pedestrian, or vehicle, §3.4.1).
  ObjectKind kind = ObjectKind::kPedestrian;
  double object_height_m = 1.75;  // Average pedestrian height, m (3-D shape).
  double object_width_m = 0.7;    // Average pedestrian box width, m (3-D shape).
  // Expected image height of a person as a fraction of the frame height: the
  // 2-D shape's patch without a camera, and the unit of every `_person_h` option.
  double person_height_frame_h = 5.0 / 36;  // 80 px in 576 lines.
  double person_width_ratio = 0.4;          // 2-D patch width / height.
  PedestrianDynamicsOptions dynamics;
  PedestrianRelaxationOptions relaxation;
  PedestrianRefinementOptions refinement;
  PedestrianAppearanceOptions appearance;

  template <typename V>
  void VisitFields(V& v) {
    v.Field("model", model, "pedestrian model: 2d2d, 2d3d or 3d3d (§3.3.1)");
    v.Field("kind", kind, "object kind on the tracks: pedestrian or vehicle (§3.4.1)");
    v.Field("object_height_m", object_height_m, "average object height, m (§3.3.1)", Range(0.01, 100.0));
    v.Field("object_width_m", object_width_m, "average object width, m (§3.3.1)", Range(0.01, 100.0));
    v.Field("person_height_frame_h", person_height_frame_h,
            "expected image height of a person, frame heights: the 2-D patch and the unit of _person_h options",
            Range(0.005, 2.0));
    v.Field("person_width_ratio", person_width_ratio, "2-D patch width / height", Range(0.05, 20.0));
    v.Group("dynamics", dynamics);
    v.Group("relaxation", relaxation);
    v.Group("refinement", refinement);
    v.Group("appearance", appearance);
  }
  Status Validate() const;
};

struct TrackerOptions {
  BackgroundOptions background;
  BlobOptions blob;
  BlobGraphOptions blob_graph;
  CameraOptions camera;
  PedestrianOptions pedestrian;
  // Frames are scaled to this many lines (and square pixels) right after
  // decoding; 0 = the video's own height.
  int working_height = 576;
  TrackerOutput output = TrackerOutput::kPedestrian;
  double min_track_s = 0.5;  // Tracks seen for less time are dropped at Finish().
  // Frame interval used when timestamps do not increase (broken stream times), ms.
  double fallback_frame_interval_ms = 100.0;

  template <typename V>
  void VisitFields(V& v) {
    v.Group("background", background);
    v.Group("blob", blob);
    v.Group("blob_graph", blob_graph);
    v.Group("camera", camera);
    v.Group("pedestrian", pedestrian);
    v.Field("working_height", working_height,
            "lines of the frames the tracker works on (scaled once after decoding); 0 = the video's own",
            Range(0, 8640));
    v.Field("output", output, "tracks to output: pedestrian (§3.3) or blob (§3.2)");
    v.Field("min_track_s", min_track_s, "tracks seen for less time are dropped, s", Range(0.0, 1e6));
    v.Field("fallback_frame_interval_ms", fallback_frame_interval_ms,
            "frame interval assumed when timestamps do not increase, ms", Range(1e-3, 1e6));
  }
  Status Validate() const;
};

}  // namespace vidx

namespace vidx {

// The vehicle application of thesis §3.4.1: the same tracker with a vehicle's
// size and dynamics instead of a pedestrian's (tracks of kind "vehicle").
TrackerOptions VehicleTrackerOptions();

// Named sets of tracker options (`vidx index --preset NAME`).
enum class TrackerPreset {
  kDefault,
  // Each frame's output depends only on the frames up to it: the training
  // period is not replayed and no track is dropped for being short.
  kCausal,
  kVehicle,  // VehicleTrackerOptions().
};
template <>
struct EnumNames<TrackerPreset> {
  static constexpr EnumName<TrackerPreset> kTable[] = {
      {TrackerPreset::kDefault, "default"}, {TrackerPreset::kCausal, "causal"}, {TrackerPreset::kVehicle, "vehicle"}};
};
TrackerOptions TrackerPresetOptions(TrackerPreset preset);

}  // namespace vidx
