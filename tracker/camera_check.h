// Checks of a camera against the view: agreement with a reference
// calibration on ground points, and a picture of the ground it implies.
#pragma once
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/status.h"
#include "tracker/camera.h"

namespace vidx {

// How an estimated camera agrees with a reference calibration of the same
// view, on points of the ground (e.g. ground-truth foot points, in the
// reference's pixels).
struct CameraComparison {
  double horizon_row_estimate = 0;
  double horizon_row_reference = 0;
  double horizon_error_frame_h = 0;  // |difference| / image height.
  double height_estimate_m = 0;
  double height_reference_m = 0;
  double median_distance_error = 0;  // Median over point pairs of |d_est - d_ref| / d_ref.
  int64_t pairs = 0;
};
// Fails when a camera has no horizon or too few points reach the ground.
StatusOr<CameraComparison> CompareCameras(const Camera& estimate, const Camera& reference,
                                          const std::vector<Eigen::Vector2d>& ground_points_px);

// A check picture of a camera over `background` (its size): the horizon, a
// ground grid every `grid_m` metres (0 = chosen from the view) and the boxes
// of people `person_height_m` tall standing on it.
cv::Mat DrawCameraCheck(const cv::Mat& background, const Camera& camera, double person_height_m, double grid_m = 0);

}  // namespace vidx
