#include "recognizer/recognizer_options.h"

#include "core/options.h"
#include "core/strings.h"

namespace vidx {
namespace {

Status Prefixed(const std::string& prefix, const Status& status) {
  if (status.ok()) return status;
  return Status::InvalidArgument(prefix + status.message());
}

}  // namespace

Status FeatureImageOptions::Validate() const {
  VIDX_RETURN_IF_ERROR(CheckPositiveFraction("feature.alpha", alpha));
  VIDX_RETURN_IF_ERROR(ValidateRanges(*this, "feature."));
  return Status::Ok();
}

Status NormalizationOptions::Validate() const { return ValidateRanges(*this, "normalization."); }

std::vector<std::string> DirectionOptions::DirectionalLabels() const { return SplitList(directional_labels); }

Status DirectionOptions::Validate() const { return ValidateRanges(*this, "direction."); }

Status EigenspaceOptions::Validate() const { return ValidateRanges(*this, "eigenspace."); }

Status ClassifierOptions::Validate() const { return ValidateRanges(*this, "classifier."); }

Status PersonLocatorOptions::Validate() const { return ValidateRanges(*this, "locator."); }

Status RecognizerOptions::Validate() const {
  const std::string prefix = "recognizer.";
  for (const Status& status : {feature.Validate(), normalization.Validate(), direction.Validate(),
                               eigenspace.Validate(), classifier.Validate(), locator.Validate()}) {
    VIDX_RETURN_IF_ERROR(Prefixed(prefix, status));
  }
  return Prefixed(prefix, ValidateRanges(*this));
}

RecognizerOptions RecognizerPresetOptions(RecognizerPreset preset) {
  RecognizerOptions options;
  if (preset == RecognizerPreset::kGestures) {
    options.feature.channels = FeatureChannels::kMotionFlow;
    options.classifier.method = ClassifierKind::kMinimumAverageDistance;
    options.classifier.mad_nearest = 8;
    options.eigenspace.reference_step_frames = 2;
  }
  return options;
}

}  // namespace vidx
