#include "datasets/dataset.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "testing/temp_dir.h"

namespace vidx {
namespace {

namespace fs = std::filesystem;

void Touch(const std::string& path, const std::string& text = "") {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path) << text;
}

TEST(DatasetTest, DetectsEachKindByItsLayout) {
  testing::TempDir dir("dataset");
  const std::string clips = dir.File("clips"), annotated = dir.File("annotated"), mocap = dir.File("mocap");
  Touch(clips + "/walk/a.avi");
  Touch(annotated + "/scene1/gt_segments.csv", "track,label,start_frame,end_frame\n");
  Touch(annotated + "/scene1/gt_tracks.txt");
  Touch(mocap + "/index.csv", "file,dataset,content,style,take,recording_group,frames,fps\n");
  fs::create_directories(mocap + "/bvh");
  for (const auto& [path, kind] : {std::pair{clips, DatasetKind::kClips}, std::pair{annotated, DatasetKind::kAnnotated},
                                   std::pair{mocap, DatasetKind::kMocap}}) {
    auto detected = DetectDataset(path);
    ASSERT_TRUE(detected.ok()) << path;
    EXPECT_EQ(*detected, kind) << path;
  }
  // An index.csv without recording groups is a Weizmann-style clip set, not mocap.
  Touch(clips + "/index.csv", "file,action,actor\n");
  fs::create_directories(clips + "/bvh");
  EXPECT_EQ(*DetectDataset(clips), DatasetKind::kClips);
  EXPECT_STREQ(DatasetKindName(DatasetKind::kMocap), "mocap (rendered)");
}

TEST(DatasetTest, NotAFolderIsNotFound) {
  testing::TempDir dir("dataset");
  Touch(dir.File("file.txt"));
  for (const std::string& path : {dir.File("missing"), dir.File("file.txt")}) {
    auto detected = DetectDataset(path);
    ASSERT_FALSE(detected.ok());
    EXPECT_EQ(detected.status().code(), Status::Code::kNotFound);
  }
}

}  // namespace
}  // namespace vidx
