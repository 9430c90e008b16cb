// After indexing: `vidx zones`, `vidx lines`, `vidx search --zone`,
// `vidx heatmap`, `vidx render` and `vidx report` on a synthetic scene whose
// tracks are its ground truth; the report opened in headless chromium.
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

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

// Two people walk left to right across the 320x240 view (one at y 120 from
// frame 0, one at y 180 from frame 40); a third walks right to left from frame
// 20. A line at x = 160 and a zone over the middle third.
class PlacesCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    SyntheticScene scene;
    scene.frame_count = 100;
    auto figure = [](int64_t id, int64_t first, double x0, double x1, double y) {
      SyntheticFigure f;
      f.id = id;
      f.width_px = 16;
      f.height_px = 40;
      f.color_bgr = cv::Scalar(40.0 * id, 60, 200);
      f.path = {{first, x0, y}, {first + 59, x1, y}};
      return f;
    };
    scene.figures = {figure(1, 0, 10, 310, 100), figure(2, 40, 10, 310, 160), figure(3, 20, 310, 10, 200)};
    const SyntheticVideo video = RenderSyntheticScene(scene);
    avi_ = dir_.File("walkers.avi");
    ASSERT_TRUE(WriteSyntheticAvi(video, avi_).ok());
    VideoIndexData data = testing::SyntheticIndexData(video, avi_);
    data.info.width = 320;
    data.info.height = 240;
    data.info.frame_count = 100;
    data.info.duration_ms = video.TimestampMs(99);
    std::map<int64_t, Track> tracks;
    for (const SyntheticTruth& t : video.truth) {
      Track& track = tracks[t.id];
      track.local_id = t.id;
      track.kind = kTrackKindPedestrian;
      TrackPoint p;
      p.frame_index = t.frame_index;
      p.timestamp_ms = video.TimestampMs(t.frame_index);
      p.box = t.box;
      p.velocity_x = 50;
      track.points.push_back(p);
    }
    for (auto& [id, t] : tracks) data.tracks.push_back(t);
    for (int64_t id : {1, 3}) {
      const int64_t start = id == 1 ? 0 : 20;
      data.segments.push_back(SyntheticSegment(video, id, id == 1 ? "walk" : "run", start, start + 59, 0.8));
    }
    db_ = dir_.File("vidx.db");
    ASSERT_TRUE(testing::StoreInIndex(db_, data).ok());
    zones_ = dir_.File("zones.geojson");
    std::ofstream(zones_) << R"({"type": "FeatureCollection", "features": [
      {"type": "Feature", "properties": {"name": "middle", "directions": ["down", "up"]},
       "geometry": {"type": "LineString", "coordinates": [[160, 0], [160, 240]]}},
      {"type": "Feature", "properties": {"name": "centre"},
       "geometry": {"type": "Polygon", "coordinates": [[[107, 0], [213, 0], [213, 240], [107, 240], [107, 0]]]}}]})";
  }

  TempDir dir_{"places_cli"};
  std::string avi_, db_, zones_;
};

TEST_F(PlacesCliTest, LinesAndZonesFromTheStoredTracks) {
  const CliResult lines = RunVidx({"lines", zones_, "--db", db_, "--json"});
  ASSERT_EQ(lines.exit_code, 0) << lines.err;
  const auto l = nlohmann::json::parse(lines.out);
  ASSERT_EQ(l.size(), 1u);
  // A line drawn downwards has the image's left on its right: walking left to
  // right is its second direction.
  EXPECT_EQ(l[0]["crossings"]["up"], 2);
  EXPECT_EQ(l[0]["crossings"]["down"], 1);

  const CliResult zones = RunVidx({"zones", zones_, "--db", db_, "--json", "--bucket", "5s"});
  ASSERT_EQ(zones.exit_code, 0) << zones.err;
  const auto z = nlohmann::json::parse(zones.out);
  ASSERT_EQ(z.size(), 2u);  // 10 s of video in 5 s buckets.
  EXPECT_EQ(z[0]["entries"].get<int>() + z[1]["entries"].get<int>(), 3);
  EXPECT_EQ(z[0]["exits"].get<int>() + z[1]["exits"].get<int>(), 3);
  // From 4 px inside (a tenth of 40 px) to 4 px outside a 106 px wide zone at 300 px in 5.9 s.
  EXPECT_NEAR(z[0]["dwell"]["mean_s"].get<double>(), 106 / (300 / 5.9), 0.15);

  const CliResult table = RunVidx({"zones", zones_, "--db", db_});
  ASSERT_EQ(table.exit_code, 0);
  EXPECT_NE(table.out.find("DWELL MEAN"), std::string::npos);
  const CliResult csv = RunVidx({"lines", zones_, "--db", db_, "--csv"});
  ASSERT_EQ(csv.exit_code, 0);
  EXPECT_EQ(csv.out.rfind("line,video,start,end,direction,crossings\n", 0), 0u) << csv.out;

  const CliResult in_zone = RunVidx({"search", "run", "--db", db_, "--zones", zones_, "--zone", "centre", "--json"});
  ASSERT_EQ(in_zone.exit_code, 0) << in_zone.err;
  EXPECT_EQ(nlohmann::json::parse(in_zone.out).size(), 1u);
  EXPECT_EQ(RunVidx({"search", "run", "--db", db_, "--zones", zones_, "--zone", "nowhere"}).exit_code, 1);
  EXPECT_EQ(RunVidx({"search", "run", "--db", db_, "--zone", "centre"}).exit_code, 2);
}

TEST_F(PlacesCliTest, BadZonesFilesAndBucketsAreRefusedClearly) {
  const std::string bad = dir_.File("bad.geojson");
  std::ofstream(bad) << R"({"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {},
    "geometry": {"type": "LineString", "coordinates": [[0, 0], [1, 1]]}}]})";
  const CliResult r = RunVidx({"lines", bad, "--db", db_});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("name"), std::string::npos) << r.err;
  EXPECT_EQ(RunVidx({"zones", zones_, "--db", db_, "--bucket", "1d"}).exit_code, 2);
  EXPECT_NE(RunVidx({"zones", dir_.File("missing.geojson"), "--db", db_}).exit_code, 0);
}

TEST_F(PlacesCliTest, HeatmapAndRenderWriteSafely) {
  const std::string png = dir_.File("heat.png");
  ASSERT_EQ(RunVidx({"heatmap", "--db", db_, "--zones", zones_, "-o", png}).exit_code, 0);
  const cv::Mat picture = cv::imread(png);
  ASSERT_EQ(picture.rows, 240);
  ASSERT_GT(picture.cols, 320);                                          // The colour scale is a panel to the right.
  EXPECT_NE(RunVidx({"heatmap", "--db", db_, "-o", png}).exit_code, 0);  // Exists: needs --force.
  EXPECT_EQ(RunVidx({"heatmap", "--db", db_, "--measure", "speed", "-o", png, "--force"}).exit_code, 0);

  const std::string mp4 = dir_.File("out.mp4");
  const CliResult all = RunVidx({"render", "walkers.avi", "--db", db_, "-o", mp4});
  ASSERT_EQ(all.exit_code, 0) << all.err;
  cv::VideoCapture capture(mp4, cv::CAP_FFMPEG);
  ASSERT_TRUE(capture.isOpened());
  EXPECT_EQ(static_cast<int>(capture.get(cv::CAP_PROP_FRAME_COUNT)), 100);
  const CliResult part =
      RunVidx({"render", "walkers.avi", "--db", db_, "-o", mp4, "--force", "--track", "3", "--from", "3", "--to", "5"});
  ASSERT_EQ(part.exit_code, 0) << part.err;
  EXPECT_NE(part.out.find(" 21 frames"), std::string::npos) << part.out;
  EXPECT_EQ(RunVidx({"render", "walkers.avi", "--db", db_, "-o", mp4, "--force", "--track", "9"}).exit_code, 1);
  EXPECT_NE(RunVidx({"render", "walkers.avi", "--db", db_, "-o", db_, "--force"}).exit_code, 0);  // Never the index.
}

// Runs a command, returns its exit status and what it printed (stdout and stderr).
int Shell(const std::string& command, std::string* output) {
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return -1;
  char buffer[4096];
  size_t n;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) output->append(buffer, n);
  const int status = pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string Chromium() {
  for (const char* name : {"chromium", "chromium-browser"}) {
    std::string out;
    if (Shell(std::string("command -v ") + name, &out) == 0) return name;
  }
  return "";
}

TEST_F(PlacesCliTest, ReportIsSelfContainedAndOpensInHeadlessChromium) {
  const std::string html_path = dir_.File("report.html");
  const CliResult r = RunVidx({"report", "--db", db_, "--zones", zones_, "-o", html_path});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::stringstream ss;
  ss << std::ifstream(html_path).rdbuf();
  const std::string html = ss.str();
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_NE(html.find("data:image/png;base64,"), std::string::npos);   // The heatmap.
  EXPECT_NE(html.find("data:image/jpeg;base64,"), std::string::npos);  // Thumbnails.
  EXPECT_NE(html.find("vidx heatmap"), std::string::npos);
  EXPECT_NE(html.find("walk"), std::string::npos);

  const std::string chromium = Chromium();
  if (chromium.empty()) GTEST_SKIP() << "chromium is not installed (scripts/install-deps.sh installs it)";
  const std::string flags =
      " --headless --no-sandbox --disable-gpu --no-first-run --disable-extensions "
      "--user-data-dir=" +
      dir_.File("profile") + " --enable-logging=stderr --v=0 ";
  std::string dom;
  ASSERT_EQ(Shell("timeout 60 " + chromium + flags + "--dump-dom file://" + html_path, &dom), 0) << dom;
  EXPECT_NE(dom.find("data-ready=\"1\""), std::string::npos) << "the page's script did not run to its end";
  EXPECT_NE(dom.find("data-charts=\""), std::string::npos);
  EXPECT_EQ(dom.find("data-charts=\"0\""), std::string::npos);
  EXPECT_EQ(dom.find("Uncaught"), std::string::npos) << dom.substr(0, 2000);
  EXPECT_EQ(dom.find(":CONSOLE("), std::string::npos) << "console messages: " << dom.substr(0, 2000);

  const std::string shot = dir_.File("shot.png");
  std::string log;
  ASSERT_EQ(
      Shell("timeout 60 " + chromium + flags + "--window-size=1000,1400 --screenshot=" + shot + " file://" + html_path,
            &log),
      0)
      << log;
  const cv::Mat image = cv::imread(shot);
  ASSERT_FALSE(image.empty()) << log;
  cv::Scalar mean, stddev;
  cv::meanStdDev(image, mean, stddev);
  EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 20) << "the screenshot is blank";
}

}  // namespace
}  // namespace vidx
