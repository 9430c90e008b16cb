// Benchmark: `vidx merge` of many shard indexes, and `vidx search` on the
// merged index against a single index of the same videos.
//
//   bench_merge [--shards N] [--segments TOTAL] [--points-per-track P] [--dir PATH]
//
// Builds (once; reused while the counts match) N synthetic shard indexes
// holding TOTAL segments in all (default 100 shards, one million segments,
// two videos per shard, a track per 10 segments, 10 points per track) and a
// single index of the same videos, then times the merge of all shards into a
// fresh index (what `vidx merge OUT SHARD...` runs, one transaction per
// shard) and the query `vidx search LABEL --limit 50` on both indexes.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "db/index_db.h"
#include "db/merge.h"
#include "testing/index_content.h"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

int64_t Count(const std::string& path, const char* table) {
  if (!fs::exists(path)) return -1;
  auto db = vidx::IndexDb::Open(path, vidx::IndexDb::Mode::kReadOnly);
  if (!db.ok()) return -1;
  auto n = (*db)->CountRows(table);
  return n.ok() ? *n : -1;
}

// Median latency of the best-first search of one label, ms.
double SearchMs(const std::string& path) {
  auto db = vidx::IndexDb::Open(path, vidx::IndexDb::Mode::kReadOnly);
  if (!db.ok()) return -1;
  std::vector<double> ms;
  const char* labels[] = {"walk", "run", "wave", "bend"};
  for (int q = 0; q < 40; ++q) {
    vidx::SegmentFilter f;
    f.label = labels[q % 4];
    f.limit = 50;
    const auto start = Clock::now();
    auto rows = (*db)->SearchSegments(f);
    ms.push_back(1000 * Seconds(start));
    if (!rows.ok() || rows->size() != 50u) return -1;
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

bool Build(const std::string& dir, int shards, int per_video, int points) {
  const int videos_per_shard = 2;
  const int64_t per_shard = static_cast<int64_t>(videos_per_shard) * per_video;
  const auto start = Clock::now();
  for (int k = 0; k < shards; ++k) {
    const std::string path = dir + "/shard-" + std::to_string(k) + ".db";
    if (Count(path, "segments") == per_shard && Count(path, "track_points") > 0) continue;
    fs::remove(path);
    vidx::Status s = vidx::testing::WriteSyntheticShard(path, std::to_string(k) + "/" + std::to_string(shards),
                                                        k * videos_per_shard, videos_per_shard, per_video, points);
    if (!s.ok()) {
      std::fprintf(stderr, "bench_merge: %s\n", s.ToString().c_str());
      return false;
    }
  }
  const std::string single = dir + "/single.db";
  if (Count(single, "segments") != per_shard * shards) {
    fs::remove(single);
    vidx::Status s = vidx::testing::WriteSyntheticShard(single, "0/1", 0, videos_per_shard * shards, per_video, points);
    if (!s.ok()) {
      std::fprintf(stderr, "bench_merge: %s\n", s.ToString().c_str());
      return false;
    }
  }
  std::printf("inputs ready in %.1f s (%s)\n", Seconds(start), dir.c_str());
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  int shards = 100;
  int64_t total = 1000000;
  int points = 10;
  std::string dir = fs::temp_directory_path() / "vidx_bench_merge";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--shards")
      shards = std::atoi(argv[i + 1]);
    else if (a == "--segments")
      total = std::atoll(argv[i + 1]);
    else if (a == "--points-per-track")
      points = std::atoi(argv[i + 1]);
    else if (a == "--dir")
      dir = argv[i + 1];
  }
  if (shards < 1 || total < 2 * shards) {
    std::fprintf(stderr, "bench_merge: need --shards >= 1 and --segments >= 2 per shard\n");
    return 2;
  }
  fs::create_directories(dir);
  const int per_video = static_cast<int>(total / shards / 2);
  if (!Build(dir, shards, per_video, points)) return 1;

  const std::string out = dir + "/merged.db";
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(out + suffix);
  auto db = vidx::IndexDb::Open(out);
  if (!db.ok()) {
    std::fprintf(stderr, "bench_merge: %s\n", db.status().ToString().c_str());
    return 1;
  }
  const auto start = Clock::now();
  double slowest = 0;
  for (int k = 0; k < shards; ++k) {
    auto r = vidx::MergeShard(db->get(), dir + "/shard-" + std::to_string(k) + ".db", {});
    if (!r.ok()) {
      std::fprintf(stderr, "bench_merge: %s\n", r.status().ToString().c_str());
      return 1;
    }
    slowest = std::max(slowest, r->seconds);
  }
  const double merge_s = Seconds(start);
  (*db)->database()->Exec("PRAGMA optimize");
  db->reset();
  std::printf(
      "merge %d shards: %lld videos, %lld tracks, %lld points, %lld segments in %.2f s "
      "(slowest shard %.3f s)\n",
      shards, static_cast<long long>(Count(out, "videos")), static_cast<long long>(Count(out, "tracks")),
      static_cast<long long>(Count(out, "track_points")), static_cast<long long>(Count(out, "segments")), merge_s,
      slowest);
  std::printf("search LABEL --limit 50: merged median %.2f ms, single index median %.2f ms\n", SearchMs(out),
              SearchMs(dir + "/single.db"));
  return 0;
}
