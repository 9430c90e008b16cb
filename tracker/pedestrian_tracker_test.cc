#include "tracker/pedestrian_tracker.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace vidx
