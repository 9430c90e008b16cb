// A line plot of sweep rows (accuracy against the swept parameter, one line
// per classifier), like the thesis's Figures 4.9, 4.13 and 4.14. Drawing
// only: the caller writes the image (e.g. cv::imwrite to PNG).
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "recognizer/evaluation.h"

namespace vidx {

struct SweepPlotOptions {
  int width_px = 720;   // Image width.
  int height_px = 440;  // Image height.
  std::string title;    // Drawn at the top; empty = "<parameter> sweep".
};

// CV_8UC3 BGR image. Values are placed by their number (m, L) or evenly in
// row order when they are not numbers (resolution "25x31"). The y axis is
// accuracy from 0 to 100%. Empty rows give a blank plot with the title.
cv::Mat PlotSweep(const std::vector<SweepRow>& rows, const SweepPlotOptions& options = {});

}  // namespace vidx
