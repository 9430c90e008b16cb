#include "testing/temp_dir.h"

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <system_error>

namespace vidx::testing {

namespace fs = std::filesystem;

TempDir::TempDir(const std::string& tag) {
  static std::atomic<int> counter{0};
  path_ =
      (fs::temp_directory_path() / ("vidx_" + tag + "_" + std::to_string(getpid()) + "_" + std::to_string(counter++)))
          .string();
  fs::remove_all(path_);
  fs::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

}  // namespace vidx::testing
