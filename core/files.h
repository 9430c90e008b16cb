// Reading input files safely: refuse what is not a regular file (a FIFO would
// block forever, a device never ends) before opening it, and say why a file
// cannot be read (no such file, a symbolic-link loop, permission denied).
#pragma once

#include <cstdint>
#include <string>

#include "core/limits.h"
#include "core/status.h"

namespace vidx {

// Ok if `path` (following symbolic links) is a regular file this process may
// read. Else NotFound (missing, dangling link), IoError (permission, a loop of
// links, another OS error) or InvalidArgument (a directory, FIFO, device,
// socket), each naming `what` (e.g. "camera file") and the path.
Status CheckReadableFile(const std::string& path, const std::string& what);

// The text of a regular file of at most `max_bytes`, after CheckReadableFile.
StatusOr<std::string> ReadTextFile(const std::string& path, const std::string& what,
                                   int64_t max_bytes = kMaxTextFileBytes);

// The reason of an errno value in words ("permission denied").
std::string ErrnoText(int error);

}  // namespace vidx
