#include "cli/output.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/files.h"

namespace vidx {

void Table::Print(std::ostream& out) const {
  std::vector<size_t> width(header_.size(), 0);
  auto measure = [&](const std::vector<std::string>& row) {
    for (size_t c = 0; c < row.size() && c < width.size(); ++c) width[c] = std::max(width[c], row[c].size());
  };
  measure(header_);
  for (const auto& row : rows_) measure(row);
  auto print = [&](const std::vector<std::string>& row) {
    std::string line;
    for (size_t c = 0; c < width.size(); ++c) {
      const std::string cell = c < row.size() ? row[c] : "";
      const std::string pad(width[c] - cell.size(), ' ');
      if (c) line += "  ";
      line += right_[c] ? pad + cell : (c + 1 == width.size() ? cell : cell + pad);
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out << line << "\n";
  };
  print(header_);
  for (const auto& row : rows_) print(row);
}

namespace {

bool SameFile(const struct stat& a, const std::string& path) {
  struct stat b {};
  return stat(path.c_str(), &b) == 0 && a.st_dev == b.st_dev && a.st_ino == b.st_ino;
}

// Why `st` (the target, links followed) may not be written, or "".
std::string ProtectedReason(const struct stat& st, const OutputPolicy& policy) {
  if (!policy.index_path.empty()) {
    for (const char* side : {"", "-wal", "-shm", "-journal"}) {
      if (SameFile(st, policy.index_path + side)) return "it is the index in use (" + policy.index_path + side + ")";
    }
  }
  for (const std::string& video : policy.source_videos) {
    if (SameFile(st, video)) return "it is a source video of the index (" + video + ")";
  }
  return "";
}

}  // namespace

StatusOr<OutputTarget> CheckOutputPath(const std::string& path, const OutputPolicy& policy) {
  namespace fs = std::filesystem;
  if (path.empty()) return Status::InvalidArgument("the output file name is empty");
  const std::string refuse = "will not write " + path + ": ";
  struct stat link {};
  if (lstat(path.c_str(), &link) != 0) {
    if (errno != ENOENT) return Status::IoError("cannot write " + path + ": " + ErrnoText(errno));
    std::error_code ec;
    const fs::path parent = fs::absolute(path, ec).parent_path();
    if (!fs::is_directory(parent, ec)) {
      return Status::NotFound("cannot write " + path + ": folder " + parent.string() + " does not exist");
    }
    return OutputTarget{path, false};
  }
  struct stat st = link;
  std::string resolved = path;
  if (S_ISLNK(link.st_mode)) {
    std::error_code ec;
    const fs::path target = fs::read_symlink(path, ec);
    if (!policy.force) {
      return Status::InvalidArgument(refuse + "it is a symbolic link" + (ec ? "" : " to " + target.string()) +
                                     "; pass --force to write to its target");
    }
    if (stat(path.c_str(), &st) != 0) {
      if (errno == ELOOP) return Status::InvalidArgument(refuse + "it is a loop of symbolic links");
      // A dangling link: the file it names is created.
      const fs::path to = target.is_absolute() ? target : fs::path(path).parent_path() / target;
      return CheckOutputPath(to.lexically_normal().string(), policy);
    }
    resolved = fs::canonical(path, ec).string();
    if (ec) return Status::IoError("cannot resolve the symbolic link " + path + ": " + ec.message());
  }
  if (S_ISDIR(st.st_mode)) return Status::InvalidArgument(refuse + "it is a directory; give a file name");
  const std::string reason = ProtectedReason(st, policy);
  if (!reason.empty()) return Status::InvalidArgument(refuse + reason + "; choose another name");
  if (!S_ISREG(st.st_mode)) {
    if (!policy.force) {
      return Status::InvalidArgument(refuse +
                                     "it is a device or FIFO, not a regular file; pass --force to "
                                     "write to it");
    }
    return OutputTarget{resolved, true};
  }
  if (!policy.force) return Status::InvalidArgument(refuse + "the file exists; pass --force to replace it");
  return OutputTarget{resolved, false};
}

StatusOr<std::string> CreateTempBeside(const std::string& path, const std::string& suffix) {
  std::string pattern = path + ".XXXXXX" + suffix;
  const int fd = mkstemps(pattern.data(), static_cast<int>(suffix.size()));
  if (fd < 0) return Status::IoError("cannot write " + path + ": " + ErrnoText(errno));
  struct stat existing {};
  mode_t mode = 0;
  if (stat(path.c_str(), &existing) == 0) {
    mode = existing.st_mode & 07777;
  } else {
    const mode_t mask = umask(0);
    umask(mask);
    mode = 0666 & ~mask;
  }
  fchmod(fd, mode);
  close(fd);
  return pattern;
}

Status ReplaceWithTemp(const std::string& tmp, const std::string& target) {
  if (std::rename(tmp.c_str(), target.c_str()) != 0) {
    const int error = errno;
    std::remove(tmp.c_str());
    return Status::IoError("cannot write " + target + ": " + ErrnoText(error));
  }
  return Status::Ok();
}

Status WriteFileAtomically(const OutputTarget& target, const std::function<Status(std::ostream&)>& write) {
  const std::string& path = target.path;
  std::string tmp = path;
  if (!target.in_place) {
    VIDX_ASSIGN_OR_RETURN(tmp, CreateTempBeside(path, ".partial"));
  }
  std::ofstream file(tmp, std::ios::binary | (target.in_place ? std::ios::out : std::ios::trunc | std::ios::out));
  if (!file) {
    if (!target.in_place) std::remove(tmp.c_str());
    return Status::IoError("cannot write " + path);
  }
  Status s = write(file);
  file.flush();
  const bool written = static_cast<bool>(file);
  file.close();
  if (!s.ok() || !written || !file) {
    if (!target.in_place) std::remove(tmp.c_str());
    return s.ok() ? Status::IoError("writing " + path + " failed (disk full?)") : s;
  }
  return target.in_place ? Status::Ok() : ReplaceWithTemp(tmp, path);
}

Status WriteFileAtomically(const OutputTarget& target, std::string_view bytes) {
  return WriteFileAtomically(target, [bytes](std::ostream& out) {
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return Status::Ok();
  });
}

void WriteCsvRow(std::ostream& out, const std::vector<std::string>& cells) {
  for (size_t i = 0; i < cells.size(); ++i) {
    if (i) out << ',';
    const std::string& c = cells[i];
    if (c.find_first_of(",\"\n\r") == std::string::npos) {
      out << c;
    } else {
      out << '"';
      for (char ch : c) {
        if (ch == '"') out << '"';
        out << ch;
      }
      out << '"';
    }
  }
  out << "\n";
}

std::string FormatHms(double ms) {
  if (ms < 0) ms = 0;
  const int64_t total = static_cast<int64_t>(std::llround(ms));
  const int64_t h = total / 3600000;
  const int64_t m = (total / 60000) % 60;
  const int64_t s = (total / 1000) % 60;
  const int64_t milli = total % 1000;
  char buffer[48];
  std::snprintf(buffer, sizeof(buffer), "%02lld:%02lld:%02lld.%03lld", static_cast<long long>(h),
                static_cast<long long>(m), static_cast<long long>(s), static_cast<long long>(milli));
  return buffer;
}

std::string FormatDuration(double ms) {
  char buffer[48];
  const double s = ms / 1000.0;
  if (s < 60) {
    std::snprintf(buffer, sizeof(buffer), "%.1f s", s);
  } else if (s < 3600) {
    std::snprintf(buffer, sizeof(buffer), "%d min %02d s", static_cast<int>(s / 60), static_cast<int>(s) % 60);
  } else {
    std::snprintf(buffer, sizeof(buffer), "%d h %02d min", static_cast<int>(s / 3600), (static_cast<int>(s) / 60) % 60);
  }
  return buffer;
}

std::string FormatBytes(int64_t bytes) {
  const char* units[] = {"B", "kB", "MB", "GB", "TB"};
  double v = static_cast<double>(bytes);
  int u = 0;
  while (v >= 1000 && u < 4) {
    v /= 1000;
    ++u;
  }
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), u == 0 ? "%.0f %s" : "%.1f %s", v, units[u]);
  return buffer;
}

std::string FormatFixed(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
  return buffer;
}

StatusOr<double> ParseTimeMs(const std::string& text) {
  auto bad = [&]() {
    return Status::InvalidArgument("bad time '" + text + "': use seconds (75.5), MM:SS or HH:MM:SS[.mmm]");
  };
  if (text.empty()) return bad();
  std::vector<std::string> parts;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, ':')) parts.push_back(part);
  if (parts.empty() || parts.size() > 3 || text.back() == ':') return bad();
  double total_s = 0;
  for (size_t i = 0; i < parts.size(); ++i) {
    const std::string& p = parts[i];
    if (p.empty()) return bad();
    size_t used = 0;
    double v = 0;
    try {
      v = std::stod(p, &used);
    } catch (const std::exception&) {
      return bad();
    }
    if (used != p.size() || !(v >= 0) || !std::isfinite(v)) return bad();
    const bool last = i + 1 == parts.size();
    if (!last && std::floor(v) != v) return bad();
    if (i > 0 && v >= 60) return bad();  // minutes and seconds fields below 60
    total_s = total_s * 60 + v;
  }
  return total_s * 1000.0;
}

std::string BaseName(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

}  // namespace vidx
