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
#include "tests/cli_runner.h"
#include "testing/index_content.h"

namespace vidx {
namespace {

using testing::RunVidx;
using testing::TempDir;

pid_t Spawn(const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    std::string binary = testing::VidxBinary();
    argv.push_back(binary.data());
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    freopen("/dev/null", "w", stdout);
    freopen("/dev/null", "w", stderr);
    execv(binary.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

// Rows committed to `db` so far (0 while it does not exist yet).
int64_t Committed(const std::string& db, const char* table) {
  auto index = IndexDb::Open(db, IndexDb::Mode::kReadOnly);
  if (!index.ok()) return 0;
  auto n = (*index)->CountRows(table);
  return n.ok() ? *n : 0;
}

TEST(MergeKillTest, AKilledMergeRerunLosesAndDoublesNothing) {
  TempDir dir("merge_kill");
  constexpr int kShards = 12;
  constexpr int kVideosPerShard = 2;
  std::vector<std::string> args = {"merge", dir.File("out.db")};
  std::map<std::string, std::string> expected;
  for (int k = 0; k < kShards; ++k) {
    const std::string shard = dir.File("shard-" + std::to_string(k) + ".db");
    ASSERT_TRUE(testing::WriteSyntheticShard(shard, std::to_string(k) + "/" + std::to_string(kShards),
                                             k * kVideosPerShard, kVideosPerShard, 4000, 20).ok());
    expected.merge(testing::VideoContent(shard));
    args.push_back(shard);
  }
  ASSERT_EQ(expected.size(), static_cast<size_t>(kShards * kVideosPerShard));

  // Killed once some shards are in and before the last one is.
  const pid_t pid = Spawn(args);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  int64_t at_kill = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    at_kill = Committed(dir.File("out.db"), "videos");
    if (at_kill >= 2 * kVideosPerShard) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the merge ended before it was killed; make the shards bigger";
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
  EXPECT_EQ(*(*out)->CountRows("segments"), kShards * kVideosPerShard * 4000);
  EXPECT_EQ(*(*out)->CountRows("tracks"), kShards * kVideosPerShard * 400);
  EXPECT_EQ(*(*out)->CountRows("track_points"), kShards * kVideosPerShard * 400 * 20);
  EXPECT_EQ(*(*out)->CountRows("runs"), kShards);
  EXPECT_EQ(*(*out)->CountRows("models"), 1);
  EXPECT_EQ(*(*out)->database()->QueryInt("SELECT count(*) FROM pragma_foreign_key_check"), 0);
  EXPECT_EQ(*(*out)->database()->QueryInt("SELECT sum(segments) FROM label_stats"), kShards * kVideosPerShard * 4000);
}

}  // namespace
}  // namespace vidx
