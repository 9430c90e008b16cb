#include "formats/kw18.h"

#include <algorithm>
#include <map>
#include <sstream>

#include "core/strings.h"
#include "formats/xml.h"

namespace vidx {

StatusOr<std::string> FormatKw18(const VideoAnnotation& a) {
  VIDX_RETURN_IF_ERROR(ValidateAnnotation(a, "the annotation"));
  std::ostringstream out;
  out << "# 1:Track-id 2:Track-length 3:Frame-number 4-5:Tracking-plane-loc(x,y) 6-7:velocity(x,y) "
         "8-9:Image-loc(x,y) 10-13:Img-bbox(TL_x,TL_y,BR_x,BR_y) 14:Area 15-17:World-loc(x,y,z) 18:timestamp "
         "19:confidence\n";
  auto num = [](double v) { return FormatShortestDouble(v); };
  for (const Track& t : a.tracks) {
    for (const TrackPoint& p : t.points) {
      const bool world = p.world_x_m && p.world_y_m;
      const double foot_x = p.box.CenterX(), foot_y = p.box.Bottom();
      out << t.local_id << ' ' << t.points.size() << ' ' << p.frame_index << ' ' << num(world ? *p.world_x_m : foot_x)
          << ' ' << num(world ? *p.world_y_m : foot_y) << ' ' << num(p.velocity_x) << ' ' << num(p.velocity_y) << ' '
          << num(foot_x) << ' ' << num(foot_y) << ' ' << num(p.box.x) << ' ' << num(p.box.y) << ' '
          << num(p.box.x + p.box.w) << ' ' << num(p.box.y + p.box.h) << ' ' << num(p.box.Area()) << ' '
          << (world ? num(*p.world_x_m) : "0") << ' ' << (world ? num(*p.world_y_m) : "0") << " 0 "
          << num(p.timestamp_ms / 1000.0) << ' ' << num(p.covered_fraction) << '\n';
    }
  }
  return out.str();
}

StatusOr<VideoAnnotation> ParseKw18(const std::string& text, const std::string& source) {
  std::map<int64_t, std::vector<TrackPoint>> by_id;
  std::istringstream in(text);
  std::string line;
  int64_t boxes = 0;
  for (int64_t n = 1; std::getline(in, line); ++n) {
    const size_t begin = line.find_first_not_of(" \t\r");
    if (begin == std::string::npos || line[begin] == '#') continue;
    const std::string where = source + ":" + std::to_string(n);
    std::vector<std::string> f;
    std::istringstream fields(line);
    for (std::string field; fields >> field && f.size() < 64;) f.push_back(field);
    if (f.size() < 13) {
      return Status::Corrupt(where + ": a KW18 line has 18 or 19 fields (at least 13: id, length, frame, ..., box)");
    }
    if (++boxes > kMaxAnnotationBoxes) {
      return Status::Corrupt(where + ": more than " + std::to_string(kMaxAnnotationBoxes) + " boxes");
    }
    VIDX_ASSIGN_OR_RETURN(int64_t id, ParseXmlInteger(f[0], 0, kMaxAnnotationTracks * 1000, where + ": track id"));
    TrackPoint p;
    VIDX_ASSIGN_OR_RETURN(p.frame_index, ParseXmlInteger(f[2], 0, kMaxAnnotationFrame - 1, where + ": frame"));
    double c[4];
    for (int i = 0; i < 4; ++i) {
      VIDX_ASSIGN_OR_RETURN(c[i], ParseXmlNumber(f[9 + i], where + ": box"));
    }
    if (!(c[2] > c[0]) || !(c[3] > c[1])) return Status::Corrupt(where + ": box needs BR_x > TL_x and BR_y > TL_y");
    p.box = BoxPx{c[0], c[1], c[2] - c[0], c[3] - c[1]};
    if (f.size() >= 18) {
      VIDX_ASSIGN_OR_RETURN(double seconds, ParseXmlNumber(f[17], where + ": timestamp"));
      p.timestamp_ms = seconds * 1000.0;
    }
    if (by_id.count(id) == 0 && static_cast<int64_t>(by_id.size()) >= kMaxAnnotationTracks) {
      return Status::Corrupt(where + ": more than " + std::to_string(kMaxAnnotationTracks) + " tracks");
    }
    by_id[id].push_back(p);
  }
  VideoAnnotation a;
  const int64_t shift = by_id.count(0) ? 1 : 0;
  for (auto& [id, points] : by_id) {
    std::stable_sort(points.begin(), points.end(),
                     [](const TrackPoint& x, const TrackPoint& y) { return x.frame_index < y.frame_index; });
    for (size_t i = 1; i < points.size(); ++i) {
      if (points[i].frame_index == points[i - 1].frame_index) {
        return Status::Corrupt(source + ": track " + std::to_string(id) + " has two boxes at frame " +
                               std::to_string(points[i].frame_index));
      }
    }
    Track t;
    t.local_id = id + shift;
    t.kind = kTrackKindPedestrian;
    t.points = std::move(points);
    a.tracks.push_back(std::move(t));
  }
  VIDX_RETURN_IF_ERROR(ValidateAnnotation(a, source));
  return a;
}

}  // namespace vidx
