// Options of every tracker level, nested as TrackerOptions. Every field has
// a default (from the thesis where it gives one), a unit in its name and a doc
// string used by `vidx index --help`. Validate() names the bad field.
#pragma once

#include <string>

#include "core/status.h"

namespace vidx {

// Image level, thesis §3.1: low-pass filter, subtraction from a learned
// background, a fixed threshold slightly above the largest fluctuation seen in
// the training period, one erosion then one dilation, slow recursive update.
struct BackgroundOptions {
  // "thesis" (§3.1, below), or OpenCV's adaptive models "mog2" / "knn" behind the
  // same interface (their own thresholds; shadows are dropped).
  std::string method = "thesis";
  int mog2_history_frames = 500;     // MOG2/KNN history length, frames.
  double mog2_var_threshold = 16;    // MOG2 squared Mahalanobis threshold.
  double knn_dist2_threshold = 400;  // KNN squared distance threshold.
  bool detect_shadows = true;        // MOG2/KNN shadow labelling (shadows are not foreground).
  // Frames that make up the background training period (§3.1).
  int training_frames = 50;
  // true: the first `training_frames` frames are buffered, the background is
  // learned from all of them, then they are replayed through the tracker, so
  // the training frames get output too (the output of those frames then depends
  // on the whole training period). false: strictly causal; no output (empty
  // foreground) until the training period is over.
  bool replay_training_frames = true;
  // Standard deviation of the Gaussian low-pass filter, px (§3.1); 0 = off.
  double blur_sigma_px = 1.0;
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
  // maximum fluctuation, i.e. scale 1 and a small margin).
  double threshold_scale = 3.5;
  double threshold_margin_gray = 2.0;
  // Bounds of the learned threshold, grey levels.
  double min_threshold_gray = 10.0;
  double max_threshold_gray = 80.0;
  // Side of the square structuring element of the single erosion and dilation, px.
  int morphology_kernel_px = 3;
  // Weight of the new frame in the very slow recursive background update
  // B <- (1 - a) B + a I at background pixels (§3.1), per frame.
  double update_rate = 0.005;
  // Weight of the same update at foreground pixels (0 in the thesis). A small
  // value dissolves "ghosts" left by people who stood still during training,
  // at the price of absorbing people who stand still much longer.
  double foreground_update_rate = 0.0;
  // Ghosts: a blob tracked for at least ghost_min_age_frames that moves slower
  // than ghost_max_speed_px_s and whose boundary edges are weaker in the frame
  // than in the background (ratio below ghost_edge_ratio) is absorbed into the
  // background (it is where something stood during training). 0 frames = off.
  int ghost_min_age_frames = 10;
  double ghost_max_speed_px_s = 10.0;
  double ghost_edge_ratio = 0.8;

  template <typename V>
  void VisitFields(V& v) {
    v.Field("method", method, "background model: thesis (§3.1), mog2 or knn (OpenCV)");
    v.Field("mog2_history_frames", mog2_history_frames, "MOG2/KNN history, frames");
    v.Field("mog2_var_threshold", mog2_var_threshold, "MOG2 variance threshold");
    v.Field("knn_dist2_threshold", knn_dist2_threshold, "KNN squared distance threshold");
    v.Field("detect_shadows", detect_shadows, "MOG2/KNN: detect shadows and drop them");
    v.Field("training_frames", training_frames, "frames in the background training period (§3.1)");
    v.Field("replay_training_frames", replay_training_frames,
            "buffer the training frames, learn, then replay them so they get output too (§3.1)");
    v.Field("blur_sigma_px", blur_sigma_px, "Gaussian low-pass filter sigma, px; 0 = off (§3.1)");
    v.Field("use_color", use_color, "colour difference (max over B,G,R) instead of grey (§3.1)");
    v.Field("fluctuation_temporal_quantile", fluctuation_temporal_quantile,
            "per-pixel temporal quantile of the training deviation; 1 = thesis maximum (§3.1)");
    v.Field("fluctuation_spatial_quantile", fluctuation_spatial_quantile,
            "quantile over pixels giving the fixed threshold; 1 = maximum (§3.1)");
    v.Field("threshold_scale", threshold_scale,
            "threshold = scale * fluctuation + margin (§3.1 'slightly above': 1)");
    v.Field("threshold_margin_gray", threshold_margin_gray,
            "threshold = scale * fluctuation + this margin, grey levels (§3.1)");
    v.Field("min_threshold_gray", min_threshold_gray, "lower bound of the threshold, grey levels");
    v.Field("max_threshold_gray", max_threshold_gray, "upper bound of the threshold, grey levels");
    v.Field("morphology_kernel_px", morphology_kernel_px,
            "square kernel side of the one erosion and one dilation, px (§3.1)");
    v.Field("update_rate", update_rate,
            "recursive background update weight per frame at background pixels (§3.1)");
    v.Field("foreground_update_rate", foreground_update_rate,
            "the same update at foreground pixels (dissolves training ghosts), 0 = thesis");
    v.Field("ghost_min_age_frames", ghost_min_age_frames,
            "age before a still blob is tested for being a training ghost, frames; 0 = off");
    v.Field("ghost_max_speed_px_s", ghost_max_speed_px_s, "only blobs slower than this, px/s");
    v.Field("ghost_edge_ratio", ghost_edge_ratio,
            "ghost if frame/background boundary edge ratio is below this");
  }
  Status Validate() const;
};

// Blob extraction, thesis §3.2.1.
struct BlobOptions {
  int min_area_px = 60;  // Smaller connected components are removed (§3.1 "small clusters").
  int connectivity = 8;  // Pixel connectivity of the components, 4 or 8.
  // Not in the thesis: a blob's pixels are smoothed inside its bounding box
  // by a box filter whose side is this fraction of the box's smaller side
  // (0 = none) before their integral image (Blob::pixel_integral) is taken;
  // the pedestrian level's pixel_overlap counts the smoothed pixels. Mass
  // spread past the box is dropped, so a blob's interior weighs more than its
  // ragged edges. Session 11 (docs/RESULTS.md), 0 / 0.5 / 1.0:
  //  - PETS09 S2.L1, mean of five runs with the Kalman noise perturbed: HOTA
  //    52.5 / 54.2 / 55.5, MOTA 68.5 / 74.6 / 73.3, IDF1 66.4 / 70.3 / 72.7;
  //    the thesis's density: 53.9 / 71.9 / 70.9;
  //  - action-segment F1 on the composite sets 21-28: 0.802 / 0.829 / 0.785;
  //    the density: 0.776. A filter as wide as a person's raised arms
  //    smears two stacked people back into one even blob.
  double pixel_blur_fraction = 0.5;

  template <typename V>
  void VisitFields(V& v) {
    v.Field("min_area_px", min_area_px, "smallest blob kept, px; smaller clusters removed (§3.1)");
    v.Field("connectivity", connectivity, "pixel connectivity of blobs, 4 or 8 (§3.2.1)");
    v.Field("pixel_blur_fraction", pixel_blur_fraction,
            "side of the box filter smoothing a blob's pixels for pixel overlaps, as a fraction of the blob box's "
            "smaller side; 0 = none (not in thesis)");
  }
  Status Validate() const;
};

// Blob graph between consecutive frames, thesis §3.2.2.
struct BlobGraphOptions {
  // Locality constraint: boxes are connected if their overlap is at least this
  // fraction of the smaller box (thesis: one half), using the predicted box.
  double min_overlap_fraction = 0.5;
  // Velocity weight beta of (3.3) (thesis: 0.5, found empirically).
  double velocity_beta = 0.5;
  // Search nodes allowed per connected component when enumerating dense valid
  // graphs; when hit, the component falls back to a greedy graph and the run
  // summary counts it ("graph_bound_hits").
  int max_search_nodes = 20000;

  template <typename V>
  void VisitFields(V& v) {
    v.Field("min_overlap_fraction", min_overlap_fraction,
            "locality: box overlap >= this fraction of the smaller box (§3.2.2, thesis 0.5)");
    v.Field("velocity_beta", velocity_beta, "beta of the blob velocity update (3.3), thesis 0.5");
    v.Field("max_search_nodes", max_search_nodes,
            "enumeration bound per graph component; greedy fallback when hit (§3.2.2)");
  }
  Status Validate() const;
};

// Camera from the thesis's parameters (§1.5); used when height_m > 0 and no
// calibration file is given to the Tracker.
struct CameraOptions {
  double height_m = 0;      // Optical centre above the ground, m; 0 = no camera.
  double tilt_deg = 30;     // Pitch below the horizon, degrees.
  double focal_px = 800;    // Focal length, px; principal point at the image centre.

  template <typename V>
  void VisitFields(V& v) {
    v.Field("height_m", height_m, "camera height above the ground, m; 0 = no camera (§1.5)");
    v.Field("tilt_deg", tilt_deg, "camera tilt below the horizon, degrees (§1.5)");
    v.Field("focal_px", focal_px, "focal length, px (§1.5)");
  }
  Status Validate() const;
};

// Pedestrian level, thesis §3.3.
struct PedestrianOptions {
  // Pedestrian model (§3.3.1): "2d2d" = 2-D dynamics + 2-D shape, "2d3d" = 2-D
  // dynamics + 3-D shape, "3d3d" = 3-D dynamics + 3-D shape (EKF). The 3-D
  // ones need a camera; without one the tracker runs "2d2d".
  std::string model = "3d3d";
  // Object kind written on the tracks ("pedestrian", or "vehicle", §3.4.1).
  std::string kind = "pedestrian";
  double object_height_m = 1.75;  // Average pedestrian height, m (3-D shape).
  double object_width_m = 0.7;    // Average pedestrian box width, m (3-D shape).
  // 2-D shape without a camera: the fixed patch size, px.
  double fixed_width_px = 32;
  double fixed_height_px = 80;
  // Acceleration variance q of Q (§3.3.1): (px/s^2)^2 for 2-D dynamics, (m/s^2)^2 for 3-D.
  double acceleration_variance_px = 1000;
  double acceleration_variance_m = 0.5;
  // Measurement sigma at full cover, px; sigma = sigma_px / covered fraction (§3.3.2.3).
  double measurement_sigma_px = 3.0;
  double min_cover_for_sigma = 0.05;  // Covered fractions below this count as this.
  // Not in the thesis: validation gate. A measured position whose squared
  // Mahalanobis distance to the prediction exceeds the gate is not used (the
  // pedestrian coasts on its prediction), e.g. when the relaxation pulls a
  // pedestrian onto somebody it passes, or a runner leaving the view onto
  // somebody coming in; 0 = no gate. One gate per dynamics model, measured
  // on PETS09 S2.L1 (docs/RESULTS.md): with the 3-D (EKF) dynamics a gate of
  // 30 raises HOTA 52.7 -> 56.2 and IDF1 70.3 -> 74.8 (13.8, the chi-square
  // 99.9% point, is too tight: the relaxed positions are not Gaussian); with
  // the 2-D dynamics every gate tried was worse or equal, so none.
  double measurement_gate_sq_3d = 30;
  double measurement_gate_sq_2d = 0;
  // Not in the thesis: overlaps (relaxation, cover, rules a-d) count the
  // blob's own foreground pixels inside a box (an integral image per blob)
  // instead of §3.3.2.3's box intersection x blob density, which spreads a
  // blob's pixels evenly over its bounding box. A merged blob of two people
  // one above the other (the farther one's feet at the nearer one's head) is
  // a tall box of even density: a box slid down onto the nearer person grows
  // with perspective and scores more there, so the farther person's
  // pedestrian left its person and the nearer one's drifted off it (a person
  // waving behind one who stands, in the composite scenes: standing was found
  // 13 times of 24 on the sets 21-28, wave-both-hands 11; with pixels, 16 and
  // 19). The pixels are smoothed first (BlobOptions::pixel_blur_fraction).
  // false = the thesis's density.
  bool pixel_overlap = true;
  // Relaxation (§3.3.2.3): start step, halved down to the end step, px.
  int relaxation_start_step_px = 64;
  int relaxation_end_step_px = 1;
  // Refinement (§3.3.2.5).
  double release_fraction = 0.10;   // (a) overlap below this share of both sizes: blob released.
  double acquire_fraction = 0.10;   // (b) overlap above this share of either: blob acquired.
  // (b) extension: a pedestrian without blobs for t s tests rule b with its box
  // grown by this much per second on every side (its prediction grows uncertain).
  double reacquire_growth_px_per_s = 20;
  int min_blob_age_frames = 4;      // (c) blobs tracked at least this long may create pedestrians.
  double create_cover_fraction = 0.30;  // (c, d) a new pedestrian must be this much covered.
  bool group_split = true;          // (d) extra pedestrians in a group blob.
  // (d) cover by the free part of the group blob an extra pedestrian needs.
  double group_cover_fraction = 0.5;
  // Not in the thesis: two pedestrians whose boxes overlap with IoU above
  // duplicate_iou for duplicate_frames cycles in a row are one; the younger is deleted.
  // Only when their image velocities differ by less than duplicate_max_speed_px_s
  // (people who cross each other move apart and are kept). 100 px/s: PETS09
  // results are the same from 100 up (60 costs IDF1 2.1), and two people
  // crossing in opposite directions in the composite scenes are kept.
  double duplicate_iou = 0.5;
  int duplicate_frames = 5;
  double duplicate_max_speed_px_s = 100;
  // Not in the thesis: appearance. While a pedestrian's box overlaps no other
  // pedestrian's by more than appearance_max_overlap of its area, the colour
  // histogram (HSV, 8x4x4 bins) of the foreground pixels in its box is
  // averaged at appearance_rate per cycle. Two pedestrians that both have at
  // least appearance_min_frames such cycles and whose histograms are further
  // apart than duplicate_min_appearance_distance (Bhattacharyya, [0, 1]) are
  // two people standing together, never a duplicate (1 = appearance unused).
  // On PETS09 S2.L1 the pedestrians the rule deletes rightly (a box half off
  // its person sees other colours) differ by 0.25-0.8, but those that differ
  // by more than 0.65 were alone for under 20 cycles; differently dressed
  // people in the composite scenes differ by 0.7-0.9. At 0.65 and 20 cycles
  // every PETS09 result is unchanged (5 cycles cost 2d3d 2.6 MOTA).
  double appearance_max_overlap = 0.05;
  double appearance_rate = 0.1;
  int appearance_min_frames = 20;
  double duplicate_min_appearance_distance = 0.65;
  // Not in the thesis: identity by appearance, for boxes wholly in view.
  //  - Two pedestrians whose boxes overlapped, and that are both alone again,
  //    exchange identities (id, appearance, age) when the frame's histograms
  //    match each other's learnt appearances better than their own, by more
  //    than appearance_swap_margin (a sum of two Bhattacharyya distances):
  //    people who crossed and whose boxes came out on the wrong person.
  //    2 = off.
  //  - A pedestrian alone whose frame histogram is further than
  //    appearance_change_distance from its learnt appearance for
  //    appearance_change_frames cycles in a row (not learnt meanwhile) is
  //    another person: it gets a new identity, i.e. its track ends and a new
  //    one begins (a box left on someone else when its person walked out of a
  //    group or out of view). 1 = off.
  double appearance_swap_margin = 0.2;
  double appearance_change_distance = 0.6;
  int appearance_change_frames = 10;
  // Not in the thesis: a pedestrian alone on its blobs whose joint box has a
  // person's size (height and width ratios to the model size within the
  // bounds below) is measured at that box's bottom centre instead
  // of the relaxed position, and its size adapts to the box height at this rate.
  bool snap_isolated = true;
  double snap_min_height_ratio = 0.8;
  double snap_max_height_ratio = 1.25;
  double snap_min_width_ratio = 0.7;
  double snap_max_width_ratio = 1.6;
  double size_adaptation_rate = 0.1;
  double max_absence_ms = 2000;     // (e) deleted after this long without blobs, ms.
  double min_inside_fraction = 0.5; // (e) deleted when less of its box than this is in view.
  // Initial uncertainty of a new pedestrian: position and velocity standard deviations
  // in state units (px or m, per second for velocity).
  double initial_position_sigma_px = 5;
  double initial_velocity_sigma_px = 40;
  double initial_position_sigma_m = 0.3;
  double initial_velocity_sigma_m = 1.0;

  template <typename V>
  void VisitFields(V& v) {
    v.Field("model", model, "pedestrian model: 2d2d, 2d3d or 3d3d (§3.3.1)");
    v.Field("kind", kind, "object kind on the tracks: pedestrian or vehicle (§3.4.1)");
    v.Field("object_height_m", object_height_m, "average object height, m (§3.3.1)");
    v.Field("object_width_m", object_width_m, "average object width, m (§3.3.1)");
    v.Field("fixed_width_px", fixed_width_px, "2-D shape patch width without a camera, px");
    v.Field("fixed_height_px", fixed_height_px, "2-D shape patch height without a camera, px");
    v.Field("acceleration_variance_px", acceleration_variance_px,
            "q of Q for 2-D dynamics, (px/s^2)^2 (§3.3.1)");
    v.Field("acceleration_variance_m", acceleration_variance_m,
            "q of Q for 3-D dynamics, (m/s^2)^2 (§3.3.1)");
    v.Field("measurement_sigma_px", measurement_sigma_px,
            "measurement sigma at full cover, px; divided by the covered fraction (§3.3.2.3)");
    v.Field("min_cover_for_sigma", min_cover_for_sigma, "floor of the covered fraction in sigma");
    v.Field("measurement_gate_sq_3d", measurement_gate_sq_3d,
            "3-D dynamics: squared Mahalanobis distance above which a measurement is not used; 0 = no gate (not in thesis)");
    v.Field("measurement_gate_sq_2d", measurement_gate_sq_2d, "the same for the 2-D dynamics models");
    v.Field("pixel_overlap", pixel_overlap,
            "overlaps count the blob's own pixels in a box, not box intersection x blob density (not in thesis)");
    v.Field("relaxation_start_step_px", relaxation_start_step_px,
            "first relaxation step, px (§3.3.2.3, thesis 64)");
    v.Field("relaxation_end_step_px", relaxation_end_step_px,
            "last relaxation step, px (§3.3.2.3, thesis 1)");
    v.Field("release_fraction", release_fraction, "(a) release a blob below this overlap share (§3.3.2.5)");
    v.Field("acquire_fraction", acquire_fraction, "(b) acquire a free blob above this overlap share");
    v.Field("reacquire_growth_px_per_s", reacquire_growth_px_per_s,
            "(b) box growth per second without blobs when re-acquiring, px/s (not in thesis)");
    v.Field("min_blob_age_frames", min_blob_age_frames, "(c) blob age needed to create a pedestrian");
    v.Field("create_cover_fraction", create_cover_fraction,
            "(c, d) cover a new pedestrian needs (§3.3.2.5, thesis 0.3)");
    v.Field("group_split", group_split, "(d) create extra pedestrians in group blobs");
    v.Field("group_cover_fraction", group_cover_fraction,
            "(d) cover by the free part of a group blob an extra pedestrian needs");
    v.Field("duplicate_iou", duplicate_iou, "boxes overlapping above this IoU ... (not in thesis)");
    v.Field("duplicate_frames", duplicate_frames, "... for this many cycles: the younger is deleted");
    v.Field("duplicate_max_speed_px_s", duplicate_max_speed_px_s,
            "... if their image velocities differ by less than this, px/s");
    v.Field("appearance_max_overlap", appearance_max_overlap,
            "appearance is learnt while other boxes cover at most this share of the box (not in thesis)");
    v.Field("appearance_rate", appearance_rate, "per-cycle learning rate of the colour histogram");
    v.Field("appearance_min_frames", appearance_min_frames, "cycles of learning before the appearance is used");
    v.Field("duplicate_min_appearance_distance", duplicate_min_appearance_distance,
            "pedestrians whose appearances differ by more (Bhattacharyya) are never duplicates; 1 = off");
    v.Field("appearance_swap_margin", appearance_swap_margin,
            "two pedestrians apart again after their boxes overlapped swap identities when the swapped "
            "appearance distances are smaller by more than this (sum of two Bhattacharyya distances); 2 = off");
    v.Field("appearance_change_distance", appearance_change_distance,
            "a pedestrian alone whose histogram is further than this from its learnt appearance for "
            "appearance_change_frames cycles gets a new identity (track); 1 = off");
    v.Field("appearance_change_frames", appearance_change_frames,
            "cycles in a row of a changed appearance before a pedestrian gets a new identity");
    v.Field("snap_isolated", snap_isolated,
            "measure a pedestrian alone on person-sized blobs at their box (not in thesis)");
    v.Field("snap_min_height_ratio", snap_min_height_ratio, "blob/model height ratio, lower bound");
    v.Field("snap_max_height_ratio", snap_max_height_ratio, "blob/model height ratio, upper bound");
    v.Field("snap_min_width_ratio", snap_min_width_ratio, "blob/model width ratio, lower bound");
    v.Field("snap_max_width_ratio", snap_max_width_ratio, "blob/model width ratio, upper bound");
    v.Field("size_adaptation_rate", size_adaptation_rate, "per-cycle rate of the size adaptation");
    v.Field("max_absence_ms", max_absence_ms, "(e) delete after this long without blobs, ms");
    v.Field("min_inside_fraction", min_inside_fraction, "(e) delete when less of the box is in view");
    v.Field("initial_position_sigma_px", initial_position_sigma_px, "initial position sigma, px");
    v.Field("initial_velocity_sigma_px", initial_velocity_sigma_px, "initial velocity sigma, px/s");
    v.Field("initial_position_sigma_m", initial_position_sigma_m, "initial position sigma (3-D), m");
    v.Field("initial_velocity_sigma_m", initial_velocity_sigma_m, "initial velocity sigma (3-D), m/s");
  }
  Status Validate() const;
};

struct TrackerOptions {
  BackgroundOptions background;
  BlobOptions blob;
  BlobGraphOptions blob_graph;
  CameraOptions camera;
  PedestrianOptions pedestrian;
  // Output: "pedestrian" tracks (§3.3) or the "blob" tracks of §3.2.
  std::string output = "pedestrian";
  int min_track_frames = 5;  // Tracks seen in fewer frames are dropped at Finish().
  // Frame interval used when timestamps do not increase (broken stream times), ms.
  double fallback_frame_interval_ms = 100.0;

  template <typename V>
  void VisitFields(V& v) {
    v.Group("background", background);
    v.Group("blob", blob);
    v.Group("blob_graph", blob_graph);
    v.Group("camera", camera);
    v.Group("pedestrian", pedestrian);
    v.Field("output", output, "tracks to output: pedestrian (§3.3) or blob (§3.2)");
    v.Field("min_track_frames", min_track_frames, "tracks seen in fewer frames are dropped");
    v.Field("fallback_frame_interval_ms", fallback_frame_interval_ms,
            "frame interval assumed when timestamps do not increase, ms");
  }
  Status Validate() const;
};

}  // namespace vidx

namespace vidx {

// The vehicle application of thesis §3.4.1: the same tracker with a vehicle's
// size and dynamics instead of a pedestrian's (tracks of kind "vehicle").
TrackerOptions VehicleTrackerOptions();

}  // namespace vidx
