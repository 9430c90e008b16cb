#include "core/track_path.h"

#include <cmath>

#include <gtest/gtest.h>

namespace vidx {
namespace {

Track WalkWithTurn() {
  // 10 s at 10 frames/s: right for 5 s, then down for 5 s, 100 px tall.
  Track t;
  for (int i = 0; i <= 100; ++i) {
    TrackPoint p;
    p.frame_index = i;
    p.timestamp_ms = i * 100.0;
    const double x = i <= 50 ? 100 + 4.0 * i : 300;
    const double y = i <= 50 ? 200 : 200 + 4.0 * (i - 50);
    p.box = {x - 20, y - 100, 40, 100};
    t.points.push_back(p);
  }
  return t;
}

TEST(TrackPath, KeepsTheCornerAndDropsTheStraightStretches) {
  const std::vector<TrackPathPoint> path = SimplifyTrackPath(WalkWithTurn());
  ASSERT_EQ(path.size(), 3u);
  EXPECT_DOUBLE_EQ(path[1].time_ms, 5000);
  EXPECT_DOUBLE_EQ(path[1].foot_x_px, 300);
  const TrackPathPoint mid = InterpolatePath(path, 2500);
  EXPECT_NEAR(mid.foot_x_px, 200, 1e-9);
  EXPECT_NEAR(mid.foot_y_px, 200, 1e-9);
}

TEST(TrackPath, KeepsAPauseBecauseTimeMatters) {
  // Walks 2 s, stands 6 s, walks 2 s on a straight line: a spatial simplifier
  // would keep only the ends; the synchronised one keeps the pause's ends.
  Track t;
  for (int i = 0; i <= 100; ++i) {
    TrackPoint p;
    p.timestamp_ms = i * 100.0;
    p.frame_index = i;
    const double x = i < 20 ? 10.0 * i : (i < 80 ? 200 : 200 + 10.0 * (i - 80));
    p.box = {x, 100, 40, 100};
    t.points.push_back(p);
  }
  const std::vector<TrackPathPoint> path = SimplifyTrackPath(t);
  ASSERT_GE(path.size(), 4u);
  for (int i = 0; i <= 100; ++i) {
    EXPECT_NEAR(InterpolatePath(path, i * 100.0).foot_x_px, t.points[i].box.CenterX(), 3.0 + 1e-9) << i;
  }
}

TEST(TrackPath, EncodesAndDecodes) {
  Track t = WalkWithTurn();
  t.points[3].world_x_m = 1.5;
  t.points[3].world_y_m = -2.25;
  std::vector<TrackPathPoint> path;
  for (const TrackPoint& p : t.points) {
    path.push_back({p.timestamp_ms + 3600e3, p.box.CenterX(), p.box.Bottom(), p.box.h, 1.25, p.world_x_m, p.world_y_m});
  }
  auto decoded = DecodeTrackPath(EncodeTrackPath(path));
  ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
  ASSERT_EQ(decoded->size(), path.size());
  EXPECT_NEAR((*decoded)[50].time_ms, path[50].time_ms, 1e-3);
  EXPECT_DOUBLE_EQ((*decoded)[50].foot_x_px, 300);
  ASSERT_TRUE((*decoded)[3].world_x_m.has_value());
  EXPECT_DOUBLE_EQ(*(*decoded)[3].world_y_m, -2.25);
  EXPECT_FALSE((*decoded)[4].world_x_m.has_value());
  EXPECT_FALSE(DecodeTrackPath("abc").ok());
  std::string bad = EncodeTrackPath(path);
  bad.resize(bad.size() - 1);
  EXPECT_FALSE(DecodeTrackPath(bad).ok());
}

}  // namespace
}  // namespace vidx
