// A clip of one person performing one action: the unit the recognizer trains
// on, classifies and evaluates. datasets/ fills it from disk; synth/ renders it.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/types.h"

namespace vidx {

struct LabelledClip {
  std::string label;            // Action label, e.g. "walk"; empty for a clip to classify.
  std::string group;            // Performer or recording group: the leave-one-group-out unit.
  std::vector<cv::Mat> frames;  // CV_8UC1 gray (CV_8UC3 BGR accepted), one size, in time order.
  std::vector<BoxPx> boxes;     // The person's box in every frame (image px), or empty to
                                // locate the person (§4.3.2, recognizer/person_locator.h).
  double fps = 25;              // Frames per second of `frames`.
  std::string source;           // Where the clip came from (file, time range), for messages.
};

}  // namespace vidx
