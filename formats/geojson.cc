#include "formats/geojson.h"

#include <cmath>
#include <map>

#include "core/json.h"

namespace vidx {
namespace {

using nlohmann::json;

bool HasGround(const Track& t) {
  for (const TrackPoint& p : t.points) {
    if (!p.world_x_m || !p.world_y_m) return false;
  }
  return !t.points.empty();
}

json Feature(const Track& t, const std::vector<const ActionSegment*>& segments, const std::string& camera) {
  const bool ground = HasGround(t);
  json coordinates = json::array(), frames = json::array(), times = json::array(), boxes = json::array(),
       velocity = json::array();
  for (const TrackPoint& p : t.points) {
    coordinates.push_back(ground ? json::array({*p.world_x_m, *p.world_y_m})
                                 : json::array({p.box.CenterX(), p.box.Bottom()}));
    frames.push_back(p.frame_index);
    times.push_back(p.timestamp_ms);
    boxes.push_back({p.box.x, p.box.y, p.box.w, p.box.h});
    velocity.push_back({p.velocity_x, p.velocity_y});
  }
  json segs = json::array();
  for (const ActionSegment* s : segments) {
    segs.push_back({{"label", s->label},
                    {"start_frame", s->start_frame},
                    {"end_frame", s->end_frame},
                    {"start_ms", s->start_ms},
                    {"end_ms", s->end_ms},
                    {"score", s->score}});
  }
  json geometry = t.points.size() == 1 ? json{{"type", "Point"}, {"coordinates", coordinates[0]}}
                                       : json{{"type", "LineString"}, {"coordinates", coordinates}};
  return {{"type", "Feature"},
          {"id", t.local_id},
          {"geometry", geometry},
          {"properties",
           {{"track", t.local_id},
            {"kind", t.kind},
            {"coordinates", ground ? "ground_m" : "image_px"},
            {"camera", ground ? camera : "none"},
            {"frames", frames},
            {"times_ms", times},
            {"boxes", boxes},
            {"velocity", velocity},
            {"segments", segs}}}};
}

}  // namespace

StatusOr<std::string> FormatGeoJsonTrajectories(const VideoAnnotation& a) {
  VIDX_RETURN_IF_ERROR(ValidateAnnotation(a, "the annotation"));
  std::map<int64_t, std::vector<const ActionSegment*>> by_track;
  for (const ActionSegment& s : a.segments) by_track[s.track_local_id].push_back(&s);
  const std::string camera = a.camera.empty() ? "none" : a.camera;
  json features = json::array();
  for (const Track& t : a.tracks) features.push_back(Feature(t, by_track[t.local_id], camera));
  json collection = {{"type", "FeatureCollection"},
                     {"vidx",
                      {{"video", a.video},
                       {"width", a.width},
                       {"height", a.height},
                       {"fps", a.fps},
                       {"frame_count", a.frame_count},
                       {"camera", camera},
                       {"coordinates",
                        "per feature: ground_m (metres on the camera's ground plane, x and y) or image_px "
                        "(video pixels, x right, y down: the boxes' bottom centres)"}}},
                     {"features", features}};
  return collection.dump() + "\n";
}

namespace {

StatusOr<double> Number(const json& j, const std::string& where) {
  if (!j.is_number()) return Status::Corrupt(where + " is not a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) return Status::Corrupt(where + " is not finite");
  return v;
}

StatusOr<int64_t> Integer(const json& j, int64_t lo, int64_t hi, const std::string& where) {
  if (!j.is_number_integer()) return Status::Corrupt(where + " is not an integer");
  const int64_t v = j.is_number_unsigned() && j.get<uint64_t>() > uint64_t(hi) ? hi + 1 : j.get<int64_t>();
  if (v < lo || v > hi) return Status::Corrupt(where + " is out of range");
  return v;
}

const json& Member(const json& j, const char* name) {
  static const json kNull;
  if (!j.is_object()) return kNull;
  auto it = j.find(name);
  return it == j.end() ? kNull : *it;
}

StatusOr<std::vector<double>> NumberList(const json& j, size_t n, const std::string& where) {
  if (!j.is_array() || j.size() != n)
    return Status::Corrupt(where + " must be a list of " + std::to_string(n) + " numbers");
  std::vector<double> out;
  for (size_t i = 0; i < n; ++i) {
    VIDX_ASSIGN_OR_RETURN(double v, Number(j[i], where));
    out.push_back(v);
  }
  return out;
}

Status ReadSegments(const json& segs, int64_t track, const std::string& where, VideoAnnotation* a) {
  if (segs.is_null()) return Status::Ok();
  if (!segs.is_array()) return Status::Corrupt(where + ": segments must be a list");
  for (const json& s : segs) {
    ActionSegment seg;
    seg.track_local_id = track;
    const json& label = Member(s, "label");
    if (!label.is_string()) return Status::Corrupt(where + ": a segment needs a label");
    seg.label = label.get<std::string>();
    VIDX_ASSIGN_OR_RETURN(seg.start_frame,
                          Integer(Member(s, "start_frame"), 0, kMaxAnnotationFrame, where + ": start_frame"));
    VIDX_ASSIGN_OR_RETURN(seg.end_frame,
                          Integer(Member(s, "end_frame"), 0, kMaxAnnotationFrame, where + ": end_frame"));
    if (!Member(s, "start_ms").is_null()) {
      VIDX_ASSIGN_OR_RETURN(seg.start_ms, Number(Member(s, "start_ms"), where + ": start_ms"));
    }
    if (!Member(s, "end_ms").is_null()) {
      VIDX_ASSIGN_OR_RETURN(seg.end_ms, Number(Member(s, "end_ms"), where + ": end_ms"));
    }
    if (!Member(s, "score").is_null()) {
      VIDX_ASSIGN_OR_RETURN(seg.score, Number(Member(s, "score"), where + ": score"));
    }
    a->segments.push_back(seg);
  }
  return Status::Ok();
}

// One feature's track: frames, boxes and times from the properties, ground
// positions from the geometry when its coordinates are ground_m.
StatusOr<Track> ReadFeature(const json& f, const std::string& where, int64_t* total_boxes, VideoAnnotation* a) {
  const json& props = Member(f, "properties");
  Track t;
  VIDX_ASSIGN_OR_RETURN(t.local_id, Integer(Member(props, "track"), 1, kMaxAnnotationTracks * 1000, where + ": track"));
  if (Member(props, "kind").is_string()) t.kind = Member(props, "kind").get<std::string>();
  const json& frames = Member(props, "frames");
  const json& boxes = Member(props, "boxes");
  const json& times = Member(props, "times_ms");
  if (!frames.is_array() || !boxes.is_array() || boxes.size() != frames.size() ||
      (!times.is_null() && (!times.is_array() || times.size() != frames.size()))) {
    return Status::Corrupt(where + ": properties need lists frames and boxes (and times_ms) of one length");
  }
  *total_boxes += static_cast<int64_t>(frames.size());
  if (*total_boxes > kMaxAnnotationBoxes) return Status::Corrupt(where + ": more than the limit of boxes");
  const bool ground = Member(props, "coordinates") == "ground_m";
  const json& geometry = Member(f, "geometry");
  const json& coords = Member(geometry, "coordinates");
  const bool point = Member(geometry, "type") == "Point";
  if (ground && (point ? frames.size() != 1 : (!coords.is_array() || coords.size() != frames.size()))) {
    return Status::Corrupt(where + ": its ground_m geometry needs one position per frame");
  }
  const json& velocity = Member(props, "velocity");
  const bool has_velocity = velocity.is_array() && velocity.size() == frames.size();
  for (size_t i = 0; i < frames.size(); ++i) {
    TrackPoint p;
    VIDX_ASSIGN_OR_RETURN(p.frame_index, Integer(frames[i], 0, kMaxAnnotationFrame - 1, where + ": a frame"));
    VIDX_ASSIGN_OR_RETURN(auto box, NumberList(boxes[i], 4, where + ": a box"));
    p.box = BoxPx{box[0], box[1], box[2], box[3]};
    if (!times.is_null()) {
      VIDX_ASSIGN_OR_RETURN(p.timestamp_ms, Number(times[i], where + ": a time"));
    }
    if (has_velocity) {
      VIDX_ASSIGN_OR_RETURN(auto v, NumberList(velocity[i], 2, where + ": a velocity"));
      p.velocity_x = v[0];
      p.velocity_y = v[1];
    }
    if (ground) {
      VIDX_ASSIGN_OR_RETURN(auto xy, NumberList(point ? coords : coords[i], 2, where + ": a ground position"));
      p.world_x_m = xy[0];
      p.world_y_m = xy[1];
    }
    t.points.push_back(p);
  }
  const json& camera = Member(props, "camera");
  if (ground && camera.is_string() && camera != "none") a->camera = camera.get<std::string>();
  VIDX_RETURN_IF_ERROR(ReadSegments(Member(props, "segments"), t.local_id, where, a));
  return t;
}

}  // namespace

StatusOr<VideoAnnotation> ParseGeoJsonTrajectories(const std::string& text, const std::string& source) {
  VIDX_ASSIGN_OR_RETURN(const json doc, ParseJsonText(text, source));
  if (Member(doc, "type") != "FeatureCollection" || !Member(doc, "features").is_array()) {
    return Status::Corrupt(source + ": not a GeoJSON FeatureCollection with a list of features");
  }
  VideoAnnotation a;
  const json& meta = Member(doc, "vidx");
  if (Member(meta, "video").is_string()) a.video = Member(meta, "video").get<std::string>();
  if (!Member(meta, "width").is_null()) {
    VIDX_ASSIGN_OR_RETURN(int64_t w, Integer(Member(meta, "width"), 0, 1 << 20, source + ": width"));
    VIDX_ASSIGN_OR_RETURN(int64_t h, Integer(Member(meta, "height"), 0, 1 << 20, source + ": height"));
    a.width = static_cast<int>(w);
    a.height = static_cast<int>(h);
  }
  if (!Member(meta, "fps").is_null()) {
    VIDX_ASSIGN_OR_RETURN(a.fps, Number(Member(meta, "fps"), source + ": fps"));
  }
  if (!Member(meta, "frame_count").is_null()) {
    VIDX_ASSIGN_OR_RETURN(a.frame_count,
                          Integer(Member(meta, "frame_count"), 0, kMaxAnnotationFrame, source + ": frame_count"));
  }
  const json& features = Member(doc, "features");
  if (static_cast<int64_t>(features.size()) > kMaxAnnotationTracks) {
    return Status::Corrupt(source + ": more than " + std::to_string(kMaxAnnotationTracks) + " features");
  }
  int64_t total_boxes = 0;
  for (size_t i = 0; i < features.size(); ++i) {
    VIDX_ASSIGN_OR_RETURN(Track t,
                          ReadFeature(features[i], source + ": feature " + std::to_string(i + 1), &total_boxes, &a));
    a.tracks.push_back(std::move(t));
  }
  VIDX_RETURN_IF_ERROR(ValidateAnnotation(a, source));
  return a;
}

}  // namespace vidx
