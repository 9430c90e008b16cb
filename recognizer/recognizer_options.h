// Options of the action recognizer of thesis chapter 4, nested as
// RecognizerOptions. Every field has a default (from the thesis where it gives
// one), a unit in its name and a doc string; Validate() names the bad field
// and its allowed range. The options a model was trained with are recorded in
// the model (recognizer/action_model.h).
#pragma once

#include <string>
#include <vector>

#include "core/options.h"
#include "core/status.h"

namespace vidx {

// Channels of a "motion+flow" feature image: |M - I|, then the flow's +x, -x,
// +y and -y (recognizer/feature_image.h).
constexpr int kFlowFeatureChannels = 5;

// Channels of a feature image (§4.1; motion+flow is an extension).
enum class FeatureChannels { kMotion, kMotionFlow };
template <>
struct EnumNames<FeatureChannels> {
  static constexpr EnumName<FeatureChannels> kTable[] = {{FeatureChannels::kMotion, "motion"},
                                                         {FeatureChannels::kMotionFlow, "motion+flow"}};
};

// The classifiers of §4.2.3.2: minimum distance (md), minimum average
// distance (mad), minimum distance to average (mda).
enum class ClassifierKind { kMinimumDistance, kMinimumAverageDistance, kMinimumDistanceToAverage };
template <>
struct EnumNames<ClassifierKind> {
  static constexpr EnumName<ClassifierKind> kTable[] = {{ClassifierKind::kMinimumDistance, "md"},
                                                        {ClassifierKind::kMinimumAverageDistance, "mad"},
                                                        {ClassifierKind::kMinimumDistanceToAverage, "mda"}};
};

// How MDA centroids are built.
enum class CentroidMethod {
  // §4.2.3.2 as written: T-bar points, the k-th averaging the temporally
  // nearest point (relative time k / (T-bar - 1)) of every reference. Assumes
  // the training samples of a class are temporally aligned (§4.2.2.2).
  kTemporal,
  // For clips that are not aligned (an extension): the class medoid (the
  // reference with the smallest summed distance (4.10) to the others) is the
  // template, and each of its points averages, over every reference, the
  // reference's nearest point in eigenspace (unit-normalised points, as (4.9)
  // compares them).
  kAligned,
};

template <>
struct EnumNames<CentroidMethod> {
  static constexpr EnumName<CentroidMethod> kTable[] = {{CentroidMethod::kTemporal, "temporal"},
                                                        {CentroidMethod::kAligned, "aligned"}};
};

// Motion feature images, thesis §4.1.
struct FeatureImageOptions {
  double alpha = 0.3;             // IIR weight of the previous frame in (4.1); Figure 4.3 uses 0.3.
  double box_width_h = 0.9;       // Feature box width, in person heights (§4.1, Figure 4.4).
  double box_height_h = 1.1;      // Feature box height, in person heights; bottom on the base line.
  double full_scale_gray = 255;   // |M - I| in gray levels that maps to 1 ("normalised to [0,1]").
  double threshold = 0.05;        // Normalised values below this are set to 0 (§4.1).
  double lowpass_sigma_h = 0.01;  // Gaussian low-pass sigma, in person heights; 0 = off (§4.1).
  int warmup_frames = 1;          // Leading frames without a feature image (M starts at I_0).
  // Channels of a feature image. "motion" is the thesis's |M - I| alone.
  // "motion+flow" (an extension) adds four channels of optical flow between
  // I_{i-1} and I_i, half-wave rectified into +x, -x, +y, -y (the motion
  // descriptor of Efros et al., "Recognizing action at a distance", 2003):
  // |M - I| keeps neither the speed nor the direction of a motion, flow does
  // (a sideways wave from a raise, a run from a walk).
  FeatureChannels channels = FeatureChannels::kMotion;
  double flow_gain = 10;  // Channel value of a flow of 1 person height per frame.
  // The person's height the frames are scaled to for the flow, px, and
  // Farneback's iterations: 48 px and 1 iteration segment as well as larger
  // sizes and more iterations at a fraction of the cost (docs/experiments/).
  // The feature image itself is 31 px high.
  int flow_height_px = 48;
  int flow_iterations = 1;  // Farneback iterations per pyramid level (OpenCV's numIters).

  template <typename V>
  void VisitFields(V& v) {
    v.Field("alpha", alpha, "IIR filter weight alpha of (4.1), in (0,1]; 1 = frame differencing (§4.1, Fig. 4.3)");
    v.Field("box_width_h", box_width_h, "feature box width in person heights (§4.1: 0.9)", Range(0.1, 10.0));
    v.Field("box_height_h", box_height_h, "feature box height in person heights, bottom on the base line (§4.1: 1.1)",
            Range(0.1, 10.0));
    v.Field("full_scale_gray", full_scale_gray, "|M-I| in gray levels mapped to 1 when normalising to [0,1] (§4.1)",
            Range(1.0, 65535.0));
    v.Field("threshold", threshold, "normalised feature values below this become 0 (§4.1: 0.05)", Range(0.0, 1.0));
    v.Field("lowpass_sigma_h", lowpass_sigma_h, "Gaussian low-pass sigma in person heights, 0 = off (§4.1)",
            Range(0.0, 0.5));
    v.Field("warmup_frames", warmup_frames, "leading frames of a clip that give no feature image (filter warm-up)",
            Range(0, 1000));
    v.Field("channels", channels,
            "feature image channels: motion (|M-I|, §4.1) or motion+flow (adds half-wave rectified optical flow "
            "+x,-x,+y,-y; an extension)");
    v.Field("flow_gain", flow_gain, "flow channels: value of a flow of one person height per frame",
            Range(0.001, 1000.0));
    v.Field("flow_height_px", flow_height_px,
            "flow channels: person height the frames are scaled to for the optical flow, px", Range(8, 1024));
    v.Field("flow_iterations", flow_iterations, "flow channels: Farneback iterations per pyramid level", Range(1, 10));
  }
  // Channels per feature image: 1 (motion) or 5 (motion+flow).
  int ChannelCount() const { return channels == FeatureChannels::kMotionFlow ? kFlowFeatureChannels : 1; }
  Status Validate() const;
};

// Magnitude and size normalisation, thesis §4.2.1.
struct NormalizationOptions {
  int width_px = 25;      // Feature image width after size normalisation (§4.4.1: 25).
  int height_px = 31;     // Feature image height after size normalisation (§4.4.1: 31).
  bool magnitude = true;  // Divide by the action's 2-norm, times sqrt(frame count) (§4.2.1).

  template <typename V>
  void VisitFields(V& v) {
    v.Field("width_px", width_px, "normalised feature image width, px (§4.4.1: 25)", Range(1, 1024));
    v.Field("height_px", height_px, "normalised feature image height, px (§4.4.1: 31)", Range(1, 1024));
    v.Field("magnitude", magnitude, "magnitude normalisation by the action's 2-norm times sqrt(frames) (§4.2.1)");
  }
  // Values per channel of a normalised feature image.
  int PixelCount() const { return width_px * height_px; }
  Status Validate() const;
};

// Direction of travel: an action performed left-to-right and right-to-left is
// the same action. Clips whose person travels to the left are mirrored so
// that travel always points to the right (an extension; the thesis filmed one
// direction). Exception: labels whose image direction is the action itself
// (side-stepping to the person's left or right, seen from the front, are
// mirror images of each other) are compared unmirrored.
struct DirectionOptions {
  bool mirror_leftward = true;  // Mirror feature images of clips travelling to the left.
  double min_travel_h = 0.5;    // Net horizontal travel, in person heights, below which a clip is "in place".
  std::string directional_labels = "walk-left,walk-right";  // Comma-separated labels never mirrored.

  template <typename V>
  void VisitFields(V& v) {
    v.Field("mirror_leftward", mirror_leftward, "mirror feature images of clips whose person travels left");
    v.Field("min_travel_h", min_travel_h,
            "net horizontal travel in person heights below which a clip counts as in place", Range(0.0, 1000.0));
    v.Field("directional_labels", directional_labels,
            "comma-separated labels whose direction of travel is part of the action (never mirrored)");
  }
  // The labels of directional_labels, split at commas, blanks trimmed.
  std::vector<std::string> DirectionalLabels() const;
  Status Validate() const;
};

// Eigenspace, thesis §4.2.2.
struct EigenspaceOptions {
  int frames_per_sample = 12;  // L: evenly spaced feature images a training sample gives (§4.4.1: 12).
  int eigenvectors = 50;       // m: eigenvectors kept (§4.4.1: up to 50).
  // A training clip's reference manifold keeps every this many frames' points
  // (1 = all, as §4.2.3 does). Recognition's cost per frame grows with the
  // number of reference points.
  int reference_step_frames = 1;

  template <typename V>
  void VisitFields(V& v) {
    v.Field("frames_per_sample", frames_per_sample,
            "L, evenly spaced feature images per training sample (§4.2.2.2: 12)", Range(1, 10000));
    v.Field("eigenvectors", eigenvectors, "m, eigenvectors kept; clamped to the rank of the training data (§4.4.1: 50)",
            Range(1, 100000));
    v.Field("reference_step_frames", reference_step_frames,
            "reference manifolds keep every this many frames' points, 1 = all (§4.2.3); recognition cost grows with "
            "the points",
            Range(1, 100));
  }
  Status Validate() const;
};

// Classification, thesis §4.2.3.2.
struct ClassifierOptions {
  ClassifierKind method = ClassifierKind::kMinimumDistanceToAverage;  // Primary classifier (§4.2.3.2).
  CentroidMethod mda_centroid = CentroidMethod::kTemporal;            // How MDA centroids are built.
  // MAD averages the distances to a label's this many nearest reference
  // manifolds; 0 = all of them (the thesis's MAD; 1 would be MD).
  int mad_nearest = 0;

  template <typename V>
  void VisitFields(V& v) {
    v.Field("method", method,
            "primary classifier: md (minimum distance), mad (minimum average distance), mda (minimum distance to "
            "average) (§4.2.3.2)");
    v.Field("mad_nearest", mad_nearest,
            "MAD: mean distance to a label's this many nearest reference manifolds; 0 = all (§4.2.3.2)",
            Range(0, 1000000));
    v.Field("mda_centroid", mda_centroid,
            "MDA centroid points: temporal (temporally nearest points, §4.2.3.2, assumes aligned training clips) or "
            "aligned (nearest points to the class medoid's)");
  }
  Status Validate() const;
};

// Locating the person in a clip without boxes, thesis §4.3.2: background
// subtraction, horizontal position by frame-to-frame correlation of a
// top-third template, height from the largest blob height.
struct PersonLocatorOptions {
  double foreground_threshold_gray = 25;        // |I - background| above this is foreground, gray levels.
  int morphology_kernel_px = 3;                 // Opening/closing kernel of the foreground mask, px; 0 = off.
  double min_blob_area_fraction = 0.002;        // Smallest blob kept, as a fraction of the frame area.
  double template_height_fraction = 1.0 / 3.0;  // Top part of the person used as the template (§4.3.2: a third).
  double search_radius_h = 0.25;                // Horizontal correlation search radius, in person heights.
  double min_correlation = 0.5;                 // Below this normalised correlation the blob centre is used.
  double template_width_h = 0.4;                // Template width for RefineMidLines, in person heights.

  template <typename V>
  void VisitFields(V& v) {
    v.Field("foreground_threshold_gray", foreground_threshold_gray,
            "background subtraction threshold, gray levels (§4.3.2)", Range(0.0, 255.0));
    v.Field("morphology_kernel_px", morphology_kernel_px, "opening/closing kernel of the foreground mask, px, 0 = off",
            Range(0, 63));
    v.Field("min_blob_area_fraction", min_blob_area_fraction,
            "smallest foreground blob kept, fraction of the frame area", Range(0.0, 1.0));
    v.Field("template_height_fraction", template_height_fraction,
            "top part of the person used as correlation template (§4.3.2: 1/3)", Range(0.05, 1.0));
    v.Field("search_radius_h", search_radius_h, "horizontal correlation search radius, person heights (§4.3.2)",
            Range(0.0, 10.0));
    v.Field("template_width_h", template_width_h,
            "template width when refining given boxes' mid lines, person heights (§4.3.2)", Range(0.05, 2.0));
    v.Field("min_correlation", min_correlation,
            "normalised correlation below which the blob centre is used instead (§4.3.2)", Range(-1.0, 1.0));
  }
  Status Validate() const;
};

struct RecognizerOptions {
  FeatureImageOptions feature;
  NormalizationOptions normalization;
  DirectionOptions direction;
  EigenspaceOptions eigenspace;
  ClassifierOptions classifier;
  PersonLocatorOptions locator;
  // The person height of a clip is this quantile of its box heights (1 = the
  // maximum, as §4.3.2 takes the maximum blob height across the sequence).
  double height_quantile = 1.0;
  // Half-width, in frames, of a moving average of the boxes' mid line and base
  // line over the clip (0 = off); steadies the feature box against box jitter
  // (e.g. an arm stretching the box) while keeping steady travel.
  int box_smoothing_frames = 0;
  // Refine given boxes' mid lines by frame-to-frame correlation (§4.3.2,
  // "correlation can then be applied to find the exact displacement").
  bool refine_mid_lines = false;
  // Frame rate the model's training clips had, Hz (0 = unknown). The IIR
  // trail (4.1) and the frames per action cycle depend on it, so the indexer
  // samples faster footage down towards it (recognizer/track_segmenter.h).
  double fps = 0;
  // Recommended to the sliding-window segmenter (SegmenterOptions::
  // travel_gate; an addition to the thesis): a window travelling slower than
  // this times a label's fast (90th percentile) training speed cannot have
  // that label. Renderings seen end-on travel little in the image, so the
  // slow (10th percentile) speed of a many-view model is near zero and rules
  // nothing out; the fast one is the label's side-view pace. 0 = off.
  double travel_gate = 0;

  template <typename V>
  void VisitFields(V& v) {
    v.Group("feature", feature);
    v.Group("normalization", normalization);
    v.Group("direction", direction);
    v.Group("eigenspace", eigenspace);
    v.Group("classifier", classifier);
    v.Group("locator", locator);
    v.Field("height_quantile", height_quantile,
            "person height of a clip = this quantile of its box heights, 1 = max (§4.3.2)", Range(0.0, 1.0));
    v.Field("refine_mid_lines", refine_mid_lines,
            "refine given boxes' mid lines by frame-to-frame correlation of the top third of the person (§4.3.2)");
    v.Field("box_smoothing_frames", box_smoothing_frames,
            "half-width of a moving average of the boxes' mid and base lines, frames, 0 = off", Range(0, 1000));
    v.Field("fps", fps,
            "frame rate of the training clips, Hz, 0 = unknown; faster footage is sampled down to it when indexing",
            Range(0.0, 1000.0));
    v.Field("travel_gate", travel_gate,
            "recommended to the indexer: a window travelling slower than this times a label's fast (90th percentile) "
            "training speed cannot have it; 0 = off",
            Range(0.0, 1.0));
  }
  // Values per stacked feature image: width_px * height_px * channels.
  int FeatureDimension() const { return normalization.PixelCount() * feature.ChannelCount(); }
  Status Validate() const;
};

// Named sets of recognizer options (`vidx train --preset NAME`).
enum class RecognizerPreset {
  kThesis,  // The defaults: the thesis's motion image and MDA.
  // Flow channels, MAD over each label's 8 nearest references, reference
  // manifolds keeping every second frame: for footage with arm gestures
  // (the composite scenes' recipe, docs/RESULTS.md); indexing with such a
  // model costs about 1.7 times indexing tracks only.
  kGestures,
};
template <>
struct EnumNames<RecognizerPreset> {
  static constexpr EnumName<RecognizerPreset> kTable[] = {{RecognizerPreset::kThesis, "thesis"},
                                                          {RecognizerPreset::kGestures, "gestures"}};
};
RecognizerOptions RecognizerPresetOptions(RecognizerPreset preset);

}  // namespace vidx
