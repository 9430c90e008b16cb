#include "tracker/gaussian_blur.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

namespace vidx {
namespace {

cv::Mat Random(cv::Size size, int channels, cv::RNG& rng) {
  cv::Mat image(size, CV_MAKETYPE(CV_8U, channels));
  rng.fill(image, cv::RNG::UNIFORM, 0, 256);
  return image;
}

cv::Mat OpenCv(const cv::Mat& image, double sigma) {
  cv::Mat out;
  cv::GaussianBlur(image, out, cv::Size(0, 0), sigma);
  return out;
}

TEST(GaussianBlur8uTest, ReadsOpenCvsFixedPointKernel) {
  const GaussianBlur8u blur(1.0, GaussianBlur8u::Use::kAlways);
  ASSERT_TRUE(blur.own());
  // OpenCV's 7-tap kernel for sigma 1, in 1/256: 1 14 62 102 62 14 1.
  EXPECT_EQ(blur.half_kernel(), (std::vector<uint16_t>{1, 14, 62, 102}));
}

TEST(GaussianBlur8uTest, EqualsOpenCvBitForBit) {
  cv::RNG rng(3);
  for (double sigma : {0.5, 0.8, 1.0, 1.3, 1.9, 2.3}) {
    const GaussianBlur8u blur(sigma, GaussianBlur8u::Use::kAlways);
    EXPECT_TRUE(blur.own()) << sigma;
    for (cv::Size size : {cv::Size(768, 576), cv::Size(353, 97), cv::Size(16, 16), cv::Size(5, 40), cv::Size(1, 1)}) {
      for (int channels : {1, 3, 4}) {
        const cv::Mat image = Random(size, channels, rng);
        cv::Mat out;
        blur.Apply(image, out);
        ASSERT_EQ(cv::norm(out, OpenCv(image, sigma), cv::NORM_INF), 0)
            << "sigma " << sigma << ", " << size << ", " << channels << " channels";
      }
    }
  }
}

TEST(GaussianBlur8uTest, InPlaceAndViewsAsOpenCv) {
  cv::RNG rng(4);
  const GaussianBlur8u blur(1.0, GaussianBlur8u::Use::kAlways);
  const cv::Mat image = Random(cv::Size(120, 90), 3, rng);
  cv::Mat in_place = image.clone();
  blur.Apply(in_place, in_place);
  EXPECT_EQ(cv::norm(in_place, OpenCv(image, 1.0), cv::NORM_INF), 0);
  // A view is filtered with the pixels around it, as OpenCV does.
  const cv::Mat view = image(cv::Rect(10, 20, 60, 40));
  cv::Mat out;
  blur.Apply(view, out);
  EXPECT_EQ(cv::norm(out, OpenCv(view, 1.0), cv::NORM_INF), 0);
}

TEST(GaussianBlur8uTest, WhenFasterGivesTheSameImages) {
  cv::RNG rng(5);
  const GaussianBlur8u blur(1.0);
  const cv::Mat image = Random(cv::Size(200, 150), 3, rng);
  cv::Mat out;
  blur.Apply(image, out);
  EXPECT_EQ(cv::norm(out, OpenCv(image, 1.0), cv::NORM_INF), 0);
}

}  // namespace
}  // namespace vidx
