// Benchmark: `vidx search` latency on a large index.
//
//   bench_search [--segments N] [--db PATH] [--queries Q]
//
// Builds (once; reused if PATH exists with the right size) an index of N
// synthetic segments (default one million) over 200 videos, 8 labels, then
// times the query `vidx search LABEL --limit 50` runs (best first), a filtered
// one (--min-duration, --from/--to) and `vidx labels`, each Q times, and
// reports median and worst latency. The segments are synthetic because only
// their number matters here; their values are spread like real ones.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "db/index_db.h"

namespace {

using Clock = std::chrono::steady_clock;

const char* kLabels[] = {"walk", "run", "unknown", "wave", "bend", "jack", "stand", "skip"};

vidx::VideoIndexData MakeVideo(int v, int segments, std::mt19937* rng) {
  vidx::VideoIndexData d;
  d.info.path = "/archive/cam" + std::to_string(v % 8) + "/video" + std::to_string(v) + ".mp4";
  d.info.fingerprint = "bench";
  d.info.fps = 25;
  const int tracks = std::max(1, segments / 25);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int t = 1; t <= tracks; ++t) {
    vidx::Track track;
    track.local_id = t;
    track.kind = vidx::kTrackKindPedestrian;
    vidx::TrackPoint p;
    p.frame_index = t * 10;
    p.timestamp_ms = t * 400.0;
    p.box = {100, 100, 30, 80};
    track.points.push_back(p);
    d.tracks.push_back(track);
  }
  for (int s = 0; s < segments; ++s) {
    vidx::ActionSegment seg;
    seg.track_local_id = 1 + s % tracks;
    seg.label = kLabels[static_cast<int>(unit(*rng) * unit(*rng) * 8) % 8];  // walk most common
    seg.start_ms = unit(*rng) * 3600000.0;
    seg.end_ms = seg.start_ms + 500 + unit(*rng) * 8000;
    seg.start_frame = static_cast<int64_t>(seg.start_ms / 40);
    seg.end_frame = static_cast<int64_t>(seg.end_ms / 40);
    seg.score = unit(*rng);
    seg.margin = unit(*rng) * 0.3;
    d.segments.push_back(seg);
  }
  return d;
}

struct Timing {
  double median_ms, worst_ms;
  size_t rows;
};

template <typename Fn>
Timing Time(int queries, Fn fn) {
  std::vector<double> ms;
  size_t rows = 0;
  for (int q = 0; q < queries; ++q) {
    const auto start = Clock::now();
    rows = fn(q);
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
  }
  std::sort(ms.begin(), ms.end());
  return {ms[ms.size() / 2], ms.back(), rows};
}

}  // namespace

int main(int argc, char** argv) {
  int64_t total = 1000000;
  int queries = 50;
  std::string path = std::filesystem::temp_directory_path() / "vidx_bench_search.db";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--segments")
      total = std::atoll(argv[i + 1]);
    else if (a == "--db")
      path = argv[i + 1];
    else if (a == "--queries")
      queries = std::atoi(argv[i + 1]);
  }
  auto db = vidx::IndexDb::Open(path);
  if (!db.ok()) {
    std::fprintf(stderr, "bench_search: %s\n", db.status().ToString().c_str());
    return 1;
  }
  if (*(*db)->CountRows("segments") != total) {
    std::filesystem::remove(path);
    db = vidx::IndexDb::Open(path);
    std::mt19937 rng(42);
    const int videos = 200;
    const auto start = Clock::now();
    for (int v = 0; v < videos; ++v) {
      auto stored = (*db)->StoreVideo(MakeVideo(v, static_cast<int>(total / videos), &rng));
      if (!stored.ok()) {
        std::fprintf(stderr, "bench_search: %s\n", stored.status().ToString().c_str());
        return 1;
      }
    }
    std::printf("built %lld segments in %.1f s (%s)\n", static_cast<long long>(*(*db)->CountRows("segments")),
                std::chrono::duration<double>(Clock::now() - start).count(), path.c_str());
  }
  vidx::IndexDb* index = db->get();
  const Timing top = Time(queries, [&](int q) {
    vidx::SegmentFilter f;
    f.label = kLabels[q % 2];
    f.limit = 50;
    return index->SearchSegments(f)->size();
  });
  const Timing filtered = Time(queries, [&](int q) {
    vidx::SegmentFilter f;
    f.label = kLabels[q % 4];
    f.min_duration_ms = 4000;
    f.from_ms = 600000;
    f.to_ms = 1800000;
    f.min_score = 0.5;
    f.limit = 50;
    return index->SearchSegments(f)->size();
  });
  const Timing labels = Time(std::max(1, queries / 10), [&](int) { return index->ListLabels()->size(); });
  std::printf("segments                         %lld\n", static_cast<long long>(*index->CountRows("segments")));
  std::printf("search LABEL --limit 50          median %7.2f ms  worst %7.2f ms  (%zu rows)\n", top.median_ms,
              top.worst_ms, top.rows);
  std::printf("search with duration/time/score  median %7.2f ms  worst %7.2f ms  (%zu rows)\n", filtered.median_ms,
              filtered.worst_ms, filtered.rows);
  std::printf("labels (full aggregate)          median %7.2f ms  worst %7.2f ms\n", labels.median_ms, labels.worst_ms);
  return 0;
}
