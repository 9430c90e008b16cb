// The training-set loop end to end, as a user runs it: index footage with a
// model that does not know an action, find the segment where it happens,
// correct its label into a training sample, retrain, rescore the stored
// tracks, and the action is now found there.
//
// Footage: one person rendered from real motion capture (mocap-bandai) over
// the vtest.avi background plate: walk 3.5 s, bow 4 s, walk 4 s.
#include <algorithm>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "db/index_db.h"
#include "synth/composite_scene.h"
#include "tests/cli_runner.h"

namespace vidx {
namespace {

using testing::CliResult;
using testing::RunVidx;
using testing::TempDir;

double Overlap(double a0, double a1, double b0, double b1) {
  const double inter = std::max(0.0, std::min(a1, b1) - std::max(a0, b0));
  const double uni = std::max(a1, b1) - std::min(a0, b0);
  return uni > 0 ? inter / uni : 0.0;
}

TEST(TrainingLoopTest, CorrectRetrainRescoreFindsTheAction) {
  const testing::CompositeSceneData data = testing::FindCompositeSceneData();
  if (!data.found()) GTEST_SKIP() << testing::kCompositeSceneDataMissing;
  TempDir dir("loop");
  auto plate = MedianBackgroundPlateBgr(data.vtest);
  ASSERT_TRUE(plate.ok()) << plate.status().ToString();
  CompositeSceneOptions options;
  options.people = "left 1 470: walk 3.5, bow 4, walk 4";
  options.seed = 11;
  auto scene = RenderCompositeSceneToFolder(options, *plate, data.mocap, dir.path() + "/scene");
  ASSERT_TRUE(scene.ok()) << scene.status().ToString();
  const std::string video = dir.path() + "/scene/video.avi";
  const std::string db = dir.File("vidx.db");
  double bow_start = 0, bow_end = 0;
  for (const ActionSegment& s : scene->segments) {
    if (s.label == "bow") {
      bow_start = s.start_ms;
      bow_end = s.end_ms;
    }
  }
  ASSERT_GT(bow_end, bow_start);

  // 1. A model of walk and run only, and the index made with it.
  CliResult r = RunVidx({"train", data.mocap, "--mocap.labels", "walk,run", "--mocap.fps", "25", "-o",
                         dir.File("walkrun.vidxmodel"), "--db", db});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = RunVidx({"index", video, "--db", db, "--camera", data.camera, "--model", dir.File("walkrun.vidxmodel"), "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The model cannot say bow: searching for it is an unknown label.
  r = RunVidx({"search", "bow", "--db", db});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("unknown label 'bow'"), std::string::npos) << r.err;

  // 2. The user looks at the segments of the person: the one over the bow
  // (whatever it was called) and the longest other one, where they walk.
  r = RunVidx({"export", "segments", "--format", "json", "--db", db});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json segments = nlohmann::json::parse(r.out);
  ASSERT_FALSE(segments.empty());
  int64_t bow_segment = 0, walk_segment = 0;
  double best_bow = 0, best_walk = 0;
  for (const auto& s : segments) {
    const double a = s["start_ms"], b = s["end_ms"];
    const double o = Overlap(a, b, bow_start, bow_end);
    if (o > best_bow) {
      best_bow = o;
      bow_segment = s["segment"];
    }
    if (b - a > best_walk && o < 0.2) {
      best_walk = b - a;
      walk_segment = s["segment"];
    }
  }
  ASSERT_GT(best_bow, 0.3) << "no segment over the bow: " << segments.dump();
  ASSERT_NE(walk_segment, 0) << "no segment outside the bow: " << segments.dump();

  // 3. Label both, retrain from the samples.
  r = RunVidx({"samples", "add", "--segment", std::to_string(bow_segment), "--label", "bow", "--db", db});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = RunVidx({"samples", "add", "--segment", std::to_string(walk_segment), "--label", "walk", "--db", db});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = RunVidx({"train", "--from-samples", "-o", dir.File("mine.vidxmodel"), "--name", "mine", "--db", db});
  ASSERT_EQ(r.exit_code, 0) << r.err;

  // 4. Rescore the stored tracks with the new model (no re-tracking).
  int64_t tracks_before = 0;
  {
    auto index = IndexDb::Open(db, IndexDb::Mode::kReadOnly);
    ASSERT_TRUE(index.ok());
    tracks_before = *(*index)->CountRows("tracks");
  }
  // A bow seen from the front moves few pixels (mean feature value ~0.001), so
  // the user lowers the motion needed to tell it from standing, and accepts
  // windows farther from a two-sample model.
  r = RunVidx({"rescore", "--model", "mine", "--db", db, "--json", "--actions.standing_energy", "0.0002",
               "--actions.reject_distance", "2.5"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json report = nlohmann::json::parse(r.out);
  EXPECT_NE(report["model"].get<std::string>().find("mine v1"), std::string::npos) << r.out;
  {
    auto index = IndexDb::Open(db, IndexDb::Mode::kReadOnly);
    ASSERT_TRUE(index.ok());
    EXPECT_EQ(*(*index)->CountRows("tracks"), tracks_before);
    // Earlier model versions are kept; the samples survive the rescore.
    EXPECT_EQ(*(*index)->CountRows("models"), 2);
    EXPECT_EQ(*(*index)->CountRows("samples"), 2);
  }

  // 5. The bow is now found where it happens.
  r = RunVidx({"search", "bow", "--db", db, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json found = nlohmann::json::parse(r.out);
  ASSERT_FALSE(found.empty()) << "bow not found after retraining";
  double best = 0;
  for (const auto& s : found) best = std::max(best, Overlap(s["start_ms"], s["end_ms"], bow_start, bow_end));
  EXPECT_GT(best, 0.5) << found.dump();
}

}  // namespace
}  // namespace vidx
