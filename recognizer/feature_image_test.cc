#include "recognizer/feature_image.h"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/check.h"
#include "recognizer/normalization.h"

namespace vidx {
namespace {

// A uniform frame of one gray level.
cv::Mat Uniform(int gray) { return cv::Mat(40, 40, CV_8UC1, cv::Scalar(gray)); }

BoxPx PersonBox() { return BoxPx{10, 5, 10, 30}; }  // h = 30 px, bottom at y = 35.

// Figure 4.2: the response to a step. With alpha = 0.5 and I = 0 before frame
// 3 and 255 (= 1 normalised) from frame 3 on, (4.1) gives M_3 = 0, M_4 = 0.5,
// M_5 = 0.75, ... so F = |M - I| = 1, 0.5, 0.25, 0.125, 0.0625, and then
// 0.03125, which the 0.05 threshold removes.
TEST(FeatureImageTest, StepResponseMatchesFigure42) {
  FeatureImageOptions options;
  options.alpha = 0.5;
  options.warmup_frames = 0;
  FeatureImageExtractor extractor(options);
  const double expected[] = {0, 0, 0, 1, 0.5, 0.25, 0.125, 0.0625, 0, 0};
  for (int i = 0; i < 10; ++i) {
    const cv::Mat f = extractor.Feed(Uniform(i < 3 ? 0 : 255), PersonBox());
    ASSERT_FALSE(f.empty());
    EXPECT_NEAR(f.at<float>(f.rows / 2, f.cols / 2), expected[i], 1e-6) << "frame " << i;
  }
}

// Without the threshold the tail keeps decaying as (1 - alpha)^k.
TEST(FeatureImageTest, StepResponseDecaysGeometrically) {
  FeatureImageOptions options;
  options.alpha = 0.3;
  options.threshold = 0;
  options.warmup_frames = 0;
  FeatureImageExtractor extractor(options);
  extractor.Feed(Uniform(0), PersonBox());
  for (int k = 0; k < 8; ++k) {
    const cv::Mat f = extractor.Feed(Uniform(255), PersonBox());
    EXPECT_NEAR(f.at<float>(3, 3), std::pow(0.7, k), 1e-5) << "k = " << k;
  }
}

TEST(FeatureImageTest, BoxIsPointNineByOnePointOneHeightsOnTheBaseLine) {
  FeatureImageOptions options;
  const BoxPx person{100, 50, 20, 100};
  const BoxPx box = FeatureBox(person, options);
  EXPECT_DOUBLE_EQ(box.w, 90);
  EXPECT_DOUBLE_EQ(box.h, 110);
  EXPECT_DOUBLE_EQ(box.Bottom(), 150);
  EXPECT_DOUBLE_EQ(box.CenterX(), 110);
  const BoxPx taller = FeatureBox(person, options, 200);
  EXPECT_DOUBLE_EQ(taller.h, 220);
  EXPECT_DOUBLE_EQ(taller.Bottom(), 150);
}

// A bright square moving right by 1 px a frame leaves a trail behind it, is
// brightest at its newly covered leading column, and the part of the feature
// box outside the frame stays zero.
TEST(FeatureImageTest, MovingEdgeLeavesTrailAndOutsideIsZero) {
  FeatureImageOptions options;
  options.lowpass_sigma_h = 0;
  options.warmup_frames = 1;
  FeatureImageExtractor extractor(options);
  // Person centred on x = 5.5 (the middle of pixel column 5), h = 30, bottom
  // 35: feature box 27 x 33 whose pixels start at column 5 - 13 = -8 (outside
  // the frame) and row 2.
  const BoxPx person{0.5, 5, 10, 30};
  cv::Mat f;
  for (int i = 0; i < 6; ++i) {
    cv::Mat frame = Uniform(0);
    frame(cv::Rect(2 + i, 15, 6, 6)).setTo(255);
    f = extractor.Feed(frame, person);
    if (i == 0) {
      EXPECT_TRUE(f.empty());
    }
  }
  ASSERT_FALSE(f.empty());
  ASSERT_EQ(f.cols, 27);
  ASSERT_EQ(f.rows, 33);
  const int offset = 8;                                                   // Feature column = frame column + 8.
  const int row = 18 - 2;                                                 // Frame row 18.
  EXPECT_EQ(f.at<float>(row, 0), 0.0f);                                   // Outside the frame.
  EXPECT_FLOAT_EQ(f.at<float>(row, offset + 12), 1.0f);                   // Newly covered: M = 0, I = 1.
  EXPECT_GT(f.at<float>(row, offset + 6), 0.3f);                          // Just uncovered: the trail.
  EXPECT_GT(f.at<float>(row, offset + 6), f.at<float>(row, offset + 4));  // Older trail is dimmer.
  EXPECT_EQ(f.at<float>(row, offset + 1), 0.0f);                          // Never reached by the motion.
}

// A textured block moving 2 px a frame: with flow channels the feature image
// has five channels, the flow shows up in the channel of its direction (+x
// moving right, -x moving left) at about 2 px / h * flow_gain, and the
// vertical channels stay small.
cv::Mat MovingBlockFeature(int dx_px_per_frame, const FeatureImageOptions& options) {
  FeatureImageExtractor extractor(options);
  cv::Mat texture(20, 20, CV_8UC1);
  cv::RNG rng(7);
  rng.fill(texture, cv::RNG::UNIFORM, 40, 250);
  cv::GaussianBlur(texture, texture, cv::Size(0, 0), 1.0);
  const BoxPx person{40, 20, 20, 40};  // h = 40 px.
  cv::Mat f;
  for (int i = 0; i < 6; ++i) {
    cv::Mat frame(80, 100, CV_8UC1, cv::Scalar(20));
    texture.copyTo(frame(cv::Rect(40 + dx_px_per_frame * (i - 3), 30, 20, 20)));
    f = extractor.Feed(frame, person);
  }
  return f;
}

TEST(FeatureImageTest, FlowChannelsShowTheDirectionAndSpeedOfMotion) {
  FeatureImageOptions options;
  options.channels = FeatureChannels::kMotionFlow;
  options.flow_height_px = 40;  // Flow at the frame's own scale.
  // Three Farneback iterations measure the speed; one (the default) at least
  // the direction.
  for (int iterations : {3, 1}) {
    options.flow_iterations = iterations;
    for (int dx : {2, -2}) {
      const cv::Mat f = MovingBlockFeature(dx, options);
      ASSERT_EQ(f.channels(), kFlowFeatureChannels);
      std::vector<cv::Mat> planes;
      cv::split(f, planes);
      const cv::Mat& along = planes[dx > 0 ? 1 : 2];
      const cv::Mat& against = planes[dx > 0 ? 2 : 1];
      const cv::Mat moving = planes[0] > 0;
      ASSERT_GT(cv::countNonZero(moving), 50);
      const double expected = 2.0 / 40 * options.flow_gain;  // 0.5.
      double peak = 0;
      cv::minMaxLoc(along, nullptr, &peak);
      if (iterations == 3) {
        EXPECT_NEAR(peak, expected, 0.25) << "dx " << dx;
      }
      EXPECT_GT(peak, 0.5 * expected) << "dx " << dx << ", " << iterations << " iterations";
      EXPECT_GT(cv::sum(along)[0], 5 * cv::sum(against)[0]) << "dx " << dx;
      EXPECT_GT(cv::sum(along)[0], 3 * (cv::sum(planes[3])[0] + cv::sum(planes[4])[0])) << "dx " << dx;
      // Flow only where the motion channel sees motion.
      cv::Mat outside;
      along.copyTo(outside, ~moving);
      EXPECT_EQ(cv::countNonZero(outside), 0);
    }
  }
  // Flow needs two frames even without a warm-up.
  FeatureImageOptions no_warmup = options;
  no_warmup.warmup_frames = 0;
  FeatureImageExtractor extractor(no_warmup);
  const cv::Mat frame(80, 100, CV_8UC1, cv::Scalar(20));
  EXPECT_TRUE(extractor.Feed(frame, BoxPx{40, 20, 20, 40}).empty());
  EXPECT_EQ(extractor.Feed(frame, BoxPx{40, 20, 20, 40}).channels(), kFlowFeatureChannels);
  // The motion channel is the thesis's feature image.
  FeatureImageOptions motion_only = options;
  motion_only.channels = FeatureChannels::kMotion;
  const cv::Mat plain = MovingBlockFeature(2, motion_only);
  std::vector<cv::Mat> planes;
  cv::split(MovingBlockFeature(2, options), planes);
  ASSERT_EQ(plain.channels(), 1);
  EXPECT_EQ(cv::norm(plain, planes[0], cv::NORM_INF), 0);
}

// With an output size the extractor size-normalises as it cuts: the motion
// channel is exactly ResizeFeatureImage of the full-size one, the flow
// channels (resampled from the flow's own scale) nearly so.
TEST(FeatureImageTest, NormalisedOutputMatchesResizedFeature) {
  FeatureImageOptions options;
  options.channels = FeatureChannels::kMotionFlow;
  options.flow_height_px = 24;  // The flow at a smaller scale than the 40-px person.
  const cv::Size size(9, 11);
  cv::Mat texture(20, 20, CV_8UC1);
  cv::RNG rng(7);
  rng.fill(texture, cv::RNG::UNIFORM, 40, 250);
  cv::GaussianBlur(texture, texture, cv::Size(0, 0), 1.0);
  const BoxPx person{40, 20, 20, 40};
  FeatureImageExtractor full(options), normalised(options, size);
  cv::Mat a, b;
  for (int i = 0; i < 6; ++i) {
    cv::Mat frame(80, 100, CV_8UC1, cv::Scalar(20));
    texture.copyTo(frame(cv::Rect(40 + 2 * (i - 3), 30, 20, 20)));
    a = full.Feed(frame, person);
    b = normalised.Feed(frame, person);
  }
  ASSERT_EQ(b.size(), size);
  ASSERT_EQ(b.channels(), kFlowFeatureChannels);
  std::vector<cv::Mat> expected, got;
  cv::split(ResizeFeatureImage(a, size.width, size.height), expected);
  cv::split(b, got);
  EXPECT_EQ(cv::norm(expected[0], got[0], cv::NORM_INF), 0);
  // +x carries the motion; the others stay near 0 in both.
  const double peak = cv::norm(expected[1], cv::NORM_INF);
  ASSERT_GT(peak, 0.1);
  for (int k = 1; k < kFlowFeatureChannels; ++k) {
    EXPECT_LT(cv::norm(expected[k], got[k], cv::NORM_L1), 0.1 * cv::norm(expected[1], cv::NORM_L1)) << "channel " << k;
  }
  EXPECT_THROW(FeatureImageExtractor(options, cv::Size(0, 5)), CheckError);
}

}  // namespace
}  // namespace vidx
