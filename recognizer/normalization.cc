#include "recognizer/normalization.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "core/check.h"

namespace vidx {

cv::Mat ResizeFeatureImage(const cv::Mat& feature, int width_px, int height_px) {
  VIDX_CHECK(feature.type() == CV_32FC1) << "feature image must be CV_32FC1";
  VIDX_CHECK(width_px > 0 && height_px > 0) << "bad size " << width_px << "x" << height_px;
  cv::Mat resized;
  const bool shrinking = width_px <= feature.cols && height_px <= feature.rows;
  cv::resize(feature, resized, cv::Size(width_px, height_px), 0, 0,
             shrinking ? cv::INTER_AREA : cv::INTER_LINEAR);
  return resized;
}

Eigen::VectorXf StackColumns(const cv::Mat& image) {
  VIDX_CHECK(image.type() == CV_32FC1) << "image must be CV_32FC1";
  Eigen::VectorXf vector(static_cast<Eigen::Index>(image.rows) * image.cols);
  Eigen::Index k = 0;
  for (int c = 0; c < image.cols; ++c) {
    for (int r = 0; r < image.rows; ++r) vector[k++] = image.at<float>(r, c);
  }
  return vector;
}

cv::Mat UnstackColumns(const Eigen::VectorXf& vector, int rows, int cols) {
  VIDX_CHECK(vector.size() == static_cast<Eigen::Index>(rows) * cols)
      << "vector of " << vector.size() << " values is not " << rows << "x" << cols;
  cv::Mat image(rows, cols, CV_32F);
  Eigen::Index k = 0;
  for (int c = 0; c < cols; ++c) {
    for (int r = 0; r < rows; ++r) image.at<float>(r, c) = vector[k++];
  }
  return image;
}

void NormalizeMagnitude(Eigen::MatrixXf* images) {
  // §4.2.1: f <- f * sqrt(T) / ||[f_1 ... f_T]||_2 (the 2-norm of all values).
  const double norm = images->cast<double>().norm();
  if (norm <= 0 || images->cols() == 0) return;
  *images *= static_cast<float>(std::sqrt(static_cast<double>(images->cols())) / norm);
}

namespace {

// Least-squares slope of the box centre's x over the frame index, px per
// frame (0 for fewer than 2 boxes).
double CentreSlope(const std::vector<BoxPx>& boxes) {
  const size_t n = boxes.size();
  if (n < 2) return 0;
  double mean_t = 0, mean_x = 0;
  for (size_t i = 0; i < n; ++i) {
    mean_t += static_cast<double>(i);
    mean_x += boxes[i].CenterX();
  }
  mean_t /= static_cast<double>(n);
  mean_x /= static_cast<double>(n);
  double stt = 0, stx = 0;
  for (size_t i = 0; i < n; ++i) {
    const double dt = static_cast<double>(i) - mean_t;
    stt += dt * dt;
    stx += dt * (boxes[i].CenterX() - mean_x);
  }
  return stx / stt;
}

}  // namespace

double NetTravelH(const std::vector<BoxPx>& boxes, double height_px) {
  VIDX_CHECK(height_px > 0) << "person height must be > 0";
  const size_t n = boxes.size();
  if (n < 2) return 0;
  return CentreSlope(boxes) * static_cast<double>(n - 1) / height_px;
}

int TravelDirectionOf(double travel_h, const DirectionOptions& options) {
  if (std::abs(travel_h) < options.min_travel_h) return 0;
  return travel_h > 0 ? 1 : -1;
}

int TravelDirection(const std::vector<BoxPx>& boxes, double height_px,
                    const DirectionOptions& options) {
  return TravelDirectionOf(NetTravelH(boxes, height_px), options);
}

double TravelSpeedPerFrame(const std::vector<BoxPx>& boxes, double height_px) {
  VIDX_CHECK(height_px > 0) << "person height must be > 0";
  return std::abs(CentreSlope(boxes)) / height_px;
}

Eigen::MatrixXf MirrorStacked(const Eigen::MatrixXf& images, int width_px, int height_px) {
  VIDX_CHECK(images.rows() == static_cast<Eigen::Index>(width_px) * height_px)
      << images.rows() << " rows is not " << width_px << "x" << height_px;
  // Image column c is the block of rows [c h, (c + 1) h); mirroring swaps
  // block c with block w - 1 - c.
  Eigen::MatrixXf mirrored(images.rows(), images.cols());
  for (int c = 0; c < width_px; ++c) {
    mirrored.middleRows(static_cast<Eigen::Index>(c) * height_px, height_px) =
        images.middleRows(static_cast<Eigen::Index>(width_px - 1 - c) * height_px, height_px);
  }
  return mirrored;
}

Eigen::MatrixXf NormalizeAction(const std::vector<cv::Mat>& features, bool mirror,
                                const NormalizationOptions& options) {
  const Eigen::Index n = static_cast<Eigen::Index>(options.width_px) * options.height_px;
  Eigen::MatrixXf images(n, static_cast<Eigen::Index>(features.size()));
  for (size_t t = 0; t < features.size(); ++t) {
    cv::Mat resized = ResizeFeatureImage(features[t], options.width_px, options.height_px);
    if (mirror) cv::flip(resized, resized, 1);
    images.col(static_cast<Eigen::Index>(t)) = StackColumns(resized);
  }
  if (options.magnitude) NormalizeMagnitude(&images);
  return images;
}

}  // namespace vidx
