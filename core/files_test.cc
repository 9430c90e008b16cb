#include "core/files.h"

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

namespace vidx {
namespace {

namespace fs = std::filesystem;

class FilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("vidx_files_test_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string File(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

TEST_F(FilesTest, ReadsARegularFile) {
  std::ofstream(File("a.txt")) << "hello";
  auto text = ReadTextFile(File("a.txt"), "scene file");
  ASSERT_TRUE(text.ok()) << text.status().message();
  EXPECT_EQ(*text, "hello");
}

TEST_F(FilesTest, RefusesAFifoWithoutBlocking) {
  ASSERT_EQ(mkfifo(File("x.mp4").c_str(), 0644), 0);
  Status s = CheckReadableFile(File("x.mp4"), "video");
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(s.message().find("FIFO"), std::string::npos) << s.message();
  EXPECT_FALSE(ReadTextFile(File("x.mp4"), "scene file").ok());
}

TEST_F(FilesTest, RefusesDevicesAndDirectories) {
  EXPECT_NE(CheckReadableFile("/dev/zero", "camera file").message().find("character device"), std::string::npos);
  EXPECT_NE(CheckReadableFile(dir_.string(), "camera file").message().find("directory"), std::string::npos);
}

TEST_F(FilesTest, NamesASymlinkLoop) {
  fs::create_symlink(File("b"), File("a"));
  fs::create_symlink(File("a"), File("b"));
  Status s = CheckReadableFile(File("a"), "video");
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("loop of symbolic links"), std::string::npos) << s.message();
}

TEST_F(FilesTest, NamesADanglingSymlinkAndAMissingFile) {
  fs::create_symlink(File("nowhere"), File("link"));
  EXPECT_NE(CheckReadableFile(File("link"), "video").message().find("symbolic link to nothing"), std::string::npos);
  EXPECT_NE(CheckReadableFile(File("none"), "video").message().find("no such file"), std::string::npos);
}

TEST_F(FilesTest, RefusesAFileLargerThanTheLimit) {
  std::ofstream(File("big.json")) << std::string(2000, ' ');
  auto text = ReadTextFile(File("big.json"), "scene file", 1000);
  EXPECT_FALSE(text.ok());
}

}  // namespace
}  // namespace vidx
