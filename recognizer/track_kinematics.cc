#include "recognizer/track_kinematics.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/check.h"

namespace vidx {
namespace {

// For every point i of a track (in time order): the first point at most
// radius_ms before it and the last at most radius_ms after it.
std::vector<std::pair<int, int>> PointsWithin(const std::vector<TrackPoint>& p, double radius_ms) {
  const int n = static_cast<int>(p.size());
  std::vector<std::pair<int, int>> near(n);
  int before = 0, after = 0;
  for (int i = 0; i < n; ++i) {
    while (p[i].timestamp_ms - p[before].timestamp_ms > radius_ms) ++before;
    after = std::max(after, i);
    while (after + 1 < n && p[after + 1].timestamp_ms - p[i].timestamp_ms <= radius_ms) ++after;
    near[i] = {before, after};
  }
  return near;
}

}  // namespace

std::vector<int> KinematicChangePoints(const Track& track, const std::vector<double>& heights, double window_s,
                                       double min_change_h_s) {
  const std::vector<TrackPoint>& p = track.points;
  const int n = static_cast<int>(p.size());
  VIDX_CHECK(static_cast<int>(heights.size()) == n) << heights.size() << " heights for " << n << " points";
  const double window_ms = 1000.0 * window_s;
  // change[i]: |v_after - v_before| / h, each velocity of the box's bottom
  // centre over up to window_s; 0 where either side spans less than 80% of it.
  std::vector<double> change(n, 0.0);
  const std::vector<std::pair<int, int>> near = PointsWithin(p, window_ms);
  for (int i = 0; i < n; ++i) {
    const auto [before, after] = near[i];
    const double dt0 = (p[i].timestamp_ms - p[before].timestamp_ms) / 1000.0;
    const double dt1 = (p[after].timestamp_ms - p[i].timestamp_ms) / 1000.0;
    if (dt0 < 0.8 * window_s || dt1 < 0.8 * window_s || !(heights[i] > 0)) continue;
    const double vx0 = (p[i].box.CenterX() - p[before].box.CenterX()) / dt0;
    const double vy0 = (p[i].box.Bottom() - p[before].box.Bottom()) / dt0;
    const double vx1 = (p[after].box.CenterX() - p[i].box.CenterX()) / dt1;
    const double vy1 = (p[after].box.Bottom() - p[i].box.Bottom()) / dt1;
    change[i] = std::hypot(vx1 - vx0, vy1 - vy0) / heights[i];
  }
  // Local maxima above the threshold, at least window_s apart (the first of equals).
  std::vector<int> points;
  for (int i = 0; i < n; ++i) {
    if (change[i] < min_change_h_s) continue;
    bool peak = true;
    for (int j = i - 1; j >= 0 && p[i].timestamp_ms - p[j].timestamp_ms < window_ms && peak; --j) {
      peak = change[j] < change[i];
    }
    for (int j = i + 1; j < n && p[j].timestamp_ms - p[i].timestamp_ms < window_ms && peak; ++j) {
      peak = change[j] <= change[i];
    }
    if (peak) points.push_back(i);
  }
  return points;
}

std::vector<StillSpan> FindStillSpans(const Track& track, const std::vector<double>& heights, double speed_window_s,
                                      double max_speed_h_s, double min_s, double max_s) {
  const std::vector<TrackPoint>& p = track.points;
  const int n = static_cast<int>(p.size());
  VIDX_CHECK(static_cast<int>(heights.size()) == n) << heights.size() << " heights for " << n << " points";
  VIDX_CHECK(max_s > 0) << "max_s must be > 0";
  std::vector<StillSpan> spans;
  if (max_speed_h_s <= 0 || n < 2) return spans;
  const double half_ms = 500.0 * speed_window_s;
  // still[i]: the box speed between the points half a window before and after i.
  std::vector<bool> still(n, false);
  const std::vector<std::pair<int, int>> near = PointsWithin(p, half_ms);
  for (int i = 0; i < n; ++i) {
    const auto [before, after] = near[i];
    const double dt_s = (p[after].timestamp_ms - p[before].timestamp_ms) / 1000.0;
    if (!(dt_s > 0) || !(heights[i] > 0)) continue;
    const double travel_px =
        std::hypot(p[after].box.CenterX() - p[before].box.CenterX(), p[after].box.Bottom() - p[before].box.Bottom());
    still[i] = travel_px / heights[i] / dt_s < max_speed_h_s;
  }
  for (int a = 0; a < n;) {
    if (!still[a]) {
      ++a;
      continue;
    }
    int b = a;
    while (b + 1 < n && still[b + 1]) ++b;
    const double duration_s = (p[b].timestamp_ms - p[a].timestamp_ms) / 1000.0;
    if (duration_s >= min_s) {
      const int parts = std::max(1, static_cast<int>(std::ceil(duration_s / max_s - 1e-9)));
      const int count = b - a + 1;
      for (int k = 0; k < parts; ++k) {
        spans.push_back(StillSpan{a + k * count / parts, a + (k + 1) * count / parts - 1});
      }
    }
    a = b + 1;
  }
  return spans;
}

}  // namespace vidx
