// `vidx merge` killed with SIGKILL in the middle of the shards, then run
// again: the output passes PRAGMA integrity_check and holds every shard's
// videos, tracks, points and segments exactly once.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "db/index_db.h"
#include "testing/index_content.h"
#include "tests/cli_runner.h"

namespace vidx {
namespace {

using testing::RunVidx;
using testing::SpawnVidx;
using testing::TempDir;

// Rows committed to `db` so far (0 while it does not exist yet).
int64_t Committed(const std::string& db, const char* table) {
  auto index = IndexDb::Open(db, IndexDb::Mode::kReadOnly);
  if (!index.ok()) return 0;
  auto n = (*index)->CountRows(table);
  return n.ok() ? *n : 0;
}

constexpr int kShards = 8;
constexpr int kVideosPerShard = 2;

class MergeKillTest : public ::testing::TestWithParam<int> {};

// SIGKILL: the process dies at once. SIGINT: it stops within the 1.5 s
// grace period with exit code 130, the shard in progress rolled back.
TEST_P(MergeKillTest, AnInterruptedMergeRerunLosesAndDoublesNothing) {
  const int sig = GetParam();
  TempDir dir("merge_kill");
  std::vector<std::string> args = {"merge", dir.File("out.db")};
  std::map<std::string, std::string> expected;
  for (int k = 0; k < kShards; ++k) {
    const std::string shard = dir.File("shard-" + std::to_string(k) + ".db");
    ASSERT_TRUE(testing::WriteSyntheticShard(shard, std::to_string(k) + "/" + std::to_string(kShards),
                                             k * kVideosPerShard, kVideosPerShard, 3000, 20)
                    .ok());
    expected.merge(testing::VideoContent(shard));
    args.push_back(shard);
  }
  ASSERT_EQ(expected.size(), static_cast<size_t>(kShards * kVideosPerShard));

  // Signalled once some shards are in and before the last one is.
  const pid_t pid = SpawnVidx(args);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    if (Committed(dir.File("out.db"), "videos") >= 2 * kVideosPerShard) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  kill(pid, sig);
  const auto signalled = std::chrono::steady_clock::now();
  int status = 0;
  waitpid(pid, &status, 0);
  const double stop_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - signalled).count();
  if (sig == SIGKILL) {
    ASSERT_TRUE(WIFSIGNALED(status)) << "the merge ended before it was killed; make the shards bigger";
  } else {
    ASSERT_TRUE(WIFEXITED(status));
    ASSERT_EQ(WEXITSTATUS(status), 130) << "the merge ended before it was interrupted; make the shards bigger";
    EXPECT_LT(stop_s, 2.0);
  }
  const int64_t after_kill = Committed(dir.File("out.db"), "videos");
  EXPECT_LT(after_kill, kShards * kVideosPerShard);
  EXPECT_EQ(after_kill % kVideosPerShard, 0) << "a shard was half merged";
  {
    auto out = IndexDb::Open(dir.File("out.db"));
    ASSERT_TRUE(out.ok()) << out.status().message();
    auto check = (*out)->database()->Prepare("PRAGMA integrity_check");
    ASSERT_TRUE(check.ok());
    ASSERT_TRUE(*(*check)->Step());
    EXPECT_EQ((*check)->ColumnText(0), "ok");
  }

  const testing::CliResult rerun = RunVidx(args);
  ASSERT_EQ(rerun.exit_code, 0) << rerun.err;
  EXPECT_EQ(testing::VideoContent(dir.File("out.db")), expected);
  auto out = IndexDb::Open(dir.File("out.db"));
  ASSERT_TRUE(out.ok());
  auto check = (*out)->database()->Prepare("PRAGMA integrity_check");
  ASSERT_TRUE(check.ok());
  ASSERT_TRUE(*(*check)->Step());
  EXPECT_EQ((*check)->ColumnText(0), "ok");
  EXPECT_EQ(*(*out)->CountRows("videos"), kShards * kVideosPerShard);
  EXPECT_EQ(*(*out)->CountRows("segments"), kShards * kVideosPerShard * 3000);
  EXPECT_EQ(*(*out)->CountRows("tracks"), kShards * kVideosPerShard * 300);
  EXPECT_EQ(*(*out)->CountRows("track_points"), kShards * kVideosPerShard * 300 * 20);
  EXPECT_EQ(*(*out)->CountRows("runs"), kShards);
  EXPECT_EQ(*(*out)->CountRows("models"), 1);
  EXPECT_EQ(*(*out)->database()->QueryInt("SELECT count(*) FROM pragma_foreign_key_check"), 0);
  EXPECT_EQ(*(*out)->database()->QueryInt("SELECT sum(segments) FROM label_stats"), kShards * kVideosPerShard * 3000);
}

INSTANTIATE_TEST_SUITE_P(Signals, MergeKillTest, ::testing::Values(SIGKILL, SIGINT),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return std::string(info.param == SIGKILL ? "SIGKILL" : "SIGINT");
                         });

}  // namespace
}  // namespace vidx
