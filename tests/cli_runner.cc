#include "tests/cli_runner.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli/cli.h"

namespace vidx::testing {

namespace fs = std::filesystem;

CliResult RunVidx(const std::vector<std::string>& args) {
  std::ostringstream out;
  std::ostringstream err;
  CliContext ctx{out, err, false};
  CliResult r;
  r.exit_code = RunCli(args, ctx);
  r.out = out.str();
  r.err = err.str();
  return r;
}

std::string VidxBinary() { return std::string(VIDX_BINARY_DIR) + "/cli/vidx"; }

std::string SharedData(const std::string& relative) {
  const std::string p = std::string(VIDX_SHARED_DATA_DIR) + "/" + relative;
  return fs::exists(p) ? p : "";
}

CompositeSceneData FindCompositeSceneData() {
  return {SharedData("mocap-bandai"), SharedData("pets09-s2l1/vtest.avi"),
          SharedData("pets09-s2l1/calibration/View_001.xml")};
}

void CopyPrefix(const std::string& from, const std::string& to, long long bytes) {
  std::ifstream in(from, std::ios::binary);
  std::ofstream out(to, std::ios::binary);
  std::vector<char> buffer(1 << 16);
  while (bytes > 0 && in) {
    in.read(buffer.data(), std::min<long long>(bytes, buffer.size()));
    out.write(buffer.data(), in.gcount());
    bytes -= in.gcount();
  }
}

int SpawnVidx(const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    std::string binary = VidxBinary();
    argv.push_back(binary.data());
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    // Keep the child's output out of the test log.
    if (!freopen("/dev/null", "w", stdout) || !freopen("/dev/null", "w", stderr)) _exit(126);
    execv(binary.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

}  // namespace vidx::testing
