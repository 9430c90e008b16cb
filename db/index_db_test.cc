#include "db/index_db.h"

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "db/schema.h"
#include "testing/temp_dir.h"

namespace vidx {
namespace {

namespace fs = std::filesystem;

using testing::TempDir;

Track MakeTrack(int64_t local_id, int64_t first_frame, int n, double fps = 10) {
  Track t;
  t.local_id = local_id;
  t.kind = kTrackKindBlob;
  for (int i = 0; i < n; ++i) {
    TrackPoint p;
    p.frame_index = first_frame + i;
    p.timestamp_ms = (first_frame + i) * 1000.0 / fps;
    p.box = BoxPx{10.0 + 3 * i, 20, 30, 80};  // moves 3 px a frame to the right
    p.velocity_x = 30;
    t.points.push_back(p);
  }
  return t;
}

VideoIndexData MakeVideo(const std::string& path, int num_tracks) {
  VideoIndexData d;
  d.info.path = path;
  d.info.size_bytes = 1000;
  d.info.mtime_ns = 42;
  d.info.fingerprint = "abc";
  d.info.fps = 10;
  d.info.frame_count = 100;
  d.info.width = 768;
  d.info.height = 576;
  d.info.duration_ms = 10000;
  for (int i = 0; i < num_tracks; ++i) d.tracks.push_back(MakeTrack(i + 1, 10 * i, 20));
  BlobEvent e;
  e.kind = BlobEventKind::kSplit;
  e.parts = 2;
  e.track_local_id = 1;
  d.events.push_back(e);
  return d;
}

TEST(IndexDbTest, FreshIndexIsMigratedToLatest) {
  TempDir dir("db");
  auto db = IndexDb::Open(dir.File("a.db"));
  ASSERT_TRUE(db.ok()) << db.status().ToString();
  EXPECT_EQ((*db)->schema_version(), LatestSchemaVersion());
  EXPECT_EQ(*(*db)->database()->QueryInt("PRAGMA user_version"), LatestSchemaVersion());
  EXPECT_EQ(*(*db)->database()->QueryInt("PRAGMA foreign_keys"), 1);
  EXPECT_EQ(*(*db)->database()->QueryInt("PRAGMA application_id"), kVidxApplicationId);
  for (const char* table :
       {"videos", "runs", "cameras", "tracks", "track_points", "blob_events", "segments", "models", "samples"}) {
    EXPECT_EQ(*(*db)->CountRows(table), 0) << table;
  }
  // Re-opening an up-to-date index runs no migration and keeps the version.
  db.value().reset();
  auto again = IndexDb::Open(dir.File("a.db"));
  ASSERT_TRUE(again.ok());
  EXPECT_EQ((*again)->schema_version(), LatestSchemaVersion());
}

TEST(IndexDbTest, NewerSchemaIsRefusedWithClearMessage) {
  TempDir dir("db");
  { ASSERT_TRUE(IndexDb::Open(dir.File("a.db")).ok()); }
  {
    auto raw = Database::Open(dir.File("a.db"), Database::Mode::kReadWrite);
    ASSERT_TRUE(raw.ok());
    ASSERT_TRUE((*raw)->Exec("PRAGMA user_version = 999").ok());
  }
  auto db = IndexDb::Open(dir.File("a.db"));
  ASSERT_FALSE(db.ok());
  EXPECT_EQ(db.status().code(), Status::Code::kUnsupported);
  EXPECT_NE(db.status().message().find("newer than this vidx"), std::string::npos) << db.status().ToString();
}

TEST(IndexDbTest, FileThatIsNotSqliteIsRefusedAndKept) {
  TempDir dir("db");
  const std::string path = dir.File("notes.db");
  { std::ofstream(path) << "these are my notes, not a database\n" << std::string(5000, 'x'); }
  auto db = IndexDb::Open(path);
  ASSERT_FALSE(db.ok());
  EXPECT_EQ(db.status().code(), Status::Code::kCorrupt);
  EXPECT_NE(db.status().message().find("is not a vidx index"), std::string::npos) << db.status().ToString();
  std::ifstream in(path);
  std::string first;
  std::getline(in, first);
  EXPECT_EQ(first, "these are my notes, not a database");  // nothing lost
}

TEST(IndexDbTest, OtherApplicationsSqliteIsRefused) {
  TempDir dir("db");
  const std::string path = dir.File("other.sqlite");
  {
    auto raw = Database::Open(path, Database::Mode::kReadWrite);
    ASSERT_TRUE((*raw)->Exec("CREATE TABLE contacts (name TEXT)").ok());
  }
  auto db = IndexDb::Open(path);
  ASSERT_FALSE(db.ok());
  EXPECT_NE(db.status().message().find("another application"), std::string::npos) << db.status().ToString();
}

TEST(IndexDbTest, UnwritableOrMissingLocationsGiveClearMessages) {
  TempDir dir("db");
  auto missing_folder = IndexDb::Open(dir.File("no/such/folder/x.db"));
  ASSERT_FALSE(missing_folder.ok());
  EXPECT_NE(missing_folder.status().message().find("does not exist"), std::string::npos);

  auto read_missing = IndexDb::Open(dir.File("absent.db"), IndexDb::Mode::kReadOnly);
  ASSERT_FALSE(read_missing.ok());
  EXPECT_EQ(read_missing.status().code(), Status::Code::kNotFound);
  EXPECT_FALSE(fs::exists(dir.File("absent.db")));  // reading never creates an index

  // A location nobody can create files in, even root (CI runs as root).
  auto proc = IndexDb::Open("/proc/vidx_test_index.db");
  ASSERT_FALSE(proc.ok());
  EXPECT_NE(proc.status().message().find("/proc/vidx_test_index.db"), std::string::npos) << proc.status().ToString();
  if (geteuid() != 0) {  // root ignores permission bits
    const std::string ro = dir.File("ro");
    fs::create_directories(ro);
    chmod(ro.c_str(), 0555);
    auto denied = IndexDb::Open(ro + "/x.db");
    ASSERT_FALSE(denied.ok());
    EXPECT_NE(denied.status().message().find("permission denied"), std::string::npos);
    chmod(ro.c_str(), 0755);
  }
  auto dir_as_db = IndexDb::Open(dir.File(""));
  ASSERT_FALSE(dir_as_db.ok());
  EXPECT_NE(dir_as_db.status().message().find("is a directory"), std::string::npos);
}

TEST(IndexDbTest, StoreAndReadBackRoundTrip) {
  auto db = IndexDb::Open(":memory:");
  ASSERT_TRUE(db.ok());
  auto run = (*db)->BeginRun("index", "{\"x\":1}");
  ASSERT_TRUE(run.ok());
  VideoIndexData data = MakeVideo("/videos/a.avi", 3);
  data.run_id = *run;
  data.tracks[0].points[0].world_x_m = 1.5;
  data.tracks[0].points[0].world_y_m = -2.0;
  auto id = (*db)->StoreVideo(data);
  ASSERT_TRUE(id.ok()) << id.status().ToString();

  auto videos = (*db)->ListVideos();
  ASSERT_TRUE(videos.ok());
  ASSERT_EQ(videos->size(), 1u);
  EXPECT_EQ((*videos)[0].info.path, "/videos/a.avi");
  EXPECT_EQ((*videos)[0].num_tracks, 3);
  EXPECT_EQ((*videos)[0].status, kVideoIndexed);
  EXPECT_EQ((*videos)[0].run_id, *run);

  auto tracks = (*db)->ListTracks({});
  ASSERT_TRUE(tracks.ok());
  ASSERT_EQ(tracks->size(), 3u);
  const TrackRecord& t = (*tracks)[0];
  EXPECT_EQ(t.local_id, 1);
  EXPECT_EQ(t.num_points, 20);
  EXPECT_DOUBLE_EQ(t.DurationMs(), 1900.0);
  EXPECT_DOUBLE_EQ(t.path_length_px, 19 * 3.0);  // 19 steps of 3 px
  EXPECT_FALSE(t.path_length_m.has_value());     // only one point has world coordinates

  auto points = (*db)->LoadTrackPoints(t.id);
  ASSERT_TRUE(points.ok());
  ASSERT_EQ(points->size(), 20u);
  EXPECT_DOUBLE_EQ((*points)[0].world_x_m.value(), 1.5);
  EXPECT_FALSE((*points)[1].world_x_m.has_value());
  EXPECT_DOUBLE_EQ((*points)[5].box.x, 25.0);
  EXPECT_EQ(*(*db)->CountRows("blob_events"), 1);

  ASSERT_TRUE((*db)->FinishRun(*run, "finished", "{}").ok());
  auto runs = (*db)->ListRuns();
  ASSERT_EQ(runs->size(), 1u);
  EXPECT_EQ((*runs)[0].status, "finished");
  EXPECT_EQ((*runs)[0].options_json, "{\"x\":1}");
}

TEST(IndexDbTest, VideosWithAnEstimatedCameraAreKnown) {
  auto db = IndexDb::Open(":memory:");
  ASSERT_TRUE(db.ok()) << db.status().ToString();
  auto given = (*db)->UpsertCamera("View_001.xml", "/c/View_001.xml", 768, 576,
                                   R"({"format": "tsai-xml", "xml": "<Camera/>"})", "fp-given");
  auto estimated =
      (*db)->UpsertCamera("estimated: b.avi", "/v/b.avi", 768, 576,
                          R"({"format": "vidx-camera", "provenance": {"kind": "estimated"}})", "estimate:fp-b");
  ASSERT_TRUE(given.ok() && estimated.ok());
  VideoIndexData a = MakeVideo("/v/a.avi", 1), b = MakeVideo("/v/b.avi", 1), c = MakeVideo("/v/c.avi", 1);
  a.camera_id = *given;
  b.camera_id = *estimated;
  auto ia = (*db)->StoreVideo(a), ib = (*db)->StoreVideo(b), ic = (*db)->StoreVideo(c);
  ASSERT_TRUE(ia.ok() && ib.ok() && ic.ok());
  auto ids = (*db)->VideosWithEstimatedCamera();
  ASSERT_TRUE(ids.ok()) << ids.status().ToString();
  EXPECT_EQ(*ids, std::set<int64_t>({*ib}));
}

TEST(IndexDbTest, TrackFiltersSelectByVideoDurationAndTime) {
  auto db = IndexDb::Open(":memory:");
  ASSERT_TRUE(db.ok());
  auto a = (*db)->StoreVideo(MakeVideo("/v/a.avi", 3));  // tracks start at 0, 1000, 2000 ms
  auto b = (*db)->StoreVideo(MakeVideo("/v/100%_b.avi", 1));
  ASSERT_TRUE(a.ok() && b.ok());

  auto ids = (*db)->ResolveVideos("a.avi");
  ASSERT_EQ(ids->size(), 1u);
  EXPECT_EQ((*ids)[0], *a);
  EXPECT_EQ((*db)->ResolveVideos("100%_b.avi")->size(), 1u);  // wildcard characters are literal
  EXPECT_EQ((*db)->ResolveVideos("%")->size(), 0u);
  EXPECT_EQ((*db)->ResolveVideos(std::to_string(*b))->at(0), *b);

  TrackFilter by_video;
  by_video.video_ids = {*b};
  EXPECT_EQ((*db)->ListTracks(by_video)->size(), 1u);

  // a's tracks span [0, 1900], [1000, 2900], [2000, 3900] ms; b's [0, 1900].
  TrackFilter by_time;
  by_time.from_ms = 2500;
  EXPECT_EQ((*db)->ListTracks(by_time)->size(), 2u);
  by_time.from_ms.reset();
  by_time.to_ms = 500;
  EXPECT_EQ((*db)->ListTracks(by_time)->size(), 2u);
  by_time.video_ids = {*a};
  EXPECT_EQ((*db)->ListTracks(by_time)->size(), 1u);

  TrackFilter by_duration;
  by_duration.min_duration_ms = 1901;
  EXPECT_EQ((*db)->ListTracks(by_duration)->size(), 0u);
  by_duration.min_duration_ms = 1900;
  EXPECT_EQ((*db)->ListTracks(by_duration)->size(), 4u);

  TrackFilter injection;
  injection.kind = "blob' OR 1=1 --";
  EXPECT_EQ((*db)->ListTracks(injection)->size(), 0u);
}

TEST(IndexDbTest, FailedStoreRollsBackAndKeepsOldRows) {
  auto db = IndexDb::Open(":memory:");
  ASSERT_TRUE(db.ok());
  ASSERT_TRUE((*db)->StoreVideo(MakeVideo("/v/a.avi", 2)).ok());

  VideoIndexData bad = MakeVideo("/v/a.avi", 5);
  ActionSegment seg;
  seg.label = "walk";
  seg.track_local_id = 77;  // no such track: the store must fail after tracks were written
  bad.segments.push_back(seg);
  auto result = (*db)->StoreVideo(bad);
  ASSERT_FALSE(result.ok());
  EXPECT_NE(result.status().message().find("track 77"), std::string::npos);

  EXPECT_EQ(*(*db)->CountRows("tracks"), 2);
  EXPECT_EQ(*(*db)->CountRows("track_points"), 40);
  EXPECT_EQ(*(*db)->CountRows("blob_events"), 1);
  EXPECT_EQ(*(*db)->CountRows("videos"), 1);
}

TEST(IndexDbTest, ReindexReplacesRowsAndKeepsVideoId) {
  TempDir dir("db");
  const std::string path = dir.File("a.db");
  auto db = IndexDb::Open(path);
  ASSERT_TRUE(db.ok());
  auto first = (*db)->StoreVideo(MakeVideo("/v/a.avi", 4));
  VideoIndexData second = MakeVideo("/v/a.avi", 2);
  ActionSegment seg;
  seg.label = "walk";
  seg.track_local_id = 2;
  second.segments.push_back(seg);
  auto again = (*db)->StoreVideo(second);
  ASSERT_TRUE(first.ok() && again.ok());
  EXPECT_EQ(*first, *again);
  EXPECT_EQ(*(*db)->CountRows("videos"), 1);
  EXPECT_EQ(*(*db)->CountRows("tracks"), 2);
  EXPECT_EQ(*(*db)->CountRows("track_points"), 40);
  EXPECT_EQ(*(*db)->CountRows("segments"), 1);

  // A reader in another connection sees the committed state.
  auto reader = IndexDb::Open(path, IndexDb::Mode::kReadOnly);
  ASSERT_TRUE(reader.ok()) << reader.status().ToString();
  EXPECT_EQ(*(*reader)->CountRows("tracks"), 2);
}

ActionSegment Seg(int64_t track, const std::string& label, double start_s, double end_s, double score) {
  ActionSegment s;
  s.track_local_id = track;
  s.label = label;
  s.start_ms = start_s * 1000;
  s.end_ms = end_s * 1000;
  s.start_frame = static_cast<int64_t>(start_s * 10);
  s.end_frame = static_cast<int64_t>(end_s * 10);
  s.score = score;
  s.margin = 0.1;
  return s;
}

TEST(IndexDbTest, SegmentSearchFiltersAndRanks) {
  auto db = IndexDb::Open(":memory:");
  ASSERT_TRUE(db.ok());
  VideoIndexData a = MakeVideo("/v/a.avi", 2);
  a.segments = {Seg(1, "walk", 0, 1.5, 0.7), Seg(1, "run", 1.5, 1.9, 0.9), Seg(2, "walk", 1.0, 2.9, 0.8)};
  VideoIndexData b = MakeVideo("/v/b.avi", 1);
  b.segments = {Seg(1, "walk", 0.2, 1.2, 0.95)};
  auto ida = (*db)->StoreVideo(a);
  auto idb = (*db)->StoreVideo(b);
  ASSERT_TRUE(ida.ok() && idb.ok());

  SegmentFilter walk;
  walk.label = "walk";
  auto found = (*db)->SearchSegments(walk);
  ASSERT_TRUE(found.ok());
  ASSERT_EQ(found->size(), 3u);
  EXPECT_DOUBLE_EQ((*found)[0].score, 0.95);  // best first
  EXPECT_EQ((*found)[0].video_path, "/v/b.avi");
  EXPECT_DOUBLE_EQ((*found)[2].score, 0.7);
  EXPECT_EQ((*found)[1].track_local_id, 2);

  walk.min_score = 0.75;
  EXPECT_EQ((*db)->SearchSegments(walk)->size(), 2u);
  walk.min_score = 0;
  walk.min_duration_ms = 1100;  // 1.5 s and 1.9 s long
  EXPECT_EQ((*db)->SearchSegments(walk)->size(), 2u);
  walk.min_duration_ms = 0;
  walk.from_ms = 1600;  // only the one ending at 2.9 s
  EXPECT_EQ((*db)->SearchSegments(walk)->size(), 1u);
  walk.from_ms.reset();
  walk.video_ids = {*ida};
  walk.limit = 1;
  auto one = (*db)->SearchSegments(walk);
  ASSERT_EQ(one->size(), 1u);
  EXPECT_DOUBLE_EQ((*one)[0].score, 0.8);

  SegmentFilter none;
  none.label = "swim";
  EXPECT_TRUE((*db)->SearchSegments(none)->empty());

  auto seg = (*db)->GetSegment((*found)[0].id);
  ASSERT_TRUE(seg.ok() && seg->has_value());
  EXPECT_EQ((*seg)->label, "walk");
  EXPECT_FALSE((*db)->GetSegment(999999)->has_value());

  auto labels = (*db)->ListLabels();
  ASSERT_TRUE(labels.ok());
  ASSERT_EQ(labels->size(), 2u);
  EXPECT_EQ((*labels)[0].label, "walk");
  EXPECT_EQ((*labels)[0].segments, 3);
  EXPECT_NEAR((*labels)[0].total_ms, 1500 + 1900 + 1000, 1e-9);
  EXPECT_EQ((*labels)[0].videos, 2);
  EXPECT_EQ((*labels)[1].label, "run");
}

TEST(IndexDbTest, ModelsAreVersionedAndFoundByContent) {
  TempDir dir("db");
  auto db = IndexDb::Open(dir.File("i.db"));
  ASSERT_TRUE(db.ok());
  ModelRecord a;
  a.name = "default";
  a.labels = {"run", "walk"};
  a.data = std::string("bytes\0with nul", 14);
  auto id1 = (*db)->AddModel(&a);
  ASSERT_TRUE(id1.ok()) << id1.status().ToString();
  EXPECT_EQ(a.version, 1);
  ModelRecord same = a;
  auto again = (*db)->FindOrAddModel(&same);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(*again, *id1);  // identical bytes: no new version
  ModelRecord b = a;
  b.data = "other bytes";
  auto id2 = (*db)->FindOrAddModel(&b);
  ASSERT_TRUE(id2.ok());
  EXPECT_NE(*id2, *id1);
  EXPECT_EQ(b.version, 2);
  EXPECT_EQ(*(*db)->LatestModel("default"), std::optional<int64_t>(*id2));
  EXPECT_FALSE((*db)->LatestModel("nope")->has_value());
  auto got = (*db)->GetModel(*id1);
  ASSERT_TRUE(got.ok() && got->has_value());
  EXPECT_EQ((*got)->data, a.data);
  EXPECT_EQ((*got)->labels, a.labels);
  EXPECT_FALSE((*db)->GetModel(999)->has_value());
  auto all = (*db)->ListModels();
  ASSERT_EQ(all->size(), 2u);
  EXPECT_EQ((*all)[0].id, *id2);
  EXPECT_TRUE((*all)[0].data.empty());
}

TEST(IndexDbTest, ReplaceSegmentsIsAtomicPerVideo) {
  TempDir dir("db");
  auto db = IndexDb::Open(dir.File("i.db"));
  ASSERT_TRUE(db.ok());
  VideoIndexData data = MakeVideo("/v/a.avi", 2);
  ActionSegment s;
  s.track_local_id = 1;
  s.label = "walk";
  s.start_frame = 0;
  s.end_frame = 10;
  data.segments = {s};
  auto vid = (*db)->StoreVideo(data);
  ASSERT_TRUE(vid.ok());
  auto other = (*db)->StoreVideo(MakeVideo("/v/b.avi", 1));
  ASSERT_TRUE(other.ok());
  ActionSegment r = s;
  r.label = "run";
  r.track_local_id = 2;
  ActionSegment bad = s;
  bad.track_local_id = 99;
  // A segment on a track the video does not have: nothing changes.
  Status st = (*db)->ReplaceSegments(*vid, {r, bad}, std::nullopt, 0);
  EXPECT_EQ(st.code(), Status::Code::kInvalidArgument);
  SegmentFilter all;
  auto before = (*db)->SearchSegments(all);
  ASSERT_EQ(before->size(), 1u);
  EXPECT_EQ((*before)[0].label, "walk");
  ASSERT_TRUE((*db)->ReplaceSegments(*vid, {r, s}, std::nullopt, 0).ok());
  auto after = (*db)->SearchSegments(all);
  ASSERT_EQ(after->size(), 2u);
  EXPECT_EQ((*db)->ReplaceSegments(12345, {}, std::nullopt, 0).code(), Status::Code::kNotFound);
}

// An index made by a version-1 vidx, with segments, is migrated in place and
// its label totals are right before and after the segments change.
TEST(IndexDbTest, VersionOneIndexMigratesWithLabelTotals) {
  TempDir dir("db");
  const std::string path = dir.File("v1.db");
  {
    auto raw = Database::Open(path, Database::Mode::kReadWrite);
    ASSERT_TRUE(raw.ok());
    ASSERT_TRUE((*raw)->Exec(IndexMigrations()[0].sql).ok());
    ASSERT_TRUE((*raw)->Exec("PRAGMA application_id = " + std::to_string(kVidxApplicationId)).ok());
    ASSERT_TRUE((*raw)->Exec("PRAGMA user_version = 1").ok());
    ASSERT_TRUE(
        (*raw)
            ->Exec("INSERT INTO videos (id, path, size_bytes, mtime_ns, fingerprint, fps, frame_count, width, height, "
                   "duration_ms, status, indexed_at) VALUES (1, '/v/a.avi', 1, 1, 'f', 10, 100, 8, 8, 10000, "
                   "'indexed', 'now');"
                   "INSERT INTO tracks (id, video_id, local_id, kind, first_frame, last_frame, start_ms, end_ms, "
                   "num_points, "
                   "path_length_px, mean_width_px, mean_height_px) VALUES (1, 1, 1, 'pedestrian', 0, 99, 0, 9900, 100, "
                   "0, 1, 1);"
                   "INSERT INTO segments (video_id, track_id, label, start_frame, end_frame, start_ms, end_ms, score, "
                   "margin) "
                   "VALUES (1, 1, 'walk', 0, 9, 0, 900, 1, 1), (1, 1, 'walk', 10, 29, 1000, 2900, 1, 1), "
                   "(1, 1, 'run', 30, 39, 3000, 3900, 1, 1);")
            .ok());
  }
  auto db = IndexDb::Open(path);
  ASSERT_TRUE(db.ok()) << db.status().ToString();
  EXPECT_EQ((*db)->schema_version(), LatestSchemaVersion());
  auto labels = (*db)->ListLabels();
  ASSERT_TRUE(labels.ok());
  ASSERT_EQ(labels->size(), 2u);
  EXPECT_EQ((*labels)[0].label, "walk");
  EXPECT_EQ((*labels)[0].segments, 2);
  EXPECT_NEAR((*labels)[0].total_ms, 2800, 1e-9);
  EXPECT_EQ((*labels)[1].videos, 1);

  // Replacing the video's segments keeps the totals exact; a label whose
  // segments are all gone disappears.
  ActionSegment s;
  s.track_local_id = 1;
  s.label = "bow";
  s.start_ms = 100;
  s.end_ms = 600;
  ASSERT_TRUE((*db)->ReplaceSegments(1, {s, s}, std::nullopt, 0).ok());
  labels = (*db)->ListLabels();
  ASSERT_EQ(labels->size(), 1u);
  EXPECT_EQ((*labels)[0].label, "bow");
  EXPECT_EQ((*labels)[0].segments, 2);
  EXPECT_NEAR((*labels)[0].total_ms, 1000, 1e-9);
  ASSERT_TRUE(
      (*db)->database()->Exec("UPDATE segments SET label = 'wave' WHERE id = (SELECT min(id) FROM segments)").ok());
  labels = (*db)->ListLabels();
  ASSERT_EQ(labels->size(), 2u);
  EXPECT_EQ((*labels)[0].segments + (*labels)[1].segments, 2);
  // Deleting the video removes its totals too.
  ASSERT_TRUE((*db)->database()->Exec("DELETE FROM videos WHERE id = 1").ok());
  EXPECT_TRUE((*db)->ListLabels()->empty());
  EXPECT_EQ(*(*db)->CountRows("label_stats"), 0);
}

}  // namespace
}  // namespace vidx
