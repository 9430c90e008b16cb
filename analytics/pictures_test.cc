#include "analytics/pictures.h"

#include <gtest/gtest.h>

namespace vidx {
namespace {

Camera TestCamera() {
  HeightTiltCamera spec;  // 6 m up, 30 degrees down, 320x240, looking along +y.
  return Camera::FromHeightTilt(spec);
}

// Green dominates where a zone's fill or outline was drawn over grey.
bool LooksGreen(const cv::Mat& image, int x, int y) {
  const cv::Vec3b c = image.at<cv::Vec3b>(y, x);
  return c[1] > c[2] + 15 && c[1] > c[0] + 15;
}

TEST(DrawPlacesTest, GroundZoneAroundTheCameraIsCutAtTheCameraAndFilled) {
  // The square reaches 10 m behind the camera (ground depth is 0 at y = -3.5 m).
  PlaceSet places;
  places.units = PlaceUnits::kGroundM;
  places.places.push_back({"yard", false, {{-10, -10}, {10, -10}, {10, 10}, {-10, 10}}});
  cv::Mat image(240, 320, CV_8UC3, cv::Scalar(100, 100, 100));
  ASSERT_TRUE(DrawPlaces(places, TestCamera(), &image));
  EXPECT_TRUE(LooksGreen(image, 160, 200));   // Ground about 6 m ahead: inside.
  EXPECT_FALSE(LooksGreen(image, 160, 20));   // Ground about 29 m ahead: outside.
  EXPECT_FALSE(LooksGreen(image, 160, 110));  // Beyond the far edge (10 m ahead: row 125).
}

TEST(DrawPlacesTest, PlacesWhollyBehindTheCameraAreLeftOutWithoutFailing) {
  PlaceSet places;
  places.units = PlaceUnits::kGroundM;
  places.places.push_back({"behind", false, {{-5, -20}, {5, -20}, {5, -10}, {-5, -10}}});
  places.places.push_back({"behind-line", true, {{-5, -15}, {5, -15}}});
  cv::Mat image(240, 320, CV_8UC3, cv::Scalar(100, 100, 100));
  const cv::Mat before = image.clone();
  EXPECT_TRUE(DrawPlaces(places, TestCamera(), &image));
  EXPECT_EQ(cv::norm(image, before, cv::NORM_INF), 0);
  // Without a camera ground places cannot be drawn: that is the failure.
  EXPECT_FALSE(DrawPlaces(places, std::nullopt, &image));
}

TEST(DrawPlacesTest, LineThroughTheBackFallsIntoItsFrontPieces) {
  // From 8 m ahead on the left, behind the camera, to 8 m ahead on the right.
  PlaceSet places;
  places.units = PlaceUnits::kGroundM;
  places.places.push_back({"detour", true, {{-4, 8}, {-4, -12}, {4, -12}, {4, 8}}});
  cv::Mat image(240, 320, CV_8UC3, cv::Scalar(100, 100, 100));
  ASSERT_TRUE(DrawPlaces(places, TestCamera(), &image));
  // Both front legs are drawn, nothing joins them across the middle.
  int left = 0, right = 0, middle = 0;
  for (int y = 150; y < 240; ++y) {
    for (int x = 0; x < 320; ++x) {
      const cv::Vec3b c = image.at<cv::Vec3b>(y, x);
      if (c[0] < 150) continue;  // Lines are cyan (255, 255, 0): blue is high.
      (x < 110 ? left : x > 210 ? right : middle) += 1;
    }
  }
  EXPECT_GT(left, 20);
  EXPECT_GT(right, 20);
  EXPECT_LT(middle, 5);
}

TEST(RenderHeatmapTest, ZonesDrawnOverTheHeatKeepTheirColour) {
  const cv::Mat background(240, 320, CV_8UC3, cv::Scalar(100, 100, 100));
  TrackPathRecord path;
  path.track_id = path.local_id = 1;
  for (int i = 0; i <= 100; ++i) {  // Ten seconds standing at (160, 120).
    TrackPathPoint p;
    p.time_ms = 100.0 * i;
    p.foot_x_px = 160;
    p.foot_y_px = 120;
    p.height_px = 60;
    path.points.push_back(p);
  }
  path.end_ms = path.points.back().time_ms;
  PlaceSet places;
  places.places.push_back({"spot", false, {{140, 100}, {180, 100}, {180, 140}, {140, 140}}});
  HeatmapOptions options;
  auto draw = [&](cv::Mat* canvas) { DrawPlaces(places, std::nullopt, canvas); };
  const cv::Mat with = RenderHeatmap(background, {path}, options, "px/s", "test", draw);
  const cv::Mat without = RenderHeatmap(background, {path}, options, "px/s", "test");
  // The zone's outline crosses the hottest cells; there it is green, not heat.
  EXPECT_FALSE(LooksGreen(without, 160, 100));
  EXPECT_TRUE(LooksGreen(with, 160, 100));
}

}  // namespace
}  // namespace vidx
