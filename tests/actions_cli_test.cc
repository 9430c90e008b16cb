// `vidx train`, `vidx classify` and `vidx eval actions` on the real Weizmann
// clips (skipped when ../shared/data/weizmann-subset is absent).
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "db/index_db.h"
#include "tests/cli_runner.h"

namespace vidx {
namespace {

using testing::CliResult;
using testing::RunVidx;
using testing::SharedData;
using testing::TempDir;

TEST(ActionsCliTest, LeaveOnePerformerOutOnWeizmann) {
  const std::string dir = SharedData("weizmann-subset");
  if (dir.empty()) GTEST_SKIP() << "../shared/data/weizmann-subset is not here";
  CliResult r = RunVidx({"eval", "actions", dir, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["clips"], 36);
  EXPECT_EQ(j["groups"].size(), 9u);
  // Measured 100% for all three (docs/RESULTS.md); the floor is 97%.
  EXPECT_GE(j["mda"]["accuracy"].get<double>(), 0.97);
  EXPECT_GE(j["mad"]["accuracy"].get<double>(), 0.97);
  EXPECT_GE(j["md"]["accuracy"].get<double>(), 0.97);
  EXPECT_EQ(j["mda"]["confusion"].size(), 4u);
}

TEST(ActionsCliTest, TrainStoresModelAndClassifyReadsIt) {
  const std::string dir = SharedData("weizmann-subset");
  if (dir.empty()) GTEST_SKIP() << "../shared/data/weizmann-subset is not here";
  TempDir tmp("actions");
  const std::string model = tmp.File("weizmann.vidxmodel");
  const std::string db = tmp.File("vidx.db");
  CliResult t = RunVidx({"train", dir, "-o", model, "--db", db});
  ASSERT_EQ(t.exit_code, 0) << t.err;
  ASSERT_TRUE(std::filesystem::exists(model));
  {
    auto index = IndexDb::Open(db, IndexDb::Mode::kReadOnly);
    ASSERT_TRUE(index.ok());
    EXPECT_EQ(*(*index)->CountRows("models"), 1);
  }
  EXPECT_EQ(RunVidx({"train", dir, "-o", model, "--db", db}).exit_code, 2);  // the file exists
  RunVidx({"train", dir, "-o", model, "--db", db, "--force"});               // a second version, the first is kept
  {
    auto index = IndexDb::Open(db, IndexDb::Mode::kReadOnly);
    EXPECT_EQ(*(*index)->CountRows("models"), 2);
  }

  // A real clip (a jumping jack of performer 0) as a video file.
  cv::Mat strip = cv::imread(dir + "/jack_actor0_04.jpg");
  ASSERT_FALSE(strip.empty());
  const std::string clip = tmp.File("jack.avi");
  cv::VideoWriter writer(clip, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25, cv::Size(64, 64));
  ASSERT_TRUE(writer.isOpened());
  // Frames are written as continuous copies: OpenCV's FFmpeg writer reads a
  // frame as one block, past the end of a column ROI of the strip.
  for (int x = 0; x + 64 <= strip.cols; x += 64) writer.write(strip(cv::Rect(x, 0, 64, 64)).clone());
  writer.release();
  // The person's box as the Weizmann reader gives it for training: centred,
  // standing on the bottom row, 64/1.1 px tall, half as wide.
  CliResult c = RunVidx({"classify", clip, "-m", model, "--json", "--box", "17.4545,5.8182,29.0909,58.1818"});
  ASSERT_EQ(c.exit_code, 0) << c.err;
  auto j = nlohmann::json::parse(c.out);
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j[0]["label"], "jack");

  // Boxes that are huge, not numbers, or outside the frame are usage errors,
  // not an abort (a 40 GB patch) or a segfault (int overflow of 1e308).
  for (const std::string box : {"0,0,100000,100000", "1e308,1e308,1e308,1e308", "nan,nan,nan,nan", "-1e308,0,10,10",
                                "500,500,10,10", "0,0,0,10", "inf,0,10,10"}) {
    CliResult hostile = RunVidx({"classify", clip, "-m", model, "--box", box});
    EXPECT_EQ(hostile.exit_code, 2) << box << ": " << hostile.err;
    EXPECT_NE(hostile.err.find("--box"), std::string::npos) << box << ": " << hostile.err;
  }

  // Damaged model files are refused with a clear message.
  std::ifstream in(model, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string truncated = tmp.File("truncated.vidxmodel");
  std::ofstream(truncated, std::ios::binary) << bytes.substr(0, bytes.size() / 3);
  CliResult bad = RunVidx({"classify", clip, "-m", truncated});
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("truncated"), std::string::npos) << bad.err;
  const std::string text = tmp.File("notes.vidxmodel");
  std::ofstream(text) << "not a model";
  CliResult junk = RunVidx({"classify", clip, "-m", text});
  EXPECT_EQ(junk.exit_code, 1);
  EXPECT_NE(junk.err.find("not a vidx action model"), std::string::npos) << junk.err;
}

// Writes one Weizmann strip (64x64 frames side by side) as an MJPG video.
std::string StripToVideo(const std::string& strip_path, const std::string& out) {
  cv::Mat strip = cv::imread(strip_path);
  cv::VideoWriter writer(out, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25, cv::Size(64, 64));
  for (int x = 0; x + 64 <= strip.cols; x += 64) writer.write(strip(cv::Rect(x, 0, 64, 64)).clone());
  return out;
}

TEST(ActionsCliTest, TrainFromSamplesMakesAModelThatRecognisesANewPerformer) {
  const std::string dir = SharedData("weizmann-subset");
  if (dir.empty()) GTEST_SKIP() << "../shared/data/weizmann-subset is not here";
  TempDir tmp("samples_loop");
  const std::string db = tmp.File("vidx.db");
  const std::string box = "17.4545,5.8182,29.0909,58.1818";  // as the Weizmann reader's training boxes
  const std::vector<std::pair<std::string, std::string>> clips = {
      {"bend_actor0_06", "bend"},   {"bend_actor1_14", "bend"},   {"jack_actor0_04", "jack"},
      {"jack_actor1_12", "jack"},   {"wave1_actor0_02", "wave1"}, {"wave1_actor1_10", "wave1"},
      {"wave2_actor0_00", "wave2"}, {"wave2_actor1_08", "wave2"}};
  for (const auto& [file, label] : clips) {
    const std::string video = StripToVideo(dir + "/" + file + ".jpg", tmp.File(file + ".avi"));
    CliResult add = RunVidx({"samples", "add", "--db", db, "--clip", video, "--label", label, "--performer",
                             file.substr(file.find("actor"), 6), "--box", box});
    ASSERT_EQ(add.exit_code, 0) << add.err;
  }
  // Samples an older vidx stored unchecked (null, huge and malformed boxes, a
  // label with a tab, a video that is gone) are skipped with a message.
  {
    auto index = IndexDb::Open(db);
    ASSERT_TRUE(index.ok());
    const std::string video = tmp.File("bend_actor0_06.avi");
    for (const auto& [label, boxes, path] : std::vector<std::tuple<std::string, std::string, std::string>>{
             {"bend", "[[-1,null,null,null,null]]", video},
             {"bend", "[[-1,1e308,1e308,1e308,1e308]]", video},
             {"bend", "[[-1,0,0,100000,100000]]", video},
             {"bend", "[\"x\"]", video},
             {"be\tnd", "", video},
             {"bend", "", tmp.File("gone.avi")}}) {
      SampleRecord bad;
      bad.label = label;
      bad.source_kind = "clip";
      bad.source_path = path;
      bad.boxes_json = boxes;
      ASSERT_TRUE((*index)->AddSample(bad).ok());
    }
  }
  const std::string model = tmp.File("mine.vidxmodel");
  CliResult train = RunVidx({"train", "--from-samples", "-o", model, "--db", db});
  ASSERT_EQ(train.exit_code, 0) << train.err;
  size_t skipped = 0;
  for (size_t at = train.err.find("skipping sample"); at != std::string::npos;
       at = train.err.find("skipping sample", at + 1)) {
    ++skipped;
  }
  EXPECT_EQ(skipped, 6u) << train.err;
  EXPECT_NE(train.out.find("Wrote"), std::string::npos);
  EXPECT_NE(train.out.find("labels bend jack wave1 wave2"), std::string::npos) << train.out;
  // Performer 2 was never seen.
  for (const auto& [file, label] :
       std::vector<std::pair<std::string, std::string>>{{"jack_actor2_20", "jack"}, {"wave2_actor2_16", "wave2"}}) {
    const std::string video = StripToVideo(dir + "/" + file + ".jpg", tmp.File(file + ".avi"));
    CliResult c = RunVidx({"classify", video, "-m", model, "--json", "--box", box});
    ASSERT_EQ(c.exit_code, 0) << c.err;
    EXPECT_EQ(nlohmann::json::parse(c.out)[0]["label"], label) << file;
  }
  EXPECT_EQ(RunVidx({"train", dir, "--from-samples", "-o", model, "--db", db, "--force"}).exit_code, 2);
}

// Annotated footage (a video, MOTChallenge boxes and a segments CSV per
// folder, as `vidx export tracks --format mot` and `vidx export segments`
// write them): each Weizmann performer's clips joined into one video, one
// segment per clip. Read this way the clips are the Weizmann reader's, so
// leave-one-performer-out accuracy must match it; --also joins both sets.
TEST(ActionsCliTest, AnnotatedFootageTrainsAndEvaluatesLikeItsClips) {
  const std::string dir = SharedData("weizmann-subset");
  if (dir.empty()) GTEST_SKIP() << "../shared/data/weizmann-subset is not here";
  TempDir tmp("annotated");
  const std::string root = tmp.File("footage");
  std::map<std::string, std::vector<std::pair<std::string, std::string>>> by_actor;  // actor -> (file, action)
  {
    std::ifstream index(dir + "/index.csv");
    std::string line;
    std::getline(index, line);
    while (std::getline(index, line)) {
      std::stringstream row(line);
      std::string file, action, actor;
      std::getline(row, file, ',');
      std::getline(row, action, ',');
      std::getline(row, actor, ',');
      by_actor[actor].emplace_back(file, action);
    }
  }
  ASSERT_EQ(by_actor.size(), 9u);
  for (const auto& [actor, clips] : by_actor) {
    const std::filesystem::path scene = std::filesystem::path(root) / actor;
    std::filesystem::create_directories(scene);
    cv::VideoWriter writer((scene / "video.avi").string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                           25, cv::Size(64, 64));
    ASSERT_TRUE(writer.isOpened());
    std::ofstream tracks(scene / "gt_tracks.txt");
    std::ofstream segments(scene / "gt_segments.csv");
    segments << "track,label,start_frame,end_frame\n";
    int frame = 0;
    for (const auto& [file, action] : clips) {
      const cv::Mat strip = cv::imread(dir + "/" + file);
      ASSERT_FALSE(strip.empty()) << file;
      const int first = frame;
      for (int x = 0; x + 64 <= strip.cols; x += 64, ++frame) {
        writer.write(strip(cv::Rect(x, 0, 64, 64)).clone());
        // The Weizmann reader's box: centred, on the bottom row, 64/1.1 px tall.
        tracks << frame + 1 << ",1,17.4545,5.8182,29.0909,58.1818,1,-1,-1,-1\n";
      }
      segments << "1," << action << "," << first << "," << frame - 1 << "\n";
    }
  }
  CliResult r =
      RunVidx({"eval", "actions", root, "--annotated.max_seconds", "0", "--annotated.min_seconds", "0", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["clips"], 36);
  EXPECT_EQ(j["groups"].size(), 9u);
  EXPECT_GE(j["mda"]["accuracy"].get<double>(), 0.97);

  CliResult t = RunVidx(
      {"train", dir, "--also", root, "--annotated.max_seconds", "0", "-o", tmp.File("both.vidxmodel"), "--no-db"});
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.err.find("Training on 72 clips"), std::string::npos) << t.err;
  CliResult bad =
      RunVidx({"train", "--from-samples", "--also", root, "-o", tmp.File("x.vidxmodel"), "--db", tmp.File("v.db")});
  EXPECT_EQ(bad.exit_code, 2);  // A usage error.
  EXPECT_NE(bad.err.find("--also"), std::string::npos) << bad.err;
}

TEST(ActionsCliTest, BadArgumentsAreUsageErrors) {
  EXPECT_EQ(RunVidx({"eval", "actions", "/nonexistent-dataset"}).exit_code, 1);
  const std::string dir = SharedData("weizmann-subset");
  if (dir.empty()) return;
  EXPECT_EQ(RunVidx({"eval", "actions", dir, "--sweep", "colour"}).exit_code, 2);
  EXPECT_EQ(RunVidx({"eval", "actions", dir, "--protocol", "random-split"}).exit_code, 2);
  EXPECT_EQ(
      RunVidx({"train", dir, "-o", "/tmp/x.vidxmodel", "--recognizer.eigenspace.num_eigenvectors", "0"}).exit_code, 2);
}

}  // namespace
}  // namespace vidx
