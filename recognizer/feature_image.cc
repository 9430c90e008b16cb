#include "recognizer/feature_image.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "core/check.h"
#include "recognizer/normalization.h"

namespace vidx {

BoxPx FeatureBox(const BoxPx& person, const FeatureImageOptions& options, double height_px) {
  // §4.1, Figure 4.4: 0.9h by 1.1h, bottom on the base line, centred on the mid line.
  const double h = height_px > 0 ? height_px : person.h;
  BoxPx box;
  box.w = options.box_width_h * h;
  box.h = options.box_height_h * h;
  box.x = person.CenterX() - 0.5 * box.w;
  box.y = person.Bottom() - box.h;
  return box;
}

FeatureImageExtractor::FeatureImageExtractor(const FeatureImageOptions& options, cv::Size output_size)
    : options_(options), output_size_(output_size) {
  const Status status = options.Validate();
  VIDX_CHECK(status.ok()) << status.ToString();
  VIDX_CHECK(output_size.width >= 0 && output_size.height >= 0 && (output_size.width > 0) == (output_size.height > 0))
      << "bad output size " << output_size.width << "x" << output_size.height;
}

void FeatureImageExtractor::Reset() {
  average_.release();
  gray_.release();
  before_.release();
  frames_seen_ = 0;
}

cv::Mat FeatureImageExtractor::Feed(const cv::Mat& frame, const BoxPx& person, double height_px) {
  Update(frame);
  return Extract(person, height_px);
}

void FeatureImageExtractor::Update(const cv::Mat& frame) {
  VIDX_CHECK(!frame.empty()) << "empty frame";
  VIDX_CHECK(frame.type() == CV_8UC1 || frame.type() == CV_8UC3)
      << "frame must be CV_8UC1 or CV_8UC3, got type " << frame.type();
  cv::Mat gray;
  if (frame.channels() == 3) {
    cv::cvtColor(frame, gray, cv::COLOR_BGR2GRAY);
  } else {
    gray = frame.clone();  // The caller may reuse its buffer.
  }
  if (frames_seen_ == 0) {
    // No frame before I_0: start the average at M_0 = I_0 (no motion yet).
    gray.convertTo(average_, CV_32F);
  } else {
    VIDX_CHECK(gray.size() == gray_.size())
        << "frame size changed from " << gray_.cols << "x" << gray_.rows << " to " << gray.cols << "x" << gray.rows;
    // (4.1): M_i = alpha * I_{i-1} + (1 - alpha) * M_{i-1}.
    cv::accumulateWeighted(gray_, average_, options_.alpha);
  }
  if (options_.ChannelCount() > 1) before_ = gray_;
  gray_ = gray;
  ++frames_seen_;
}

cv::Mat FeatureImageExtractor::Extract(const BoxPx& person, double height_px) const {
  if (!ready()) return cv::Mat();

  const double h = height_px > 0 ? height_px : person.h;
  VIDX_CHECK(h > 0) << "person height must be > 0";
  const BoxPx box = FeatureBox(person, options_, h);
  // The patch is allocated at the box's size and indexed in int: a box must be
  // finite, at most a few frames large and near the frame (callers validate
  // boxes from outside with CheckBoxInFrame, core/limits.h).
  const double reach = 4.0 * std::max(gray_.cols, gray_.rows);
  VIDX_CHECK(std::isfinite(box.x) && std::isfinite(box.y) && box.w <= reach && box.h <= reach &&
             std::abs(box.x) <= reach && std::abs(box.y) <= reach)
      << "person box " << person.x << "," << person.y << "," << person.w << "," << person.h << " (height " << h
      << ") is beyond the " << gray_.cols << "x" << gray_.rows << " frame";
  const int width = std::max(1, static_cast<int>(std::lround(box.w)));
  const int height = std::max(1, static_cast<int>(std::lround(box.h)));
  // The width x height patch centred on the mid line with its bottom on the
  // base line, at sub-pixel precision (box coordinates are continuous: pixel
  // (c, r) covers [c, c+1) x [r, r+1)), so that mirroring the patch mirrors
  // the person about the mid line exactly.
  const double center_x = box.CenterX();
  const double center_y = box.Bottom() - 0.5 * height;
  const int x0 = static_cast<int>(std::floor(center_x - 0.5 * width)) - 1;
  const int y0 = static_cast<int>(std::floor(center_y - 0.5 * height)) - 1;
  const cv::Rect padded(x0, y0, width + 3, height + 3);
  const cv::Rect inside = padded & cv::Rect(0, 0, gray_.cols, gray_.rows);

  // F_i = |M_i - I_i| over the part of the padded patch inside the frame
  // (0 outside), divided by the full scale so that values lie in [0, 1] (§4.1).
  cv::Mat difference = cv::Mat::zeros(padded.height, padded.width, CV_32F);
  if (inside.area() > 0) {
    cv::Mat target = difference(inside - padded.tl());
    gray_(inside).convertTo(target, CV_32F);
    cv::absdiff(average_(inside), target, target);
    target *= 1.0 / options_.full_scale_gray;
  }
  cv::Mat feature;
  // getRectSubPix takes the centre with pixel centres at integer coordinates.
  const cv::Point2f patch_center(static_cast<float>(center_x - 0.5 - x0), static_cast<float>(center_y - 0.5 - y0));
  cv::getRectSubPix(difference, cv::Size(width, height), patch_center, feature, CV_32F);
  cv::min(feature, 1.0, feature);
  // Threshold: changes below 0.05 are noise (§4.1).
  cv::threshold(feature, feature, options_.threshold, 0.0, cv::THRESH_TOZERO);
  // Low-pass filter (§4.1), with a sigma that scales with the person. (A
  // Gaussian narrower than 0.05 px is the identity on a pixel grid.)
  const double sigma_px = options_.lowpass_sigma_h * h;
  if (sigma_px > 0.05) {
    cv::GaussianBlur(feature, feature, cv::Size(0, 0), sigma_px, sigma_px, cv::BORDER_REPLICATE);
  }
  const cv::Size size = output_size_.empty() ? feature.size() : output_size_;
  cv::Mat motion = ResizeFeatureImage(feature, size.width, size.height);
  if (options_.ChannelCount() == 1) return motion;

  cv::Mat flow = FlowChannels(padded, patch_center, h, feature, size);
  if (output_size_.empty()) {
    // At the feature box's size: flow only where the motion channel has motion.
    flow.setTo(0.0, feature == 0);
  }
  cv::Mat merged;
  cv::merge(std::vector<cv::Mat>{motion, flow}, merged);
  return merged;
}

cv::Mat FeatureImageExtractor::FlowChannels(const cv::Rect& padded, const cv::Point2f& patch_center, double h,
                                            const cv::Mat& motion, const cv::Size& size) const {
  // Optical flow from I_{i-1} to I_i over the padded patch (0 outside the
  // frame), computed with the person scaled to flow_height_px so that its
  // parameters and cost do not depend on the person's size.
  const cv::Rect inside = padded & cv::Rect(0, 0, gray_.cols, gray_.rows);
  cv::Mat a = cv::Mat::zeros(padded.height, padded.width, CV_8U);
  cv::Mat b = cv::Mat::zeros(padded.height, padded.width, CV_8U);
  if (inside.area() > 0) {
    before_(inside).copyTo(a(inside - padded.tl()));
    gray_(inside).copyTo(b(inside - padded.tl()));
  }
  const double scale = options_.flow_height_px / h;
  const cv::Size small(std::max(8, static_cast<int>(std::lround(padded.width * scale))),
                       std::max(8, static_cast<int>(std::lround(padded.height * scale))));
  const int interpolation = scale < 1 ? cv::INTER_AREA : cv::INTER_LINEAR;
  cv::resize(a, a, small, 0, 0, interpolation);
  cv::resize(b, b, small, 0, 0, interpolation);
  cv::Mat flow;
  // Farneback (OpenCV): 9-px windows at the scaled size (a second pyramid
  // level is asked for, but OpenCV skips levels under 32 px, so at the
  // default 48 px there is one). Farneback rather than DIS: it gave the better
  // segments (docs/experiments/).
  cv::calcOpticalFlowFarneback(a, b, flow, 0.5, 2, 9, options_.flow_iterations, 5, 1.1, 0);

  // The feature patch at the flow's scale: a translation and no resampling
  // beyond it (warpAffine takes the two channels at once; getRectSubPix one).
  const double sx = static_cast<double>(small.width) / padded.width;
  const double sy = static_cast<double>(small.height) / padded.height;
  const cv::Size cut(std::max(1, static_cast<int>(std::lround(motion.cols * sx))),
                     std::max(1, static_cast<int>(std::lround(motion.rows * sy))));
  // Patch centre in continuous coordinates at the small scale, then the
  // shift that puts the cut's centre there.
  const double cx = (patch_center.x + 0.5) * sx, cy = (patch_center.y + 0.5) * sy;
  const cv::Matx23d shift(1, 0, cx - 0.5 * cut.width, 0, 1, cy - 0.5 * cut.height);
  cv::Mat flow_cut;
  cv::warpAffine(flow, flow_cut, shift, cut, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REPLICATE);
  // The share of each cut pixel where |M - I| has motion.
  cv::Mat moving = motion > 0;
  moving.convertTo(moving, CV_32F, 1.0 / 255);
  moving = ResizeFeatureImage(moving, cut.width, cut.height);

  // Half-wave rectified +x, -x, +y, -y, in flow_gain per person height per
  // frame (scaled px per frame / (scale * h)), times the moving share.
  const float gain = static_cast<float>(options_.flow_gain / (scale * h));
  cv::Mat rectified(cut, CV_32FC4);
  for (int r = 0; r < cut.height; ++r) {
    const cv::Vec2f* f = flow_cut.ptr<cv::Vec2f>(r);
    const float* m = moving.ptr<float>(r);
    cv::Vec4f* out = rectified.ptr<cv::Vec4f>(r);
    for (int c = 0; c < cut.width; ++c) {
      const float fx = f[c][0] * gain * m[c], fy = f[c][1] * gain * m[c];
      out[c] = cv::Vec4f(std::max(fx, 0.0f), std::max(-fx, 0.0f), std::max(fy, 0.0f), std::max(-fy, 0.0f));
    }
  }
  return ResizeFeatureImage(rectified, size.width, size.height);
}

std::vector<cv::Mat> ComputeFeatureImages(const std::vector<cv::Mat>& frames, const std::vector<BoxPx>& boxes,
                                          const FeatureImageOptions& options, double height_px,
                                          std::vector<int>* frame_indices, cv::Size output_size) {
  VIDX_CHECK(frames.size() == boxes.size()) << frames.size() << " frames but " << boxes.size() << " boxes";
  FeatureImageExtractor extractor(options, output_size);
  std::vector<cv::Mat> images;
  images.reserve(frames.size());
  if (frame_indices != nullptr) frame_indices->clear();
  for (size_t i = 0; i < frames.size(); ++i) {
    cv::Mat feature = extractor.Feed(frames[i], boxes[i], height_px);
    if (feature.empty()) continue;
    images.push_back(std::move(feature));
    if (frame_indices != nullptr) frame_indices->push_back(static_cast<int>(i));
  }
  return images;
}

}  // namespace vidx
