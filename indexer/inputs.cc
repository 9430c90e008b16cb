#include "indexer/inputs.h"

#include <glob.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include "core/check.h"
#include "core/files.h"
#include "core/fnv1a.h"
#include "core/options.h"
#include "indexer/video_source.h"

namespace vidx {
namespace {

namespace fs = std::filesystem;

bool HasGlobCharacters(const std::string& s) { return s.find_first_of("*?[") != std::string::npos; }

std::string Normalise(const fs::path& p) {
  std::error_code ec;
  fs::path abs = fs::absolute(p, ec);
  if (ec) abs = p;
  return abs.lexically_normal().string();
}

void AddPath(const std::string& given, const fs::path& path, std::vector<InputFile>* out) {
  std::error_code ec;
  struct stat st {};
  struct stat link {};
  if (stat(path.c_str(), &st) != 0 && errno == ENOENT && lstat(path.c_str(), &link) != 0) {
    out->push_back({"", given, "no such file or folder: " + given});
    return;
  }
  // Anything else that exists (a link loop, a file vidx may not read, a FIFO)
  // is kept: StatFile says why it cannot be indexed, and the index records it.
  if (fs::is_directory(path, ec)) {
    std::vector<std::string> found;
    for (auto it = fs::recursive_directory_iterator(path, fs::directory_options::skip_permission_denied, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
      if (it->is_regular_file(ec) && HasVideoExtension(it->path().string())) found.push_back(Normalise(it->path()));
    }
    if (ec) {
      out->push_back({"", given, "cannot list folder " + given + ": " + ec.message()});
      return;
    }
    std::sort(found.begin(), found.end());
    if (found.empty()) out->push_back({"", given, "no video files (by extension) in folder " + given});
    for (const std::string& f : found) out->push_back({f, given, ""});
    return;
  }
  out->push_back({Normalise(path), given, ""});
}

void AddArgument(const std::string& given, const fs::path& base, std::vector<InputFile>* out) {
  fs::path p(given);
  if (p.is_relative() && !base.empty()) p = base / p;
  if (HasGlobCharacters(given) && !fs::exists(p)) {
    glob_t g{};
    const int rc = glob(p.string().c_str(), 0, nullptr, &g);
    if (rc != 0 || g.gl_pathc == 0) {
      out->push_back({"", given, "no file matches the pattern " + given});
    } else {
      for (size_t i = 0; i < g.gl_pathc; ++i) AddPath(g.gl_pathv[i], g.gl_pathv[i], out);
    }
    globfree(&g);
    return;
  }
  AddPath(given, p, out);
}

}  // namespace

StatusOr<std::vector<InputFile>> ExpandInputs(const std::vector<std::string>& args,
                                              const std::vector<std::string>& manifests) {
  std::vector<InputFile> expanded;
  for (const std::string& a : args) AddArgument(a, {}, &expanded);
  for (const std::string& m : manifests) {
    std::ifstream in(m);
    if (!in) return Status::NotFound("cannot read manifest " + m);
    const fs::path base = fs::absolute(m).parent_path();
    std::string line;
    int line_number = 0;
    while (std::getline(in, line)) {
      ++line_number;
      // Trim spaces and a Windows line end.
      const size_t begin = line.find_first_not_of(" \t\r");
      if (begin == std::string::npos) continue;
      const size_t end = line.find_last_not_of(" \t\r");
      line = line.substr(begin, end - begin + 1);
      if (line[0] == '#') continue;
      const size_t before = expanded.size();
      AddArgument(line, base, &expanded);
      for (size_t i = before; i < expanded.size(); ++i) {
        if (!expanded[i].error.empty()) expanded[i].error += " (" + m + ":" + std::to_string(line_number) + ")";
      }
    }
  }
  std::vector<InputFile> unique;
  std::set<std::string> seen;
  for (InputFile& f : expanded) {
    if (!f.error.empty() || seen.insert(f.path).second) unique.push_back(std::move(f));
  }
  return unique;
}

namespace {

bool ParseInt(const std::string& text, int* value) {
  if (text.empty()) return false;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), *value);
  return ec == std::errc() && end == text.data() + text.size();
}

}  // namespace

Status ShardSpec::Validate() const { return ValidateRanges(*this, "shard."); }

StatusOr<ShardSpec> ParseShard(const std::string& text) {
  const size_t slash = text.find('/');
  ShardSpec shard;
  if (slash == std::string::npos || !ParseInt(text.substr(0, slash), &shard.index) ||
      !ParseInt(text.substr(slash + 1), &shard.count)) {
    return Status::InvalidArgument("--shard must be K/N (part K of N, 0 <= K < N), got '" + text + "'");
  }
  if (shard.count < 1 || shard.count > kMaxShards || shard.index < 0 || shard.index >= shard.count) {
    return Status::InvalidArgument("--shard K/N needs 0 <= K < N <= " + std::to_string(kMaxShards) + ", got '" + text +
                                   "'");
  }
  return shard;
}

std::vector<int> AssignShards(const std::vector<InputFile>& files, const std::vector<std::optional<int64_t>>& sizes,
                              int count) {
  VIDX_CHECK(sizes.size() == files.size()) << "one size per file";
  VIDX_CHECK(count >= 1) << "at least one shard";
  std::vector<int> part(files.size(), 0);
  std::vector<uint64_t> hash(files.size());
  std::vector<size_t> sized;
  for (size_t i = 0; i < files.size(); ++i) {
    hash[i] = Fnv1a(files[i].path.empty() ? files[i].given : files[i].path);
    if (sizes[i]) {
      sized.push_back(i);
    } else {
      part[i] = static_cast<int>(hash[i] % static_cast<uint64_t>(count));
    }
  }
  // Largest first to the least loaded part (LPT): within 4/3 of the best
  // balance, and deterministic given the list and the sizes.
  std::sort(sized.begin(), sized.end(), [&](size_t a, size_t b) {
    if (*sizes[a] != *sizes[b]) return *sizes[a] > *sizes[b];
    if (hash[a] != hash[b]) return hash[a] < hash[b];
    return files[a].path < files[b].path;
  });
  std::vector<int64_t> load(count, 0);
  for (size_t i : sized) {
    const int least = static_cast<int>(std::min_element(load.begin(), load.end()) - load.begin());
    part[i] = least;
    load[least] += std::max<int64_t>(*sizes[i], 1);
  }
  return part;
}

std::vector<InputFile> SelectShard(const std::vector<InputFile>& files, const ShardSpec& shard) {
  if (!shard.active()) return files;
  std::vector<std::optional<int64_t>> sizes(files.size());
  for (size_t i = 0; i < files.size(); ++i) {
    struct stat st {};
    if (files[i].error.empty() && stat(files[i].path.c_str(), &st) == 0 && S_ISREG(st.st_mode)) {
      sizes[i] = static_cast<int64_t>(st.st_size);
    }
  }
  const std::vector<int> part = AssignShards(files, sizes, shard.count);
  std::vector<InputFile> mine;
  for (size_t i = 0; i < files.size(); ++i) {
    if (part[i] == shard.index) mine.push_back(files[i]);
  }
  return mine;
}

StatusOr<FileStat> StatFile(const std::string& path) {
  // Refuses FIFOs and devices before anything opens them: a FIFO blocks until
  // a writer comes, a device never ends.
  VIDX_RETURN_IF_ERROR(CheckReadableFile(path, "video"));
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) return Status::NotFound("cannot read video " + path + ": " + ErrnoText(errno));
  FileStat fstat;
  fstat.size_bytes = st.st_size;
  fstat.mtime_ns = static_cast<int64_t>(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec;
  return fstat;
}

StatusOr<std::string> FingerprintFile(const std::string& path) {
  constexpr int64_t kSample = 256 * 1024;
  VIDX_ASSIGN_OR_RETURN(FileStat st, StatFile(path));
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return Status::IoError("cannot read " + path + ": " + ErrnoText(errno));
  uint64_t h = Fnv1aBytes(&st.size_bytes, sizeof(st.size_bytes));
  std::vector<unsigned char> buffer(kSample);
  for (int64_t offset : {int64_t{0}, std::max<int64_t>(0, st.size_bytes / 2 - kSample / 2),
                         std::max<int64_t>(0, st.size_bytes - kSample)}) {
    if (std::fseek(f, static_cast<long>(offset), SEEK_SET) != 0) break;
    const size_t n = std::fread(buffer.data(), 1, buffer.size(), f);
    h = Fnv1aBytes(buffer.data(), n, h);
  }
  std::fclose(f);
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016llx", static_cast<unsigned long long>(h));
  return std::string(hex);
}

}  // namespace vidx
