#include "tracker/pedestrian_tracker.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "tracker/blob_extractor.h"

namespace vidx {
namespace {

Blob MakeBlob(double x, double y, double w, double h, double density) {
  Blob b;
  b.box = {x, y, w, h};
  b.density = density;
  b.area_px = density * w * h;
  return b;
}

TEST(PedestrianTrackerTest, SharedOverlapDividesCommonAreaAsInFigure34) {
  // Blob b2: 20 x 10 at the origin, density 0.5. Pedestrian p1 covers x in
  // [0, 12), p2 covers x in [8, 20): the common strip c is 4 x 10.
  const Blob b2 = MakeBlob(0, 0, 20, 10, 0.5);
  const BoxPx p1{0, 0, 12, 10}, p2{8, 0, 12, 10};
  // p1: b x D + c x D / 2 = 80 * 0.5 + 40 * 0.5 / 2 = 50.
  EXPECT_DOUBLE_EQ(PedestrianTracker::SharedOverlap(p1, b2, {p2}), 50.0);
  EXPECT_DOUBLE_EQ(PedestrianTracker::SharedOverlap(p2, b2, {p1}), 50.0);
  // Alone, p1 gets its whole intersection x density: 120 * 0.5.
  EXPECT_DOUBLE_EQ(PedestrianTracker::SharedOverlap(p1, b2, {}), 60.0);
  // Disjoint: nothing.
  EXPECT_DOUBLE_EQ(PedestrianTracker::SharedOverlap(BoxPx{30, 0, 5, 5}, b2, {}), 0.0);
}

// Two people one above the other in one blob: the farther one (top, waving,
// so the blob box is wide) and the nearer one (below, narrow, standing). The
// nearer one's box is fixed; the farther one's box either stays on its person
// or slides down beside the nearer one, where the 3-D shape makes it larger.
// Box x density scores the larger, wrong place at least as high; the blob's
// pixels do not.
TEST(PedestrianTrackerTest, PixelOverlapKeepsAFartherPersonOffANearerOneInOneBlob) {
  cv::Mat mask(260, 200, CV_8UC1, cv::Scalar(0));
  mask(cv::Rect(90, 20, 20, 100)).setTo(255);   // Farther person.
  mask(cv::Rect(60, 40, 80, 10)).setTo(255);    // Its raised arms.
  mask(cv::Rect(95, 120, 20, 120)).setTo(255);  // Nearer person, touching: one blob.
  BlobParams params;
  params.min_area_px = 1;
  params.options.pixel_blur_fraction = 0;
  const std::vector<Blob> blobs = ExtractBlobs(mask, params);
  ASSERT_EQ(blobs.size(), 1u);
  const Blob& blob = blobs[0];  // Box 60..140 x 20..240.
  const BoxPx nearer{90, 120, 30, 121};
  const BoxPx on_person{70, 20, 60, 100};
  const BoxPx slid_down{60, 100, 80, 140};
  const bool by_density = true;
  EXPECT_GE(PedestrianTracker::SharedOverlap(slid_down, blob, {nearer}, by_density),
            PedestrianTracker::SharedOverlap(on_person, blob, {nearer}, by_density));
  EXPECT_GT(PedestrianTracker::SharedOverlap(on_person, blob, {nearer}),
            1.25 * PedestrianTracker::SharedOverlap(slid_down, blob, {nearer}));
  params.options.pixel_blur_fraction = BlobParams().options.pixel_blur_fraction;  // The default smoothing too.
  const Blob smoothed = ExtractBlobs(mask, params)[0];
  EXPECT_GT(PedestrianTracker::SharedOverlap(on_person, smoothed, {nearer}),
            PedestrianTracker::SharedOverlap(slid_down, smoothed, {nearer}));
}

}  // namespace
}  // namespace vidx
