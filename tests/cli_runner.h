// Helpers for the integration tests: run `vidx` in-process or as a child
// process, temporary folders, and the real data's location.
#pragma once

#include <string>
#include <vector>

#include "testing/temp_dir.h"  // TempDir, for the tests that include this.

namespace vidx::testing {

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

// Runs `vidx ARGS...` in this process with captured streams.
CliResult RunVidx(const std::vector<std::string>& args);

// The vidx executable of this build.
std::string VidxBinary();

// Starts `vidx ARGS...` as a child process with its output discarded;
// returns its pid (waitpid it).
int SpawnVidx(const std::vector<std::string>& args);

// Path of a file under ../shared/data, or "" if it is not there.
std::string SharedData(const std::string& relative);

// The real data composite scenes are rendered from (synth/composite_scene.h):
// the mocap-bandai takes, and PETS09 S2L1's vtest.avi (the background plate)
// with its calibration. A path is "" when it is not here.
struct CompositeSceneData {
  std::string mocap;
  std::string vtest;
  std::string camera;
  bool found() const { return !mocap.empty() && !vtest.empty() && !camera.empty(); }
};
CompositeSceneData FindCompositeSceneData();
// Why a test skips when !found().
inline constexpr const char* kCompositeSceneDataMissing =
    "needs ../shared/data/mocap-bandai and pets09-s2l1 (vtest.avi, calibration)";

// Copies the first `bytes` of `from` to `to`.
void CopyPrefix(const std::string& from, const std::string& to, long long bytes);

}  // namespace vidx::testing
