#include "tracker/camera_check.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <opencv2/imgproc.hpp>

namespace vidx {

StatusOr<CameraComparison> CompareCameras(const Camera& estimate_any, const Camera& reference,
                                          const std::vector<Eigen::Vector2d>& points) {
  const Camera estimate = estimate_any.Scaled(reference.width_px(), reference.height_px());
  const std::optional<double> he = estimate.HorizonRow(), hr = reference.HorizonRow();
  if (!he || !hr) return Status::Unsupported("a camera has no horizon (it looks straight down)");
  CameraComparison c;
  c.horizon_row_estimate = *he;
  c.horizon_row_reference = *hr;
  c.horizon_error_frame_h = std::abs(*he - *hr) / reference.height_px();
  c.height_estimate_m = estimate.HeightM();
  c.height_reference_m = reference.HeightM();
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> ground;
  for (const Eigen::Vector2d& p : points) {
    Eigen::Vector2d ge, gr;
    if (estimate.ImageToGround(p, &ge) && reference.ImageToGround(p, &gr)) ground.emplace_back(ge, gr);
  }
  if (ground.size() < 2) return Status::Unsupported("too few points reach the ground in both cameras");
  std::vector<double> errors;
  for (size_t i = 0; i < ground.size(); ++i) {
    for (size_t j = i + 1; j < ground.size(); ++j) {
      const double dr = (ground[i].second - ground[j].second).norm();
      if (dr < 0.5) continue;  // Pairs closer than half a metre measure the box noise.
      errors.push_back(std::abs((ground[i].first - ground[j].first).norm() - dr) / dr);
    }
  }
  if (errors.empty()) return Status::Unsupported("no pair of points half a metre apart");
  auto middle = errors.begin() + static_cast<std::ptrdiff_t>(errors.size() / 2);
  std::nth_element(errors.begin(), middle, errors.end());
  c.median_distance_error = *middle;
  c.pairs = static_cast<int64_t>(errors.size());
  return c;
}

namespace {

// Ground points in view on a grid around the camera's footprint.
double ChooseGridSpacing(const Camera& camera) {
  Eigen::Vector2d a, b;
  const double w = camera.width_px(), h = camera.height_px();
  const double far_row = std::max(0.05 * h, camera.HorizonRow().value_or(0) + 0.1 * h);
  if (!camera.ImageToGround({0.5 * w, 0.95 * h}, &a) || !camera.ImageToGround({0.5 * w, far_row}, &b)) return 1;
  const double span = (b - a).norm();
  for (double step : {0.5, 1.0, 2.0, 5.0, 10.0, 20.0}) {
    if (span / step <= 25) return step;
  }
  return 50;
}

void DrawGroundGrid(cv::Mat& canvas, const Camera& camera, double step) {
  const double w = camera.width_px(), h = camera.height_px();
  Eigen::Vector2d centre;
  if (!camera.ImageToGround({0.5 * w, 0.8 * h}, &centre)) return;
  const int n = 40;
  for (int axis = 0; axis < 2; ++axis) {
    for (int i = -n; i <= n; ++i) {
      std::vector<cv::Point> line;
      for (int k = -4 * n; k <= 4 * n; ++k) {
        const double along = i * step, across = 0.25 * k * step;
        const Eigen::Vector2d g =
            centre + (axis == 0 ? Eigen::Vector2d(along, across) : Eigen::Vector2d(across, along));
        Eigen::Vector2d px;
        if (camera.WorldToImage({g.x(), g.y(), 0}, &px) && px.x() > -w && px.x() < 2 * w && px.y() > -h &&
            px.y() < 2 * h) {
          line.emplace_back(cvRound(px.x()), cvRound(px.y()));
        } else if (line.size() > 1) {
          cv::polylines(canvas, line, false, cv::Scalar(255, 255, 0), 1, cv::LINE_AA);
          line.clear();
        } else {
          line.clear();
        }
      }
      if (line.size() > 1) cv::polylines(canvas, line, false, cv::Scalar(255, 255, 0), 1, cv::LINE_AA);
    }
  }
}

}  // namespace

cv::Mat DrawCameraCheck(const cv::Mat& background, const Camera& camera_any, double person_height_m, double grid_m) {
  const Camera camera = camera_any.Scaled(background.cols, background.rows);
  cv::Mat canvas = background.clone();
  const double step = grid_m > 0 ? grid_m : ChooseGridSpacing(camera);
  DrawGroundGrid(canvas, camera, step);
  if (const auto horizon = camera.HorizonRow(); horizon && *horizon > 0 && *horizon < canvas.rows) {
    cv::line(canvas, {0, cvRound(*horizon)}, {canvas.cols, cvRound(*horizon)}, cv::Scalar(0, 0, 255), 2, cv::LINE_AA);
  }
  for (double fy = 0.3; fy < 1.0; fy += 0.15) {
    for (double fx = 0.1; fx < 1.0; fx += 0.2) {
      const auto box =
          camera.ExpectedBoxAtFoot({fx * canvas.cols, fy * canvas.rows}, person_height_m, 0.4 * person_height_m);
      if (!box || box->h < 2) continue;
      cv::rectangle(canvas, cv::Rect(cvRound(box->x), cvRound(box->y), cvRound(box->w), cvRound(box->h)),
                    cv::Scalar(0, 255, 0), 1, cv::LINE_AA);
    }
  }
  std::ostringstream caption;
  caption.precision(3);
  caption << "camera " << camera.HeightM() << " m high; grid " << step << " m; boxes: people " << person_height_m
          << " m; red: horizon";
  cv::putText(canvas, caption.str(), {10, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
  cv::putText(canvas, caption.str(), {10, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(255, 255, 255), 1,
              cv::LINE_AA);
  return canvas;
}

}  // namespace vidx
