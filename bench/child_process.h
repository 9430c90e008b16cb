// Runs a program as a child process and measures its wall time and peak
// resident memory (the high-water mark of its own image, polled every 2 ms). For the benchmark's
// whole-command figures (memory is a property of the process, not of a call).
#pragma once

#include <string>
#include <vector>

namespace vidx_bench {

struct ChildRun {
  int exit_code = -1;  // -1: did not start or was killed.
  double wall_s = 0;
  double peak_mb = 0;  // Maximum resident set size, MB (2^20 bytes).
};

// Runs `argv` (argv[0] is the program's path), its output discarded.
ChildRun RunChild(const std::vector<std::string>& argv);

// Runs a shell command line (for ffmpeg); true when it exits with 0.
bool RunShell(const std::string& command);

}  // namespace vidx_bench
