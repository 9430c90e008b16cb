// `vidx rescore`, `vidx review` and `vidx models`: recognition re-run on the
// stored tracks, the review queue, and their bad-input messages.
#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "db/index_db.h"
#include "tests/cli_runner.h"
#include "tests/support/synthetic_scene.h"
#include "tests/support/truth_track.h"

namespace vidx {
namespace {

using testing::CliResult;
using testing::RunVidx;
using testing::TempDir;

// A walker video and an index holding its true track (no tracking needed)
// plus one old segment that rescoring must replace.
struct Fixture {
  explicit Fixture(TempDir& dir) : db(dir.File("vidx.db")), avi(dir.File("walker.avi")) {
    const SyntheticVideo video = RenderSyntheticScene(OneWalkerScene(60, {0, 40, 130}, {59, 280, 130}));
    EXPECT_TRUE(WriteSyntheticAvi(video, avi).ok());
    // Indexed once (tracks only) for the video's row and fingerprint, so
    // that rescore sees the file unchanged; the track is then replaced by the truth.
    CliResult r =
        RunVidx({"index", avi, "--db", db, "--model", "none", "-q", "--tracker.pedestrian.person_height_frame_h",
                 "0.2083", "--tracker.pedestrian.person_width_ratio", "0.4"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    auto index = IndexDb::Open(db);
    auto stored = (*index)->FindVideo(std::filesystem::absolute(avi).string());
    EXPECT_TRUE(stored.ok() && stored->has_value());
    VideoIndexData data;
    data.info = (*stored)->info;
    data.info.fps = video.fps;
    data.tracks = {SyntheticTruthTrack(video, 1, kTrackKindPedestrian)};
    ActionSegment old;
    old.track_local_id = 1;
    old.label = "old-label";
    old.start_frame = 0;
    old.end_frame = 59;
    old.end_ms = 5900;
    data.segments = {old};
    EXPECT_TRUE((*index)->StoreVideo(data).ok());
  }
  std::string db;
  std::string avi;
};

TEST(RescoreCliTest, ReplacesSegmentsWithTheModelsAndRecordsIt) {
  TempDir dir("rescore");
  Fixture fx(dir);
  ASSERT_EQ(RunVidx({"search", "old-label", "--db", fx.db, "--json"}).exit_code, 0);

  // The default model (built with vidx) over the stored track.
  CliResult r = RunVidx({"rescore", "--db", fx.db, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json report = nlohmann::json::parse(r.out);
  EXPECT_NE(report["model"].get<std::string>().find("default v"), std::string::npos) << r.out;
  ASSERT_EQ(report["videos"].size(), 1u);
  EXPECT_EQ(report["videos"][0]["status"], "rescored");
  EXPECT_GE(report["segments"].get<int>(), 1);

  auto index = IndexDb::Open(fx.db, IndexDb::Mode::kReadOnly);
  ASSERT_TRUE(index.ok());
  SegmentFilter all;
  all.best_first = false;
  auto segments = (*index)->SearchSegments(all);
  ASSERT_TRUE(segments.ok());
  ASSERT_FALSE(segments->empty());
  for (const SegmentRecord& s : *segments) {
    EXPECT_NE(s.label, "old-label");
    ASSERT_TRUE(s.model_id.has_value());
  }
  // Segments tile the track: first starts at its first frame, last ends at its last.
  EXPECT_EQ(segments->front().start_frame, 0);
  EXPECT_EQ(segments->back().end_frame, 59);
  auto models = (*index)->ListModels();
  ASSERT_EQ(models->size(), 1u);
  EXPECT_EQ(models->front().name, "default");
  EXPECT_EQ(*segments->front().model_id, models->front().id);
  auto runs = (*index)->ListRuns();
  ASSERT_TRUE(runs.ok());
  bool rescore_run = false;
  for (const RunRecord& run : *runs) rescore_run |= run.command == "rescore" && run.status == "finished";
  EXPECT_TRUE(rescore_run);

  // Rescoring again with the same model file adds no model version.
  ASSERT_EQ(RunVidx({"rescore", "--db", fx.db, "-q"}).exit_code, 0);
  EXPECT_EQ((*index)->ListModels()->size(), 1u);

  r = RunVidx({"models", "--db", fx.db});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("default"), std::string::npos);
}

// Indexing recognises in the tracking pass's own decode; rescore decodes the
// video again along the stored tracks. The same tracks give the same segments.
TEST(RescoreCliTest, SegmentsFoundWhileTrackingAreThoseOfRescoring) {
  TempDir dir("rescore_same");
  SyntheticScene scene;
  scene.frame_count = 150;  // Past the training period, so frames wait for the tracker.
  SyntheticFigure a, b;
  a.width_px = b.width_px = 20;
  a.height_px = b.height_px = 50;
  a.path = {{0, 30, 120}, {149, 290, 120}};
  b.path = {{60, 290, 160}, {149, 120, 160}};
  scene.figures = {a, b};
  const std::string avi = dir.File("two.avi");
  ASSERT_TRUE(WriteSyntheticAvi(RenderSyntheticScene(scene), avi).ok());
  const std::string db = dir.File("vidx.db");
  CliResult r = RunVidx({"index", avi, "--db", db, "-q", "--tracker.pedestrian.person_height_frame_h", "0.2083",
                         "--tracker.pedestrian.person_width_ratio", "0.4"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto segments = [&] {
    auto index = IndexDb::Open(db, IndexDb::Mode::kReadOnly);
    EXPECT_TRUE(index.ok());
    SegmentFilter all;
    all.best_first = false;
    auto found = (*index)->SearchSegments(all);
    EXPECT_TRUE(found.ok());
    std::vector<std::tuple<int64_t, std::string, int64_t, int64_t, double, double>> rows;
    for (const SegmentRecord& s : *found) {
      rows.emplace_back(s.track_local_id, s.label, s.start_frame, s.end_frame, s.score, s.margin);
    }
    return rows;
  };
  const auto indexed = segments();
  ASSERT_GE(indexed.size(), 2u);
  ASSERT_EQ(RunVidx({"rescore", "--db", db, "-q"}).exit_code, 0);
  EXPECT_EQ(segments(), indexed);
  // With --jobs 2 the segmenter runs in the worker's thread instead of its own: the same again.
  ASSERT_EQ(
      RunVidx({"index", avi, "--db", db, "-q", "--reindex", "--jobs", "2", "--tracker.pedestrian.person_height_frame_h",
               "0.2083", "--tracker.pedestrian.person_width_ratio", "0.4"})
          .exit_code,
      0);
  EXPECT_EQ(segments(), indexed);
}

TEST(RescoreCliTest, BadInputGetsClearMessages) {
  TempDir dir("rescore_bad");
  Fixture fx(dir);
  CliResult r = RunVidx({"rescore", "--db", fx.db, "--model", "42"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("no model with id 42"), std::string::npos) << r.err;
  r = RunVidx({"rescore", "--db", fx.db, "--model", "no-such-model"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("neither a model file"), std::string::npos) << r.err;
  {
    std::ofstream bad(dir.File("bad.vidxmodel"), std::ios::binary);
    bad << "VIDXACTM garbage";
  }
  r = RunVidx({"rescore", "--db", fx.db, "--model", dir.File("bad.vidxmodel")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("truncated"), std::string::npos) << r.err;
  r = RunVidx({"rescore", "nope.avi", "--db", fx.db});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("no indexed video matches 'nope.avi'"), std::string::npos) << r.err;
  r = RunVidx({"rescore", "--db", fx.db, "--model", "none"});
  EXPECT_EQ(r.exit_code, 2);
  r = RunVidx({"rescore", "--db", fx.db, "--actions.window_s", "0"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("actions.window_s"), std::string::npos) << r.err;
  // The old segment is untouched by all of the above.
  EXPECT_EQ(RunVidx({"search", "old-label", "--db", fx.db, "--json"}).exit_code, 0);

  // A video that changed on disk since indexing is not rescored against stale tracks.
  {
    std::ofstream append(fx.avi, std::ios::binary | std::ios::app);
    append << "x";
  }
  r = RunVidx({"rescore", "--db", fx.db});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("changed since it was indexed"), std::string::npos) << r.err;
  EXPECT_EQ(RunVidx({"search", "old-label", "--db", fx.db, "--json"}).exit_code, 0);
}

TEST(ReviewCliTest, UnknownFirstThenLowScore) {
  TempDir dir("review");
  const std::string db = dir.File("vidx.db");
  {
    auto index = IndexDb::Open(db);
    ASSERT_TRUE(index.ok());
    VideoIndexData data;
    data.info.path = "/v/a.avi";
    data.info.fingerprint = "x";
    Track track;
    track.local_id = 1;
    for (int i = 0; i < 100; ++i) {
      TrackPoint p;
      p.frame_index = i;
      p.timestamp_ms = 100.0 * i;
      p.box = BoxPx{0, 0, 10, 30};
      track.points.push_back(p);
    }
    data.tracks = {track};
    auto seg = [](const std::string& label, int a, int b, double score) {
      ActionSegment s;
      s.track_local_id = 1;
      s.label = label;
      s.start_frame = a;
      s.end_frame = b;
      s.start_ms = 100.0 * a;
      s.end_ms = 100.0 * b;
      s.score = score;
      return s;
    };
    data.segments = {seg("walk", 0, 19, 0.9),     seg("unknown", 20, 29, 0.5),   seg("run", 30, 49, 0.05),
                     seg("unknown", 50, 79, 0.6), seg("standing", 80, 89, 0.01), seg("walk", 90, 99, 0.1)};
    ASSERT_TRUE((*index)->StoreVideo(data).ok());
  }
  CliResult r = RunVidx({"review", "--db", db, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json queue = nlohmann::json::parse(r.out);
  ASSERT_EQ(queue.size(), 4u) << r.out;  // the confident walk and the standing are left out
  EXPECT_EQ(queue[0]["label"], "unknown");
  EXPECT_EQ(queue[0]["start"], "00:00:05.000");  // the longer unknown first
  EXPECT_EQ(queue[1]["label"], "unknown");
  EXPECT_EQ(queue[2]["label"], "run");  // then the lowest score
  EXPECT_EQ(queue[3]["label"], "walk");
  r = RunVidx({"review", "--db", db, "--max-score", "0.01", "--limit", "10"});
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("vidx samples add --segment"), std::string::npos) << r.out;
  EXPECT_EQ(RunVidx({"review", "--db", db, "--max-score", "2"}).exit_code, 2);
  EXPECT_EQ(RunVidx({"review", "--db", db, "--video", "zzz"}).exit_code, 1);
  EXPECT_EQ(RunVidx({"review", "--db", dir.File("missing.db")}).exit_code, 1);
}

}  // namespace
}  // namespace vidx
