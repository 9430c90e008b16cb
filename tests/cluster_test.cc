// The cluster recipes of samples/cluster, run for real on this machine: GNU
// parallel with 4 local shards, and a single-node Slurm (slurmctld + slurmd
// on localhost, munge) running the array job and its dependent merge. Each
// merged index must hold what a single `vidx index` of the same videos holds
// (tracks and segments per video, compared by content, not ids).
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "testing/index_content.h"
#include "tests/cli_runner.h"
#include "tests/support/synthetic_scene.h"

namespace vidx {
namespace {

using testing::RunVidx;
using testing::TempDir;
using testing::VideoContent;

// The walkers' size for the 2-D shape model (no camera): 44-50 px of 240;
// tracked in the videos' own size (small and quick).
const std::vector<std::string> kSizeArgs = {"--tracker.pedestrian.person_height_frame_h",
                                            "0.19583",
                                            "--tracker.pedestrian.person_width_ratio",
                                            "0.404",
                                            "--tracker.working_height",
                                            "0"};

// `count` short videos of two walkers each, of different lengths and paths.
std::vector<std::string> MakeVideos(const TempDir& dir, int count) {
  std::vector<std::string> paths;
  for (int i = 0; i < count; ++i) {
    SyntheticScene scene;
    scene.frame_count = 30 + 6 * i;
    scene.seed = 21 + i;
    SyntheticFigure a;
    a.id = 1;
    a.color_bgr = cv::Scalar(40, 40, 200);
    a.width_px = 18;
    a.height_px = 44;
    a.path = {{4, 20.0 + 5 * i, 70}, {scene.frame_count - 1, 300, 80.0 + 3 * i}};
    SyntheticFigure b = a;
    b.id = 2;
    b.color_bgr = cv::Scalar(220, 200, 40);
    b.height_px = 50;
    b.path = {{6, 300, 170}, {scene.frame_count - 1, 40.0 + 4 * i, 175}};
    scene.figures = {a, b};
    paths.push_back(dir.File("videos/cam" + std::to_string(i) + ".avi"));
    std::filesystem::create_directories(dir.File("videos"));
    EXPECT_TRUE(WriteSyntheticAvi(RenderSyntheticScene(scene), paths.back()).ok());
  }
  return paths;
}

std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Runs a shell command with its output in `log`; returns its exit status.
int Shell(const std::string& command, const std::string& log) {
  const int rc = std::system((command + " >" + Quote(log) + " 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string Script(const std::string& name) { return std::string(VIDX_SOURCE_DIR) + "/" + name; }

// The index a single `vidx index` of `videos` writes.
std::map<std::string, std::string> SingleRun(const TempDir& dir, const std::vector<std::string>& videos) {
  std::vector<std::string> args = {"index"};
  args.insert(args.end(), videos.begin(), videos.end());
  args.insert(args.end(), {"--db", dir.File("single.db")});
  args.insert(args.end(), kSizeArgs.begin(), kSizeArgs.end());
  const testing::CliResult r = RunVidx(args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return VideoContent(dir.File("single.db"));
}

void ExpectEveryVideoFromAShard(const std::string& db, int shards) {
  const auto videos = nlohmann::json::parse(RunVidx({"videos", "--db", db, "--json"}).out);
  std::set<std::string> seen;
  for (const auto& v : videos) {
    ASSERT_TRUE(v["shard"].is_string()) << v.dump();
    EXPECT_TRUE(v["shard_db"].is_string()) << v.dump();
    EXPECT_TRUE(v["shard_run_id"].is_number()) << v.dump();
    EXPECT_GT(v["tracks"].get<int>(), 0) << v.dump();
    seen.insert(v["shard"].get<std::string>());
  }
  EXPECT_EQ(seen.size(), static_cast<size_t>(shards)) << videos.dump(1);
}

TEST(ClusterTest, GnuParallelWithFourLocalShardsEqualsOneRun) {
  if (Shell("parallel --version | grep -q 'GNU parallel'", "/dev/null") != 0) {
    GTEST_SKIP() << "GNU parallel is not installed (scripts/install-deps.sh installs it)";
  }
  TempDir dir("cluster_parallel");
  const std::vector<std::string> videos = MakeVideos(dir, 4);
  const auto single = SingleRun(dir, videos);
  ASSERT_EQ(single.size(), 4u);

  std::string command = "VIDX=" + Quote(testing::VidxBinary()) + " " + Script("samples/cluster/parallel.sh") +
                        " -n 4 -j 2 -w " + Quote(dir.File("shards")) + " " + Quote(dir.File("merged.db"));
  for (const std::string& v : videos) command += " " + Quote(v);
  command += " --";
  for (const std::string& a : kSizeArgs) command += " " + a;
  const std::string log = dir.File("parallel.log");
  ASSERT_EQ(Shell(command, log), 0) << ReadAll(log);
  EXPECT_EQ(VideoContent(dir.File("merged.db")), single) << ReadAll(log);
  ExpectEveryVideoFromAShard(dir.File("merged.db"), 4);

  // A re-run finds every shard done and the merge changes nothing.
  const std::string before = testing::DumpIndex(dir.File("merged.db"));
  ASSERT_EQ(Shell(command, log), 0) << ReadAll(log);
  EXPECT_EQ(testing::DumpIndex(dir.File("merged.db")), before) << ReadAll(log);
}

TEST(ClusterTest, SlurmArrayJobAndDependentMergeEqualOneRun) {
  TempDir dir("cluster_slurm");
  const std::string slurm_dir = dir.File("slurm");
  const std::string log = dir.File("start.log");
  const int started = Shell(Script("tests/cluster/slurm-local.sh") + " start " + Quote(slurm_dir), log);
  if (started == 77) GTEST_SKIP() << ReadAll(log);
  struct Stop {
    std::string dir;
    ~Stop() { Shell(Script("tests/cluster/slurm-local.sh") + " stop " + Quote(dir), "/dev/null"); }
  } stop{slurm_dir};
  ASSERT_EQ(started, 0) << ReadAll(log);

  const std::vector<std::string> videos = MakeVideos(dir, 3);
  const auto single = SingleRun(dir, videos);
  std::string args;
  for (const std::string& a : kSizeArgs) args += a + " ";
  std::string command = "export SLURM_CONF=" + Quote(slurm_dir + "/slurm.conf") +
                        " VIDX=" + Quote(testing::VidxBinary()) + " VIDX_INDEX_ARGS=" + Quote(args) + "; cd " +
                        Quote(dir.path()) + " && timeout 120 " + Script("samples/cluster/slurm-submit.sh") +
                        " -n 3 --wait " + Quote(dir.File("merged.db")) + " " + Quote(dir.File("results"));
  for (const std::string& v : videos) command += " " + Quote(v);
  const std::string submit_log = dir.File("submit.log");
  const int rc = Shell(command, submit_log);
  Shell("cat " + Quote(dir.path()) + "/vidx-*.out", dir.File("jobs.log"));
  const std::string logs = ReadAll(submit_log) + ReadAll(dir.File("jobs.log"));
  ASSERT_EQ(rc, 0) << logs;
  EXPECT_EQ(VideoContent(dir.File("merged.db")), single) << logs;
  ExpectEveryVideoFromAShard(dir.File("merged.db"), 3);
}

}  // namespace
}  // namespace vidx
