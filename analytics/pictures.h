// Pictures made from the stored tracks: the camera stored for a video, the
// zones and lines drawn over a frame, and the heatmap of where people were.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "analytics/zones_file.h"
#include "core/status.h"
#include "db/index_db.h"
#include "tracker/camera.h"

namespace vidx {

// The camera stored for the video (given or estimated when indexing), scaled
// to the video's own pixels; nullopt when it was indexed without one.
StatusOr<std::optional<Camera>> LoadVideoCamera(IndexDb* db, const VideoRecord& video);

// Draws every place over `image` (the video's own pixels): zones outlined and
// lightly filled, lines with an arrow for their first direction, names
// beside them. Ground places are projected through `camera`, cut where they
// pass behind it; without a camera they are not drawn and false is returned.
bool DrawPlaces(const PlaceSet& places, const std::optional<Camera>& camera, cv::Mat* image);

enum class HeatmapMeasure {
  kPresence,   // Time people spent in each cell.
  kMeanSpeed,  // Mean speed of the people who passed each cell.
};

struct HeatmapOptions {
  HeatmapMeasure measure = HeatmapMeasure::kPresence;
  double cell_frame_w = 0.015;  // Cell side, fraction of the frame width.
  double blur_cells = 1.0;      // Smoothing, Gaussian sigma in cells.
  double sample_s = 0.1;        // Paths are sampled this often, seconds.
  double opacity = 0.65;        // Of the colour where the measure is highest, 0..1.

  Status Validate() const;
};

// The foot points of `paths` accumulated over a picture of `background`'s
// size, coloured (inferno, saturating at the 98th percentile of the visited
// cells) over it, with a colour scale in a panel to the right, labelled in
// the measure's unit (`speed_unit` for kMeanSpeed: "m/s" or
// "px/s") and a caption. `overlay` (may be empty) draws over the blended
// picture before the caption, so that what it draws (e.g. DrawPlaces) keeps
// its own colours. Returns the picture (BGR, 8 bits).
cv::Mat RenderHeatmap(const cv::Mat& background, const std::vector<TrackPathRecord>& paths,
                      const HeatmapOptions& options, const std::string& speed_unit, const std::string& caption,
                      const std::function<void(cv::Mat*)>& overlay = {});

}  // namespace vidx
