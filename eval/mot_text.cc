// The MOTChallenge text format: parsing, reading and writing boxes, and the
// boxes of tracks (the functions of mot_metrics.h that are not metrics).
#include "eval/mot_metrics.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "core/strings.h"

namespace vidx {
namespace {

std::string FormatDouble(double x) { return FormatShortestDouble(x); }

std::string Trim(const std::string& s) {
  const char* space = " \t\r\n\v\f";
  const size_t begin = s.find_first_not_of(space);
  if (begin == std::string::npos) return "";
  return s.substr(begin, s.find_last_not_of(space) - begin + 1);
}

// Fields split at commas, or at whitespace when the line has no comma.
std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> fields;
  if (line.find(',') != std::string::npos) {
    std::stringstream stream(line);
    std::string field;
    while (std::getline(stream, field, ',')) fields.push_back(Trim(field));
    if (!line.empty() && line.back() == ',') fields.push_back("");
  } else {
    std::istringstream stream(line);
    std::string field;
    while (stream >> field) fields.push_back(field);
  }
  return fields;
}

bool ParseNumber(const std::string& s, double& value) {
  if (s.empty()) return false;
  errno = 0;
  char* end = nullptr;
  value = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && errno != ERANGE && std::isfinite(value);
}

bool ParseInteger(const std::string& s, int64_t& value) {
  double x = 0;
  // 2^53: beyond it doubles no longer hold every integer.
  if (!ParseNumber(s, x) || x != std::floor(x) || std::abs(x) > 9007199254740992.0) return false;
  value = static_cast<int64_t>(x);
  return true;
}

}  // namespace

StatusOr<std::vector<MotBox>> ParseMotText(const std::string& text, const std::string& source) {
  std::vector<MotBox> boxes;
  std::map<std::pair<int64_t, int64_t>, int64_t> line_of;  // (frame, id) -> line.
  std::istringstream stream(text);
  std::string line;
  int64_t line_number = 0;
  while (std::getline(stream, line)) {
    ++line_number;
    if (Trim(line).empty()) continue;
    auto error = [&](const std::string& what) {
      return Status::Corrupt(source + ":" + std::to_string(line_number) + ": " + what);
    };
    const std::vector<std::string> fields = SplitFields(line);
    if (fields.size() < 6) {
      return error("expected at least 6 fields frame,id,left,top,width,height, got " + std::to_string(fields.size()));
    }
    MotBox box;
    if (!ParseInteger(fields[0], box.frame)) return error("frame '" + fields[0] + "' is not an integer");
    if (box.frame < 1) return error("frame " + fields[0] + " is not >= 1 (frames are 1-based)");
    if (!ParseInteger(fields[1], box.id)) return error("id '" + fields[1] + "' is not an integer");
    double values[4];
    const char* names[4] = {"left", "top", "width", "height"};
    for (int i = 0; i < 4; ++i) {
      if (!ParseNumber(fields[2 + i], values[i])) {
        return error(std::string(names[i]) + " '" + fields[2 + i] + "' is not a finite number");
      }
    }
    if (values[2] < 0 || values[3] < 0) {
      return error("width and height must be >= 0, got " + fields[4] + " x " + fields[5]);
    }
    box.box = BoxPx{values[0], values[1], values[2], values[3]};
    if (fields.size() >= 7 && !ParseNumber(fields[6], box.confidence)) {
      return error("confidence '" + fields[6] + "' is not a finite number");
    }
    const auto [it, inserted] = line_of.emplace(std::make_pair(box.frame, box.id), line_number);
    if (!inserted) {
      return error("id " + fields[1] + " occurs twice in frame " + fields[0] + " (also line " +
                   std::to_string(it->second) + ")");
    }
    boxes.push_back(box);
  }
  return boxes;
}

StatusOr<std::vector<MotBox>> ReadMotFile(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return Status::IoError("cannot open MOT file " + path);
  std::ostringstream content;
  content << file.rdbuf();
  if (file.bad()) return Status::IoError("cannot read MOT file " + path);
  return ParseMotText(content.str(), path);
}

std::string FormatMotText(const std::vector<MotBox>& boxes) {
  std::string out;
  for (const MotBox& b : boxes) {
    out += std::to_string(b.frame) + "," + std::to_string(b.id) + "," + FormatDouble(b.box.x) + "," +
           FormatDouble(b.box.y) + "," + FormatDouble(b.box.w) + "," + FormatDouble(b.box.h) + "," +
           FormatDouble(b.confidence) + ",-1,-1,-1\n";
  }
  return out;
}

std::vector<MotBox> MotBoxesFromTracks(const std::vector<Track>& tracks) {
  std::vector<MotBox> boxes;
  for (const Track& track : tracks) {
    for (const TrackPoint& point : track.points) {
      boxes.push_back(MotBox{point.frame_index + 1, track.local_id, point.box, 1.0});
    }
  }
  return boxes;
}

}  // namespace vidx
