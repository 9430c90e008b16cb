// Composite-scene segment F1 regression (scripts/eval-segments.sh in small):
// renders the 4 scenes of the default composite set (synth/composite_scene.h,
// people rendered from mocap-bandai over the PETS09 vtest background plate),
// trains an action model on the mocap takes the scenes do NOT play
// (--mocap.exclude_files), indexes both videos with the PETS09 camera and
// scores the action segments with `vidx eval segments` (tIoU >= 0.5, same
// person, same label). The scenes are renderings, not real video.
#include <cstdio>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "synth/composite_scene.h"
#include "synth/mocap_dataset.h"
#include "tests/cli_runner.h"

namespace vidx {
namespace {

using testing::CliResult;
using testing::RunVidx;
using testing::TempDir;

constexpr const char* kLabels = "walk,run,wave-right-hand,wave-both-hands,bow,raise-up-both-hands,walk-back";

TEST(CompositeSegmentsTest, SegmentF1OnTheDefaultSet) {
  const testing::CompositeSceneData data = testing::FindCompositeSceneData();
  if (!data.found()) GTEST_SKIP() << testing::kCompositeSceneDataMissing;
  TempDir dir("composite_segments");
  auto plate = MedianBackgroundPlateBgr(data.vtest);
  ASSERT_TRUE(plate.ok()) << plate.status().ToString();
  std::vector<std::string> names;
  const std::vector<CompositeSceneOptions> set = MakeDefaultCompositeSet(1, &names);
  const std::vector<int> picked = {0, 1, 2, 3};  // 22 + 37 + 27 + 25 s of video.
  std::set<std::string> takes;
  std::vector<std::string> index_args = {"index"};
  for (int i : picked) {
    auto scene = RenderCompositeSceneToFolder(set[i], *plate, data.mocap, dir.File(names[i]));
    ASSERT_TRUE(scene.ok()) << scene.status().ToString();
    for (const CompositePiece& piece : scene->pieces) takes.insert(piece.file);
    index_args.push_back(dir.File(names[i] + "/video.avi"));
  }
  std::string exclude;
  for (const std::string& t : takes) exclude += (exclude.empty() ? "" : ",") + t;

  const std::string model = dir.File("eval.vidxmodel");
  // The training of scripts/eval-segments.sh: two appearances per take,
  // camera 10 degrees above the side view, the gestures preset (flow
  // channels, MAD over each label's 8 nearest references, reference
  // manifolds every second frame), wave-both-hands clips from the start of
  // their takes.
  CliResult r = RunVidx({"train", data.mocap, "--mocap.labels", kLabels, "--mocap.fps", "25", "--mocap.exclude_files",
                         exclude, "--mocap.variants_per_take", "2", "--mocap.view_elevations_deg", "10", "--preset",
                         "gestures", "--mocap.start_window_labels", "wave-both-hands", "-o", model, "--no-db"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string db = dir.File("index.db");
  index_args.insert(index_args.end(), {"--db", db, "--camera", data.camera, "--model", model, "-q", "--no-progress"});
  r = RunVidx(index_args);
  ASSERT_EQ(r.exit_code, 0) << r.err;

  int64_t gt = 0, pred = 0, tp = 0;
  for (int i : picked) {
    r = RunVidx({"eval", "segments", "--db", db, "--video", names[i] + "/video.avi", "--gt",
                 dir.File(names[i] + "/gt_segments.csv"), "--gt-tracks", dir.File(names[i] + "/gt_tracks.txt"),
                 "--json"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    gt += j["num_gt"].get<int64_t>();
    pred += j["num_pred"].get<int64_t>();
    tp += j["tp"].get<int64_t>();
    // The index pairs one track with each person of these scenes.
    EXPECT_GE(j["tracks_paired"].get<int>(), 3) << names[i];
  }
  ASSERT_EQ(gt, 51);  // 10 + 13 + 14 + 14 ground-truth segments.
  const double f1 = 2.0 * tp / (gt + pred);
  // The defaults reach 0.900 here (45 of 51 found, 49 predicted; unknown
  // segments are not scored; the same with either pairing). A regression
  // loses more than 0.03. The figures over many sets: docs/RESULTS.md.
  EXPECT_GE(f1, 0.870) << "tp " << tp << " of " << gt << " gt, " << pred << " predicted";
  RecordProperty("segment_f1", std::to_string(f1));
  std::printf("composite segment F1 %.3f (tp %lld, gt %lld, predicted %lld)\n", f1, static_cast<long long>(tp),
              static_cast<long long>(gt), static_cast<long long>(pred));
}

}  // namespace
}  // namespace vidx
