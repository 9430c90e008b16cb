#include "recognizer/track_kinematics.h"

#include <cmath>

#include <gtest/gtest.h>

namespace vidx {
namespace {

TEST(KinematicChangePointsTest, StopsStartsAndTurns) {
  const double fps = 25;
  Track track;
  std::vector<double> heights;
  double x = 100;
  for (int i = 0; i < 10 * 25; ++i) {
    const double t = i / fps;
    const double v = t < 4 ? 0.5 : t < 7 ? 0.0 : -1.5;  // Heights per s.
    x += v * 40 / fps;
    TrackPoint p;
    p.frame_index = i;
    p.timestamp_ms = 1000.0 * t;
    p.box = BoxPx{x - 5, 50, 10, 40};
    track.points.push_back(p);
    heights.push_back(40);
  }
  const std::vector<int> changes = KinematicChangePoints(track, heights, 0.5, 0.3);
  ASSERT_EQ(changes.size(), 2u);
  EXPECT_NEAR(changes[0], 100, 1);
  EXPECT_NEAR(changes[1], 175, 1);
  // A smaller change than the threshold is none; nor is steady walking.
  EXPECT_EQ(KinematicChangePoints(track, heights, 0.5, 2.5).size(), 0u);
  Track steady = track;
  for (int i = 0; i < static_cast<int>(steady.points.size()); ++i) steady.points[i].box.x = 2.0 * i;
  EXPECT_TRUE(KinematicChangePoints(steady, heights, 0.5, 0.3).empty());
}

// A walker (0.5 heights/s, 10 fps) who halts from 3 s to 6 s and for 0.5 s
// at 8 s: one still span, over the halt to within half the speed window;
// the short halt is none; a longer span is cut into equal parts.
TEST(FindStillSpansTest, HaltsLongEnough) {
  Track track;
  std::vector<double> heights;
  double x = 0;
  for (int i = 0; i < 100; ++i) {
    const double t = i / 10.0;
    const bool halted = (t >= 3 && t < 6) || (t >= 8 && t < 8.5);
    if (!halted) x += 0.5 * 40 / 10.0;
    TrackPoint p;
    p.frame_index = i;
    p.timestamp_ms = 1000.0 * t;
    p.box = BoxPx{x, 10, 20, 40};
    track.points.push_back(p);
    heights.push_back(40);
  }
  std::vector<StillSpan> spans = FindStillSpans(track, heights, 0.8, 0.2, 1.0, 8.0);
  ASSERT_EQ(spans.size(), 1u);
  // Within 0.4 s of the halt, at least 60% of the centred 0.8 s is travel.
  EXPECT_NEAR(spans[0].first_point, 30, 3);
  EXPECT_NEAR(spans[0].last_point, 60, 3);
  // 0.5 s halts count with a shorter minimum.
  EXPECT_EQ(FindStillSpans(track, heights, 0.8, 0.2, 0.05, 8.0).size(), 2u);
  // At most 1.2 s each: the ~2.6-s span in three equal parts, end to end.
  const std::vector<StillSpan> parts = FindStillSpans(track, heights, 0.8, 0.2, 1.0, 1.2);
  ASSERT_EQ(parts.size(), 3u);
  EXPECT_EQ(parts[0].first_point, spans[0].first_point);
  EXPECT_EQ(parts[2].last_point, spans[0].last_point);
  for (int k = 0; k < 2; ++k) EXPECT_EQ(parts[k].last_point + 1, parts[k + 1].first_point);
  EXPECT_LE(std::abs((parts[0].last_point - parts[0].first_point) - (parts[2].last_point - parts[2].first_point)), 1);
  // Off, or too fast to be still.
  EXPECT_TRUE(FindStillSpans(track, heights, 0.8, 0.0, 1.0, 8.0).empty());
  for (TrackPoint& p : track.points) p.box.x = 2.0 * p.frame_index;  // Steady travel, 0.5 heights/s.
  EXPECT_TRUE(FindStillSpans(track, heights, 0.8, 0.2, 1.0, 8.0).empty());
}

// Windows whose centre lies in a still span take its label: the commonest
// of its non-standing windows (a bow seen as bow, raise and standing in
// turn), or standing when enough of them are; windows outside keep theirs;
// a long run of standing windows beside a long other part splits the span.
}  // namespace
}  // namespace vidx
