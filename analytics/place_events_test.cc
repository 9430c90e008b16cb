#include "analytics/place_events.h"

#include <cmath>

#include <gtest/gtest.h>

namespace vidx {
namespace {

Place Line() {
  Place p;
  p.name = "door";
  p.is_line = true;
  p.points = {{0, 300}, {400, 300}};
  return p;
}

Place Square() {
  Place p;
  p.name = "square";
  p.points = {{100, 100}, {300, 100}, {300, 300}, {100, 300}};
  return p;
}

// A 100 px tall person whose foot point is at (x(t), y(t)), sampled at 10/s.
template <typename F>
std::vector<TrackPathPoint> Path(double seconds, F foot) {
  std::vector<TrackPathPoint> path;
  for (int i = 0; i <= static_cast<int>(seconds * 10); ++i) {
    const double t = i / 10.0;
    const auto [x, y] = foot(t);
    path.push_back({1000 * t, x, y, 100, 0, std::nullopt, std::nullopt});
  }
  return path;
}

TEST(LineCrossings, CountsOneCrossingDespiteJitterAtTheLine) {
  // Walks down across y = 300 and lingers on it, jittering +-8 px (within the
  // 10 px margin) for 3 s before walking on.
  const auto path = Path(10, [](double t) {
    const double y = t < 3 ? 200 + 100 * t / 3 : (t < 6 ? 300 + 8 * std::sin(20 * t) : 300 + 30 * (t - 6));
    return std::pair{200.0, y};
  });
  const PlaceShape shape(Line());
  const auto crossings = LineCrossings(shape, PlaceUnits::kImagePx, path, {});
  ASSERT_EQ(crossings.size(), 1u);
  EXPECT_TRUE(crossings[0].forward);  // Down across a line drawn left to right: from its left to its right.
  EXPECT_GT(crossings[0].time_ms, 6000);
  // Without a margin or a minimum time, the jitter counts many times.
  PlaceEventOptions loose;
  loose.margin_person_h = 0;
  loose.min_time_s = 0;
  EXPECT_GT(LineCrossings(shape, PlaceUnits::kImagePx, path, loose).size(), 5u);
}

TEST(LineCrossings, WalkingRoundTheEndIsNoCrossingAndDirectionsDiffer) {
  const PlaceShape shape(Line());
  // Goes round the line's right end: from above to below without touching it.
  const auto around = Path(12, [](double t) {
    if (t < 4) return std::pair{300 + 50 * t, 250.0};
    if (t < 8) return std::pair{500.0, 250 + 25 * (t - 4)};
    return std::pair{500 - 50 * (t - 8), 350.0};
  });
  EXPECT_TRUE(LineCrossings(shape, PlaceUnits::kImagePx, around, {}).empty());
  // Down and back up: two crossings, one each way.
  const auto back = Path(10, [](double t) { return std::pair{200.0, t < 5 ? 200 + 40 * t : 400 - 40 * (t - 5)}; });
  const auto c = LineCrossings(shape, PlaceUnits::kImagePx, back, {});
  ASSERT_EQ(c.size(), 2u);
  EXPECT_NE(c[0].forward, c[1].forward);
}

TEST(ZoneVisits, DwellFromEntryToExitAndBriefExcursionsIgnored) {
  const PlaceShape shape(Square());
  // Walks across at 30 px/s: 10 px (the margin) inside at t = 2 s, 10 px out
  // past the far side at t = 8.67 s.
  const auto path = Path(10, [](double t) { return std::pair{50 + 30 * t, 200.0}; });
  const auto visits = ZoneVisits(shape, PlaceUnits::kImagePx, path, {});
  ASSERT_EQ(visits.size(), 1u);
  EXPECT_NEAR(visits[0].enter_ms, 2000, 50);
  EXPECT_NEAR(visits[0].exit_ms, 8667, 50);
  EXPECT_FALSE(visits[0].appeared_inside);
  EXPECT_FALSE(visits[0].vanished_inside);

  // A person standing inside who leans 15 px out for 0.3 s, twice.
  const auto stand = Path(10, [](double t) {
    const bool out = (t > 3 && t < 3.3) || (t > 6 && t < 6.3);
    return std::pair{out ? 85.0 : 120.0, 200.0};
  });
  const auto v2 = ZoneVisits(shape, PlaceUnits::kImagePx, stand, {});
  ASSERT_EQ(v2.size(), 1u);
  EXPECT_TRUE(v2[0].appeared_inside);
  EXPECT_TRUE(v2[0].vanished_inside);
  EXPECT_DOUBLE_EQ(v2[0].enter_ms, 0);
  EXPECT_DOUBLE_EQ(v2[0].exit_ms, 10000);
  PlaceEventOptions quick;
  quick.min_time_s = 0.1;
  EXPECT_EQ(ZoneVisits(shape, PlaceUnits::kImagePx, stand, quick).size(), 3u);
}

TEST(ZoneVisits, GroundZonesUseTheGroundPositions) {
  Place square;
  square.name = "g";
  square.points = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  const PlaceShape shape(square);
  std::vector<TrackPathPoint> path;
  for (int i = 0; i <= 60; ++i) {  // 1 m/s along y = 1 from x = -2 to x = 4.
    TrackPathPoint p{i * 100.0, 5.0, 5.0, 100, 1, -2 + 0.1 * i, 1.0};
    path.push_back(p);
  }
  const auto visits = ZoneVisits(shape, PlaceUnits::kGroundM, path, {});
  ASSERT_EQ(visits.size(), 1u);
  EXPECT_NEAR(visits[0].enter_ms, 2200, 60);  // 0.2 m past x = 0.
  EXPECT_NEAR(visits[0].exit_ms, 4200, 60);
  EXPECT_TRUE(ZoneVisits(shape, PlaceUnits::kImagePx, path, {}).empty());
}

}  // namespace
}  // namespace vidx
