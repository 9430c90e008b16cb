// What the parts of the composite scenes share (synth/composite_scene.h):
// the label of a held pose, number formatting, and the renderer that the
// in-memory and the streamed scenes both use. Internal to synth/.
#pragma once

#include <functional>
#include <string>

#include <opencv2/core.hpp>

#include "core/status.h"
#include "synth/composite_scene.h"

namespace vidx::composite {

inline constexpr const char* kStandLabel = "standing";  // As recognizer/segmenter_options.h kStandingLabel.

// `v` with up to 12 significant digits.
std::string FormatNumber(double v);

// Renders the scene; frames go to `sink` when given (and are not kept), else into scene.frames.
StatusOr<CompositeScene> RenderScene(const CompositeSceneOptions& o, const cv::Mat& plate_in,
                                     const std::string& mocap_root, const std::function<Status(const cv::Mat&)>* sink);

}  // namespace vidx::composite
