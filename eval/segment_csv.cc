#include "eval/segment_csv.h"

#include <sstream>
#include <stdexcept>

#include "core/files.h"

namespace vidx {

namespace {
// Beyond any video (about 1,000 years at 30 fps); keeps frame arithmetic in
// int64_t range.
constexpr int64_t kMaxSegmentFrame = 1000000000000;
}  // namespace

StatusOr<std::vector<ActionSegment>> ParseSegmentCsv(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  if (line.rfind("track,label,start_frame,end_frame", 0) != 0) {
    return Status::Corrupt(source + ":1: expected the header track,label,start_frame,end_frame[,start_ms,end_ms]");
  }
  std::vector<ActionSegment> out;
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty() || line == "\r") continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    ActionSegment seg;
    try {
      if (cells.size() < 4) throw std::invalid_argument("fields");
      seg.track_local_id = std::stoll(cells[0]);
      seg.label = cells[1];
      seg.start_frame = std::stoll(cells[2]);
      seg.end_frame = std::stoll(cells[3]);
      if (cells.size() >= 6) {
        seg.start_ms = std::stod(cells[4]);
        seg.end_ms = std::stod(cells[5]);
      }
    } catch (const std::exception&) {
      return Status::Corrupt(source + ":" + std::to_string(n) + ": expected track,label,start_frame,end_frame,...");
    }
    if (seg.label.empty() || seg.end_frame < seg.start_frame) {
      return Status::Corrupt(source + ":" + std::to_string(n) + ": empty label or end_frame before start_frame");
    }
    if (seg.start_frame < 0 || seg.end_frame > kMaxSegmentFrame) {
      return Status::Corrupt(source + ":" + std::to_string(n) + ": frames must be in 0.." +
                             std::to_string(kMaxSegmentFrame));
    }
    out.push_back(seg);
  }
  return out;
}

StatusOr<std::vector<ActionSegment>> ReadSegmentCsv(const std::string& path) {
  VIDX_ASSIGN_OR_RETURN(const std::string text, ReadTextFile(path, "ground-truth segments file"));
  return ParseSegmentCsv(text, path);
}

}  // namespace vidx
