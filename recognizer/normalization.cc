#include "recognizer/normalization.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "core/check.h"

namespace vidx {

cv::Mat ResizeFeatureImage(const cv::Mat& feature, int width_px, int height_px) {
  VIDX_CHECK(feature.depth() == CV_32F) << "feature image must be CV_32F";
  VIDX_CHECK(width_px > 0 && height_px > 0) << "bad size " << width_px << "x" << height_px;
  if (feature.cols == width_px && feature.rows == height_px) return feature;
  const bool shrinking = width_px <= feature.cols && height_px <= feature.rows;
  const int interpolation = shrinking ? cv::INTER_AREA : cv::INTER_LINEAR;
  cv::Mat resized;
  if (feature.channels() <= 4) {
    cv::resize(feature, resized, cv::Size(width_px, height_px), 0, 0, interpolation);
    return resized;
  }
  // cv::resize takes at most 4 channels.
  std::vector<cv::Mat> planes;
  cv::split(feature, planes);
  for (cv::Mat& plane : planes) {
    cv::resize(plane, plane, cv::Size(width_px, height_px), 0, 0, interpolation);
  }
  cv::merge(planes, resized);
  return resized;
}

Eigen::VectorXf StackColumns(const cv::Mat& image) {
  VIDX_CHECK(image.depth() == CV_32F) << "image must be CV_32F";
  const int channels = image.channels();
  Eigen::VectorXf vector(static_cast<Eigen::Index>(image.rows) * image.cols * channels);
  Eigen::Index k = 0;
  for (int channel = 0; channel < channels; ++channel) {
    for (int c = 0; c < image.cols; ++c) {
      const float* column = image.ptr<float>(0) + static_cast<ptrdiff_t>(c) * channels + channel;
      const size_t step = image.step1();
      for (int r = 0; r < image.rows; ++r) vector[k++] = column[r * step];
    }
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

int TravelDirection(const std::vector<BoxPx>& boxes, double height_px, const DirectionOptions& options) {
  return TravelDirectionOf(NetTravelH(boxes, height_px), options);
}

double TravelSpeedPerFrame(const std::vector<BoxPx>& boxes, double height_px) {
  VIDX_CHECK(height_px > 0) << "person height must be > 0";
  return std::abs(CentreSlope(boxes)) / height_px;
}

int MirroredChannel(int channel, int channels) {
  if (channels == kFlowFeatureChannels && (channel == 1 || channel == 2)) return 3 - channel;
  return channel;
}

Eigen::MatrixXf MirrorStacked(const Eigen::MatrixXf& images, int width_px, int height_px) {
  const Eigen::Index plane = static_cast<Eigen::Index>(width_px) * height_px;
  VIDX_CHECK(plane > 0 && images.rows() % plane == 0)
      << images.rows() << " rows is not a multiple of " << width_px << "x" << height_px;
  const int channels = static_cast<int>(images.rows() / plane);
  // Channel k, image column c is the block of rows [k w h + c h, k w h + (c + 1) h);
  // mirroring moves it to column w - 1 - c of the mirrored channel.
  Eigen::MatrixXf mirrored(images.rows(), images.cols());
  for (int k = 0; k < channels; ++k) {
    const Eigen::Index from = k * plane, to = MirroredChannel(k, channels) * plane;
    for (int c = 0; c < width_px; ++c) {
      mirrored.middleRows(to + static_cast<Eigen::Index>(c) * height_px, height_px) =
          images.middleRows(from + static_cast<Eigen::Index>(width_px - 1 - c) * height_px, height_px);
    }
  }
  return mirrored;
}

cv::Mat MirrorFeatureImage(const cv::Mat& image) {
  cv::Mat flipped;
  cv::flip(image, flipped, 1);
  const int channels = image.channels();
  if (channels == 1) return flipped;
  std::vector<cv::Mat> planes, mirrored(static_cast<size_t>(channels));
  cv::split(flipped, planes);
  for (int k = 0; k < channels; ++k) mirrored[MirroredChannel(k, channels)] = planes[k];
  cv::merge(mirrored, flipped);
  return flipped;
}

Eigen::MatrixXf NormalizeAction(const std::vector<cv::Mat>& features, bool mirror,
                                const NormalizationOptions& options) {
  const int channels = features.empty() ? 1 : features.front().channels();
  const Eigen::Index n = static_cast<Eigen::Index>(options.width_px) * options.height_px * channels;
  Eigen::MatrixXf images(n, static_cast<Eigen::Index>(features.size()));
  for (size_t t = 0; t < features.size(); ++t) {
    VIDX_CHECK(features[t].channels() == channels) << "feature images of different channel counts";
    cv::Mat resized = ResizeFeatureImage(features[t], options.width_px, options.height_px);
    if (mirror) resized = MirrorFeatureImage(resized);
    images.col(static_cast<Eigen::Index>(t)) = StackColumns(resized);
  }
  if (options.magnitude) NormalizeMagnitude(&images);
  return images;
}

}  // namespace vidx
