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
  VIDX_RETURN_IF_ERROR(CheckRange("feature.box_width_h", box_width_h, 0.1, 10.0));
  VIDX_RETURN_IF_ERROR(CheckRange("feature.box_height_h", box_height_h, 0.1, 10.0));
  VIDX_RETURN_IF_ERROR(CheckRange("feature.full_scale_gray", full_scale_gray, 1.0, 65535.0));
  VIDX_RETURN_IF_ERROR(CheckRange("feature.threshold", threshold, 0.0, 1.0));
  VIDX_RETURN_IF_ERROR(CheckRange("feature.lowpass_sigma_h", lowpass_sigma_h, 0.0, 0.5));
  VIDX_RETURN_IF_ERROR(CheckRange("feature.warmup_frames", warmup_frames, 0, 1000));
  if (channels != "motion" && channels != "motion+flow") {
    return Status::InvalidArgument("feature.channels must be motion or motion+flow, got '" +
                                   channels + "'");
  }
  VIDX_RETURN_IF_ERROR(CheckRange("feature.flow_gain", flow_gain, 0.001, 1000.0));
  VIDX_RETURN_IF_ERROR(CheckRange("feature.flow_height_px", flow_height_px, 8, 1024));
  VIDX_RETURN_IF_ERROR(CheckRange("feature.flow_iterations", flow_iterations, 1, 10));
  return Status::Ok();
}

Status NormalizationOptions::Validate() const {
  VIDX_RETURN_IF_ERROR(CheckRange("normalization.width_px", width_px, 1, 1024));
  VIDX_RETURN_IF_ERROR(CheckRange("normalization.height_px", height_px, 1, 1024));
  return Status::Ok();
}

std::vector<std::string> DirectionOptions::DirectionalLabels() const { return SplitList(directional_labels); }

Status DirectionOptions::Validate() const {
  return CheckRange("direction.min_travel_h", min_travel_h, 0.0, 1000.0);
}

Status EigenspaceOptions::Validate() const {
  VIDX_RETURN_IF_ERROR(CheckRange("eigenspace.frames_per_sample", frames_per_sample, 1, 10000));
  VIDX_RETURN_IF_ERROR(CheckRange("eigenspace.eigenvectors", eigenvectors, 1, 100000));
  VIDX_RETURN_IF_ERROR(CheckRange("eigenspace.reference_step_frames", reference_step_frames, 1, 100));
  return Status::Ok();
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
  VIDX_RETURN_IF_ERROR(CheckRange("classifier.mad_nearest", mad_nearest, 0, 1000000));
  return Status::Ok();
}

Status PersonLocatorOptions::Validate() const {
  VIDX_RETURN_IF_ERROR(
      CheckRange("locator.foreground_threshold_gray", foreground_threshold_gray, 0.0, 255.0));
  VIDX_RETURN_IF_ERROR(CheckRange("locator.morphology_kernel_px", morphology_kernel_px, 0, 63));
  VIDX_RETURN_IF_ERROR(
      CheckRange("locator.min_blob_area_fraction", min_blob_area_fraction, 0.0, 1.0));
  VIDX_RETURN_IF_ERROR(
      CheckRange("locator.template_height_fraction", template_height_fraction, 0.05, 1.0));
  VIDX_RETURN_IF_ERROR(CheckRange("locator.search_radius_h", search_radius_h, 0.0, 10.0));
  VIDX_RETURN_IF_ERROR(CheckRange("locator.min_correlation", min_correlation, -1.0, 1.0));
  VIDX_RETURN_IF_ERROR(CheckRange("locator.template_width_h", template_width_h, 0.05, 2.0));
  return Status::Ok();
}

Status RecognizerOptions::Validate() const {
  const std::string prefix = "recognizer.";
  for (const Status& status : {feature.Validate(), normalization.Validate(), direction.Validate(),
                               eigenspace.Validate(), classifier.Validate(), locator.Validate()}) {
    VIDX_RETURN_IF_ERROR(Prefixed(prefix, status));
  }
  VIDX_RETURN_IF_ERROR(
      Prefixed(prefix, CheckRange("height_quantile", height_quantile, 0.0, 1.0)));
  VIDX_RETURN_IF_ERROR(
      Prefixed(prefix, CheckRange("box_smoothing_frames", box_smoothing_frames, 0, 1000)));
  VIDX_RETURN_IF_ERROR(Prefixed(prefix, CheckRange("fps", fps, 0.0, 1000.0)));
  VIDX_RETURN_IF_ERROR(Prefixed(prefix, CheckRange("travel_gate", travel_gate, 0.0, 1.0)));
  return Status::Ok();
}

}  // namespace vidx
