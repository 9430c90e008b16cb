// The action recognizer of thesis chapter 4 as three calls:
//   Train(clips, options) -> ActionModel
//   Classify(model, clip) -> ranked labels with distances (MD, MAD, MDA)
//   Evaluate(clips, options, protocol) -> report   (recognizer/evaluation.h)
//
// Pipeline per clip: person boxes (given, or located, §4.3.2) -> feature
// images (§4.1) -> direction of travel (mirror leftward clips) -> size and
// magnitude normalisation (§4.2.1) -> projection into the eigenspace (4.8)
// -> manifold distances (4.10) -> MD / MAD / MDA (§4.2.3.2).
//
// No I/O. Expected failures (a clip too short, no person found, bad
// options) are Status values that name the clip's source.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "core/check.h"
#include "core/status.h"
#include "recognizer/action_model.h"
#include "recognizer/classifier.h"
#include "recognizer/feature_image.h"
#include "recognizer/labelled_clip.h"
#include "recognizer/recognizer_options.h"

namespace vidx {

// The normalised feature images of one clip.
struct ActionFeatures {
  Eigen::MatrixXf images;          // n x T: stacked feature images (§4.2.2.2), normalised.
  std::vector<int> frame_indices;  // Frame of the clip each column belongs to.
  double height_px = 0;            // Person height used for the feature boxes.
  int travel_direction = 0;        // +1 right, -1 left, 0 in place.
  bool mirrored = false;           // `images` were mirrored so that travel points right.
  double speed_h_s = -1;           // Horizontal travel speed, person heights per s; < 0 unknown.

  // The feature images as seen, before direction mirroring.
  Eigen::MatrixXf Unmirrored(const NormalizationOptions& options) const;
};

// Per label of the model: true when its direction of travel is part of the
// action (DirectionOptions::directional_labels), so its references are unmirrored.
std::vector<bool> DirectionalLabelFlags(const ActionModel& model);

// Feature images of a clip with the model's (or training) options. Uses the
// clip's boxes, or locates the person (§4.3.2) when it has none.
StatusOr<ActionFeatures> ExtractActionFeatures(const LabelledClip& clip, const RecognizerOptions& options);

// Online feature extraction for one tracked person, for the indexer: frames
// are fed as they are decoded (with the tracker's box), feature images are
// kept at the normalised size, and Features() returns the normalised
// features of any window of the frames fed so far. Unlike
// ExtractActionFeatures, each frame's feature box uses that frame's box
// height (the clip's maximum is not known yet). Frames as in
// FeatureImageExtractor. Not thread-safe.
class OnlineActionFeatures {
 public:
  explicit OnlineActionFeatures(const RecognizerOptions& options);

  void Feed(const cv::Mat& frame, const BoxPx& person);
  int frames_fed() const { return static_cast<int>(boxes_.size()); }

  // Features of the fed frames [first_frame, end_frame) (end_frame < 0: all
  // fed so far): direction from their boxes, mirroring, magnitude
  // normalisation. Fails when the window holds no feature image.
  StatusOr<ActionFeatures> Features(int first_frame = 0, int end_frame = -1) const;

 private:
  RecognizerOptions options_;
  FeatureImageExtractor extractor_;
  std::vector<BoxPx> boxes_;       // Per fed frame.
  std::vector<cv::Mat> images_;    // Size-normalised feature images.
  std::vector<int> image_frames_;  // Fed-frame index of each image.
};

// A clip's features with its label, group and source (training input).
struct LabelledFeatures {
  std::string label;
  std::string group;
  std::string source;
  ActionFeatures features;
};

// The features of every clip (after validating `options`), in clip order.
StatusOr<std::vector<LabelledFeatures>> ComputeFeatures(const std::vector<LabelledClip>& clips,
                                                        const RecognizerOptions& options);

// Trains a model: features of every clip, eigenspace of L evenly spaced
// feature images per clip (§4.2.2.2), reference manifolds and MDA centroids.
// Fails on invalid options, no clips, a clip without a label, or a clip
// whose features cannot be computed (the message names its source).
StatusOr<ActionModel> Train(const std::vector<LabelledClip>& clips, const RecognizerOptions& options);
// The same from precomputed features (which must come from `options`).
StatusOr<ActionModel> TrainFromFeatures(const std::vector<LabelledFeatures>& samples, const RecognizerOptions& options);

// Ranked labels, nearest first, by each classifier.
struct Classification {
  std::vector<RankedLabel> md;
  std::vector<RankedLabel> mad;
  std::vector<RankedLabel> mda;
  ClassifierKind primary = ClassifierKind::kMinimumDistanceToAverage;  // model's classifier.method
  int feature_images = 0;                                              // Points on the test manifold.
  int travel_direction = 0;                                            // As in ActionFeatures.

  const std::vector<RankedLabel>& Ranked(ClassifierKind kind) const;
  // The primary classifier's ranking.
  const std::vector<RankedLabel>& Ranked() const { return Ranked(primary); }
  // The primary classifier's nearest label (a trained model always ranks at least one).
  const std::string& BestLabel() const {
    VIDX_CHECK(!Ranked().empty()) << "empty ranking";
    return Ranked().front().label;
  }
};

// Holds a model with its unit-normalised manifolds, ready for many queries.
// Immutable after construction; Classify may be called from several threads.
class ActionRecognizer {
 public:
  // `dimensions` uses only the first that many eigenvectors (<= 0: all).
  explicit ActionRecognizer(ActionModel model, int dimensions = 0);

  StatusOr<Classification> Classify(const LabelledClip& clip) const;
  Classification ClassifyFeatures(const ActionFeatures& features) const;
  // Classifies a manifold already projected into the model's eigenspace;
  // `unmirrored` is its projection before direction mirroring, if mirrored.
  Classification ClassifyManifold(const Eigen::MatrixXf& manifold, const Eigen::MatrixXf* unmirrored = nullptr) const;

  const ActionModel& model() const { return model_; }

 private:
  ActionModel model_;
  ManifoldClassifier classifier_;
  ClassifierKind primary_;
};

// One-shot convenience: ActionRecognizer(model).Classify(clip).
StatusOr<Classification> Classify(const ActionModel& model, const LabelledClip& clip);

}  // namespace vidx
