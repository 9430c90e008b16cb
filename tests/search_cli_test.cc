// `vidx search`, `vidx labels` and `vidx export segments` on an index whose
// segments are known exactly.
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "db/index_db.h"
#include "tests/cli_runner.h"

namespace vidx {
namespace {

using testing::CliResult;
using testing::RunVidx;
using testing::TempDir;

VideoIndexData VideoWithSegments(const std::string& path) {
  VideoIndexData d;
  d.info.path = path;
  d.info.fingerprint = "f";
  d.info.fps = 10;
  d.info.frame_count = 600;
  d.info.duration_ms = 60000;
  for (int id = 1; id <= 2; ++id) {
    Track t;
    t.local_id = id;
    t.kind = kTrackKindPedestrian;
    for (int f = (id - 1) * 300; f < 600; f += 10) {  // track 2 enters at 30 s
      TrackPoint p;
      p.frame_index = f;
      p.timestamp_ms = f * 100.0;
      p.box = BoxPx{10.0 * id, 20, 30, 80};
      t.points.push_back(p);
    }
    d.tracks.push_back(t);
  }
  auto seg = [](int64_t track, const char* label, double s0, double s1, double score) {
    ActionSegment s;
    s.track_local_id = track;
    s.label = label;
    s.start_ms = s0 * 1000;
    s.end_ms = s1 * 1000;
    s.start_frame = static_cast<int64_t>(s0 * 10);
    s.end_frame = static_cast<int64_t>(s1 * 10);
    s.score = score;
    return s;
  };
  d.segments = {seg(1, "walk", 0, 12.5, 0.81), seg(1, "run", 12.5, 15.0, 0.92), seg(2, "walk", 3, 40, 0.66),
                seg(2, "run", 41, 43.25, 0.55)};
  return d;
}

class SearchCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto db = IndexDb::Open(db_path_);
    ASSERT_TRUE(db.ok());
    ASSERT_TRUE((*db)->StoreVideo(VideoWithSegments("/archive/cam1.avi")).ok());
    ASSERT_TRUE((*db)->StoreVideo(VideoWithSegments("/archive/cam2.avi")).ok());
  }
  TempDir dir_{"search"};
  std::string db_path_ = dir_.File("vidx.db");
};

TEST_F(SearchCliTest, FindsSegmentsBestFirstWithFilters) {
  CliResult r = RunVidx({"search", "run", "--db", db_path_, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.size(), 4u);
  EXPECT_DOUBLE_EQ(j[0]["score"].get<double>(), 0.92);
  EXPECT_EQ(j[0]["start"], "00:00:12.500");
  EXPECT_EQ(j[0]["end"], "00:00:15.000");
  EXPECT_DOUBLE_EQ(j[3]["score"].get<double>(), 0.55);

  r = RunVidx({"search", "run", "--db", db_path_, "--json", "--video", "cam2.avi", "--min-score", "0.6"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j[0]["video"], "/archive/cam2.avi");

  r = RunVidx({"search", "walk", "--db", db_path_, "--json", "--min-duration", "20", "--from", "0:30"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out).size(), 2u);  // track 2's 37 s walk, in each video

  r = RunVidx({"search", "walk", "--db", db_path_, "--limit", "1"});
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("00:00:00.000"), std::string::npos) << r.out;  // best walk (0.81) starts at 0
  EXPECT_NE(r.out.find("limit reached"), std::string::npos);

  r = RunVidx({"search", "walk", "--db", db_path_, "--csv"});
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out.rfind("segment,video,track,label,start,end,duration_s,score,margin\n", 0), 0u) << r.out;
}

TEST_F(SearchCliTest, UnknownLabelEmptyResultAndBadRanges) {
  CliResult unknown = RunVidx({"search", "swim", "--db", db_path_});
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_NE(unknown.err.find("unknown label 'swim'"), std::string::npos) << unknown.err;
  EXPECT_NE(unknown.err.find("run, walk"), std::string::npos) << unknown.err;

  CliResult empty = RunVidx({"search", "run", "--db", db_path_, "--min-score", "0.99"});
  EXPECT_EQ(empty.exit_code, 0) << "nothing found is not an error";
  EXPECT_NE(empty.out.find("No 'run' segments match"), std::string::npos);

  EXPECT_EQ(RunVidx({"search", "run", "--db", db_path_, "--from", "2:00", "--to", "1:00"}).exit_code, 2);
  EXPECT_EQ(RunVidx({"search", "run", "--db", db_path_, "--from", "soon"}).exit_code, 2);
  EXPECT_EQ(RunVidx({"search", "run", "--db", db_path_, "--min-score", "7"}).exit_code, 2);
  EXPECT_EQ(RunVidx({"search", "--db", db_path_}).exit_code, 2);
  EXPECT_EQ(RunVidx({"search", "run", "--db", db_path_, "--video", "cam9.avi"}).exit_code, 1);
}

TEST_F(SearchCliTest, LabelsSummariseCountsAndTime) {
  CliResult r = RunVidx({"labels", "--db", db_path_, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[0]["label"], "walk");
  EXPECT_EQ(j[0]["segments"], 4);
  EXPECT_DOUBLE_EQ(j[0]["total_ms"].get<double>(), 2 * (12500 + 37000));
  EXPECT_EQ(j[1]["label"], "run");
  EXPECT_DOUBLE_EQ(j[1]["total_ms"].get<double>(), 2 * (2500 + 2250));
}

TEST_F(SearchCliTest, ExportsSubtitlesPerVideo) {
  CliResult vtt = RunVidx({"export", "segments", "--db", db_path_, "--video", "cam1.avi", "--format", "vtt"});
  ASSERT_EQ(vtt.exit_code, 0) << vtt.err;
  EXPECT_EQ(vtt.out.rfind("WEBVTT\n\n1\n00:00:00.000 --> 00:00:12.500\nperson 1: walk (0.81)\n", 0), 0u) << vtt.out;

  CliResult srt = RunVidx({"export", "segments", "--db", db_path_, "--video", "cam1.avi", "--format", "srt"});
  ASSERT_EQ(srt.exit_code, 0);
  EXPECT_NE(srt.out.find("00:00:41,000 --> 00:00:43,250\nperson 2: run (0.55)"), std::string::npos) << srt.out;

  // Two videos need a folder.
  EXPECT_EQ(RunVidx({"export", "segments", "--db", db_path_, "--format", "vtt"}).exit_code, 2);
  CliResult folder = RunVidx({"export", "segments", "--db", db_path_, "--format", "vtt", "-o", dir_.path()});
  ASSERT_EQ(folder.exit_code, 0) << folder.err;
  std::ifstream cam2(dir_.File("cam2.vtt"));
  std::stringstream text;
  text << cam2.rdbuf();
  EXPECT_EQ(text.str().rfind("WEBVTT", 0), 0u);
  EXPECT_NE(text.str().find("person 2: walk"), std::string::npos);

  CliResult csv = RunVidx({"export", "segments", "--db", db_path_, "--format", "csv", "--label", "run"});
  ASSERT_EQ(csv.exit_code, 0);
  EXPECT_EQ(std::count(csv.out.begin(), csv.out.end(), '\n'), 5);  // header + 4 runs
}

TEST_F(SearchCliTest, EvaluatesSegmentsAgainstGroundTruth) {
  // The same two people as in the index, numbered 7 and 8 by the ground truth.
  std::ofstream tracks(dir_.File("gt_tracks.txt"));
  for (int f = 0; f < 600; f += 10) {
    tracks << f + 1 << ",7,10,20,30,80,1,-1,-1,-1\n";
    if (f >= 300) tracks << f + 1 << ",8,20,20,30,80,1,-1,-1,-1\n";
  }
  tracks.close();
  // Three segments as indexed, and a fourth whose label differs ("bend", indexed as "run").
  std::ofstream gt(dir_.File("gt_segments.csv"));
  gt << "track,label,start_frame,end_frame,start_ms,end_ms\n7,walk,0,125,0,12500\n7,run,125,150,12500,15000\n"
     << "8,walk,30,400,3000,40000\n8,bend,410,432,41000,43250\n";
  gt.close();
  CliResult r = RunVidx({"eval", "segments", "--db", db_path_, "--video", "cam1.avi", "--gt",
                         dir_.File("gt_segments.csv"), "--gt-tracks", dir_.File("gt_tracks.txt"), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["tracks_paired"], 2);
  EXPECT_EQ(j["tp"], 3);  // TP 3, FP 1 (run), FN 1 (bend): P = R = F1 = 0.75
  EXPECT_DOUBLE_EQ(j["f1"].get<double>(), 0.75);
  EXPECT_DOUBLE_EQ(j["precision"].get<double>(), 0.75);

  // An `unknown` segment (a rejection) is no claim: not scored unless asked.
  {
    auto db = IndexDb::Open(db_path_);
    ASSERT_TRUE(db.ok());
    VideoIndexData v = VideoWithSegments("/archive/cam2.avi");
    ActionSegment unknown = v.segments.back();
    unknown.label = "unknown";
    unknown.start_frame = 440;
    unknown.end_frame = 500;
    unknown.start_ms = 44000;
    unknown.end_ms = 50000;
    v.segments.push_back(unknown);
    ASSERT_TRUE((*db)->StoreVideo(v).ok());
  }
  const std::vector<std::string> cam2 = {"eval",        "segments",
                                         "--db",        db_path_,
                                         "--video",     "cam2.avi",
                                         "--gt",        dir_.File("gt_segments.csv"),
                                         "--gt-tracks", dir_.File("gt_tracks.txt")};
  std::vector<std::string> cam2_json = cam2;
  cam2_json.push_back("--json");
  auto not_scored = nlohmann::json::parse(RunVidx(cam2_json).out);
  EXPECT_EQ(not_scored["num_pred"], 4);
  EXPECT_EQ(not_scored["unknown_segments_not_scored"], 1);
  EXPECT_DOUBLE_EQ(not_scored["precision"].get<double>(), 0.75);
  cam2_json.push_back("--score-unknown");
  auto scored = nlohmann::json::parse(RunVidx(cam2_json).out);
  EXPECT_EQ(scored["num_pred"], 5);
  EXPECT_DOUBLE_EQ(scored["precision"].get<double>(), 0.6);
  CliResult table = RunVidx(cam2);
  EXPECT_NE(table.out.find("1 unknown segments not scored"), std::string::npos) << table.out;

  std::ofstream(dir_.File("bad.csv")) << "start,end\n1,2\n";
  CliResult bad = RunVidx({"eval", "segments", "--db", db_path_, "--video", "cam1.avi", "--gt", dir_.File("bad.csv")});
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("bad.csv:1"), std::string::npos) << bad.err;
}

// A track that switches people (its box leaves person 7 at 20 s and is on
// person 9 from 21 s): each segment belongs to the person under its boxes
// (--pairing segment, the default), or to the track's main person (track).
TEST_F(SearchCliTest, SegmentsArePairedWithThePersonUnderTheirBoxes) {
  {
    VideoIndexData d;
    d.info.path = "/archive/switch.avi";
    d.info.fingerprint = "s";
    d.info.fps = 10;
    d.info.frame_count = 600;
    d.info.duration_ms = 60000;
    Track t;
    t.local_id = 1;
    t.kind = kTrackKindPedestrian;
    for (int f = 0; f < 600; f += 10) {
      TrackPoint p;
      p.frame_index = f;
      p.timestamp_ms = f * 100.0;
      p.box = f <= 200 ? BoxPx{10, 20, 30, 80} : BoxPx{200, 20, 30, 80};
      t.points.push_back(p);
    }
    d.tracks.push_back(t);
    ActionSegment walk, run;
    walk.track_local_id = run.track_local_id = 1;
    walk.label = "walk";
    walk.start_frame = 0;
    walk.end_frame = 200;
    run.label = "run";
    run.start_frame = 210;
    run.end_frame = 590;
    d.segments = {walk, run};
    auto db = IndexDb::Open(db_path_);
    ASSERT_TRUE(db.ok());
    ASSERT_TRUE((*db)->StoreVideo(d).ok());
  }
  std::ofstream tracks(dir_.File("switch_tracks.txt"));
  for (int f = 0; f < 600; f += 10) {
    if (f <= 200) tracks << f + 1 << ",7,10,20,30,80,1,-1,-1,-1\n";
    if (f >= 210) tracks << f + 1 << ",9,200,20,30,80,1,-1,-1,-1\n";
  }
  tracks.close();
  std::ofstream(dir_.File("switch.csv")) << "track,label,start_frame,end_frame\n7,walk,0,200\n9,run,210,590\n";
  std::vector<std::string> args = {"eval",        "segments",
                                   "--db",        db_path_,
                                   "--video",     "switch.avi",
                                   "--gt",        dir_.File("switch.csv"),
                                   "--gt-tracks", dir_.File("switch_tracks.txt"),
                                   "--json"};
  auto by_segment = nlohmann::json::parse(RunVidx(args).out);
  EXPECT_EQ(by_segment["pairing"], "segment");
  EXPECT_EQ(by_segment["tp"], 2);
  args.insert(args.end(), {"--pairing", "track"});
  auto by_track = nlohmann::json::parse(RunVidx(args).out);
  EXPECT_EQ(by_track["pairing"], "track");
  EXPECT_EQ(by_track["tp"], 1);  // The walk is charged to person 9, the track's main person.
  args.back() = "tube";
  CliResult bad = RunVidx(args);
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find("pairing"), std::string::npos) << bad.err;
}

TEST_F(SearchCliTest, SamplesFromSegmentsAreAddedListedAndRemoved) {
  auto run = nlohmann::json::parse(RunVidx({"search", "run", "--db", db_path_, "--json", "--limit", "1"}).out);
  const std::string segment = std::to_string(run[0]["segment"].get<int64_t>());
  CliResult confirm = RunVidx({"samples", "add", "--db", db_path_, "--segment", segment});
  ASSERT_EQ(confirm.exit_code, 0) << confirm.err;
  CliResult relabel = RunVidx({"samples", "add", "--db", db_path_, "--segment", segment, "--label", "skip"});
  ASSERT_EQ(relabel.exit_code, 0) << relabel.err;
  EXPECT_NE(relabel.out.find("skip (was run)"), std::string::npos) << relabel.out;

  auto list = nlohmann::json::parse(RunVidx({"samples", "list", "--db", db_path_, "--json"}).out);
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[0]["label"], "run");  // sorted by label
  EXPECT_EQ(list[1]["label"], "skip");
  EXPECT_EQ(list[1]["original_label"], "run");
  EXPECT_DOUBLE_EQ(list[0]["start_ms"].get<double>(), 12500);
  {
    auto db = IndexDb::Open(db_path_, IndexDb::Mode::kReadOnly);
    auto samples = (*db)->ListSamples("run");
    ASSERT_EQ(samples->size(), 1u);
    auto boxes = nlohmann::json::parse((*samples)[0].boxes_json);
    EXPECT_EQ(boxes.size(), 3u);  // track 1's points at frames 130, 140, 150 of [125, 150]
  }

  EXPECT_EQ(RunVidx({"samples", "add", "--db", db_path_, "--segment", "999999"}).exit_code, 1);
  EXPECT_EQ(RunVidx({"samples", "add", "--db", db_path_}).exit_code, 2);
  CliResult removed = RunVidx({"samples", "remove", "--db", db_path_, std::to_string(list[1]["id"].get<int64_t>())});
  EXPECT_EQ(removed.exit_code, 0) << removed.err;
  EXPECT_EQ(nlohmann::json::parse(RunVidx({"samples", "list", "--db", db_path_, "--json"}).out).size(), 1u);
  EXPECT_EQ(RunVidx({"samples", "remove", "--db", db_path_, "424242"}).exit_code, 1);
}

TEST_F(SearchCliTest, CountsPeoplePerBucket) {
  CliResult r = RunVidx({"count", "--db", db_path_, "--video", "cam1.avi", "--bucket", "20", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j[0]["people"], 2);
  const auto& b = j[0]["buckets"];
  ASSERT_EQ(b.size(), 3u);  // 0-20, 20-40, 40-60 s
  EXPECT_EQ(b[0]["present"], 1);
  EXPECT_EQ(b[0]["entered"], 1);
  EXPECT_EQ(b[1]["present"], 2);  // track 2 enters at 30 s
  EXPECT_EQ(b[1]["entered"], 1);
  EXPECT_EQ(b[2]["present"], 2);
  EXPECT_EQ(b[2]["entered"], 0);
  EXPECT_EQ(RunVidx({"count", "--db", db_path_, "--bucket", "0"}).exit_code, 2);
}

}  // namespace
}  // namespace vidx
