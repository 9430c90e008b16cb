// End-to-end: `vidx index` on synthetic and real footage, then `vidx videos`,
// `vidx tracks` and `vidx export tracks`; bad inputs in one batch; bad index
// paths. (Interruption is in interrupt_test.cc.)
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "tests/cli_runner.h"
#include "tests/support/synthetic_scene.h"

namespace vidx {
namespace {

using testing::CliResult;
using testing::RunVidx;
using testing::SharedData;
using testing::TempDir;

namespace fs = std::filesystem;

// Two people walking in opposite directions on separate rows of a 320x240
// scene; both enter after the background training frames have started.
SyntheticScene TwoWalkers(int frames = 80) {
  SyntheticScene scene;
  scene.frame_count = frames;
  scene.seed = 7;
  SyntheticFigure a;
  a.id = 1;
  a.color_bgr = cv::Scalar(40, 40, 200);
  a.width_px = 18;
  a.height_px = 44;
  a.path = {{5, 20, 70}, {frames - 1, 300, 80}};
  SyntheticFigure b;
  b.id = 2;
  b.color_bgr = cv::Scalar(220, 200, 40);
  b.width_px = 20;
  b.height_px = 50;
  b.path = {{8, 300, 170}, {frames - 1, 40, 175}};
  scene.figures = {a, b};
  return scene;
}

struct MotRow {
  int64_t frame, id;
  BoxPx box;
};

std::vector<MotRow> ParseMot(const std::string& text) {
  std::vector<MotRow> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<double> v;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
    EXPECT_EQ(v.size(), 10u) << line;
    if (v.size() < 6) continue;
    rows.push_back({static_cast<int64_t>(v[0]), static_cast<int64_t>(v[1]), BoxPx{v[2], v[3], v[4], v[5]}});
  }
  return rows;
}

// Share of ground-truth boxes that some exported box in the same frame
// overlaps with IoU >= 0.5 (a detection recall, identity ignored).
double BoxRecall(const std::vector<MotRow>& truth, const std::vector<MotRow>& found) {
  std::multimap<int64_t, BoxPx> by_frame;
  for (const MotRow& r : found) by_frame.emplace(r.frame, r.box);
  int hit = 0;
  for (const MotRow& t : truth) {
    auto range = by_frame.equal_range(t.frame);
    for (auto it = range.first; it != range.second; ++it) {
      if (IoU(t.box, it->second) >= 0.5) {
        ++hit;
        break;
      }
    }
  }
  return truth.empty() ? 0 : static_cast<double>(hit) / truth.size();
}

TEST(IndexIntegrationTest, SyntheticVideoIsIndexedAndExported) {
  TempDir dir("index_synth");
  const SyntheticVideo video = RenderSyntheticScene(TwoWalkers());
  const std::string avi = dir.File("walkers.avi");
  ASSERT_TRUE(WriteSyntheticAvi(video, avi).ok());
  const std::string db = dir.File("vidx.db");

  // No camera: the 2-D shape model's patch is the walkers' size (§3.3.1, model 1).
  const std::vector<std::string> size = {"--tracker.pedestrian.person_height_frame_h", "0.19583",
                                         "--tracker.pedestrian.person_width_ratio", "0.404"};  // 19 x 47 px.
  std::vector<std::string> args = {"index", avi, "--db", db, "--tracker.background.training_period_s", "2"};
  args.insert(args.end(), size.begin(), size.end());
  CliResult r = RunVidx(args);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("1 indexed"), std::string::npos) << r.out;

  CliResult videos = RunVidx({"videos", "--db", db, "--json"});
  ASSERT_EQ(videos.exit_code, 0) << videos.err;
  auto vj = nlohmann::json::parse(videos.out);
  ASSERT_EQ(vj.size(), 1u);
  EXPECT_EQ(vj[0]["status"], "indexed");
  EXPECT_EQ(vj[0]["frames"], 80);
  EXPECT_EQ(vj[0]["width"], 320);

  CliResult tracks = RunVidx({"tracks", "--db", db, "--json", "--min-duration", "4"});
  ASSERT_EQ(tracks.exit_code, 0) << tracks.err;
  auto tj = nlohmann::json::parse(tracks.out);
  EXPECT_GE(tj.size(), 2u) << tracks.out;  // both walkers are on screen for over 7 s

  CliResult mot = RunVidx({"export", "tracks", "--db", db, "--format", "mot"});
  ASSERT_EQ(mot.exit_code, 0) << mot.err;
  const double recall = BoxRecall(ParseMot(SyntheticTruthToMot(video.truth)), ParseMot(mot.out));
  EXPECT_GE(recall, 0.8) << "exported boxes do not cover the walkers";

  // Unchanged: skipped. --reindex: replaced, not duplicated.
  CliResult again = RunVidx({"index", avi, "--db", db});
  EXPECT_EQ(again.exit_code, 0);
  EXPECT_NE(again.out.find("1 skipped"), std::string::npos) << again.out;
  args.push_back("--reindex");
  CliResult re = RunVidx(args);
  EXPECT_EQ(re.exit_code, 0);
  CliResult tracks2 = RunVidx({"tracks", "--db", db, "--json", "--min-duration", "4"});
  EXPECT_EQ(nlohmann::json::parse(tracks2.out).size(), tj.size());

  CliResult csv = RunVidx({"export", "tracks", "--db", db, "--format", "csv", "-o", dir.File("t.csv")});
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  std::ifstream in(dir.File("t.csv"));
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("video,track,kind,frame,time_ms,x_px", 0), 0u) << header;
}

TEST(IndexIntegrationTest, CalibrateEstimatesThePetsCameraFromItsWalkers) {
  const std::string vtest = SharedData("pets09-s2l1/vtest.avi");
  const std::string gt = SharedData("pets09-s2l1/gt/gt.txt");
  const std::string tsai = SharedData("pets09-s2l1/calibration/View_001.xml");
  if (vtest.empty() || gt.empty() || tsai.empty()) GTEST_SKIP() << "../shared/data/pets09-s2l1 is not here";
  TempDir dir("calibrate_pets");
  const std::string camera = dir.File("camera.json");
  CliResult r = RunVidx({"calibrate", vtest, "-o", camera, "--picture", dir.File("check.png"), "--reference", tsai,
                         "--gt", gt, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["provenance"]["kind"], "estimated");
  // The targets (horizon within 5% of the image height, distances within 10%);
  // the estimate's bootstrap sigma of the horizon is about 1.6% of the height.
  EXPECT_LT(j["comparison"]["horizon_error_frame_h"].get<double>(), 0.05) << r.out;
  EXPECT_LT(j["comparison"]["median_distance_error"].get<double>(), 0.08) << r.out;
  EXPECT_TRUE(fs::exists(dir.File("check.png")));
  // The estimate is a camera file that `vidx index --camera` reads; an existing output needs --force.
  CliResult again = RunVidx({"calibrate", vtest, "-o", camera});
  EXPECT_EQ(again.exit_code, 2) << again.err;
  CliResult index = RunVidx({"index", vtest, "--db", dir.File("vidx.db"), "--camera", camera, "--model", "none"});
  EXPECT_EQ(index.exit_code, 0) << index.err;
}

// `source` at half its size as an MJPG file, and `gt` (MOTChallenge) scaled the same way.
void WriteHalfSizeCopy(const std::string& source, const std::string& gt, const std::string& path,
                       const std::string& gt_path) {
  cv::VideoCapture in(source);
  ASSERT_TRUE(in.isOpened());
  cv::VideoWriter out;
  cv::Mat frame, half;
  while (in.read(frame)) {
    cv::resize(frame, half, frame.size() / 2, 0, 0, cv::INTER_AREA);
    if (!out.isOpened()) out.open(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10, half.size());
    out.write(half);
  }
  std::ifstream lines(gt);
  std::ofstream scaled(gt_path);
  std::string line;
  while (std::getline(lines, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    ASSERT_GE(f.size(), 6u) << line;
    scaled << f[0] << ',' << f[1];
    for (int k = 2; k < 6; ++k) scaled << ',' << std::stod(f[static_cast<size_t>(k)]) / 2;
    for (size_t k = 6; k < f.size(); ++k) scaled << ',' << f[k];
    scaled << '\n';
  }
}

// The comparison carries the reference to the video's size and reads the
// ground truth in the video's pixels.
TEST(IndexIntegrationTest, CalibrateComparesAtTheVideosOwnSize) {
  const std::string vtest = SharedData("pets09-s2l1/vtest.avi");
  const std::string gt = SharedData("pets09-s2l1/gt/gt.txt");
  const std::string tsai = SharedData("pets09-s2l1/calibration/View_001.xml");
  if (vtest.empty() || gt.empty() || tsai.empty()) GTEST_SKIP() << "../shared/data/pets09-s2l1 is not here";
  TempDir dir("calibrate_half");
  WriteHalfSizeCopy(vtest, gt, dir.File("half.avi"), dir.File("half.gt.txt"));
  CliResult r = RunVidx({"calibrate", dir.File("half.avi"), "-o", dir.File("camera.json"), "--reference", tsai, "--gt",
                         dir.File("half.gt.txt"), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_LT(j["comparison"]["horizon_error_frame_h"].get<double>(), 0.08) << r.out;
  EXPECT_LT(j["comparison"]["median_distance_error"].get<double>(), 0.08) << r.out;
  // A reference for another display aspect ratio is refused.
  const std::string square = dir.File("square.json");
  std::ofstream(square) << R"({"format": "vidx-camera", "version": 1, "image_width": 500, "image_height": 500,
    "height_m": 6, "tilt_deg": 20, "roll_deg": 0, "focal_px": 600})";
  CliResult other = RunVidx({"calibrate", dir.File("half.avi"), "-o", dir.File("c2.json"), "--reference", square,
                             "--gt", dir.File("half.gt.txt")});
  EXPECT_NE(other.exit_code, 0);
  EXPECT_NE(other.err.find("display aspect"), std::string::npos) << other.err;
}

// Frames [first, last) of `source` as an MJPG file.
void WriteClip(const std::string& source, int first, int last, const std::string& path) {
  cv::VideoCapture in(source);
  ASSERT_TRUE(in.isOpened());
  cv::VideoWriter out;
  cv::Mat frame;
  for (int i = 0; i < last && in.read(frame); ++i) {
    if (i < first) continue;
    if (!out.isOpened()) out.open(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10, frame.size());
    out.write(frame);
  }
  ASSERT_TRUE(out.isOpened());
}

TEST(IndexIntegrationTest, VideosOfOneCameraGroupShareOneEstimate) {
  const std::string vtest = SharedData("pets09-s2l1/vtest.avi");
  if (vtest.empty()) GTEST_SKIP() << "../shared/data/pets09-s2l1 is not here";
  TempDir dir("camera_group");
  fs::create_directories(dir.File("cam1"));
  WriteClip(vtest, 0, 400, dir.File("cam1/a.avi"));
  WriteClip(vtest, 400, 795, dir.File("cam1/b.avi"));
  const std::string db = dir.File("vidx.db");
  CliResult r =
      RunVidx({"index", dir.File("cam1"), "--db", db, "--model", "none", "--calibration.group_by_folder", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("camera of group"), std::string::npos) << r.out << r.err;
  auto camera_ids = [&]() {
    CliResult v = RunVidx({"videos", "--db", db, "--json"});
    std::set<int64_t> ids;
    for (const auto& video : nlohmann::json::parse(v.out)) ids.insert(video["camera_id"].get<int64_t>());
    return ids;
  };
  EXPECT_EQ(camera_ids().size(), 1u) << "one camera for the two videos of the folder";
  // A later video of the group reuses the stored estimate, and its metres are marked approximate.
  WriteClip(vtest, 200, 600, dir.File("cam1/c.avi"));
  CliResult later =
      RunVidx({"index", dir.File("cam1/c.avi"), "--db", db, "--model", "none", "--calibration.group_by_folder", "1"});
  ASSERT_EQ(later.exit_code, 0) << later.out << later.err;
  EXPECT_NE(later.out.find("(stored)"), std::string::npos) << later.out << later.err;
  EXPECT_EQ(camera_ids().size(), 1u);
  CliResult csv = RunVidx({"export", "tracks", "--db", db, "--video", "c.avi", "--format", "csv"});
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  EXPECT_NE(csv.out.find("metres_estimated"), std::string::npos);
  EXPECT_NE(csv.out.find(",1\n"), std::string::npos) << "rows flagged as estimated metres";
}

TEST(IndexIntegrationTest, RealPetsFootageGivesTrajectoriesOfThePeople) {
  const std::string vtest = SharedData("pets09-s2l1/vtest.avi");
  const std::string gt = SharedData("pets09-s2l1/gt/gt.txt");
  if (vtest.empty() || gt.empty()) GTEST_SKIP() << "../shared/data/pets09-s2l1 is not here";
  TempDir dir("index_pets");
  const std::string db = dir.File("vidx.db");
  CliResult r = RunVidx({"index", vtest, "--db", db});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;

  CliResult tracks = RunVidx({"tracks", "--db", db, "--video", "vtest.avi", "--min-duration", "3", "--json"});
  ASSERT_EQ(tracks.exit_code, 0) << tracks.err;
  EXPECT_GE(nlohmann::json::parse(tracks.out).size(), 10u) << "19 people walk through vtest.avi";

  CliResult mot = RunVidx({"export", "tracks", "--db", db, "--video", "vtest.avi", "--format", "mot"});
  ASSERT_EQ(mot.exit_code, 0) << mot.err;
  std::ifstream in(gt);
  std::stringstream truth;
  truth << in.rdbuf();
  const double recall = BoxRecall(ParseMot(truth.str()), ParseMot(mot.out));
  // Ground truth includes people standing still and fully occluded ones.
  EXPECT_GE(recall, 0.35) << "too few of the annotated people are found";

  CliResult window = RunVidx({"tracks", "--db", db, "--from", "0:20", "--to", "0:30", "--json"});
  ASSERT_EQ(window.exit_code, 0);
  for (const auto& t : nlohmann::json::parse(window.out)) {
    EXPECT_GE(t["end_ms"].get<double>(), 20000.0);
    EXPECT_LE(t["start_ms"].get<double>(), 30000.0);
  }
}

TEST(IndexIntegrationTest, BadFilesFailAloneAndTheRestIsIndexed) {
  TempDir dir("index_bad");
  const std::string good = dir.File("good.avi");
  ASSERT_TRUE(WriteSyntheticAvi(RenderSyntheticScene(TwoWalkers(40)), good).ok());
  const std::string zero = dir.File("zero.avi");
  std::ofstream(zero).close();
  const std::string text = dir.File("notes.mp4");
  std::ofstream(text) << "this is a text file, not a video\n";
  const std::string missing = dir.File("missing.avi");
  std::vector<std::string> args = {"index", zero, text, missing, good};
  std::string truncated;
  const std::string vtest = SharedData("pets09-s2l1/vtest.avi");
  if (!vtest.empty()) {
    truncated = dir.File("vtest_half.avi");
    testing::CopyPrefix(vtest, truncated, static_cast<long long>(fs::file_size(vtest) / 2));
    args.push_back(truncated);
  }
  const std::string db = dir.File("vidx.db");
  args.insert(args.end(), {"--db", db});

  CliResult r = RunVidx(args);
  EXPECT_EQ(r.exit_code, 1) << "failures must show in the exit code";
  EXPECT_NE(r.err.find("empty file (0 bytes)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not a video FFmpeg can open"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no such file or folder"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("3 failed"), std::string::npos) << r.out;

  auto videos = nlohmann::json::parse(RunVidx({"videos", "--db", db, "--json"}).out);
  std::map<std::string, nlohmann::json> by_path;
  for (const auto& v : videos) by_path[v["path"]] = v;
  EXPECT_EQ(by_path.at(good)["status"], "indexed");
  EXPECT_GT(by_path.at(good)["tracks"].get<int>(), 0);
  EXPECT_EQ(by_path.at(zero)["status"], "failed");
  EXPECT_EQ(by_path.at(text)["status"], "failed");
  EXPECT_EQ(by_path.count(missing), 0u);  // nothing to record for a path that does not exist
  if (!truncated.empty()) {
    // What decodes is kept, and the status says the file is damaged.
    EXPECT_EQ(by_path.at(truncated)["status"], "partial");
    EXPECT_NE(by_path.at(truncated)["error"].get<std::string>().find("truncated"), std::string::npos);
    EXPECT_GT(by_path.at(truncated)["frames"].get<int>(), 300);
    EXPECT_LT(by_path.at(truncated)["frames"].get<int>(), 795);
  }
  // The failed ones are retried on the next run; the good one is skipped.
  CliResult again = RunVidx({"index", good, zero, "--db", db});
  EXPECT_NE(again.out.find("1 skipped, 1 failed"), std::string::npos) << again.out;
}

TEST(IndexIntegrationTest, BadIndexPathsGiveClearMessagesAndLoseNothing) {
  TempDir dir("index_paths");
  const std::string good = dir.File("good.avi");
  ASSERT_TRUE(WriteSyntheticAvi(RenderSyntheticScene(TwoWalkers(30)), good).ok());

  CliResult unwritable = RunVidx({"index", good, "--db", "/proc/vidx-cannot-write-here.db"});
  EXPECT_EQ(unwritable.exit_code, 1);
  EXPECT_NE(unwritable.err.find("/proc/vidx-cannot-write-here.db"), std::string::npos) << unwritable.err;

  CliResult no_folder = RunVidx({"index", good, "--db", dir.File("nope/vidx.db")});
  EXPECT_EQ(no_folder.exit_code, 1);
  EXPECT_NE(no_folder.err.find("does not exist"), std::string::npos) << no_folder.err;

  const std::string not_db = dir.File("thesis-notes.db");
  const std::string content = "Chapter 3 notes: blobs split and merge.\n";
  std::ofstream(not_db) << content;
  CliResult r = RunVidx({"index", good, "--db", not_db});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("is not a vidx index"), std::string::npos) << r.err;
  std::ifstream in(not_db);
  std::stringstream kept;
  kept << in.rdbuf();
  EXPECT_EQ(kept.str(), content) << "the file must be left as it was";

  CliResult read_missing = RunVidx({"tracks", "--db", dir.File("absent.db")});
  EXPECT_EQ(read_missing.exit_code, 1);
  EXPECT_NE(read_missing.err.find("no index at"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir.File("absent.db")));
}

TEST(IndexIntegrationTest, CalibrationProblemsAreNamed) {
  const std::string calibration = SharedData("pets09-s2l1/calibration/View_001.xml");
  if (calibration.empty()) GTEST_SKIP() << "../shared/data/pets09-s2l1/calibration is not here";
  TempDir dir("index_camera");
  // 320x180 (16:9); the calibration is for 768x576 (4:3): another aspect is refused.
  const std::string small = dir.File("small.avi");
  SyntheticScene wide = TwoWalkers(30);
  wide.height_px = 180;
  ASSERT_TRUE(WriteSyntheticAvi(RenderSyntheticScene(wide), small).ok());
  const std::string db = dir.File("vidx.db");

  CliResult r = RunVidx({"index", small, "--db", db, "--camera", calibration});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("768x576"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("320x180"), std::string::npos) << r.err;
  auto videos = nlohmann::json::parse(RunVidx({"videos", "--db", db, "--json"}).out);
  ASSERT_EQ(videos.size(), 1u);
  EXPECT_EQ(videos[0]["status"], "failed");

  // A calibration with a field missing: the batch does not start, the message names file and field.
  std::ifstream in(calibration);
  std::stringstream xml;
  xml << in.rdbuf();
  std::string broken = xml.str();
  const size_t at = broken.find("focal=");
  ASSERT_NE(at, std::string::npos);
  broken.replace(at, 6, "focus=");
  const std::string bad = dir.File("broken.xml");
  std::ofstream(bad) << broken;
  CliResult b = RunVidx({"index", small, "--db", db, "--camera", bad});
  EXPECT_EQ(b.exit_code, 1);
  EXPECT_NE(b.err.find("broken.xml"), std::string::npos) << b.err;
  EXPECT_NE(b.err.find("focal"), std::string::npos) << b.err;
}

TEST(IndexIntegrationTest, ParallelJobsIndexAFolderWithOneWriter) {
  TempDir dir("index_jobs");
  fs::create_directories(dir.File("cam/day1"));
  std::vector<std::string> paths = {dir.File("cam/a.avi"), dir.File("cam/day1/b.avi"), dir.File("cam/day1/c.avi")};
  for (size_t i = 0; i < paths.size(); ++i) {
    SyntheticScene scene = TwoWalkers(30 + 10 * static_cast<int>(i));
    scene.seed = 11 + i;
    ASSERT_TRUE(WriteSyntheticAvi(RenderSyntheticScene(scene), paths[i]).ok());
  }
  std::ofstream(dir.File("cam/readme.txt")) << "not a video, and not picked up from a folder";
  const std::string db = dir.File("vidx.db");
  CliResult r =
      RunVidx({"index", dir.File("cam"), "--db", db, "--jobs", "2", "--tracker.pedestrian.person_height_frame_h",
               "0.19583", "--tracker.pedestrian.person_width_ratio", "0.404"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("3 indexed"), std::string::npos) << r.out;
  auto videos = nlohmann::json::parse(RunVidx({"videos", "--db", db, "--json"}).out);
  ASSERT_EQ(videos.size(), 3u);
  int frames = 0;
  for (const auto& v : videos) {
    EXPECT_EQ(v["status"], "indexed");
    EXPECT_GT(v["tracks"].get<int>(), 0) << v["path"];
    frames += v["frames"].get<int>();
  }
  EXPECT_EQ(frames, 30 + 40 + 50);
}

TEST(IndexIntegrationTest, UsageErrorsExitWithTwo) {
  EXPECT_EQ(RunVidx({"index", "x.avi", "--jobs", "0"}).exit_code, 2);
  EXPECT_EQ(RunVidx({"index", "x.avi", "--tracker.min_track_s", "many"}).exit_code, 2);
  EXPECT_EQ(RunVidx({"tracks", "--from", "1:99"}).exit_code, 2);
  EXPECT_EQ(RunVidx({"export", "tracks", "--format", "xml"}).exit_code, 2);
  EXPECT_EQ(RunVidx({"frobnicate"}).exit_code, 2);
  EXPECT_EQ(RunVidx({}).exit_code, 2);
  CliResult help = RunVidx({"index", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--tracker.background.training_period_s"), std::string::npos) << help.out;
  EXPECT_EQ(RunVidx({"--version"}).exit_code, 0);
}

}  // namespace
}  // namespace vidx
