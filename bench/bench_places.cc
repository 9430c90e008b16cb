// Benchmark: `vidx zones` and `vidx lines` on an index of many hours.
//
//   bench_places [--hours H] [--db PATH] [--zones FILE] [--repeat R]
//
// Builds (once; reused if PATH holds H one-hour videos) an index of synthetic
// pedestrian tracks over a 768x576 view: one person arriving every 20 s on
// average at a border, walking at 0.8 person heights per second towards two
// to four waypoints, one in five pausing 3-20 s at one, with box jitter of 1%
// of the height, seen twice a second. Then times the query of every zone and
// line of FILE (default samples/pets-places.geojson) over all videos, one
// bucket per hour, R times, and reports the median and worst.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "analytics/place_query.h"

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kWidth = 768, kHeight = 576, kFps = 2;

double HeightAt(double y) { return 40 + 0.15 * y; }  // Perspective: nearer people are taller.

vidx::Track MakeWalker(int64_t id, double start_s, std::mt19937* rng) {
  std::uniform_real_distribution<double> unit(0, 1);
  std::normal_distribution<double> noise(0, 1);
  vidx::Track t;
  t.local_id = id;
  t.kind = vidx::kTrackKindPedestrian;
  // Start on the left, right or bottom border.
  const int side = static_cast<int>(unit(*rng) * 3);
  double x = side == 0 ? 0 : (side == 1 ? kWidth : unit(*rng) * kWidth);
  double y = side == 2 ? kHeight : 150 + unit(*rng) * (kHeight - 150);
  const int legs = 2 + static_cast<int>(unit(*rng) * 3);
  double time_s = start_s;
  int64_t frame = static_cast<int64_t>(std::ceil(start_s * kFps));
  auto emit = [&](double px, double py) {
    vidx::TrackPoint p;
    p.frame_index = frame;
    p.timestamp_ms = 1000.0 * frame / kFps;
    const double h = HeightAt(py) * (1 + 0.02 * noise(*rng));
    p.box = {px - 0.2 * h + 0.01 * h * noise(*rng), py - h + 0.01 * h * noise(*rng), 0.4 * h, h};
    t.points.push_back(p);
    ++frame;
  };
  for (int leg = 0; leg < legs; ++leg) {
    const bool last = leg + 1 == legs;
    const double tx = last ? (unit(*rng) < 0.5 ? 0 : kWidth) : 50 + unit(*rng) * (kWidth - 100);
    const double ty = 150 + unit(*rng) * (kHeight - 180);
    const double dist = std::hypot(tx - x, ty - y);
    const double speed = 0.8 * HeightAt(0.5 * (y + ty));
    const double end_s = time_s + dist / speed;
    while (1.0 * frame / kFps <= end_s) {
      const double s = std::clamp((1.0 * frame / kFps - time_s) / std::max(1e-9, end_s - time_s), 0.0, 1.0);
      emit(x + s * (tx - x), y + s * (ty - y));
    }
    x = tx;
    y = ty;
    time_s = end_s;
    if (!last && unit(*rng) < 0.2) {
      const double pause_end = time_s + 3 + 17 * unit(*rng);
      while (1.0 * frame / kFps <= pause_end) emit(x, y);
      time_s = pause_end;
    }
  }
  if (t.points.empty()) emit(x, y);
  return t;
}

vidx::VideoIndexData MakeVideo(int v, std::mt19937* rng) {
  vidx::VideoIndexData d;
  d.info.path = "/archive/cam" + std::to_string(v % 8) + "/hour" + std::to_string(v) + ".mp4";
  d.info.fingerprint = "bench";
  d.info.fps = 25;
  d.info.width = static_cast<int>(kWidth);
  d.info.height = static_cast<int>(kHeight);
  d.info.duration_ms = 3600e3;
  std::exponential_distribution<double> gap(1.0 / 20);
  int64_t id = 1;
  for (double t = gap(*rng); t < 3600 - 60; t += gap(*rng)) d.tracks.push_back(MakeWalker(id++, t, rng));
  return d;
}

}  // namespace

int main(int argc, char** argv) {
  int hours = 1000;
  int repeat = 3;
  std::string path = std::filesystem::temp_directory_path() / "vidx_bench_places.db";
  std::string zones = std::string(VIDX_SOURCE_DIR) + "/samples/pets-places.geojson";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--hours")
      hours = std::atoi(argv[i + 1]);
    else if (a == "--db")
      path = argv[i + 1];
    else if (a == "--zones")
      zones = argv[i + 1];
    else if (a == "--repeat")
      repeat = std::max(1, std::atoi(argv[i + 1]));
  }
  auto db = vidx::IndexDb::Open(path);
  if (!db.ok() || *(*db)->CountRows("videos") != hours) {
    if (db.ok()) db->reset();  // Closed before the file is replaced.
    std::filesystem::remove(path);
    std::filesystem::remove(path + "-wal");
    std::filesystem::remove(path + "-shm");
    db = vidx::IndexDb::Open(path);
    if (!db.ok()) {
      std::fprintf(stderr, "bench_places: %s\n", db.status().ToString().c_str());
      return 1;
    }
    std::mt19937 rng(42);
    const auto start = Clock::now();
    for (int v = 0; v < hours; ++v) {
      auto stored = (*db)->StoreVideo(MakeVideo(v, &rng));
      if (!stored.ok()) {
        std::fprintf(stderr, "bench_places: %s\n", stored.status().ToString().c_str());
        return 1;
      }
    }
    std::printf("built %d hours, %lld tracks, %lld points in %.1f s (%s)\n", hours,
                static_cast<long long>(*(*db)->CountRows("tracks")),
                static_cast<long long>(*(*db)->CountRows("track_points")),
                std::chrono::duration<double>(Clock::now() - start).count(), path.c_str());
  }
  auto places = vidx::ReadPlacesFile(zones);
  if (!places.ok()) {
    std::fprintf(stderr, "bench_places: %s\n", places.status().ToString().c_str());
    return 1;
  }
  vidx::PlaceQuery query;
  query.filter.kind = vidx::kTrackKindPedestrian;
  query.bucket_s = 3600;
  std::vector<double> ms, cpu_ms;
  vidx::PlaceReport report;
  for (int r = 0; r < repeat; ++r) {
    const auto start = Clock::now();
    const std::clock_t cpu_start = std::clock();
    auto answer = vidx::QueryPlaces(db->get(), *places, query);
    cpu_ms.push_back(1000.0 * static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC);
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
    if (!answer.ok()) {
      std::fprintf(stderr, "bench_places: %s\n", answer.status().ToString().c_str());
      return 1;
    }
    report = std::move(*answer);
  }
  std::sort(ms.begin(), ms.end());
  std::sort(cpu_ms.begin(), cpu_ms.end());
  int64_t entries = 0, crossings = 0;
  for (const auto& z : report.zones) entries += z.entries;
  for (const auto& l : report.lines) crossings += l.forward + l.backward;
  std::printf("zones+lines over %d h: %lld tracks, %lld path points (%.1f per track); %zu zones, %zu lines\n", hours,
              static_cast<long long>(report.tracks), static_cast<long long>(report.path_points),
              report.tracks ? 1.0 * report.path_points / report.tracks : 0.0, places->Zones().size(),
              places->Lines().size());
  std::printf(
      "query all places, 1 h buckets    median %8.1f ms  worst %8.1f ms  CPU median %8.1f ms  (%lld entries, "
      "%lld crossings)\n",
      ms[ms.size() / 2], ms.back(), cpu_ms[cpu_ms.size() / 2], static_cast<long long>(entries),
      static_cast<long long>(crossings));
  return 0;
}
