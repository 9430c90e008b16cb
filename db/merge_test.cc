#include "db/merge.h"

#include <atomic>
#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "db/schema.h"
#include "testing/index_content.h"
#include "testing/temp_dir.h"

namespace vidx {
namespace {

using testing::DumpIndex;
using testing::TempDir;
using testing::VideoContent;

Track MakeTrack(int64_t local_id, int n, double x0) {
  Track t;
  t.local_id = local_id;
  t.kind = kTrackKindPedestrian;
  for (int i = 0; i < n; ++i) {
    TrackPoint p;
    p.frame_index = i;
    p.timestamp_ms = i * 100.0;
    p.box = BoxPx{x0 + 2 * i, 20, 30, 80};
    t.points.push_back(p);
  }
  return t;
}

VideoIndexData MakeVideo(const std::string& path, int tracks, double x0) {
  VideoIndexData d;
  d.info.path = path;
  d.info.size_bytes = 1000;
  d.info.fingerprint = "fp-" + path;
  d.info.fps = 10;
  d.info.frame_count = 50;
  d.info.width = 320;
  d.info.height = 240;
  for (int i = 0; i < tracks; ++i) {
    d.tracks.push_back(MakeTrack(i + 1, 20, x0 + 10 * i));
    d.segments.push_back({i + 1, "walk", 0, 9, 0, 900, 0.8, 0.2});
    d.segments.push_back({i + 1, i % 2 ? "run" : "wave", 10, 19, 1000, 1900, 0.6, 0.1});
  }
  BlobEvent e;
  e.kind = BlobEventKind::kAppear;
  e.track_local_id = 1;
  d.events.push_back(e);
  return d;
}

// A shard index at `path` holding `videos` (path -> first x), indexed by one
// run of part K/N with a model of bytes `model_bytes` ("" = tracks only).
void WriteShard(const std::string& path, const std::vector<std::pair<std::string, double>>& videos,
                const std::string& model_bytes, const std::string& shard = "0/1") {
  auto db = IndexDb::Open(path);
  ASSERT_TRUE(db.ok()) << db.status().message();
  std::optional<int64_t> model_id;
  if (!model_bytes.empty()) {
    ModelRecord m;
    m.name = "default";
    m.labels = {"walk", "run", "wave"};
    m.data = model_bytes;
    auto id = (*db)->AddModel(&m);
    ASSERT_TRUE(id.ok());
    model_id = *id;
  }
  const size_t slash = shard.find('/');
  const std::string options =
      "{\"shard\": {\"index\": " + shard.substr(0, slash) + ", \"count\": " + shard.substr(slash + 1) + "}}";
  auto run = (*db)->BeginRun("index", options, model_id);
  ASSERT_TRUE(run.ok());
  auto camera = (*db)->UpsertCamera("cam", "/cam.xml", 320, 240, "{}", "camera-fp");
  ASSERT_TRUE(camera.ok());
  for (const auto& [video, x0] : videos) {
    VideoIndexData d = MakeVideo(video, 3, x0);
    d.run_id = *run;
    d.model_id = model_id;
    d.camera_id = *camera;
    ASSERT_TRUE((*db)->StoreVideo(d).ok());
  }
  ASSERT_TRUE((*db)->FinishRun(*run, "finished", "{}").ok());
}

StatusOr<ShardMergeReport> Merge(const std::string& out, const std::string& shard, const MergeOptions& o = {},
                                 const std::atomic<bool>* cancel = nullptr) {
  auto db = IndexDb::Open(out);
  if (!db.ok()) return db.status();
  return MergeShard(db->get(), shard, o, cancel);
}

int64_t Count(const std::string& db_path, const std::string& table) {
  auto db = IndexDb::Open(db_path, IndexDb::Mode::kReadOnly);
  return db.ok() ? (*db)->CountRows(table).value() : -1;
}

TEST(MergeTest, TheMergedIndexHoldsWhatTheShardsHeld) {
  TempDir dir("merge");
  WriteShard(dir.File("s0.db"), {{"/v/a.avi", 10}, {"/v/b.avi", 20}}, "model-1", "0/2");
  WriteShard(dir.File("s1.db"), {{"/v/c.avi", 30}}, "model-1", "1/2");
  const std::string out = dir.File("out.db");
  for (const char* s : {"s0.db", "s1.db"}) {
    auto r = Merge(out, dir.File(s));
    ASSERT_TRUE(r.ok()) << r.status().message();
  }
  auto expected = VideoContent(dir.File("s0.db"));
  expected.merge(VideoContent(dir.File("s1.db")));
  EXPECT_EQ(VideoContent(out), expected);
  EXPECT_EQ(Count(out, "models"), 1);  // The same bytes in both shards: one model.
  EXPECT_EQ(Count(out, "cameras"), 1);
  EXPECT_EQ(Count(out, "runs"), 2);
  EXPECT_EQ(Count(out, "blob_events"), 3);
  EXPECT_EQ(Count(out, "segments"), 18);

  auto db = IndexDb::Open(out, IndexDb::Mode::kReadOnly);
  ASSERT_TRUE(db.ok());
  auto videos = (*db)->ListVideos();
  ASSERT_TRUE(videos.ok());
  ASSERT_EQ(videos->size(), 3u);
  EXPECT_EQ((*videos)[0].shard, "0/2");
  EXPECT_EQ((*videos)[2].shard, "1/2");
  EXPECT_EQ((*videos)[2].source_db, dir.File("s1.db"));
  EXPECT_EQ((*videos)[2].source_run_id, 1);
  EXPECT_TRUE((*videos)[2].camera_id.has_value());
  // The label totals follow the copied segments.
  auto labels = (*db)->ListLabels();
  ASSERT_TRUE(labels.ok());
  int64_t segments = 0;
  for (const LabelSummary& l : *labels) segments += l.segments;
  EXPECT_EQ(segments, 18);
  SegmentFilter walk;
  walk.label = "walk";
  auto search = (*db)->SearchSegments(walk);
  ASSERT_TRUE(search.ok());
  EXPECT_EQ(search->size(), 9u);
  EXPECT_EQ(*(*db)->database()->QueryInt("SELECT count(*) FROM pragma_foreign_key_check"), 0);
}

TEST(MergeTest, MergingTheSameShardAgainChangesNothing) {
  TempDir dir("merge");
  WriteShard(dir.File("s0.db"), {{"/v/a.avi", 10}, {"/v/b.avi", 20}}, "model-1");
  const std::string out = dir.File("out.db");
  ASSERT_TRUE(Merge(out, dir.File("s0.db")).ok());
  const std::string before = DumpIndex(out);
  auto again = Merge(out, dir.File("s0.db"));
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->videos_unchanged, 2);
  EXPECT_FALSE(again->changed());
  EXPECT_EQ(DumpIndex(out), before);
}

TEST(MergeTest, AVideoInTwoShardsKeepsTheNewerRunAndSaysSo) {
  TempDir dir("merge");
  WriteShard(dir.File("old.db"), {{"/v/a.avi", 10}, {"/v/b.avi", 20}}, "model-1");
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  WriteShard(dir.File("new.db"), {{"/v/a.avi", 99}}, "model-1");
  const auto newer = VideoContent(dir.File("new.db")).at("/v/a.avi");
  for (const auto& order :
       {std::vector<std::string>{"old.db", "new.db"}, std::vector<std::string>{"new.db", "old.db"}}) {
    const std::string out = dir.File("out-" + order[0]);
    std::vector<ShardMergeReport> reports;
    for (const std::string& s : order) {
      auto r = Merge(out, dir.File(s));
      ASSERT_TRUE(r.ok()) << r.status().message();
      reports.push_back(*r);
    }
    EXPECT_EQ(VideoContent(out).at("/v/a.avi"), newer) << "merged " << order[0] << " first";
    ASSERT_EQ(reports[1].notes.size(), 1u);
    EXPECT_NE(reports[1].notes[0].find("/v/a.avi: in two indexes; kept the newer run"), std::string::npos);
    EXPECT_EQ(reports[1].videos_replaced + reports[1].videos_kept, 1);
    EXPECT_EQ(Count(out, "videos"), 2);
    EXPECT_EQ(Count(out, "tracks"), 6);  // The older copy's tracks are gone.
    EXPECT_EQ(Count(out, "segments"), 12);
  }
}

TEST(MergeTest, AnotherModelForTheSameVideoIsRefusedUnlessReplace) {
  TempDir dir("merge");
  WriteShard(dir.File("s0.db"), {{"/v/a.avi", 10}}, "model-1");
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  WriteShard(dir.File("s1.db"), {{"/v/a.avi", 50}, {"/v/z.avi", 60}}, "model-2");
  const std::string out = dir.File("out.db");
  ASSERT_TRUE(Merge(out, dir.File("s0.db")).ok());
  const std::string before = DumpIndex(out);
  auto refused = Merge(out, dir.File("s1.db"));
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.status().code(), Status::Code::kInvalidArgument);
  EXPECT_NE(refused.status().message().find("--replace"), std::string::npos) << refused.status().message();
  EXPECT_EQ(DumpIndex(out), before);  // Nothing of the refused shard, not even z.avi.

  MergeOptions replace;
  replace.replace = true;
  auto r = Merge(out, dir.File("s1.db"), replace);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(VideoContent(out), VideoContent(dir.File("s1.db")));
  EXPECT_EQ(Count(out, "models"), 2);
}

TEST(MergeTest, ANewerSchemaAndTheOutputItselfAreRefused) {
  TempDir dir("merge");
  WriteShard(dir.File("s0.db"), {{"/v/a.avi", 10}}, "");
  {
    auto raw = Database::Open(dir.File("s0.db"), Database::Mode::kReadWrite);
    ASSERT_TRUE(raw.ok());
    ASSERT_TRUE((*raw)->Exec("PRAGMA user_version = " + std::to_string(LatestSchemaVersion() + 1)).ok());
  }
  const std::string out = dir.File("out.db");
  auto newer = Merge(out, dir.File("s0.db"));
  ASSERT_FALSE(newer.ok());
  EXPECT_EQ(newer.status().code(), Status::Code::kUnsupported);
  EXPECT_EQ(Count(out, "videos"), 0);
  auto self = Merge(out, out);
  ASSERT_FALSE(self.ok());
  EXPECT_NE(self.status().message().find("output index itself"), std::string::npos);
}

TEST(MergeTest, AnOlderShardIsMigratedFirst) {
  TempDir dir("merge");
  WriteShard(dir.File("s0.db"), {{"/v/a.avi", 10}}, "model-1");
  {
    // What version 2 had: no track paths, no provenance columns on runs.
    auto raw = Database::Open(dir.File("s0.db"), Database::Mode::kReadWrite);
    ASSERT_TRUE(raw.ok());
    ASSERT_TRUE((*raw)
                    ->Exec("DROP TABLE track_paths; DROP INDEX runs_by_origin; ALTER TABLE runs DROP COLUMN origin; "
                           "ALTER TABLE runs DROP COLUMN source_db; ALTER TABLE runs DROP COLUMN source_run_id; "
                           "ALTER TABLE runs DROP COLUMN merged_at; PRAGMA user_version = 2")
                    .ok());
  }
  const std::string out = dir.File("out.db");
  auto r = Merge(out, dir.File("s0.db"));
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(VideoContent(out), VideoContent(dir.File("s0.db")));
}

TEST(MergeTest, ACancelledMergeLeavesTheOutputAsItWas) {
  TempDir dir("merge");
  WriteShard(dir.File("s0.db"), {{"/v/a.avi", 10}}, "model-1");
  WriteShard(dir.File("s1.db"), {{"/v/b.avi", 10}}, "model-1");
  const std::string out = dir.File("out.db");
  ASSERT_TRUE(Merge(out, dir.File("s0.db")).ok());
  const std::string before = DumpIndex(out);
  std::atomic<bool> cancel{true};
  auto r = Merge(out, dir.File("s1.db"), {}, &cancel);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), Status::Code::kAborted);
  EXPECT_EQ(DumpIndex(out), before);
}

TEST(MergeTest, SamplesFollowTheirVideoAndSegment) {
  TempDir dir("merge");
  WriteShard(dir.File("s0.db"), {{"/v/a.avi", 10}}, "model-1");
  {
    auto db = IndexDb::Open(dir.File("s0.db"));
    ASSERT_TRUE(db.ok());
    SegmentFilter wave;
    wave.label = "wave";
    auto segment = (*db)->SearchSegments(wave);
    ASSERT_TRUE(segment.ok() && !segment->empty());
    SampleRecord s;
    s.label = "jump";
    s.source_kind = "segment";
    s.source_path = "/v/a.avi";
    s.video_id = (*segment)[0].video_id;
    s.segment_id = (*segment)[0].id;
    s.track_local_id = (*segment)[0].track_local_id;
    s.start_ms = 1000;
    s.end_ms = 1900;
    ASSERT_TRUE((*db)->AddSample(s).ok());
  }
  const std::string out = dir.File("out.db");
  WriteShard(out, {{"/v/first.avi", 0}}, "model-1");  // OUT has rows of its own: ids differ.
  ASSERT_TRUE(Merge(out, dir.File("s0.db")).ok());
  ASSERT_TRUE(Merge(out, dir.File("s0.db")).ok());
  auto db = IndexDb::Open(out, IndexDb::Mode::kReadOnly);
  ASSERT_TRUE(db.ok());
  auto samples = (*db)->ListSamples();
  ASSERT_TRUE(samples.ok());
  ASSERT_EQ(samples->size(), 1u);
  ASSERT_TRUE((*samples)[0].segment_id.has_value());
  auto segment = (*db)->GetSegment(*(*samples)[0].segment_id);
  ASSERT_TRUE(segment.ok() && segment->has_value());
  EXPECT_EQ((*segment)->label, "wave");
  EXPECT_EQ((*segment)->video_path, "/v/a.avi");
  EXPECT_EQ((*segment)->track_local_id, (*samples)[0].track_local_id);
}

}  // namespace
}  // namespace vidx
