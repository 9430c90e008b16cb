// Leave-one-group-out evaluation of the recognizer over labelled clips held
// in memory (thesis §4.4): accuracy, top-2 accuracy, per-class recall and
// the confusion matrix of MD, MAD and MDA; and the parameter sweeps of
// Figures 4.9 (m), 4.13 (resolution) and 4.14 (L), as rows for a CSV.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/status.h"
#include "recognizer/classifier.h"
#include "recognizer/labelled_clip.h"
#include "recognizer/recognizer.h"
#include "recognizer/recognizer_options.h"

namespace vidx {

struct EvaluationProtocol {
  // "leave-one-group-out" (alias "leave-one-performer-out"): for every group,
  // train on the clips of all other groups and classify the group's clips.
  std::string name = "leave-one-group-out";
};

struct ClassifierReport {
  ClassifierKind kind = ClassifierKind::kMinimumDistanceToAverage;
  int clips = 0;
  int correct = 0;                          // Best label right.
  int correct_top2 = 0;                     // Right label among the first two.
  double accuracy = 0;                      // correct / clips.
  double top2_accuracy = 0;                 // correct_top2 / clips.
  std::vector<double> per_class_recall;     // By label index; NaN-free: 0 for absent classes.
  std::vector<std::vector<int>> confusion;  // [true label][predicted label] counts.
};

// The outcome for one test clip.
struct ClipOutcome {
  std::string source;
  std::string group;
  std::string label;                   // True label.
  std::vector<std::string> predicted;  // Best label by md, mad, mda.
  std::vector<double> distance;        // Distance of that best label, same order.
};

struct EvaluationReport {
  std::string protocol;
  std::vector<std::string> labels;            // All labels of the clips, sorted.
  std::vector<std::string> groups;            // Folds, sorted.
  std::vector<ClassifierReport> classifiers;  // md, mad, mda.
  std::vector<ClipOutcome> clips;
  int eigenvectors = 0;       // m used (the smallest over folds, after clamping to the rank).
  double variance_share = 0;  // Mean over folds of the variance the m eigenvectors capture.

  const ClassifierReport& For(ClassifierKind kind) const;
};

// Evaluates `options` on `clips` by the protocol. Fails on invalid options, an
// unknown protocol, fewer than two groups, or a clip whose features fail.
StatusOr<EvaluationReport> Evaluate(const std::vector<LabelledClip>& clips, const RecognizerOptions& options,
                                    const EvaluationProtocol& protocol = {});
// The same on precomputed features (computed with `options`).
StatusOr<EvaluationReport> EvaluateFeatures(const std::vector<LabelledFeatures>& samples,
                                            const RecognizerOptions& options, const EvaluationProtocol& protocol = {});

// A plain-text summary: accuracy and top-2 per classifier, per-class recall
// and the confusion matrix of each.
std::string FormatEvaluationReport(const EvaluationReport& report);

// Scoring a trained model on a labelled data set without training (e.g. the
// default model on real Weizmann clips): every clip, and its sliding windows,
// classified by the model as the indexer's windows are (footage faster than
// max_fps_ratio times the model's rate sampled down towards it, §4.4.3
// windows), against the model label each data-set label is expected to get.
struct ModelScoreOptions {
  // Comma-separated FROM=TO pairs: clips labelled FROM should get the model's
  // label TO; other labels are expected as they are. The default maps the
  // Weizmann and mocap-bandai labels to the procedural vocabulary's.
  std::string expect =
      "wave1=wave-one-hand,wave2=wave-both-hands,bend=bow,jack=jump,wave-right-hand=wave-one-hand,dash=run,"
      "walk-left=walk,walk-right=walk";
  double window_s = 1.5;       // Sliding window length, s (SegmenterOptions::window_s).
  double stride_s = 0.5;       // Time between window starts, s.
  double max_fps_ratio = 1.5;  // Clips faster than this times the model's fps are sampled down (the segmenter's rule).
  std::string classifier;      // "md", "mad" or "mda" (§4.2.3.2); empty = the model's primary classifier.
};

// Per data-set label: clips and windows whose primary-classifier best label
// is the expected one, and what they were labelled.
struct LabelScore {
  std::string label;     // The data set's.
  std::string expected;  // The model label it should get ("" = the model does not know it).
  int clips = 0, clips_correct = 0;
  int windows = 0, windows_correct = 0;
  std::map<std::string, int> clip_predictions;    // Best label -> clips.
  std::map<std::string, int> window_predictions;  // Best label -> windows.
};

struct ModelScoreReport {
  std::vector<LabelScore> labels;  // Sorted by data-set label.
  int clips = 0, clips_correct = 0, windows = 0, windows_correct = 0;
};

// Scores `model` on `clips`. Fails on a malformed `expect` or a clip the model
// cannot classify (no person found, too short).
StatusOr<ModelScoreReport> ScoreModel(const ActionModel& model, const std::vector<LabelledClip>& clips,
                                      const ModelScoreOptions& options = {});

// A plain-text table: per label, clips and windows right, and the labels given.
std::string FormatModelScoreReport(const ModelScoreReport& report);

// Parameter sweeps (§4.4.1, §4.4.2).
enum class SweepParameter {
  kEigenvectors,     // m, Figure 4.9.
  kFramesPerSample,  // L, Figure 4.14.
  kResolution,       // width x height of normalised feature images, Figure 4.13.
};
// "m", "L", "resolution".
StatusOr<SweepParameter> ParseSweepParameter(const std::string& name);
const char* SweepParameterName(SweepParameter parameter);
// The thesis's values: m from 1 to 50 (16 values, Figure 4.9 runs 1..50);
// L = 1, 2, 3, 4, 6, 12, 18, 24 (Figure 4.14); resolutions
// from 5x6 to 50x62 around 25x31 ("WxH").
std::vector<std::string> DefaultSweepValues(SweepParameter parameter);

struct SweepRow {
  std::string parameter;   // "m", "L" or "resolution".
  std::string value;       // e.g. "12" or "25x31".
  std::string classifier;  // "md", "mad", "mda".
  double accuracy = 0;
  double top2_accuracy = 0;
  int eigenvectors = 0;  // m actually used.
  double variance_share = 0;
};

// Runs the evaluation once per value (m values reuse one training per fold).
// Fails on a value that does not parse or is out of range.
StatusOr<std::vector<SweepRow>> Sweep(const std::vector<LabelledClip>& clips, const RecognizerOptions& options,
                                      const EvaluationProtocol& protocol, SweepParameter parameter,
                                      const std::vector<std::string>& values);

// The m and L sweeps on precomputed features (computed with `options`); a
// resolution sweep needs the clips and fails here.
StatusOr<std::vector<SweepRow>> SweepFeatures(const std::vector<LabelledFeatures>& samples,
                                              const RecognizerOptions& options, const EvaluationProtocol& protocol,
                                              SweepParameter parameter, const std::vector<std::string>& values);

// "parameter,value,classifier,accuracy,top2_accuracy,eigenvectors,variance_share" + rows.
std::string SweepRowsToCsv(const std::vector<SweepRow>& rows);

}  // namespace vidx
