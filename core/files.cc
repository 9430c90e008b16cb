#include "core/files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstring>

namespace vidx {
namespace {

const char* FileKind(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

}  // namespace

std::string ErrnoText(int error) {
  switch (error) {
    case ENOENT:
      return "no such file";
    case ELOOP:
      return "a loop of symbolic links";
    case EACCES:
      return "permission denied";
    case ENOTDIR:
      return "a part of the path is not a folder";
    case ENAMETOOLONG:
      return "the name is too long";
    default: {
      std::string text = std::strerror(error);
      if (!text.empty()) text[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(text[0])));
      return text;
    }
  }
}

Status CheckReadableFile(const std::string& path, const std::string& what) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) {
    const int error = errno;
    const std::string message = "cannot read " + what + " " + path + ": " + ErrnoText(error);
    if (error == ENOENT) {
      struct stat link {};
      const bool dangling = lstat(path.c_str(), &link) == 0 && S_ISLNK(link.st_mode);
      return Status::NotFound(dangling ? "cannot read " + what + " " + path + ": a symbolic link to nothing" : message);
    }
    return Status::IoError(message);
  }
  if (!S_ISREG(st.st_mode)) {
    return Status::InvalidArgument("cannot read " + what + " " + path + ": it is " + FileKind(st.st_mode) +
                                   ", not a regular file");
  }
  if (access(path.c_str(), R_OK) != 0) {
    return Status::IoError("cannot read " + what + " " + path + ": " + ErrnoText(errno));
  }
  return Status::Ok();
}

StatusOr<std::string> ReadTextFile(const std::string& path, const std::string& what, int64_t max_bytes) {
  VIDX_RETURN_IF_ERROR(CheckReadableFile(path, what));
  // O_NONBLOCK: should the file have been swapped for a FIFO since the check,
  // open does not wait for a writer (the fstat below then refuses it).
  const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return Status::IoError("cannot read " + what + " " + path + ": " + ErrnoText(errno));
  struct stat st {};
  if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    close(fd);
    return Status::InvalidArgument("cannot read " + what + " " + path + ": not a regular file");
  }
  if (st.st_size > max_bytes) {
    close(fd);
    return Status::InvalidArgument(what + " " + path + " is larger than " + std::to_string(max_bytes >> 20) +
                                   " MB; this is not a " + what);
  }
  std::string text(static_cast<size_t>(st.st_size), '\0');
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = read(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int error = errno;
      close(fd);
      return Status::IoError("cannot read " + what + " " + path + ": " + ErrnoText(error));
    }
    if (n == 0) break;
    done += static_cast<size_t>(n);
  }
  close(fd);
  text.resize(done);
  return text;
}

}  // namespace vidx
