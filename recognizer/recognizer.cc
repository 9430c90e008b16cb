#include "recognizer/recognizer.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/check.h"
#include "recognizer/eigenspace.h"
#include "recognizer/feature_image.h"
#include "recognizer/normalization.h"
#include "recognizer/person_locator.h"

namespace vidx {
namespace {

std::string Name(const LabelledClip& clip) { return clip.source.empty() ? std::string("clip") : clip.source; }

// The clip's person height: the height_quantile of its box heights
// (1 = the maximum, as §4.3.2 takes the maximum blob height).
double ClipHeight(const std::vector<BoxPx>& boxes, double quantile) {
  std::vector<double> heights;
  for (const BoxPx& box : boxes) heights.push_back(box.h);
  const size_t k = static_cast<size_t>(std::lround(quantile * static_cast<double>(heights.size() - 1)));
  std::nth_element(heights.begin(), heights.begin() + k, heights.end());
  return heights[k];
}

// Moving average of the mid line (centre x) and base line (bottom) over
// +-half frames, shrinking the window at the ends so that it stays centred
// (a centred average keeps steady travel unchanged).
std::vector<BoxPx> SmoothBoxes(const std::vector<BoxPx>& boxes, int half) {
  if (half <= 0) return boxes;
  const int n = static_cast<int>(boxes.size());
  std::vector<BoxPx> smoothed = boxes;
  for (int i = 0; i < n; ++i) {
    const int k = std::min({half, i, n - 1 - i});
    double cx = 0, bottom = 0;
    for (int j = i - k; j <= i + k; ++j) {
      cx += boxes[j].CenterX();
      bottom += boxes[j].Bottom();
    }
    cx /= 2 * k + 1;
    bottom /= 2 * k + 1;
    smoothed[i].x = cx - 0.5 * boxes[i].w;
    smoothed[i].y = bottom - boxes[i].h;
  }
  return smoothed;
}

}  // namespace

StatusOr<ActionFeatures> ExtractActionFeatures(const LabelledClip& clip, const RecognizerOptions& options) {
  if (clip.frames.empty()) return Status::InvalidArgument(Name(clip) + ": clip has no frames");
  const cv::Size size = clip.frames.front().size();
  for (size_t i = 0; i < clip.frames.size(); ++i) {
    const cv::Mat& frame = clip.frames[i];
    if (frame.size() != size || (frame.type() != CV_8UC1 && frame.type() != CV_8UC3)) {
      return Status::InvalidArgument(Name(clip) + ": frame " + std::to_string(i) +
                                     " is not an 8-bit gray or BGR image of the first frame's size");
    }
  }
  std::vector<BoxPx> boxes = clip.boxes;
  if (boxes.empty()) {
    LocatedPerson person = LocatePerson(clip.frames, options.locator);
    if (person.boxes.empty()) {
      return Status::NotFound(Name(clip) +
                              ": no moving person found (§4.3.2 background "
                              "subtraction); give the person's boxes");
    }
    boxes = std::move(person.boxes);
  }
  if (boxes.size() != clip.frames.size()) {
    return Status::InvalidArgument(Name(clip) + ": " + std::to_string(boxes.size()) + " boxes for " +
                                   std::to_string(clip.frames.size()) + " frames");
  }
  ActionFeatures features;
  features.height_px = ClipHeight(boxes, options.height_quantile);
  if (!(features.height_px >= 2)) {
    return Status::InvalidArgument(Name(clip) + ": person height is below 2 px");
  }
  if (options.refine_mid_lines && !clip.boxes.empty()) {
    boxes = RefineMidLines(clip.frames, boxes, features.height_px, options.locator);
  }
  boxes = SmoothBoxes(boxes, options.box_smoothing_frames);
  // Size-normalised as they are cut (§4.2.1; FeatureImageExtractor).
  const std::vector<cv::Mat> images =
      ComputeFeatureImages(clip.frames, boxes, options.feature, features.height_px, &features.frame_indices,
                           NormalizedSize(options.normalization));
  if (images.empty()) {
    return Status::InvalidArgument(Name(clip) + ": too short (" + std::to_string(clip.frames.size()) +
                                   " frames) for a feature image after the filter warm-up");
  }
  features.travel_direction = TravelDirection(boxes, features.height_px, options.direction);
  features.speed_h_s = TravelSpeedPerFrame(boxes, features.height_px) * clip.fps;
  features.mirrored = options.direction.mirror_leftward && features.travel_direction < 0;
  features.images = NormalizeAction(images, features.mirrored, options.normalization);
  return features;
}

Eigen::MatrixXf ActionFeatures::Unmirrored(const NormalizationOptions& options) const {
  return mirrored ? MirrorStacked(images, options.width_px, options.height_px) : images;
}

std::vector<bool> DirectionalLabelFlags(const ActionModel& model) {
  const std::vector<std::string> directional = model.options.direction.DirectionalLabels();
  std::vector<bool> flags;
  for (const std::string& label : model.labels) {
    flags.push_back(std::find(directional.begin(), directional.end(), label) != directional.end());
  }
  return flags;
}

OnlineActionFeatures::OnlineActionFeatures(const RecognizerOptions& options)
    : options_(options), extractor_(options.feature, NormalizedSize(options.normalization)) {
  const Status status = options.Validate();
  VIDX_CHECK(status.ok()) << status.ToString();
}

void OnlineActionFeatures::Feed(const cv::Mat& frame, const BoxPx& person) {
  const int index = static_cast<int>(boxes_.size());
  boxes_.push_back(person);
  // Size-normalised now (§4.2.1): only width_px x height_px values a frame are kept.
  cv::Mat feature = extractor_.Feed(frame, person);
  if (feature.empty()) return;
  images_.push_back(std::move(feature));
  image_frames_.push_back(index);
}

StatusOr<ActionFeatures> OnlineActionFeatures::Features(int first_frame, int end_frame) const {
  const int end = end_frame < 0 ? frames_fed() : std::min(end_frame, frames_fed());
  const int first = std::max(0, first_frame);
  ActionFeatures features;
  std::vector<cv::Mat> window;
  for (size_t i = 0; i < images_.size(); ++i) {
    if (image_frames_[i] < first || image_frames_[i] >= end) continue;
    window.push_back(images_[i]);
    features.frame_indices.push_back(image_frames_[i]);
  }
  if (window.empty()) {
    return Status::InvalidArgument("no feature image in frames [" + std::to_string(first) + ", " + std::to_string(end) +
                                   ")");
  }
  const std::vector<BoxPx> boxes(boxes_.begin() + first, boxes_.begin() + end);
  features.height_px = ClipHeight(boxes, options_.height_quantile);
  features.travel_direction = TravelDirection(boxes, features.height_px, options_.direction);
  features.mirrored = options_.direction.mirror_leftward && features.travel_direction < 0;
  // The images already have the normalised size, so NormalizeAction only
  // mirrors, stacks and applies the magnitude normalisation.
  features.images = NormalizeAction(window, features.mirrored, options_.normalization);
  return features;
}

namespace {

// Columns 0, step, 2 step, ... of m.
Eigen::MatrixXf EveryNthColumn(const Eigen::MatrixXf& m, int step) {
  if (step <= 1) return m;
  Eigen::MatrixXf kept(m.rows(), (m.cols() + step - 1) / step);
  for (Eigen::Index c = 0; c < kept.cols(); ++c) kept.col(c) = m.col(c * step);
  return kept;
}

}  // namespace

StatusOr<ActionModel> TrainFromFeatures(const std::vector<LabelledFeatures>& samples,
                                        const RecognizerOptions& options) {
  VIDX_RETURN_IF_ERROR(options.Validate());
  if (samples.empty()) return Status::InvalidArgument("no training clips");
  ActionModel model;
  model.options = options;
  std::map<std::string, int> label_index;
  for (const LabelledFeatures& sample : samples) {
    if (sample.label.empty()) {
      return Status::InvalidArgument(sample.source + ": training clip without a label");
    }
    label_index[sample.label] = 0;
  }
  for (auto& [label, index] : label_index) {
    index = static_cast<int>(model.labels.size());
    model.labels.push_back(label);
  }
  // Directional labels train on their unmirrored feature images.
  const std::vector<bool> directional = DirectionalLabelFlags(model);
  std::vector<Eigen::MatrixXf> matrices;
  matrices.reserve(samples.size());
  for (const LabelledFeatures& sample : samples) {
    const int label = label_index[sample.label];
    if (sample.features.images.rows() != options.FeatureDimension()) {
      return Status::InvalidArgument(sample.source + ": features of another resolution");
    }
    matrices.push_back(directional[label] ? sample.features.Unmirrored(options.normalization) : sample.features.images);
  }
  model.eigenspace = ComputeEigenspace(matrices, options.eigenspace);
  for (size_t i = 0; i < samples.size(); ++i) {
    ReferenceManifold reference;
    reference.label_index = label_index[samples[i].label];
    reference.group = samples[i].group;
    reference.source = samples[i].source;
    reference.points = Project(model.eigenspace, EveryNthColumn(matrices[i], options.eigenspace.reference_step_frames));
    reference.speed_h_s = samples[i].features.speed_h_s;
    model.references.push_back(std::move(reference));
  }
  model.centroids = ComputeCentroidManifolds(model.references, static_cast<int>(model.labels.size()),
                                             model.options.classifier.mda_centroid);
  return model;
}

StatusOr<std::vector<LabelledFeatures>> ComputeFeatures(const std::vector<LabelledClip>& clips,
                                                        const RecognizerOptions& options) {
  VIDX_RETURN_IF_ERROR(options.Validate());
  std::vector<LabelledFeatures> samples;
  samples.reserve(clips.size());
  for (const LabelledClip& clip : clips) {
    VIDX_ASSIGN_OR_RETURN(ActionFeatures features, ExtractActionFeatures(clip, options));
    samples.push_back({clip.label, clip.group, clip.source, std::move(features)});
  }
  return samples;
}

StatusOr<ActionModel> Train(const std::vector<LabelledClip>& clips, const RecognizerOptions& options) {
  VIDX_ASSIGN_OR_RETURN(const std::vector<LabelledFeatures> samples, ComputeFeatures(clips, options));
  return TrainFromFeatures(samples, options);
}

const std::vector<RankedLabel>& Classification::Ranked(ClassifierKind kind) const {
  switch (kind) {
    case ClassifierKind::kMinimumDistance:
      return md;
    case ClassifierKind::kMinimumAverageDistance:
      return mad;
    case ClassifierKind::kMinimumDistanceToAverage:
      return mda;
  }
  return mda;
}

namespace {
ClassifierKind PrimaryOf(const ActionModel& model) { return model.options.classifier.method; }
}  // namespace

ActionRecognizer::ActionRecognizer(ActionModel model, int dimensions)
    : model_(std::move(model)),
      classifier_(model_.labels, model_.references, model_.centroids, dimensions, DirectionalLabelFlags(model_),
                  model_.options.classifier.mad_nearest),
      primary_(PrimaryOf(model_)) {}

Classification ActionRecognizer::ClassifyManifold(const Eigen::MatrixXf& manifold,
                                                  const Eigen::MatrixXf* unmirrored) const {
  Classification result;
  result.primary = primary_;
  result.feature_images = static_cast<int>(manifold.cols());
  std::vector<std::vector<RankedLabel>> all = classifier_.RankAll(manifold, unmirrored);
  result.md = std::move(all[0]);
  result.mad = std::move(all[1]);
  result.mda = std::move(all[2]);
  return result;
}

Classification ActionRecognizer::ClassifyFeatures(const ActionFeatures& features) const {
  const Eigen::MatrixXf manifold = Project(model_.eigenspace, features.images);
  Classification result;
  if (features.mirrored) {
    const Eigen::MatrixXf unmirrored = Project(model_.eigenspace, features.Unmirrored(model_.options.normalization));
    result = ClassifyManifold(manifold, &unmirrored);
  } else {
    result = ClassifyManifold(manifold);
  }
  result.travel_direction = features.travel_direction;
  return result;
}

StatusOr<Classification> ActionRecognizer::Classify(const LabelledClip& clip) const {
  VIDX_ASSIGN_OR_RETURN(ActionFeatures features, ExtractActionFeatures(clip, model_.options));
  if (features.images.rows() != model_.eigenspace.mean.size()) {
    return Status::Internal("feature size differs from the model's eigenspace");
  }
  return ClassifyFeatures(features);
}

StatusOr<Classification> Classify(const ActionModel& model, const LabelledClip& clip) {
  return ActionRecognizer(model).Classify(clip);
}

}  // namespace vidx
