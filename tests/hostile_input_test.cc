// Hostile input: what a careless or hostile user can hand vidx. Nothing at an
// output path is harmed, nothing crashes or hangs, and every refusal is a
// clear message with a non-zero exit code (docs/reliability.md).
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "db/index_db.h"
#include "tests/cli_runner.h"
#include "tests/support/synthetic_scene.h"
#include "tests/support/truth_track.h"
#include "tests/synthetic_index.h"

namespace vidx {
namespace {

namespace fs = std::filesystem;
using testing::CliResult;
using testing::RunVidx;
using testing::TempDir;

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct ChildResult {
  int exit_code = -1;  // -1: killed by a signal (then `signal` says which).
  int signal = 0;
  double seconds = 0;
  std::string err;
};

// Runs the vidx binary as a child; `setup` runs in the child before exec
// (limits, privileges); `during` runs in the parent while it runs. The child
// is killed after `timeout_s`.
ChildResult RunChild(const std::vector<std::string>& args, const std::string& err_path,
                     const std::function<void()>& setup = {}, const std::function<void(pid_t)>& during = {},
                     double timeout_s = 60) {
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    if (setup) setup();
    const int err = open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0666);
    dup2(err, STDERR_FILENO);
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, STDOUT_FILENO);
    std::vector<char*> argv;
    std::string binary = testing::VidxBinary();
    argv.push_back(binary.data());
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(binary.c_str(), argv.data());
    _exit(127);
  }
  if (during) during(pid);
  ChildResult r;
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > timeout_s) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  r.err = ReadAll(err_path);
  return r;
}

// Drops to the unprivileged user "nobody" (for permission tests run as root).
void BecomeNobody() {
  if (getuid() != 0) return;
  if (setgid(65534) != 0 || setuid(65534) != 0) _exit(126);
}

// An index with one synthetic walker video, its truth stored as the track and
// one "walk" segment, made without tracking.
class HostileInputTest : public ::testing::Test {
 protected:
  void SetUp() override {
    SyntheticScene scene = OneWalkerScene(40, {0, 60, 120}, {39, 260, 120});
    scene.width_px = 640;  // Large enough that a clip of it outgrows the "full disk" below.
    scene.height_px = 480;
    const SyntheticVideo video = RenderSyntheticScene(scene);
    avi_ = dir_.File("walker.avi");
    ASSERT_TRUE(WriteSyntheticAvi(video, avi_).ok());
    VideoIndexData data = testing::SyntheticIndexData(video, avi_);
    data.info.duration_ms = video.TimestampMs(39);
    data.tracks = {SyntheticTruthTrack(video, 1, kTrackKindPedestrian)};
    data.segments = {SyntheticSegment(video, 1, "walk", 10, 30, 0.9)};  // 1 s to 3 s.
    db_ = dir_.File("vidx.db");
    auto index = IndexDb::Open(db_);
    ASSERT_TRUE(index.ok());
    ASSERT_TRUE((*index)->StoreVideo(data).ok());
    auto found = (*index)->SearchSegments(SegmentFilter{});
    ASSERT_TRUE(found.ok() && found->size() == 1u);
    segment_ = std::to_string((*found)[0].id);
  }

  bool IndexIsIntact() {
    auto index = IndexDb::Open(db_, IndexDb::Mode::kReadOnly);
    return index.ok() && *(*index)->CountRows("tracks") == 1;
  }

  TempDir dir_{"hostile"};
  std::string avi_, db_, segment_;
};

TEST_F(HostileInputTest, OutputNeverReplacesTheIndexOrItsVideos) {
  const std::string video_bytes = ReadAll(avi_);
  for (bool force : {false, true}) {
    std::vector<std::string> extra = force ? std::vector<std::string>{"--force"} : std::vector<std::string>{};
    auto with = [&](std::vector<std::string> args) {
      args.insert(args.end(), extra.begin(), extra.end());
      return RunVidx(args);
    };
    CliResult r = with({"export", "tracks", "--db", db_, "-o", db_});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("index in use"), std::string::npos) << r.err;
    r = with({"export", "segments", "--db", db_, "-o", avi_});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("source video"), std::string::npos) << r.err;
    r = with({"clip", segment_, "--db", db_, "-o", avi_});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    r = with({"export", "tracks", "--db", db_, "-o", dir_.path()});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("directory"), std::string::npos) << r.err;
  }
  // A hard link to the index is the index.
  fs::create_hard_link(db_, dir_.File("alias.db"));
  EXPECT_EQ(RunVidx({"export", "tracks", "--db", db_, "-o", dir_.File("alias.db"), "--force"}).exit_code, 2);
  EXPECT_TRUE(IndexIsIntact());
  EXPECT_EQ(ReadAll(avi_), video_bytes);
}

TEST_F(HostileInputTest, ExistingFilesLinksAndDevicesNeedForce) {
  const std::string existing = dir_.File("tracks.csv");
  std::ofstream(existing) << "keep me";
  CliResult r = RunVidx({"export", "tracks", "--db", db_, "-o", existing});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
  EXPECT_EQ(ReadAll(existing), "keep me");
  ASSERT_EQ(RunVidx({"export", "tracks", "--db", db_, "-o", existing, "--force"}).exit_code, 0);
  EXPECT_NE(ReadAll(existing).find("video,track"), std::string::npos);

  // A link: refused, then with --force its target is written and the link stays.
  const std::string target = dir_.File("target.csv");
  std::ofstream(target) << "old";
  fs::create_symlink(target, dir_.File("link.csv"));
  EXPECT_EQ(RunVidx({"export", "tracks", "--db", db_, "-o", dir_.File("link.csv")}).exit_code, 2);
  EXPECT_EQ(ReadAll(target), "old");
  ASSERT_EQ(RunVidx({"export", "tracks", "--db", db_, "-o", dir_.File("link.csv"), "--force"}).exit_code, 0);
  EXPECT_TRUE(fs::is_symlink(dir_.File("link.csv")));
  EXPECT_NE(ReadAll(target).find("video,track"), std::string::npos);
  // A link to the index is refused even with --force.
  fs::create_symlink(db_, dir_.File("db-link.csv"));
  EXPECT_EQ(RunVidx({"export", "tracks", "--db", db_, "-o", dir_.File("db-link.csv"), "--force"}).exit_code, 2);
  EXPECT_TRUE(IndexIsIntact());

  // A device node is never replaced by a file; with --force it is written in place.
  r = RunVidx({"export", "tracks", "--db", db_, "-o", "/dev/null"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(RunVidx({"export", "tracks", "--db", db_, "-o", "/dev/null", "--force"}).exit_code, 0);
  struct stat st {};
  ASSERT_EQ(stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  // No temporary file is left behind.
  for (const auto& entry : fs::directory_iterator(dir_.path())) {
    EXPECT_EQ(entry.path().string().find(".partial"), std::string::npos) << entry.path();
  }
}

TEST_F(HostileInputTest, WriteFailuresAreErrorsIncludingTheClipsFinalWrite) {
  // RLIMIT_FSIZE stands in for a full disk: no file may grow beyond 48 kB
  // (the index is only read; its 32 kB -shm file fits).
  auto small_disk = [] {
    signal(SIGXFSZ, SIG_IGN);
    rlimit limit{49152, 49152};
    setrlimit(RLIMIT_FSIZE, &limit);
  };
  const std::string clip = dir_.File("clip.mp4");
  ChildResult r = RunChild({"clip", segment_, "--db", db_, "-o", clip}, dir_.File("clip.err"), small_disk);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("disk full"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(clip));
  // Without the limit the same clip is written, and is larger than the limit.
  EXPECT_EQ(RunVidx({"clip", segment_, "--db", db_, "-o", clip}).exit_code, 0);
  ASSERT_TRUE(fs::exists(clip));
  EXPECT_GT(fs::file_size(clip), 49152u);
}

TEST_F(HostileInputTest, NonsenseOptionValuesAreUsageErrors) {
  const std::vector<std::vector<std::string>> bad = {
      {"tracks", "--min-duration", "nan"},
      {"tracks", "--limit", "-5"},
      {"tracks", "--kind", "xyz"},
      {"tracks", "--from", ""},
      {"tracks", "--to", "1e400"},
      {"count", "--bucket", "inf"},
      {"count", "--bucket", "-1"},
      {"search", "walk", "--min-score", "nan"},
      {"search", "walk", "--limit", "-5"},
      {"export", "segments", "--min-score", "nan"},
      {"clip", segment_, "-o", dir_.File("c.mp4"), "--margin", "nan"},
      {"index", avi_, "--tracker.background.blur_sigma_px", "nan"},
      {"samples", "add", "--clip", avi_, "--label", ""},
      {"samples", "add", "--clip", avi_, "--label", "   "},
      {"samples", "add", "--clip", avi_, "--label", "a\tb"},
      {"samples", "add", "--clip", avi_, "--label", "a\nb"},
      {"samples", "add", "--clip", avi_, "--label", "run", "--performer", "x\ty"},
      {"samples", "add", "--clip", avi_, "--label", "run", "--box", "nan,nan,nan,nan"},
      {"samples", "add", "--clip", avi_, "--label", "run", "--box", "1e308,1e308,1e308,1e308"},
      {"samples", "add", "--clip", avi_, "--label", "run", "--box", "0,0,100000,100000"},
  };
  for (std::vector<std::string> args : bad) {
    args.push_back("--db");
    args.push_back(db_);
    CliResult r = RunVidx(args);
    std::string line;
    for (const std::string& a : args) line += a + " ";
    EXPECT_EQ(r.exit_code, 2) << line << "\n" << r.err;
    EXPECT_FALSE(r.err.empty()) << line;
  }
  auto index = IndexDb::Open(db_, IndexDb::Mode::kReadOnly);
  ASSERT_TRUE(index.ok());
  EXPECT_EQ(*(*index)->CountRows("samples"), 0);
}

TEST_F(HostileInputTest, TinyBucketsAreRefusedBeforeAllocating) {
  const auto start = std::chrono::steady_clock::now();
  CliResult r = RunVidx({"count", "--db", db_, "--bucket", "0.000001"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("buckets"), std::string::npos) << r.err;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
  EXPECT_EQ(RunVidx({"count", "--db", db_, "--bucket", "0.5"}).exit_code, 0);
}

TEST_F(HostileInputTest, UnknownCommandIsNamed) {
  CliResult r = RunVidx({"nosuchcmd"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown command 'nosuchcmd'"), std::string::npos) << r.err;
}

TEST_F(HostileInputTest, FifosLinkLoopsAndUnreadableFilesAreRefusedWithTheReason) {
  const std::string fifo = dir_.File("x.mp4");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0644), 0);
  fs::create_symlink(dir_.File("loop-b.mp4"), dir_.File("loop-a.mp4"));
  fs::create_symlink(dir_.File("loop-a.mp4"), dir_.File("loop-b.mp4"));
  ChildResult r = RunChild({"index", fifo, dir_.File("loop-a.mp4"), "--db", db_, "--model", "none"},
                           dir_.File("fifo.err"), {}, {}, 30);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_LT(r.seconds, 20);
  EXPECT_NE(r.err.find("FIFO"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("loop of symbolic links"), std::string::npos) << r.err;
  // Other commands refuse a FIFO up front too.
  r = RunChild({"classify", fifo, "-m", fifo}, dir_.File("classify.err"), {}, {}, 30);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  r = RunChild({"index", avi_, "--scene", fifo, "--db", db_}, dir_.File("scene.err"), {}, {}, 30);
  EXPECT_EQ(r.exit_code, 2) << r.err;

  // A file vidx may not read: the reason, and a failed video in the index.
  const std::string locked = dir_.File("locked.avi");
  fs::copy_file(avi_, locked);
  chmod(locked.c_str(), 0);
  chmod(dir_.path().c_str(), 0777);
  chmod(db_.c_str(), 0666);
  r = RunChild({"index", locked, "--db", db_, "--model", "none"}, dir_.File("locked.err"), BecomeNobody);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("permission denied"), std::string::npos) << r.err;
  CliResult videos = RunVidx({"videos", "--db", db_, "--json"});
  ASSERT_EQ(videos.exit_code, 0) << videos.err;
  bool recorded = false;
  for (const auto& v : nlohmann::json::parse(videos.out)) {
    if (v.value("path", "") == locked) recorded = v.dump().find("permission denied") != std::string::npos;
  }
  EXPECT_TRUE(recorded) << videos.out;
}

TEST_F(HostileInputTest, AReadOnlyIndexOpensForEveryQueryCommand) {
  // Checkpoint the WAL into the file, then make the folder unwritable (as
  // "nobody" when run as root, since root writes anywhere).
  { auto index = IndexDb::Open(db_); }
  chmod(db_.c_str(), 0444);
  chmod(dir_.path().c_str(), 0555);
  const std::vector<std::vector<std::string>> queries = {
      {"videos"}, {"tracks"}, {"count"},           {"search", "walk"},   {"labels"},
      {"review"}, {"models"}, {"samples", "list"}, {"export", "tracks"}, {"export", "segments"}};
  for (std::vector<std::string> args : queries) {
    args.push_back("--db");
    args.push_back(db_);
    ChildResult r = RunChild(args, "/tmp/vidx_hostile_ro_" + std::to_string(getpid()) + ".err", BecomeNobody);
    EXPECT_EQ(r.exit_code, 0) << args[0] << ": " << r.err;
    EXPECT_NE(r.err.find("read-only"), std::string::npos) << args[0] << ": " << r.err;
  }
  std::remove(("/tmp/vidx_hostile_ro_" + std::to_string(getpid()) + ".err").c_str());
  chmod(dir_.path().c_str(), 0755);
}

TEST(HostileIndexTest, ConcurrentOpensOfANewIndexAllMigrateIt) {
  for (int round = 0; round < 5; ++round) {
    TempDir dir("race");
    const std::string db = dir.File("new.db");
    std::vector<std::thread> threads;
    std::vector<Status> results(6);
    for (size_t i = 0; i < results.size(); ++i) {
      threads.emplace_back([&, i] {
        auto index = IndexDb::Open(db);
        results[i] = index.status();
      });
    }
    for (std::thread& t : threads) t.join();
    for (const Status& s : results) EXPECT_TRUE(s.ok()) << s.message();
  }
}

TEST_F(HostileInputTest, HugeScenePolygonsAreRefusedAtOnce) {
  std::string scene = R"({"ignore": [[)";
  for (int i = 0; i < 1000000; ++i) scene += (i ? "," : "") + std::string("[") + std::to_string(i % 320) + ",5]";
  scene += "]]}";
  std::ofstream(dir_.File("scene.json")) << scene;
  ChildResult r = RunChild({"index", avi_, "--scene", dir_.File("scene.json"), "--db", dir_.File("s.db")},
                           dir_.File("scene.err"), {}, {}, 30);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_LT(r.seconds, 20);
  EXPECT_NE(r.err.find("more than 10000"), std::string::npos) << r.err;
}

TEST_F(HostileInputTest, AHeaderClaimingHugeFramesIsRefusedBeforeDecoding) {
  // A YUV4MPEG2 header claiming 16000x16000 frames (384 MB each), then a
  // little data: FFmpeg announces the size, and decoding would allocate it.
  const std::string big = dir_.File("big.y4m");
  {
    std::ofstream out(big, std::ios::binary);
    out << "YUV4MPEG2 W16000 H16000 F25:1 Ip A1:1 C420jpeg\nFRAME\n" << std::string(100000, '\x80');
  }
  ChildResult r = RunChild({"index", big, "--db", dir_.File("big.db"), "--model", "none"}, dir_.File("big.err"), [] {
#ifndef __SANITIZE_ADDRESS__                         // AddressSanitizer reserves terabytes of address space.
    rlimit limit{size_t{2} << 30, size_t{2} << 30};  // 2 GB of address space
    setrlimit(RLIMIT_AS, &limit);
#endif
  });
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(r.signal, 0);
  EXPECT_NE(r.err.find("16000x16000 is beyond"), std::string::npos) << r.err;
}

// A sweep of many values of m: many models trained, several seconds with no frame loop.
std::vector<std::string> SweepArgs(const std::string& weizmann, const std::string& out) {
  std::vector<std::string> args = {"eval", "actions", weizmann, "--sweep", "m", "--out", out, "--values"};
  for (int m = 5; m <= 200; m += 5) args.push_back(std::to_string(m));
  return args;
}

// Waits until the child has written to `err` (it is past its start-up and has
// its signal handlers), at least 800 ms and at most 10 s.
void WaitUntilStarted(const std::string& err) {
  const auto start = std::chrono::steady_clock::now();
  std::this_thread::sleep_for(std::chrono::milliseconds(800));
  std::error_code ec;
  while (std::chrono::steady_clock::now() - start < std::chrono::seconds(10)) {
    if (std::filesystem::file_size(err, ec) > 0 && !ec) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

TEST_F(HostileInputTest, SigtermEndsALongCommandOutsideTheFrameLoop) {
  const std::string weizmann = testing::SharedData("weizmann-subset");
  if (weizmann.empty()) GTEST_SKIP() << "../shared/data/weizmann-subset is not here";
  // A parameter sweep trains many models: minutes with no frame loop.
  for (int sig : {SIGTERM, SIGINT}) {
    double signalled_at = 0;
    const auto start = std::chrono::steady_clock::now();
    ChildResult r = RunChild(SweepArgs(weizmann, dir_.File("sweep")), dir_.File("sweep.err"), {}, [&](pid_t pid) {
      WaitUntilStarted(dir_.File("sweep.err"));
      signalled_at = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      kill(pid, sig);
    });
    EXPECT_EQ(r.exit_code, 130) << r.err;
    EXPECT_EQ(r.signal, 0);
    EXPECT_LT(r.seconds - signalled_at, 3.0);
  }
  // A second signal exits at once.
  double second_at = 0;
  const auto start = std::chrono::steady_clock::now();
  ChildResult r = RunChild(SweepArgs(weizmann, dir_.File("sweep")), dir_.File("sweep2.err"), {}, [&](pid_t pid) {
    WaitUntilStarted(dir_.File("sweep2.err"));
    kill(pid, SIGINT);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    second_at = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    kill(pid, SIGINT);
  });
  EXPECT_EQ(r.exit_code, 130);
  EXPECT_LT(r.seconds - second_at, 0.5);
}

}  // namespace
}  // namespace vidx
