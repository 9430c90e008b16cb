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
  BlobOptions options;
  options.min_area_px = 10;
  cv::Mat labels;
  const std::vector<Blob> blobs = ExtractBlobs(mask, options, &labels);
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
  BlobOptions options;
  options.min_area_px = 1;
  options.connectivity = 8;
  EXPECT_EQ(ExtractBlobs(mask, options).size(), 1u);
  options.connectivity = 4;
  EXPECT_EQ(ExtractBlobs(mask, options).size(), 2u);
}

}  // namespace
}  // namespace vidx
