#include "tracker/scene.h"

#include <gtest/gtest.h>

namespace vidx {
namespace {

TEST(SceneTest, ParsesZonesAndMasks) {
  auto scene = ParseSceneJson(
      R"({"entry_zones": [[[0,0],[10,0],[10,10],[0,10]]], "ignore": [[[20,20],[29,20],[29,29],[20,29]]]})", "s.json");
  ASSERT_TRUE(scene.ok()) << scene.status().ToString();
  EXPECT_TRUE(scene->AllowsEntryAt(5, 5));
  EXPECT_FALSE(scene->AllowsEntryAt(15, 5));
  const cv::Mat mask = scene->IgnoreMask(cv::Size(40, 40));
  EXPECT_EQ(cv::countNonZero(mask), 100);  // The 10 x 10 square, borders included.
  EXPECT_EQ(mask.at<uchar>(25, 25), 255);
  EXPECT_EQ(mask.at<uchar>(5, 5), 0);
}

TEST(SceneTest, NoZonesMeansAnywhere) {
  auto scene = ParseSceneJson("{}", "e.json");
  ASSERT_TRUE(scene.ok());
  EXPECT_TRUE(scene->AllowsEntryAt(1000, -5));
}

TEST(SceneTest, ErrorsNameFileAndField) {
  auto bad = ParseSceneJson(R"({"entry_zones": [[[0,0],[1,"x"],[2,2]]]})", "scene.json");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("scene.json: entry_zones[0][1]"), std::string::npos) << bad.status().message();
  bad = ParseSceneJson(R"({"ignore": [[[0,0],[1,1]]]})", "scene.json");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("ignore[0]"), std::string::npos);
  bad = ParseSceneJson(R"({"entry": []})", "scene.json");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("'entry'"), std::string::npos);
  bad = ParseSceneJson("{not json", "broken.json");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("broken.json"), std::string::npos);
}

TEST(SceneTest, RefusesHostileSizesAndCoordinates) {
  std::string many = R"({"ignore": [[)";
  for (int i = 0; i < 10001; ++i) many += (i ? "," : "") + std::string("[") + std::to_string(i % 300) + ",1]";
  many += "]]}";
  auto bad = ParseSceneJson(many, "many.json");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("more than 10000"), std::string::npos) << bad.status().message();

  bad = ParseSceneJson(R"({"ignore": [[[0,0],[1e308,0],[1,1]]]})", "far.json");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("ignore[0][1]"), std::string::npos) << bad.status().message();

  bad = ParseSceneJson(std::string(5000, '[') + std::string(5000, ']'), "deep.json");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("deep.json"), std::string::npos);
}

}  // namespace
}  // namespace vidx
