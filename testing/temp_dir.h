// Test support shared by every folder's tests: a temporary folder per test.
#pragma once

#include <string>

namespace vidx::testing {

// A fresh, empty folder under the system's temporary directory, named after
// `tag`, the process and a counter; removed with everything in it at destruction.
class TempDir {
 public:
  explicit TempDir(const std::string& tag);
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }
  std::string File(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

}  // namespace vidx::testing
