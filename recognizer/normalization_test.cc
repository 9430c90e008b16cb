#include "recognizer/normalization.h"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

namespace vidx {
namespace {

// After (§4.2.1) magnitude normalisation the action's 2-norm is sqrt(T),
// whatever its contrast: doubling every value changes nothing.
TEST(NormalizationTest, MagnitudeNormalisation) {
  Eigen::MatrixXf images(6, 4);
  for (int i = 0; i < images.size(); ++i) images.data()[i] = 0.1f * (i % 7);
  Eigen::MatrixXf doubled = 2.0f * images;
  NormalizeMagnitude(&images);
  NormalizeMagnitude(&doubled);
  EXPECT_NEAR(images.norm(), 2.0, 1e-5);  // sqrt(4 frames).
  EXPECT_LT((images - doubled).norm(), 1e-5);
  Eigen::MatrixXf zero = Eigen::MatrixXf::Zero(6, 3);
  NormalizeMagnitude(&zero);
  EXPECT_EQ(zero.norm(), 0);
}

TEST(NormalizationTest, StackAndMirror) {
  cv::Mat image = (cv::Mat_<float>(2, 3) << 1, 2, 3, 4, 5, 6);
  const Eigen::VectorXf stacked = StackColumns(image);
  // Column after column: (1,4), (2,5), (3,6).
  EXPECT_EQ(stacked[0], 1);
  EXPECT_EQ(stacked[1], 4);
  EXPECT_EQ(stacked[2], 2);
  EXPECT_EQ(stacked[5], 6);
  cv::Mat flipped;
  cv::flip(image, flipped, 1);
  const Eigen::MatrixXf mirrored = MirrorStacked(stacked, 3, 2);
  EXPECT_EQ(mirrored.col(0), StackColumns(flipped));
  EXPECT_EQ(cv::norm(UnstackColumns(stacked, 2, 3), image, cv::NORM_INF), 0);
  // Size normalisation by area averaging: a 4x4 ramp to 2x2.
  cv::Mat ramp(4, 4, CV_32F);
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) ramp.at<float>(r, c) = static_cast<float>(c);
  }
  const cv::Mat small = ResizeFeatureImage(ramp, 2, 2);
  EXPECT_FLOAT_EQ(small.at<float>(0, 0), 0.5f);
  EXPECT_FLOAT_EQ(small.at<float>(1, 1), 2.5f);
}

// A five-channel (motion+flow) image stacks channel after channel; mirroring
// flips every channel and swaps +x and -x flow, the same on images and on
// stacked vectors (the segmenter mirrors the eigenvectors with MirrorStacked).
TEST(NormalizationTest, StackAndMirrorFlowChannels) {
  cv::Mat image(4, 3, CV_32FC(kFlowFeatureChannels));
  cv::RNG rng(3);
  rng.fill(image, cv::RNG::UNIFORM, 0.0, 1.0);
  std::vector<cv::Mat> planes;
  cv::split(image, planes);
  const Eigen::VectorXf stacked = StackColumns(image);
  ASSERT_EQ(stacked.size(), 4 * 3 * kFlowFeatureChannels);
  for (int k = 0; k < kFlowFeatureChannels; ++k) {
    EXPECT_EQ(stacked.segment(k * 12, 12), StackColumns(planes[k])) << "channel " << k;
  }
  const cv::Mat mirrored = MirrorFeatureImage(image);
  std::vector<cv::Mat> mirrored_planes;
  cv::split(mirrored, mirrored_planes);
  const int expected_source[] = {0, 2, 1, 3, 4};
  for (int k = 0; k < kFlowFeatureChannels; ++k) {
    cv::Mat flipped;
    cv::flip(planes[expected_source[k]], flipped, 1);
    EXPECT_EQ(cv::norm(mirrored_planes[k], flipped, cv::NORM_INF), 0) << "channel " << k;
  }
  EXPECT_EQ(MirrorStacked(stacked, 3, 4).col(0), StackColumns(mirrored));
  // Mirroring twice is the identity.
  EXPECT_EQ(MirrorStacked(MirrorStacked(stacked, 3, 4), 3, 4).col(0), stacked);
  // Size normalisation keeps the channels.
  const cv::Mat small = ResizeFeatureImage(image, 2, 2);
  EXPECT_EQ(small.channels(), kFlowFeatureChannels);
  EXPECT_EQ(small.size(), cv::Size(2, 2));
}

TEST(NormalizationTest, TravelDirection) {
  DirectionOptions options;  // In place below 0.5 person heights of net travel.
  std::vector<BoxPx> right, left, still;
  for (int i = 0; i < 20; ++i) {
    right.push_back(BoxPx{10.0 + 2 * i, 0, 10, 40});
    left.push_back(BoxPx{100.0 - 2 * i, 0, 10, 40});
    still.push_back(BoxPx{50.0 + (i % 2), 0, 10, 40});  // Jitter only.
  }
  EXPECT_EQ(TravelDirection(right, 40, options), 1);  // 38 px = 0.95 h.
  EXPECT_EQ(TravelDirection(left, 40, options), -1);
  EXPECT_EQ(TravelDirection(still, 40, options), 0);
  options.min_travel_h = 1.0;
  EXPECT_EQ(TravelDirection(right, 40, options), 0);
}

}  // namespace
}  // namespace vidx
