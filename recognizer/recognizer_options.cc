#include "recognizer/recognizer_options.h"

#include <sstream>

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
  if (!(alpha > 0.0 && alpha <= 1.0)) {
    std::ostringstream message;
    message << "feature.alpha must be in (0, 1], got " << alpha;
    return Status::InvalidArgument(message.str());
  }
  VIDX_RETURN_IF_ERROR(ValidateRanges(*this, "feature."));
  if (channels != "motion" && channels != "motion+flow") {
    return Status::InvalidArgument("feature.channels must be motion or motion+flow, got '" +
                                   channels + "'");
  }
  return Status::Ok();
}

Status NormalizationOptions::Validate() const {
  return ValidateRanges(*this, "normalization.");
}

std::vector<std::string> DirectionOptions::DirectionalLabels() const { return SplitList(directional_labels); }

Status DirectionOptions::Validate() const {
  return ValidateRanges(*this, "direction.");
}

Status EigenspaceOptions::Validate() const {
  return ValidateRanges(*this, "eigenspace.");
}

Status ClassifierOptions::Validate() const {
  if (method != "md" && method != "mad" && method != "mda") {
    return Status::InvalidArgument("classifier.method must be one of md, mad, mda, got '" +
                                   method + "'");
  }
  if (mda_centroid != "temporal" && mda_centroid != "aligned") {
    return Status::InvalidArgument(
        "classifier.mda_centroid must be temporal or aligned, got '" + mda_centroid + "'");
  }
  return ValidateRanges(*this, "classifier.");
}

Status PersonLocatorOptions::Validate() const {
  return ValidateRanges(*this, "locator.");
}

Status RecognizerOptions::Validate() const {
  const std::string prefix = "recognizer.";
  for (const Status& status : {feature.Validate(), normalization.Validate(), direction.Validate(),
                               eigenspace.Validate(), classifier.Validate(), locator.Validate()}) {
    VIDX_RETURN_IF_ERROR(Prefixed(prefix, status));
  }
  return Prefixed(prefix, ValidateRanges(*this));
}

}  // namespace vidx
