// The formats annotators and other tools use, through the commands: an index
// exported as CVAT XML, KW18, GeoJSON and ELAN is the ground truth of the
// same index (every metric perfect), a CVAT file becomes training samples,
// and --config files set any command's options.
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "db/index_db.h"
#include "tests/cli_runner.h"
#include "tests/support/synthetic_scene.h"
#include "tests/support/truth_track.h"
#include "tests/synthetic_index.h"

namespace vidx {
namespace {

using testing::CliResult;
using testing::RunVidx;
using testing::TempDir;

// Two walkers rendered into a small AVI and stored as the index's tracks,
// each with two action segments; the first walker is unseen for 5 frames.
class FormatsCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    SyntheticScene scene;
    scene.frame_count = 40;
    scene.fps = 25;
    SyntheticFigure a, b;
    a.width_px = b.width_px = 20;
    a.height_px = b.height_px = 50;
    a.id = 1;
    b.id = 2;
    a.path = {{0, 40, 100}, {39, 240, 110}};
    b.path = {{0, 280, 150}, {39, 60, 140}};
    scene.figures = {a, b};
    const SyntheticVideo video = RenderSyntheticScene(scene);
    avi_ = dir_.File("walkers.avi");
    ASSERT_TRUE(WriteSyntheticAvi(video, avi_).ok());
    VideoIndexData data = testing::SyntheticIndexData(video, avi_);
    data.info.frame_count = scene.frame_count;
    data.info.width = video.frames[0].cols;
    data.info.height = video.frames[0].rows;
    for (int id : {1, 2}) {
      Track t;
      t.local_id = id;
      t.kind = kTrackKindPedestrian;
      for (const SyntheticTruth& truth : video.truth) {
        if (truth.id != id || (id == 1 && truth.frame_index >= 20 && truth.frame_index < 25)) continue;
        TrackPoint p;
        p.frame_index = truth.frame_index;
        p.timestamp_ms = video.TimestampMs(truth.frame_index);
        p.box = truth.box;
        t.points.push_back(p);
      }
      data.tracks.push_back(t);
      for (auto [label, start, end] : {std::tuple{"walk", 2, 17}, std::tuple{"run", 22, 36}}) {
        data.segments.push_back(SyntheticSegment(video, id, label, start, end, 0.9));
      }
    }
    db_ = dir_.File("vidx.db");
    ASSERT_TRUE(testing::StoreInIndex(db_, data).ok());
  }

  // Writes `config` (what --print-config printed) to the file `name` and
  // checks that `vidx index` reads it back to the same options.
  void ExpectConfigReadsBack(const std::string& config, const std::string& name) {
    const std::string printed = dir_.File(name);
    std::ofstream(printed) << config;
    CliResult again = RunVidx({"index", "--config", printed, "--print-config"});
    ASSERT_EQ(again.exit_code, 0) << again.err;
    EXPECT_EQ(again.out, config);
  }

  std::string Export(const std::string& what, const std::string& format, const std::string& name) {
    const std::string path = dir_.File(name);
    CliResult r = RunVidx({"export", what, "--format", format, "-o", path, "--db", db_});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return path;
  }

  nlohmann::json Eval(const std::vector<std::string>& args) {
    std::vector<std::string> all = {"eval"};
    all.insert(all.end(), args.begin(), args.end());
    all.insert(all.end(), {"--db", db_, "--json"});
    CliResult r = RunVidx(all);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.exit_code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json::object();
  }

  TempDir dir_{"formats-cli"};
  std::string avi_, db_;
};

TEST_F(FormatsCliTest, ExportedTracksAreTheGroundTruthOfTheIndex) {
  for (auto [format, name] : {std::pair{"cvat", "gt.xml"}, {"kw18", "gt.kw18"}, {"geojson", "gt.geojson"}}) {
    const std::string gt = Export("tracks", format, name);
    const nlohmann::json m = Eval({"tracks", "--gt", gt});
    EXPECT_EQ(m.value("mota", 0.0), 1.0) << format;
    EXPECT_EQ(m.value("idf1", 0.0), 1.0) << format;
    EXPECT_EQ(m.value("num_gt", 0.0), 75.0) << format;  // 40 + 40 boxes less the 5 unseen.
  }
}

TEST_F(FormatsCliTest, ExportedSegmentsAreTheGroundTruthOfTheIndex) {
  const std::string xml = Export("tracks", "cvat", "gt.xml");
  nlohmann::json m = Eval({"segments", "--gt", xml});
  EXPECT_EQ(m.value("num_gt", 0.0), 4.0);
  EXPECT_EQ(m.value("f1", 0.0), 1.0);
  EXPECT_EQ(m.value("tracks_paired", 0), 2);
  const std::string eaf = Export("segments", "eaf", "gt.eaf");
  m = Eval({"segments", "--gt", eaf, "--gt-tracks", xml});
  EXPECT_EQ(m.value("num_gt", 0.0), 4.0);
  EXPECT_EQ(m.value("f1", 0.0), 1.0);
  const std::string geojson = Export("tracks", "geojson", "gt.geojson");
  m = Eval({"segments", "--gt", geojson});
  EXPECT_EQ(m.value("f1", 0.0), 1.0);
}

TEST_F(FormatsCliTest, ACorrectedCvatFileBecomesTrainingSamples) {
  const std::string xml = Export("tracks", "cvat", "walkers.xml");
  // An annotator relabels the first walker's run as a jog in CVAT.
  std::ifstream in(xml);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t track2 = text.find("<track id=\"1\"");
  ASSERT_NE(track2, std::string::npos);
  for (size_t at; (at = text.find(">run<")) != std::string::npos && at < track2;) text.replace(at, 5, ">jog<");
  std::ofstream(xml) << text;
  CliResult r = RunVidx({"samples", "add", "--cvat", xml, "--db", db_});  // The video beside the file.
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("Added 4 samples"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("jog 1"), std::string::npos) << r.out;
  r = RunVidx({"samples", "list", "--db", db_, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json samples = nlohmann::json::parse(r.out);
  ASSERT_EQ(samples.size(), 4u);
  EXPECT_EQ(samples[0]["label"], "jog");
  EXPECT_NEAR(samples[0]["start_ms"].get<double>(), 22 * 1000.0 / 25, 1e-6);
  // The wrong video is refused before anything is added.
  r = RunVidx({"samples", "add", "--cvat", xml, "--video", xml, "--db", db_});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(nlohmann::json::parse(RunVidx({"samples", "list", "--db", db_, "--json"}).out).size(), 4u);
}

TEST_F(FormatsCliTest, AConfigFileSetsEveryCommandsOptions) {
  const std::string config = dir_.File("vidx.toml");
  std::ofstream(config) << "db = \"" << db_ << "\"\n[index]\njobs = 3\ntracker.working_height = 480\n"
                        << "[index.actions]\nwindow_s = 2.5\n[tracks]\nmin-duration = 1\n";
  CliResult r = RunVidx({"videos", "--config", config, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("walkers.avi"), std::string::npos);  // The db of the file.
  r = RunVidx({"index", "--config", config, "--print-config", "--jobs", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("[index]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("jobs=2"), std::string::npos) << r.out;  // The flag wins.
  EXPECT_NE(r.out.find("tracker.working_height=480"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("actions.window_s=2.5"), std::string::npos) << r.out;
  // What --print-config prints is a config file that gives the same options.
  ExpectConfigReadsBack(r.out, "printed.toml");
}

TEST_F(FormatsCliTest, PresetsStartFromNamedOptionsAndGivenFlagsStillApply) {
  // The flag before --preset and the one after it both win over the preset.
  CliResult r = RunVidx({"index", "--tracker.pedestrian.object_width_m", "2.5", "--preset", "vehicle",
                         "--tracker.background.method", "knn", "--print-config"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("tracker.pedestrian.kind=\"vehicle\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("tracker.pedestrian.object_height_m=1.5\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("tracker.pedestrian.object_width_m=2.5\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("tracker.background.method=\"knn\""), std::string::npos) << r.out;
  // Printed, it reads back to the same options.
  ExpectConfigReadsBack(r.out, "preset.toml");
  r = RunVidx({"index", "--preset", "causal", "--print-config"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("tracker.background.replay_training_frames=0\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("tracker.min_track_s=0\n"), std::string::npos) << r.out;
  // Unknown presets and enum names are usage errors that list the names.
  r = RunVidx({"index", "--preset", "fast", "--print-config"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("default"), std::string::npos) << r.err;
  r = RunVidx({"index", "--tracker.pedestrian.model", "4d4d", "--print-config"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("3d3d"), std::string::npos) << r.err;
}

TEST_F(FormatsCliTest, BadConfigFilesGetClearMessages) {
  struct Case {
    std::string text, expect;
  };
  for (const Case& c : std::vector<Case>{{"[nosuch]\nx = 1\n", "[nosuch] is not a vidx command"},
                                         {"[index]\nnosuchoption = 1\n", "`vidx index` has no option --nosuchoption"},
                                         {"nosuchoption = 1\n", "no vidx command has an option --nosuchoption"},
                                         {"[index]\njobs = \"many\"\n", "jobs"}}) {
    const std::string config = dir_.File("bad.toml");
    std::ofstream(config) << c.text;
    CliResult r = RunVidx({"index", "--config", config, "--print-config"});
    EXPECT_EQ(r.exit_code, 2) << c.text;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
  }
  CliResult r = RunVidx({"videos", "--config", dir_.File("missing.toml")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("missing.toml"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace vidx
