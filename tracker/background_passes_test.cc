#include "tracker/background_passes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace vidx {
namespace {

// The difference image as OpenCV's whole-image operations compute it.
cv::Mat ReferenceDifference(const cv::Mat& filtered, const cv::Mat& background, double gain, double threshold) {
  cv::Mat background_8u, difference, mask;
  background.convertTo(background_8u, CV_8U, gain);
  cv::absdiff(filtered, background_8u, difference);
  if (difference.channels() == 3) {
    std::vector<cv::Mat> planes;
    cv::split(difference, planes);
    cv::max(planes[0], planes[1], planes[0]);
    cv::max(planes[0], planes[2], difference);
  }
  cv::threshold(difference, mask, std::floor(threshold), 255, cv::THRESH_BINARY);
  return mask;
}

// A background near the frame, with values on and near the rounding ties
// (x.5), out of range (below 0, above 255) and the frame's own values.
cv::Mat MakeBackground(const cv::Mat& frame, cv::RNG& rng) {
  cv::Mat background;
  frame.convertTo(background, CV_32F);
  cv::Mat noise(frame.size(), background.type());
  rng.fill(noise, cv::RNG::NORMAL, 0, 12);
  background += noise;
  float* values = background.ptr<float>();
  const size_t n = background.total() * background.channels();
  for (size_t e = 0; e < n; e += 7) values[e] = std::floor(values[e]) + 0.5f;
  for (size_t e = 3; e < n; e += 101) values[e] = e % 2 == 0 ? -3.0f : 300.0f;
  return background;
}

TEST(BackgroundPassesTest, MatchesOpenCvOperationsBitForBit) {
  cv::RNG rng(21);
  int differing_cases = 0;
  for (int channels : {1, 3}) {
    // Widths with and without a remainder after whole vectors.
    for (int cols : {1, 15, 16, 17, 64, 95, 768}) {
      for (double gain : {1.0, 0.93, 1.071}) {
        for (double threshold : {-2.0, 0.0, 9.7, 25.0, 254.5, 255.0, 300.0}) {
          cv::Mat frame(13, cols, CV_MAKETYPE(CV_8U, channels));
          rng.fill(frame, cv::RNG::UNIFORM, 0, 256);
          const cv::Mat background = MakeBackground(frame, rng);
          cv::Mat mask;
          ThresholdedDifference(frame, background, gain, threshold, mask);
          const cv::Mat expected = ReferenceDifference(frame, background, gain, threshold);
          ASSERT_EQ(mask.type(), CV_8UC1);
          ASSERT_EQ(mask.size(), frame.size());
          ASSERT_EQ(cv::norm(mask, expected, cv::NORM_INF), 0)
              << channels << " channels, " << cols << " columns, gain " << gain << ", threshold " << threshold;
          const double foreground = cv::countNonZero(mask);
          if (foreground > 0 && foreground < static_cast<double>(mask.total())) ++differing_cases;
        }
      }
    }
  }
  // The cases are not all blank or all foreground: the comparison means something.
  EXPECT_GT(differing_cases, 40);
}

TEST(BackgroundPassesTest, ReusesTheMaskBuffer) {
  cv::Mat frame(24, 40, CV_8UC3, cv::Scalar::all(100));
  cv::Mat background(frame.size(), CV_32FC3, cv::Scalar::all(100));
  background.at<cv::Vec3f>(5, 7)[1] = 140;
  cv::Mat mask(frame.size(), CV_8UC1);
  const uchar* data = mask.data;
  ThresholdedDifference(frame, background, 1.0, 20, mask);
  EXPECT_EQ(mask.data, data);
  EXPECT_EQ(cv::countNonZero(mask), 1);
  EXPECT_EQ(mask.at<uchar>(5, 7), 255);
}

TEST(BackgroundPassesTest, UpdateAtBackgroundMatchesMaskedAccumulateBitForBit) {
  cv::RNG rng(5);
  for (int channels : {1, 3}) {
    // Frames whose pixel count is and is not a multiple of 64 (the remainder
    // goes through OpenCV's scalar loop).
    for (cv::Size size : {cv::Size(768, 576), cv::Size(100, 37), cv::Size(7, 3), cv::Size(64, 1)}) {
      for (double foreground_fraction : {0.0, 0.05, 0.5, 1.0}) {
        cv::Mat frame(size, CV_MAKETYPE(CV_8U, channels));
        rng.fill(frame, cv::RNG::UNIFORM, 0, 256);
        cv::Mat background(size, CV_MAKETYPE(CV_32F, channels));
        rng.fill(background, cv::RNG::UNIFORM, 0, 255);
        cv::Mat draw(size, CV_32FC1);
        rng.fill(draw, cv::RNG::UNIFORM, 0, 1);
        const cv::Mat foreground = draw < foreground_fraction;
        const cv::Mat before = background.clone();
        cv::Mat expected = background.clone(), at_background;
        cv::bitwise_not(foreground, at_background);
        cv::accumulateWeighted(frame, expected, 0.005, at_background);
        BackgroundUpdateState state;
        cv::Mat rounded;
        const bool did_round = AccumulateAtBackground(frame, background, 0.005, foreground, state, &rounded);
        // Bitwise: the float images compared as integers.
        const cv::Mat bits(background.rows, background.cols * channels, CV_32SC1, background.data);
        const cv::Mat expected_bits(expected.rows, expected.cols * channels, CV_32SC1, expected.data);
        ASSERT_EQ(cv::countNonZero(bits != expected_bits), 0)
            << channels << " channels, " << size << ", foreground " << foreground_fraction;
        if (did_round) {
          cv::Mat expected_rounded;
          expected.convertTo(expected_rounded, CV_8U);
          ASSERT_EQ(cv::norm(rounded, expected_rounded, cv::NORM_INF), 0);
        }
        // The comparison means something: the update changed the background.
        if (foreground_fraction < 1) {
          EXPECT_GT(cv::norm(background, before, cv::NORM_INF), 0);
        }
      }
    }
  }
}

TEST(BackgroundPassesTest, DifferenceWithARoundedBackgroundEqualsGainOne) {
  cv::RNG rng(9);
  for (int channels : {1, 3}) {
    for (int cols : {17, 768}) {
      cv::Mat frame(11, cols, CV_MAKETYPE(CV_8U, channels));
      rng.fill(frame, cv::RNG::UNIFORM, 0, 256);
      const cv::Mat background = MakeBackground(frame, rng);
      cv::Mat rounded, expected, mask;
      background.convertTo(rounded, CV_8U);
      ThresholdedDifference(frame, background, 1.0, 12.5, expected);
      ThresholdedDifference8u(frame, rounded, 12.5, mask);
      ASSERT_EQ(cv::norm(mask, expected, cv::NORM_INF), 0) << channels << " channels, " << cols << " columns";
      EXPECT_GT(cv::countNonZero(mask), 0);
    }
  }
}

}  // namespace
}  // namespace vidx
