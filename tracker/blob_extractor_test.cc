#include "tracker/blob_extractor.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace vidx {
namespace {

TEST(BlobExtractorTest, AreasBoxesAndDensities) {
  cv::Mat mask(60, 80, CV_8UC1, cv::Scalar(0));
  mask(cv::Rect(5, 7, 10, 20)).setTo(255);  // Solid 10 x 20: area 200, density 1.
  // An L: 20 x 4 bar plus a 4 x 16 leg below its left end: area 80 + 64 = 144, box 20 x 20.
  mask(cv::Rect(40, 10, 20, 4)).setTo(255);
  mask(cv::Rect(40, 14, 4, 16)).setTo(255);
  mask(cv::Rect(70, 50, 3, 3)).setTo(255);  // 9 px: below min_area_px, removed.
  BlobParams params;
  params.min_area_px = 10;
  cv::Mat labels;
  const std::vector<Blob> blobs = ExtractBlobs(mask, params, &labels);
  ASSERT_EQ(blobs.size(), 2u);
  // Raster order of first pixel: the L starts at row 10, the rectangle at row 7.
  const Blob& rect = blobs[0];
  EXPECT_DOUBLE_EQ(rect.area_px, 200);
  EXPECT_DOUBLE_EQ(rect.box.x, 5);
  EXPECT_DOUBLE_EQ(rect.box.y, 7);
  EXPECT_DOUBLE_EQ(rect.box.w, 10);
  EXPECT_DOUBLE_EQ(rect.box.h, 20);
  EXPECT_DOUBLE_EQ(rect.density, 1.0);
  EXPECT_DOUBLE_EQ(rect.centroid_x, 9.5);
  const Blob& ell = blobs[1];
  EXPECT_DOUBLE_EQ(ell.area_px, 144);
  EXPECT_DOUBLE_EQ(ell.box.x, 40);
  EXPECT_DOUBLE_EQ(ell.box.y, 10);
  EXPECT_DOUBLE_EQ(ell.box.w, 20);
  EXPECT_DOUBLE_EQ(ell.box.h, 20);
  EXPECT_DOUBLE_EQ(ell.density, 144.0 / 400.0);
  EXPECT_EQ(labels.at<int>(8, 6), rect.label);
  EXPECT_EQ(labels.at<int>(11, 50), ell.label);
  EXPECT_NE(rect.label, ell.label);
  EXPECT_EQ(labels.at<int>(0, 0), 0);
  const int removed = labels.at<int>(51, 71);  // The removed cluster has no blob.
  EXPECT_NE(removed, 0);
  EXPECT_NE(removed, rect.label);
  EXPECT_NE(removed, ell.label);
}

TEST(BlobExtractorTest, ConnectivityDecidesDiagonalNeighbours) {
  cv::Mat mask(20, 20, CV_8UC1, cv::Scalar(0));
  mask(cv::Rect(2, 2, 4, 4)).setTo(255);
  mask(cv::Rect(6, 6, 4, 4)).setTo(255);  // Touches the first only at a corner.
  BlobParams params;
  params.min_area_px = 1;
  params.options.connectivity = 8;
  EXPECT_EQ(ExtractBlobs(mask, params).size(), 1u);
  params.options.connectivity = 4;
  EXPECT_EQ(ExtractBlobs(mask, params).size(), 2u);
}

TEST(BlobExtractorTest, PixelIntegralCountsOwnPixelsInAnyBox) {
  cv::Mat mask(40, 40, CV_8UC1, cv::Scalar(0));
  mask(cv::Rect(10, 10, 10, 20)).setTo(255);  // A 10 x 20 body ...
  mask(cv::Rect(20, 10, 6, 2)).setTo(255);    // ... with a 6 x 2 arm: box 16 x 20, 212 px.
  mask(cv::Rect(22, 20, 3, 5)).setTo(255);    // Another blob, inside that box, under the arm.
  BlobParams params;
  params.min_area_px = 1;
  params.options.pixel_blur_fraction = 0;  // Exact pixels.
  const std::vector<Blob> blobs = ExtractBlobs(mask, params);
  ASSERT_EQ(blobs.size(), 2u);
  const Blob& b = blobs[0];
  ASSERT_DOUBLE_EQ(b.area_px, 212);
  EXPECT_NEAR(b.AreaIn(b.box), 212, 1e-9);
  EXPECT_NEAR(b.AreaIn(BoxPx{0, 0, 40, 40}), 212, 1e-9);  // Clamped to the box.
  EXPECT_NEAR(b.AreaIn(BoxPx{20, 0, 20, 40}), 12, 1e-9);  // The arm only.
  EXPECT_NEAR(b.AreaIn(BoxPx{20, 12, 6, 18}), 0, 1e-9);   // Under the arm: the other blob's pixels are not its.
  EXPECT_NEAR(blobs[1].AreaIn(BoxPx{20, 12, 6, 18}), 15, 1e-9);
  EXPECT_NEAR(b.AreaIn(BoxPx{9.5, 10, 1, 1}), 0.5, 1e-9);  // Half of one pixel: continuous in the box.
  EXPECT_NEAR(b.AreaIn(BoxPx{15, 15, 2.25, 4}), 9, 1e-9);
  // The thesis's density spreads the 212 px evenly over the 320 px box.
  EXPECT_NEAR(b.AreaIn(BoxPx{20, 12, 6, 18}, /*by_density=*/true), 108 * 212.0 / 320.0, 1e-9);
  // A blob made by hand has no integral: density.
  Blob hand = b;
  hand.pixel_integral = cv::Mat();
  EXPECT_NEAR(hand.AreaIn(BoxPx{20, 12, 6, 18}), 108 * 212.0 / 320.0, 1e-9);
}

TEST(BlobExtractorTest, SmoothingDropsTheMassSpreadPastTheBox) {
  cv::Mat mask(60, 60, CV_8UC1, cv::Scalar(0));
  mask(cv::Rect(10, 10, 40, 40)).setTo(255);  // Solid 40 x 40.
  BlobParams params;
  params.min_area_px = 1;
  params.options.pixel_blur_fraction = 0.5;  // A 21-px box filter (half of 40, made odd).
  const std::vector<Blob> blobs = ExtractBlobs(mask, params);
  ASSERT_EQ(blobs.size(), 1u);
  const Blob& b = blobs[0];
  // 10 px or more from every edge, a pixel keeps its whole mass; a corner
  // pixel keeps the 11 x 11 of its 21 x 21 neighbourhood inside the box.
  EXPECT_NEAR(b.AreaIn(BoxPx{30, 30, 1, 1}), 1.0, 1e-9);
  EXPECT_NEAR(b.AreaIn(BoxPx{10, 10, 1, 1}), 121.0 / 441.0, 1e-9);
  EXPECT_LT(b.AreaIn(b.box), b.area_px);
  EXPECT_GT(b.AreaIn(b.box), 0.5 * b.area_px);
}

// Labels of random masks (noise, blobs, both; foreground anywhere or in one
// corner, so that the labelled box starts on odd and even rows and columns)
// equal cv::connectedComponents' on the whole mask, on one thread and on several.
TEST(BlobExtractorTest, LabelsEqualOpenCvsOnTheWholeMask) {
  cv::RNG rng(8);
  const int threads = cv::getNumThreads();
  int cases = 0;
  for (int thread_count : {1, threads}) {
    cv::setNumThreads(thread_count);
    for (int connectivity : {4, 8}) {
      for (int trial = 0; trial < 40; ++trial) {
        // A third at full working size, where OpenCV labels in parallel stripes.
        const cv::Size size = trial % 3 == 0 ? cv::Size(768, 576) : cv::Size(rng.uniform(1, 300), rng.uniform(1, 200));
        cv::Mat noise(size, CV_32FC1);
        rng.fill(noise, cv::RNG::UNIFORM, 0, 1);
        cv::Mat mask = noise < rng.uniform(0.0, 0.6);
        const cv::Rect window(rng.uniform(0, size.width), rng.uniform(0, size.height), rng.uniform(1, size.width + 1),
                              rng.uniform(1, size.height + 1));
        if (trial % 2 == 1) {  // Foreground only inside a window.
          cv::Mat kept = cv::Mat::zeros(size, CV_8UC1);
          mask(window & cv::Rect(cv::Point(0, 0), size)).copyTo(kept(window & cv::Rect(cv::Point(0, 0), size)));
          mask = kept;
        }
        if (trial % 10 == 9) mask.setTo(0);
        cv::Mat expected, labels;
        const int n = cv::connectedComponents(mask, expected, connectivity, CV_32S);
        BlobParams params;
        params.options.connectivity = connectivity;
        params.min_area_px = 1;
        const std::vector<Blob> blobs = ExtractBlobs(mask, params, &labels);
        ASSERT_EQ(cv::countNonZero(labels != expected), 0) << size << ", trial " << trial;
        ASSERT_EQ(static_cast<int>(blobs.size()), n - 1);
        double area = 0;
        for (const Blob& b : blobs) area += b.area_px;
        ASSERT_EQ(area, cv::countNonZero(mask));
        ++cases;
      }
    }
  }
  cv::setNumThreads(threads);
  EXPECT_EQ(cases, 160);
}

}  // namespace
}  // namespace vidx
