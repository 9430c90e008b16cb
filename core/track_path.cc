#include "core/track_path.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace vidx {
namespace {

TrackPathPoint ToPathPoint(const TrackPoint& p) {
  TrackPathPoint q;
  q.time_ms = p.timestamp_ms;
  q.foot_x_px = p.box.CenterX();
  q.foot_y_px = p.box.Bottom();
  q.height_px = p.box.h;
  q.speed = std::hypot(p.velocity_x, p.velocity_y);
  q.world_x_m = p.world_x_m;
  q.world_y_m = p.world_y_m;
  return q;
}

// Distance of `p` from where the segment a-b, travelled at constant pace,
// is at p's time; in units of p's height.
double SynchronisedError(const TrackPathPoint& a, const TrackPathPoint& b, const TrackPathPoint& p) {
  const double span = b.time_ms - a.time_ms;
  const double s = span > 0 ? (p.time_ms - a.time_ms) / span : 0;
  const double x = a.foot_x_px + s * (b.foot_x_px - a.foot_x_px);
  const double y = a.foot_y_px + s * (b.foot_y_px - a.foot_y_px);
  const double h = a.height_px + s * (b.height_px - a.height_px);
  const double scale = std::max(1.0, p.height_px);
  return std::max(std::hypot(p.foot_x_px - x, p.foot_y_px - y), std::abs(p.height_px - h)) / scale;
}

}  // namespace

std::vector<TrackPathPoint> SimplifyTrackPath(const Track& track, const TrackPathOptions& options) {
  const size_t n = track.points.size();
  std::vector<TrackPathPoint> all;
  all.reserve(n);
  for (const TrackPoint& p : track.points) all.push_back(ToPathPoint(p));
  if (n <= 2) return all;
  // Iterative Douglas-Peucker (an explicit stack: tracks can be long).
  std::vector<bool> keep(n, false);
  keep.front() = keep.back() = true;
  std::vector<std::pair<size_t, size_t>> stack = {{0, n - 1}};
  while (!stack.empty()) {
    const auto [first, last] = stack.back();
    stack.pop_back();
    double worst = -1;
    size_t worst_i = first;
    for (size_t i = first + 1; i < last; ++i) {
      const double e = SynchronisedError(all[first], all[last], all[i]);
      // Ground positions appear or vanish with the camera's view: keep the change.
      const bool world_change = all[i].world_x_m.has_value() != all[first].world_x_m.has_value();
      const double score = world_change ? std::numeric_limits<double>::infinity() : e;
      if (score > worst) {
        worst = score;
        worst_i = i;
      }
    }
    if (worst > options.tolerance_person_h) {
      keep[worst_i] = true;
      if (worst_i - first > 1) stack.push_back({first, worst_i});
      if (last - worst_i > 1) stack.push_back({worst_i, last});
    }
  }
  std::vector<TrackPathPoint> out;
  for (size_t i = 0; i < n; ++i) {
    if (keep[i]) out.push_back(all[i]);
  }
  return out;
}

TrackPathPoint InterpolatePath(const std::vector<TrackPathPoint>& points, double time_ms) {
  if (time_ms <= points.front().time_ms) return points.front();
  if (time_ms >= points.back().time_ms) return points.back();
  auto it = std::upper_bound(points.begin(), points.end(), time_ms,
                             [](double t, const TrackPathPoint& p) { return t < p.time_ms; });
  const TrackPathPoint& b = *it;
  const TrackPathPoint& a = *(it - 1);
  const double span = b.time_ms - a.time_ms;
  const double s = span > 0 ? (time_ms - a.time_ms) / span : 0;
  TrackPathPoint p;
  p.time_ms = time_ms;
  p.foot_x_px = a.foot_x_px + s * (b.foot_x_px - a.foot_x_px);
  p.foot_y_px = a.foot_y_px + s * (b.foot_y_px - a.foot_y_px);
  p.height_px = a.height_px + s * (b.height_px - a.height_px);
  p.speed = a.speed + s * (b.speed - a.speed);
  if (a.world_x_m && b.world_x_m && a.world_y_m && b.world_y_m) {
    p.world_x_m = *a.world_x_m + s * (*b.world_x_m - *a.world_x_m);
    p.world_y_m = *a.world_y_m + s * (*b.world_y_m - *a.world_y_m);
  }
  return p;
}

namespace {

constexpr size_t kFloatsPerPoint = 7;
constexpr size_t kPointBytes = kFloatsPerPoint * sizeof(float);

void PutFloat(std::string* out, double v) {
  const float f = static_cast<float>(v);
  char b[sizeof(float)];
  std::memcpy(b, &f, sizeof f);
  out->append(b, sizeof b);
}

float GetFloat(const char* p) {
  float f;
  std::memcpy(&f, p, sizeof f);
  return f;
}

}  // namespace

std::string EncodeTrackPath(const std::vector<TrackPathPoint>& points) {
  std::string out;
  const double start = points.empty() ? 0 : points.front().time_ms;
  out.resize(sizeof(double));
  std::memcpy(out.data(), &start, sizeof start);
  out.reserve(sizeof(double) + points.size() * kPointBytes);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const TrackPathPoint& p : points) {
    PutFloat(&out, p.time_ms - start);
    PutFloat(&out, p.foot_x_px);
    PutFloat(&out, p.foot_y_px);
    PutFloat(&out, p.height_px);
    PutFloat(&out, p.speed);
    PutFloat(&out, p.world_x_m.value_or(nan));
    PutFloat(&out, p.world_y_m.value_or(nan));
  }
  return out;
}

StatusOr<std::vector<TrackPathPoint>> DecodeTrackPath(const std::string& bytes) {
  if (bytes.size() < sizeof(double) || (bytes.size() - sizeof(double)) % kPointBytes != 0) {
    return Status::Corrupt("stored track path has " + std::to_string(bytes.size()) +
                           " bytes, not a whole number of points");
  }
  double start;
  std::memcpy(&start, bytes.data(), sizeof start);
  if (!std::isfinite(start)) return Status::Corrupt("stored track path has a non-finite start time");
  const size_t n = (bytes.size() - sizeof(double)) / kPointBytes;
  std::vector<TrackPathPoint> points(n);
  const char* p = bytes.data() + sizeof(double);
  for (size_t i = 0; i < n; ++i, p += kPointBytes) {
    float v[kFloatsPerPoint];
    for (size_t k = 0; k < kFloatsPerPoint; ++k) v[k] = GetFloat(p + k * sizeof(float));
    for (size_t k = 0; k < 5; ++k) {
      if (!std::isfinite(v[k]))
        return Status::Corrupt("stored track path has a non-finite value at point " + std::to_string(i));
    }
    TrackPathPoint& q = points[i];
    q.time_ms = start + v[0];
    q.foot_x_px = v[1];
    q.foot_y_px = v[2];
    q.height_px = v[3];
    q.speed = v[4];
    if (std::isfinite(v[5]) && std::isfinite(v[6])) {
      q.world_x_m = v[5];
      q.world_y_m = v[6];
    }
    if (i > 0 && q.time_ms < points[i - 1].time_ms)
      return Status::Corrupt("stored track path goes back in time at point " + std::to_string(i));
  }
  return points;
}

}  // namespace vidx
