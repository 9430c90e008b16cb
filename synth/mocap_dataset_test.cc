#include "synth/mocap_dataset.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "testing/temp_dir.h"

namespace vidx {
namespace {

std::filesystem::path MocapRoot() { return std::filesystem::path(VIDX_SHARED_DATA_DIR) / "mocap-bandai"; }

TEST(MocapDatasetTest, ReadsTheIndex) {
  if (!std::filesystem::exists(MocapRoot() / "index.csv")) GTEST_SKIP() << "mocap-bandai not found at " << MocapRoot();
  StatusOr<std::vector<MocapTake>> takes = ReadMocapIndex(MocapRoot().string());
  ASSERT_TRUE(takes.ok()) << takes.status().ToString();
  ASSERT_EQ(takes->size(), 255u);
  std::map<std::string, int> per_label;
  for (const MocapTake& t : *takes) ++per_label[t.content];
  EXPECT_EQ(per_label["walk"], 51);
  EXPECT_EQ(per_label["run"], 36);
  EXPECT_EQ(per_label["wave-both-hands"], 21);
  const MocapTake& first = takes->front();
  EXPECT_EQ(first.file, "bvh/dataset-1_bow_active_001.bvh");
  EXPECT_EQ(first.dataset, 1);
  EXPECT_EQ(first.content, "bow");
  EXPECT_EQ(first.style, "active");
  EXPECT_EQ(first.recording_group, "G1A");
  EXPECT_EQ(first.frames, 128);
  EXPECT_NEAR(first.root_dz_cm, 7.4, 1e-9);
  EXPECT_TRUE(std::filesystem::exists(first.path));
}

TEST(MocapDatasetTest, MissingOrMalformedIndexIsAnError) {
  const testing::TempDir tmp("synth_index");
  const std::filesystem::path dir = tmp.path();
  StatusOr<std::vector<MocapTake>> missing = ReadMocapIndex(dir.string());
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), Status::Code::kNotFound);
  {
    std::ofstream out(dir / "index.csv");
    out << "file,dataset,content,style,take,recording_group,frames,fps,seconds,root_dx_cm,root_dy_cm,root_dz_cm\n"
        << "bvh/a.bvh,1,walk,normal,001,G1A,100,30.0,3.3,0,0,10\n"
        << "bvh/b.bvh,1,walk,normal,001,G1A,lots,30.0,3.3,0,0,10\n";
  }
  StatusOr<std::vector<MocapTake>> bad = ReadMocapIndex(dir.string());
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), Status::Code::kCorrupt);
  EXPECT_NE(bad.status().message().find("index.csv:3:"), std::string::npos) << bad.status().message();
}

TEST(MocapDatasetTest, RendersLabelledClipsOfSelectedTakes) {
  if (!std::filesystem::exists(MocapRoot() / "index.csv")) GTEST_SKIP() << "mocap-bandai not found at " << MocapRoot();
  MocapDatasetOptions options;
  options.labels = "walk-back, raise-up-both-hands";
  options.max_seconds = 1.0;
  std::map<std::string, int> per_label;
  std::map<std::string, std::string> views;
  int clips = 0;
  const Status status = ForEachMocapClip(MocapRoot().string(), options, {}, [&](MocapClip&& clip) {
    ++clips;
    ++per_label[clip.label];
    views[clip.label] = clip.view;
    EXPECT_FALSE(clip.group.empty());
    EXPECT_DOUBLE_EQ(clip.fps, 25.0);
    EXPECT_EQ(clip.frames.size(), clip.boxes.size());
    EXPECT_LE(clip.frames.size(), 26u);  // At most 1 s at 25 fps.
    EXPECT_GE(clip.frames.size(), 20u) << clip.source;
    for (size_t t = 0; t < clip.frames.size(); ++t) {
      const BoxPx& b = clip.boxes[t];
      EXPECT_EQ(clip.frames[t].rows, 128);
      EXPECT_GT(b.h, 60) << clip.source << " frame " << t;  // 80-px figure, arms may rise above the head.
      EXPECT_LT(b.h, 120) << clip.source << " frame " << t;
      EXPECT_GE(b.x, 0);
      EXPECT_LE(b.Right(), clip.frames[t].cols);
    }
    return true;
  });
  ASSERT_TRUE(status.ok()) << status.ToString();
  EXPECT_EQ(clips, 15 + 21);
  EXPECT_EQ(per_label["walk-back"], 15);
  EXPECT_EQ(views["walk-back"], "side");
  EXPECT_EQ(views["raise-up-both-hands"], "in-place-front");
}

TEST(MocapDatasetTest, SameTakeSameSeedSameClipAndVariantsDiffer) {
  if (!std::filesystem::exists(MocapRoot() / "index.csv")) GTEST_SKIP() << "mocap-bandai not found at " << MocapRoot();
  const std::vector<MocapTake> takes = ReadMocapIndex(MocapRoot().string()).value();
  MocapDatasetOptions options;
  options.max_seconds = 0.5;
  const MocapClip a = RenderMocapTake(takes[3], options, 0).value();
  const MocapClip b = RenderMocapTake(takes[3], options, 0).value();
  const MocapClip c = RenderMocapTake(takes[3], options, 1).value();
  EXPECT_EQ(cv::norm(a.frames[5], b.frames[5], cv::NORM_INF), 0.0);
  EXPECT_NE(a.appearance.upper_gray, c.appearance.upper_gray);
  EXPECT_EQ(a.source, takes[3].file + "#0");
}

// start_window_labels: the shorter window of a take of those labels is its
// start, as with centre_window = false; other labels keep the middle.
TEST(MocapDatasetTest, StartWindowLabelsTakeTheStartOfTheTake) {
  if (!std::filesystem::exists(MocapRoot() / "index.csv")) GTEST_SKIP() << "mocap-bandai not found at " << MocapRoot();
  const std::vector<MocapTake> takes = ReadMocapIndex(MocapRoot().string()).value();
  auto wave =
      std::find_if(takes.begin(), takes.end(), [](const MocapTake& t) { return t.content == "wave-both-hands"; });
  ASSERT_NE(wave, takes.end());
  MocapDatasetOptions centre;
  centre.max_seconds = 0.5;
  MocapDatasetOptions start = centre;
  start.centre_window = false;
  MocapDatasetOptions by_label = centre;
  by_label.start_window_labels = "bow,wave-both-hands";
  MocapDatasetOptions other_label = centre;
  other_label.start_window_labels = "bow";
  auto same = [](const MocapClip& x, const MocapClip& y) {
    return x.frames.size() == y.frames.size() && x.frames[0].size() == y.frames[0].size() &&
           cv::norm(x.frames[0], y.frames[0], cv::NORM_INF) == 0.0;
  };
  for (int variant : {0, 1}) {
    const MocapClip a = RenderMocapTake(*wave, by_label, variant).value();
    const MocapClip middle = RenderMocapTake(*wave, centre, variant).value();
    EXPECT_TRUE(same(a, RenderMocapTake(*wave, start, variant).value())) << variant;
    EXPECT_FALSE(same(a, middle)) << variant;  // The start is not the middle.
    EXPECT_TRUE(same(RenderMocapTake(*wave, other_label, variant).value(), middle)) << variant;
  }
}

TEST(MocapDatasetTest, ProceduralLabelsAreRenderedPerPerformer) {
  if (!std::filesystem::exists(MocapRoot() / "index.csv")) GTEST_SKIP() << "mocap-bandai not found at " << MocapRoot();
  MocapDatasetOptions options;
  options.labels = "bow,hop";
  options.max_seconds = 0.5;
  options.procedural_performers = 3;
  options.procedural_takes = 2;
  std::map<std::string, int> per_label, per_group;
  ASSERT_TRUE(ForEachMocapClip(MocapRoot().string(), options, {}, [&](MocapClip&& clip) {
                ++per_label[clip.label];
                if (clip.label == "hop") ++per_group[clip.group];
                return true;
              }).ok());
  EXPECT_EQ(per_label["bow"], 15);
  EXPECT_EQ(per_label["hop"], 6);
  EXPECT_EQ(per_group["performer-0"], 2);
  EXPECT_EQ(per_group["performer-2"], 2);
}

TEST(MocapDatasetTest, LeftViewLabelsReverseTheTravelDirection) {
  if (!std::filesystem::exists(MocapRoot() / "index.csv")) GTEST_SKIP() << "mocap-bandai not found at " << MocapRoot();
  const std::vector<MocapTake> takes = ReadMocapIndex(MocapRoot().string()).value();
  MocapDatasetOptions options;
  options.max_seconds = 1.0;
  const MocapTake* right = nullptr;
  for (const MocapTake& t : takes) {
    if (t.content == "walk-right" && t.style == "normal") right = &t;
  }
  ASSERT_NE(right, nullptr);
  options.world_view_labels = "";  // The automatic (travel-perpendicular) view.
  const MocapClip from_right = RenderMocapTake(*right, options, 0).value();
  options.left_view_labels = "walk-right";
  const MocapClip from_left = RenderMocapTake(*right, options, 0).value();
  EXPECT_GT(from_right.boxes.back().CenterX() - from_right.boxes.front().CenterX(), 40);
  EXPECT_LT(from_left.boxes.back().CenterX() - from_left.boxes.front().CenterX(), -40);
}

TEST(MocapDatasetTest, WorldViewShowsWalkLeftAndRightGoingOppositeWays) {
  if (!std::filesystem::exists(MocapRoot() / "index.csv")) GTEST_SKIP() << "mocap-bandai not found at " << MocapRoot();
  const std::vector<MocapTake> takes = ReadMocapIndex(MocapRoot().string()).value();
  MocapDatasetOptions options;
  options.max_seconds = 1.0;
  options.world_view_labels = "walk-left,walk-right";
  const MocapTake* left = nullptr;
  const MocapTake* right = nullptr;
  for (const MocapTake& t : takes) {
    if (t.content == "walk-left" && t.style == "normal") left = &t;
    if (t.content == "walk-right" && t.style == "normal") right = &t;
  }
  ASSERT_NE(left, nullptr);
  ASSERT_NE(right, nullptr);
  const MocapClip l = RenderMocapTake(*left, options, 0).value();
  const MocapClip r = RenderMocapTake(*right, options, 0).value();
  EXPECT_EQ(l.view, "world");
  EXPECT_EQ(r.view, "world");
  // Camera on +Z looking along -Z: +X (walk-left) is image right.
  EXPECT_GT(l.boxes.back().CenterX() - l.boxes.front().CenterX(), 40);
  EXPECT_LT(r.boxes.back().CenterX() - r.boxes.front().CenterX(), -40);
  options.render.world_view_azimuth_deg = 400;
  EXPECT_NE(options.Validate().message().find("world_view_azimuth_deg"), std::string::npos);
}

TEST(MocapDatasetTest, CameraListsAreCycledOverRenderings) {
  MocapDatasetOptions options;
  EXPECT_EQ(options.Cameras().value(), (std::vector<std::pair<double, double>>{{0.0, 0.0}}));
  options.view_azimuths_deg = "0, 90";
  options.view_elevations_deg = "0,30";
  EXPECT_EQ(options.Cameras().value(),
            (std::vector<std::pair<double, double>>{{0.0, 0.0}, {90.0, 0.0}, {0.0, 30.0}, {90.0, 30.0}}));
  options.view_elevations_deg = "0,x";
  EXPECT_NE(options.Validate().message().find("view_elevations_deg"), std::string::npos);
  options.view_elevations_deg = "";
  options.view_azimuths_deg = "0,200";
  EXPECT_NE(options.Validate().message().find("view_azimuths_deg"), std::string::npos);

  if (!std::filesystem::exists(MocapRoot() / "index.csv")) GTEST_SKIP() << "mocap-bandai not found at " << MocapRoot();
  const std::vector<MocapTake> takes = ReadMocapIndex(MocapRoot().string()).value();
  const MocapTake* walk = nullptr;
  for (const MocapTake& t : takes) {
    if (t.content == "walk" && t.dataset == 2 && walk == nullptr) walk = &t;
  }
  ASSERT_NE(walk, nullptr);
  options.max_seconds = 1.0;
  options.view_azimuths_deg = "0,90";  // Side view and travel towards/away from the camera.
  const MocapClip a = RenderMocapTake(*walk, options, 0).value();
  const MocapClip b = RenderMocapTake(*walk, options, 1).value();
  const double travel_a = std::abs(a.boxes.back().CenterX() - a.boxes.front().CenterX());
  const double travel_b = std::abs(b.boxes.back().CenterX() - b.boxes.front().CenterX());
  // One of the two renderings crosses the image, the other hardly moves across it.
  EXPECT_GT(std::max(travel_a, travel_b), 40);
  EXPECT_LT(std::min(travel_a, travel_b), 10);
}

TEST(MocapDatasetTest, UnknownLabelAndBadOptionsAreErrors) {
  if (!std::filesystem::exists(MocapRoot() / "index.csv")) GTEST_SKIP() << "mocap-bandai not found at " << MocapRoot();
  MocapDatasetOptions options;
  options.labels = "moonwalk";
  StatusOr<std::vector<MocapClip>> clips = LoadMocapClips(MocapRoot().string(), options);
  ASSERT_FALSE(clips.ok());
  EXPECT_EQ(clips.status().code(), Status::Code::kNotFound);
  EXPECT_NE(clips.status().message().find("moonwalk"), std::string::npos);
  options = MocapDatasetOptions();
  options.render.figure_height_px = 1;
  const Status bad = options.Validate();
  EXPECT_NE(bad.message().find("render: figure_height_px"), std::string::npos) << bad.message();
}

TEST(MocapDatasetTest, LabelMapRenamesTakesDefinedByTheSameMotion) {
  MocapDatasetOptions options;
  options.label_map = "walk-left=walk, walk-right=walk,dash=run";
  ASSERT_TRUE(options.Validate().ok()) << options.Validate().ToString();
  EXPECT_EQ(options.MappedLabel("walk-left"), "walk");
  EXPECT_EQ(options.MappedLabel("walk-right"), "walk");
  EXPECT_EQ(options.MappedLabel("dash"), "run");
  EXPECT_EQ(options.MappedLabel("walk"), "walk");
  EXPECT_EQ(options.MappedLabel("walk-lef"), "walk-lef");
  for (const char* bad : {"walk-left", "=walk", "dash=", "a=b=c"}) {
    options.label_map = bad;
    const Status status = options.Validate();
    EXPECT_FALSE(status.ok()) << bad;
    EXPECT_NE(status.message().find("label_map"), std::string::npos) << status.message();
  }
  if (!std::filesystem::exists(MocapRoot() / "index.csv")) GTEST_SKIP() << "mocap-bandai not found at " << MocapRoot();
  options = MocapDatasetOptions();
  options.labels = "dash";
  options.label_map = "dash=run";
  options.max_seconds = 0.5;
  options.fps = 5;
  StatusOr<std::vector<MocapClip>> clips = LoadMocapClips(MocapRoot().string(), options);
  ASSERT_TRUE(clips.ok()) << clips.status().ToString();
  ASSERT_EQ(clips->size(), 15u);
  for (const MocapClip& clip : *clips) EXPECT_EQ(clip.label, "run") << clip.source;
}

TEST(MocapDatasetTest, MedianPlateRemovesThePedestrians) {
  const std::filesystem::path video = std::filesystem::path(VIDX_SHARED_DATA_DIR) / "pets09-s2l1" / "vtest.avi";
  if (!std::filesystem::exists(video)) GTEST_SKIP() << "vtest.avi not found at " << video;
  StatusOr<cv::Mat> plate = MedianBackgroundPlate(video.string(), 15);
  ASSERT_TRUE(plate.ok()) << plate.status().ToString();
  EXPECT_EQ(plate->type(), CV_8UC1);
  EXPECT_EQ(plate->cols, 768);
  EXPECT_EQ(plate->rows, 576);
  StatusOr<cv::Mat> missing = MedianBackgroundPlate("/nonexistent.avi");
  EXPECT_EQ(missing.status().code(), Status::Code::kIoError);
}

}  // namespace
}  // namespace vidx
