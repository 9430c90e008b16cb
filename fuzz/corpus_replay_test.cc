// Replays every file of every fuzz/corpus/<target>/ folder through the same
// target body the fuzzer runs (fuzz/targets.h): seeds and every crash the
// fuzzers found must neither crash nor throw.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fuzz/targets.h"

namespace vidx {
namespace {
namespace fs = std::filesystem;

const fs::path kCorpus = fs::path(VIDX_SOURCE_DIR) / "fuzz" / "corpus";

std::vector<fs::path> Sorted(const fs::path& dir, bool directories) {
  std::vector<fs::path> out;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (directories ? entry.is_directory() : entry.is_regular_file()) out.push_back(entry.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(FuzzCorpusReplay, EveryTargetHasACorpus) {
  for (const char* name : {"camera_xml", "camera_json", "scene_json", "action_model", "bvh", "mot_text",
                           "segment_csv", "annotated", "eval_segment_csv", "zones_geojson", "cvat_xml", "kw18",
                           "geojson", "elan", "config"}) {
    const fs::path dir = kCorpus / name;
    ASSERT_TRUE(fs::is_directory(dir)) << dir;
    EXPECT_FALSE(Sorted(dir, false).empty()) << dir << " holds no seed";
  }
}

TEST(FuzzCorpusReplay, EveryFileRunsCleanThroughItsTarget) {
  ASSERT_TRUE(fs::is_directory(kCorpus)) << kCorpus;
  int files = 0;
  for (const fs::path& dir : Sorted(kCorpus, true)) {
    const FuzzTarget target = FuzzTargetByName(dir.filename().string());
    ASSERT_NE(target, nullptr) << dir << " names no fuzz target in fuzz/targets.cc";
    for (const fs::path& file : Sorted(dir, false)) {
      std::ifstream in(file, std::ios::binary);
      const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      SCOPED_TRACE(file.string());
      EXPECT_NO_THROW(target(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()));
      ++files;
    }
  }
  EXPECT_GT(files, 0);
}

}  // namespace
}  // namespace vidx
