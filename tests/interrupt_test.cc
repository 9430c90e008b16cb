// An interrupted `vidx index` (SIGKILL or Ctrl-C in the middle of a video)
// leaves no half-written video, and running it again completes the batch
// without duplicates.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "db/index_db.h"
#include "tests/cli_runner.h"
#include "tests/support/synthetic_scene.h"

namespace vidx {
namespace {

using testing::RunVidx;
using testing::SpawnVidx;
using testing::TempDir;

SyntheticScene Walker(int width, int height, int frames) {
  SyntheticScene scene;
  scene.width_px = width;
  scene.height_px = height;
  scene.frame_count = frames;
  SyntheticFigure f;
  f.width_px = width / 16.0;
  f.height_px = height / 5.0;
  f.path = {{3, width * 0.1, height * 0.5}, {frames - 1, width * 0.9, height * 0.55}};
  scene.figures = {f};
  return scene;
}

int64_t CountOrZero(const std::string& db_path, const std::string& table) {
  auto db = IndexDb::Open(db_path, IndexDb::Mode::kReadOnly);
  if (!db.ok()) return 0;
  auto n = (*db)->CountRows(table);
  return n.ok() ? *n : 0;
}

class InterruptTest : public ::testing::TestWithParam<int> {};

// Indexes a short video then a long one; the signal arrives while the long
// one is being tracked (after the short one's transaction committed).
TEST_P(InterruptTest, NoHalfWrittenVideoAndTheRerunCompletes) {
  const int sig = GetParam();
  TempDir dir("interrupt");
  const std::string first = dir.File("first.avi");
  ASSERT_TRUE(WriteSyntheticAvi(RenderSyntheticScene(Walker(320, 240, 30)), first).ok());
  std::string second = testing::SharedData("pets09-s2l1/vtest.avi");
  if (second.empty()) {
    second = dir.File("second.avi");
    ASSERT_TRUE(WriteSyntheticAvi(RenderSyntheticScene(Walker(640, 480, 500)), second).ok());
  }
  const std::string db = dir.File("vidx.db");

  // The walker's size for the 2-D shape model (no camera).
  const std::vector<std::string> size = {"--tracker.pedestrian.person_height_frame_h", "0.1",
                                         "--tracker.pedestrian.person_width_ratio", "0.417"};  // 20 x 48 px.
  std::vector<std::string> args = {"index", first, second, "--db", db, "--jobs", "1"};
  args.insert(args.end(), size.begin(), size.end());
  const pid_t child = SpawnVidx(args);
  ASSERT_GT(child, 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (CountOrZero(db, "videos") < 1 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(CountOrZero(db, "videos"), 1) << "the first video was never stored";
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // well inside the second video
  ASSERT_EQ(kill(child, sig), 0);
  int wstatus = 0;
  ASSERT_EQ(waitpid(child, &wstatus, 0), child);
  if (sig == SIGKILL) {
    ASSERT_TRUE(WIFSIGNALED(wstatus));
  } else {
    ASSERT_TRUE(WIFEXITED(wstatus));
    EXPECT_EQ(WEXITSTATUS(wstatus), 130) << "Ctrl-C exits with 130";
  }

  {
    auto index = IndexDb::Open(db, IndexDb::Mode::kReadOnly);
    ASSERT_TRUE(index.ok()) << index.status().ToString();
    auto videos = (*index)->ListVideos();
    ASSERT_EQ(videos->size(), 1u) << "the interrupted video must not be in the index";
    EXPECT_EQ((*videos)[0].info.path, first);
    auto tracks = (*index)->ListTracks({});
    for (const TrackRecord& t : *tracks) EXPECT_EQ(t.video_id, (*videos)[0].id);
    auto runs = (*index)->ListRuns();
    ASSERT_EQ(runs->size(), 1u);
    EXPECT_EQ((*runs)[0].status, sig == SIGKILL ? "running" : "interrupted");
    auto check = (*index)->database()->Prepare("PRAGMA integrity_check");
    ASSERT_TRUE(check.ok());
    ASSERT_TRUE(*(*check)->Step());
    EXPECT_EQ((*check)->ColumnText(0), "ok");
  }

  args.erase(args.begin() + 5, args.begin() + 7);  // same batch, default jobs
  testing::CliResult rerun = RunVidx(args);
  ASSERT_EQ(rerun.exit_code, 0) << rerun.out << rerun.err;
  EXPECT_NE(rerun.out.find("1 indexed"), std::string::npos) << rerun.out;
  EXPECT_NE(rerun.out.find("1 skipped"), std::string::npos) << rerun.out;

  auto index = IndexDb::Open(db, IndexDb::Mode::kReadOnly);
  ASSERT_TRUE(index.ok());
  auto videos = (*index)->ListVideos();
  ASSERT_EQ(videos->size(), 2u);
  for (const VideoRecord& v : *videos) {
    EXPECT_EQ(v.status, kVideoIndexed) << v.info.path;
    EXPECT_GT(v.num_tracks, 0) << v.info.path;
  }
  auto runs = (*index)->ListRuns();
  ASSERT_EQ(runs->size(), 2u);
  EXPECT_EQ((*runs)[0].status, "interrupted") << "the killed run is recognised as abandoned";
  EXPECT_EQ((*runs)[1].status, "finished");
}

INSTANTIATE_TEST_SUITE_P(Signals, InterruptTest, ::testing::Values(SIGKILL, SIGINT),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return info.param == SIGKILL ? std::string("Sigkill") : std::string("Sigint");
                         });

}  // namespace
}  // namespace vidx
