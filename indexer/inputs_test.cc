#include "indexer/inputs.h"

#include <filesystem>
#include <fstream>
#include <map>
#include <set>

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

TEST(ShardTest, ParseShardTakesKOfNFromZero) {
  auto s = ParseShard("3/8");
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->index, 3);
  EXPECT_EQ(s->count, 8);
  for (const char* bad : {"8/8", "-1/4", "1/0", "a/b", "2", "1/2/3", "1/ 2", ""}) {
    EXPECT_FALSE(ParseShard(bad).ok()) << bad;
  }
}

std::vector<InputFile> Files(int n) {
  std::vector<InputFile> files;
  for (int i = 0; i < n; ++i)
    files.push_back({"/archive/cam" + std::to_string(i % 7) + "/" + std::to_string(i) + ".mp4", "", ""});
  return files;
}

TEST(ShardTest, EveryFileIsInExactlyOnePartWhateverTheListOrder) {
  std::vector<InputFile> files = Files(60);
  std::vector<std::optional<int64_t>> sizes;
  for (int i = 0; i < 60; ++i)
    sizes.push_back(i % 5 == 0 ? std::nullopt : std::optional<int64_t>(1000 + (i * 7919) % 5000));
  const std::vector<int> part = AssignShards(files, sizes, 4);
  std::map<std::string, int> by_path;
  for (size_t i = 0; i < files.size(); ++i) {
    ASSERT_GE(part[i], 0);
    ASSERT_LT(part[i], 4);
    by_path[files[i].path] = part[i];
  }
  // The same list in another order: every file keeps its part.
  std::vector<size_t> order(files.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = (i * 37) % order.size();
  std::vector<InputFile> shuffled;
  std::vector<std::optional<int64_t>> shuffled_sizes;
  for (size_t i : order) {
    shuffled.push_back(files[i]);
    shuffled_sizes.push_back(sizes[i]);
  }
  const std::vector<int> again = AssignShards(shuffled, shuffled_sizes, 4);
  for (size_t i = 0; i < shuffled.size(); ++i) EXPECT_EQ(again[i], by_path[shuffled[i].path]) << shuffled[i].path;
}

TEST(ShardTest, KnownSizesAreBalancedByBytes) {
  std::vector<InputFile> files = Files(41);
  std::vector<std::optional<int64_t>> sizes;
  int64_t total = 0, largest = 0;
  for (int i = 0; i < 41; ++i) {
    const int64_t size = i == 0 ? 50000 : 100 + (i * 104729) % 9000;  // One long video and many short ones.
    sizes.push_back(size);
    total += size;
    largest = std::max(largest, size);
  }
  const std::vector<int> part = AssignShards(files, sizes, 4);
  std::vector<int64_t> load(4, 0);
  for (size_t i = 0; i < files.size(); ++i) load[part[i]] += *sizes[i];
  const int64_t heaviest = *std::max_element(load.begin(), load.end());
  const int64_t lightest = *std::min_element(load.begin(), load.end());
  // Largest first to the lightest part: every part within one short file of the even share.
  ASSERT_LT(largest, total / 4);
  EXPECT_LE(heaviest, total / 4 + 9100);
  EXPECT_GE(lightest, total / 4 - 9100);
  // Without sizes the parts come from the path's hash: all four are used.
  const std::vector<int> hashed = AssignShards(files, std::vector<std::optional<int64_t>>(41), 4);
  EXPECT_EQ(std::set<int>(hashed.begin(), hashed.end()).size(), 4u);
}

TEST_F(InputsTest, SelectShardSplitsTheExpandedList) {
  auto files = ExpandInputs({root_.string()}, {});
  ASSERT_TRUE(files.ok());
  ASSERT_EQ(files->size(), 4u);
  std::multiset<std::string> seen;
  for (int k = 0; k < 3; ++k) {
    for (const InputFile& f : SelectShard(*files, ShardSpec{k, 3})) seen.insert(f.path);
  }
  std::multiset<std::string> all;
  for (const InputFile& f : *files) all.insert(f.path);
  EXPECT_EQ(seen, all);
  EXPECT_EQ(SelectShard(*files, ShardSpec{}).size(), 4u);
  IndexOptions options;
  options.shard = {3, 3};
  EXPECT_FALSE(options.Validate().ok());
  options.shard = {2, 3};
  EXPECT_TRUE(options.Validate().ok());
  EXPECT_EQ(OptionsToJson(options)["shard"]["count"], 3);
}

}  // namespace
}  // namespace vidx
