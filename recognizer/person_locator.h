// Locating the person in a clip without boxes, thesis §4.3.2: background
// subtraction isolates the person; a small template of the top third of the
// body, where little shape varies, is correlated frame to frame to place the
// person precisely in x; the height is the largest blob height across the
// sequence. (When indexing, the tracker's boxes are used instead.)
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "core/types.h"
#include "recognizer/recognizer_options.h"

namespace vidx {

struct LocatedPerson {
  std::vector<BoxPx> boxes;  // One per frame (image px): height = height_px, bottom = base line.
  double height_px = 0;      // Largest blob height across the sequence (§4.3.2).
  int frames_with_blob = 0;  // Frames in which a foreground blob was found.
};

// Locates the single moving person in `frames` (CV_8UC1 or CV_8UC3, one
// size). `background` (same size, gray) is the empty scene; when empty, the
// per-pixel temporal median of the frames is used, which works when the
// person moves through the scene but not for actions performed in place.
// Frames without a blob keep the previous box (or the next one found).
// Returns no boxes when no frame has a foreground blob ("nothing found").
LocatedPerson LocatePerson(const std::vector<cv::Mat>& frames, const PersonLocatorOptions& options,
                           const cv::Mat& background = cv::Mat());

// Refines the mid lines of given boxes (e.g. a tracker's, or a renderer's
// full-body boxes that an outstretched arm widens) as §4.3.2 suggests for the
// general case: the displacement between frames is found by correlating a
// template of the top part of the person (template_height_fraction of
// `height_px` from the top, template_width_h * height_px wide, centred on the
// current mid line) within +-search_radius_h * height_px; the summed
// displacements are anchored to the boxes by their median offset. Frames
// whose correlation is below min_correlation keep the box's displacement.
// Returns the boxes with moved x (w, h, y unchanged).
std::vector<BoxPx> RefineMidLines(const std::vector<cv::Mat>& frames, const std::vector<BoxPx>& boxes, double height_px,
                                  const PersonLocatorOptions& options);

// Per-pixel temporal median of up to `max_frames` evenly spaced frames (gray).
cv::Mat MedianBackground(const std::vector<cv::Mat>& frames, int max_frames = 25);

}  // namespace vidx
