#include "indexer/inputs.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "core/options_json.h"
#include "indexer/indexer.h"
#include "testing/temp_dir.h"

namespace vidx {
namespace {

namespace fs = std::filesystem;

class InputsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::create_directories(root_ / "cam1" / "day2");
    Touch("cam1/a.avi", "a");
    Touch("cam1/day2/b.MP4", "b");
    Touch("cam1/notes.txt", "n");
    Touch("c.mkv", "c");
    Touch("100% [x].avi", "d");
  }
  void Touch(const std::string& rel, const std::string& content) { std::ofstream(root_ / rel) << content; }
  std::string P(const std::string& rel) const { return (root_ / rel).lexically_normal().string(); }

  testing::TempDir dir_{"inputs"};
  const fs::path root_{dir_.path()};
};

TEST_F(InputsTest, FoldersRecurseByExtensionAndFilesAreKeptAsGiven) {
  auto files = ExpandInputs({P("cam1"), P("cam1/notes.txt")}, {});
  ASSERT_TRUE(files.ok());
  ASSERT_EQ(files->size(), 3u);
  EXPECT_EQ((*files)[0].path, P("cam1/a.avi"));
  EXPECT_EQ((*files)[1].path, P("cam1/day2/b.MP4"));  // extension match ignores case
  EXPECT_EQ((*files)[2].path, P("cam1/notes.txt"));   // named explicitly: the decoder decides
}

TEST_F(InputsTest, GlobsManifestsAndDuplicates) {
  const std::string manifest = P("list.txt");
  {
    std::ofstream m(manifest);
    m << "# my archive\n\n  c.mkv  \r\ncam1/a.avi\nmissing.avi\n";
  }
  auto files = ExpandInputs({P("cam1/*.avi"), P("c.mkv")}, {manifest});
  ASSERT_TRUE(files.ok());
  ASSERT_EQ(files->size(), 3u);  // a.avi (glob), c.mkv, then the manifest's duplicates drop out
  EXPECT_EQ((*files)[0].path, P("cam1/a.avi"));
  EXPECT_EQ((*files)[1].path, P("c.mkv"));
  EXPECT_TRUE((*files)[2].path.empty());
  EXPECT_NE((*files)[2].error.find("missing.avi"), std::string::npos);
  EXPECT_NE((*files)[2].error.find("list.txt:5"), std::string::npos);  // names the manifest line
}

TEST_F(InputsTest, LiteralFileWithGlobCharactersIsNotAPattern) {
  auto files = ExpandInputs({P("100% [x].avi")}, {});
  ASSERT_TRUE(files.ok());
  ASSERT_EQ(files->size(), 1u);
  EXPECT_EQ((*files)[0].path, P("100% [x].avi"));
}

TEST_F(InputsTest, MissingPathsAndEmptyGlobsAreReportedNotFatal) {
  auto files = ExpandInputs({P("nope.avi"), P("*.webm"), P("c.mkv")}, {});
  ASSERT_TRUE(files.ok());
  ASSERT_EQ(files->size(), 3u);
  EXPECT_NE((*files)[0].error.find("no such file"), std::string::npos);
  EXPECT_NE((*files)[1].error.find("no file matches"), std::string::npos);
  EXPECT_TRUE((*files)[2].error.empty());
  EXPECT_FALSE(ExpandInputs({}, {P("no-manifest.txt")}).ok());
}

TEST_F(InputsTest, FingerprintChangesWithContentNotWithName) {
  Touch("x.avi", std::string(600000, 'x'));
  Touch("y.avi", std::string(600000, 'x'));
  auto fx = FingerprintFile(P("x.avi"));
  auto fy = FingerprintFile(P("y.avi"));
  ASSERT_TRUE(fx.ok() && fy.ok());
  EXPECT_EQ(fx->size(), 16u);
  EXPECT_EQ(*fx, *fy);
  std::string changed(600000, 'x');
  changed[300000] = 'y';  // in the middle sample
  Touch("y.avi", changed);
  EXPECT_NE(*fx, *FingerprintFile(P("y.avi")));
  Touch("y.avi", std::string(300000, 'x'));  // truncated
  EXPECT_NE(*fx, *FingerprintFile(P("y.avi")));
}

TEST(IndexOptionsTest, JsonRoundTripAndValidation) {
  IndexOptions options;
  options.jobs = 3;
  options.tracker.min_track_s = 9;
  const nlohmann::json j = OptionsToJson(options);
  EXPECT_EQ(j["jobs"], 3);
  EXPECT_EQ(j["tracker"]["min_track_s"], 9);
  IndexOptions back;
  ASSERT_TRUE(OptionsFromJson(j, &back).ok());
  EXPECT_EQ(back.jobs, 3);
  EXPECT_EQ(back.tracker.min_track_s, 9);
  nlohmann::json bad = j;
  bad["tracker"]["min_track_s"] = "many";
  const Status s = OptionsFromJson(bad, &back);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("tracker.min_track_s"), std::string::npos);
  options.jobs = 0;
  EXPECT_FALSE(options.Validate().ok());
}

}  // namespace
}  // namespace vidx
