#include "cli/output.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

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

Status WriteFileAtomically(const std::string& path, const std::function<Status(std::ostream&)>& write) {
  const std::string tmp = path + ".partial";
  {
    std::ofstream file(tmp, std::ios::binary);
    if (!file) return Status::IoError("cannot write " + path);
    Status s = write(file);
    file.close();
    if (!s.ok() || !file) {
      std::remove(tmp.c_str());
      return s.ok() ? Status::IoError("writing " + path + " failed (disk full?)") : s;
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    return Status::IoError("cannot write " + path);
  }
  return Status::Ok();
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
    std::snprintf(buffer, sizeof(buffer), "%d h %02d min", static_cast<int>(s / 3600),
                  (static_cast<int>(s) / 60) % 60);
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
