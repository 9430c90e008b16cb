#include "tests/support/synthetic_scene.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/videoio.hpp>

#include "testing/temp_dir.h"

namespace vidx {
namespace {

SyntheticScene OneWalker() {
  SyntheticScene scene;
  scene.frame_count = 11;
  SyntheticFigure f;
  f.id = 7;
  f.width_px = 16;
  f.height_px = 40;
  f.path = {{0, 50, 100}, {10, 150, 100}};
  scene.figures.push_back(f);
  return scene;
}

TEST(SyntheticSceneTest, TruthFollowsThePathExactly) {
  const SyntheticVideo video = RenderSyntheticScene(OneWalker());
  ASSERT_EQ(video.frames.size(), 11u);
  ASSERT_EQ(video.truth.size(), 11u);
  // Frame 5 is half way: centre (100, 100), box 16 x 40.
  const SyntheticTruth& t = video.truth[5];
  EXPECT_EQ(t.frame_index, 5);
  EXPECT_EQ(t.id, 7);
  EXPECT_DOUBLE_EQ(t.box.x, 92);
  EXPECT_DOUBLE_EQ(t.box.y, 80);
  EXPECT_DOUBLE_EQ(t.box.w, 16);
  EXPECT_DOUBLE_EQ(t.box.h, 40);
  EXPECT_DOUBLE_EQ(t.visible_fraction, 1.0);
  // The figure's colour (40, 40, 200) is drawn at its centre, up to noise.
  const cv::Vec3b pixel = video.frames[5].at<cv::Vec3b>(100, 100);
  EXPECT_NEAR(pixel[2], 200, 10);
  EXPECT_NEAR(pixel[0], 40, 10);
}

TEST(SyntheticSceneTest, DeterministicFromSeed) {
  const SyntheticVideo a = RenderSyntheticScene(OneWalker());
  const SyntheticVideo b = RenderSyntheticScene(OneWalker());
  SyntheticScene other = OneWalker();
  other.seed = 2;
  const SyntheticVideo c = RenderSyntheticScene(other);
  EXPECT_EQ(cv::norm(a.frames[3], b.frames[3], cv::NORM_INF), 0);
  EXPECT_GT(cv::norm(a.frames[3], c.frames[3], cv::NORM_INF), 0);
}

TEST(SyntheticSceneTest, OccluderHidesFigure) {
  SyntheticScene scene = OneWalker();
  scene.occluders.push_back({BoxPx{90, 60, 20, 80}, cv::Scalar(90, 140, 90)});
  const SyntheticVideo video = RenderSyntheticScene(scene);
  // Frame 5: figure x in [92, 108) lies inside the occluder x in [90, 110).
  EXPECT_NEAR(video.truth[5].visible_fraction, 0.0, 1e-9);
  EXPECT_NEAR(video.truth[0].visible_fraction, 1.0, 1e-9);
}

TEST(SyntheticSceneTest, CameraProjectsAndBackProjects) {
  SyntheticCamera camera;  // 6 m high, 30 deg tilt, f = 300 px, 320 x 240.
  // The optical axis hits the ground at y = 6 / tan(30 deg) = 10.392 m; that is the image centre.
  double u = 0, v = 0;
  ASSERT_TRUE(camera.Project(0, 6.0 / std::tan(30.0 * M_PI / 180.0), 0, &u, &v));
  EXPECT_NEAR(u, 160, 1e-9);
  EXPECT_NEAR(v, 120, 1e-9);
  double x = 0, y = 0;
  ASSERT_TRUE(camera.Project(1.5, 8.0, 0, &u, &v));
  ASSERT_TRUE(camera.ImageToGround(u, v, &x, &y));
  EXPECT_NEAR(x, 1.5, 1e-9);
  EXPECT_NEAR(y, 8.0, 1e-9);
}

TEST(SyntheticSceneTest, CalibratedSceneCarriesGroundTruthPositions) {
  SyntheticScene scene;
  scene.frame_count = 3;
  scene.camera = SyntheticCamera{};
  SyntheticFigure f;
  f.path = {{0, 0, 10}, {2, 2, 10}};
  scene.figures.push_back(f);
  const SyntheticVideo video = RenderSyntheticScene(scene);
  ASSERT_EQ(video.truth.size(), 3u);
  EXPECT_DOUBLE_EQ(*video.truth[1].world_x_m, 1.0);
  EXPECT_DOUBLE_EQ(*video.truth[1].world_y_m, 10.0);
  // A 1.75 m person at 10 m: the box is tens of pixels high, centred on u = 160 at x = 0.
  EXPECT_NEAR(video.truth[0].box.CenterX(), 160, 1e-9);
  EXPECT_GT(video.truth[0].box.h, 30);
  EXPECT_LT(video.truth[0].box.h, 80);
}

TEST(SyntheticSceneTest, WritesReadableAvi) {
  const SyntheticVideo video = RenderSyntheticScene(OneWalker());
  const testing::TempDir dir("synthetic");
  const std::string path = dir.File("walker.avi");
  ASSERT_TRUE(WriteSyntheticAvi(video, path).ok());
  cv::VideoCapture capture(path);
  ASSERT_TRUE(capture.isOpened());
  int frames = 0;
  cv::Mat frame;
  while (capture.read(frame)) ++frames;
  EXPECT_EQ(frames, 11);
  EXPECT_FALSE(WriteSyntheticAvi(video, "/nonexistent-dir/x.avi").ok());
}

TEST(SyntheticSceneTest, MotTextIsOneBased) {
  const SyntheticVideo video = RenderSyntheticScene(OneWalker());
  const std::string mot = SyntheticTruthToMot(video.truth);
  EXPECT_EQ(mot.substr(0, mot.find('\n')), "1,7,42,80,16,40,1,-1,-1,-1");
}

}  // namespace
}  // namespace vidx
