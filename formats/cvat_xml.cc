#include "formats/cvat_xml.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>

#include "core/strings.h"
#include "formats/xml.h"

namespace vidx {
namespace {

// ----------------------------------------------------------------- writing

// A track's segments as frame -> label lookups.
class TrackLabels {
 public:
  explicit TrackLabels(std::vector<const ActionSegment*> segments) : segments_(std::move(segments)) {
    std::sort(segments_.begin(), segments_.end(),
              [](const ActionSegment* a, const ActionSegment* b) { return a->start_frame < b->start_frame; });
  }
  std::string At(int64_t frame) const {
    auto it = std::upper_bound(segments_.begin(), segments_.end(), frame,
                               [](int64_t f, const ActionSegment* s) { return f < s->start_frame; });
    if (it == segments_.begin()) return kCvatNoAction;
    --it;
    return frame <= (*it)->end_frame ? (*it)->label : kCvatNoAction;
  }
  const std::vector<const ActionSegment*>& segments() const { return segments_; }

 private:
  std::vector<const ActionSegment*> segments_;
};

void AddBox(pugi::xml_node track, int64_t frame, const BoxPx& box, bool outside, const std::string& label) {
  pugi::xml_node b = track.append_child("box");
  b.append_attribute("frame") = std::to_string(frame).c_str();
  b.append_attribute("keyframe") = "1";
  b.append_attribute("outside") = outside ? "1" : "0";
  b.append_attribute("occluded") = "0";
  b.append_attribute("xtl") = FormatShortestDouble(box.x).c_str();
  b.append_attribute("ytl") = FormatShortestDouble(box.y).c_str();
  b.append_attribute("xbr") = FormatShortestDouble(box.x + box.w).c_str();
  b.append_attribute("ybr") = FormatShortestDouble(box.y + box.h).c_str();
  b.append_attribute("z_order") = "0";
  pugi::xml_node a = b.append_child("attribute");
  a.append_attribute("name") = kCvatActionAttribute;
  a.text() = label.c_str();
}

// One <track>: every box a keyframe; frames of the span without a box are
// outside keyframes where the object leaves and where the label changes.
void AddTrack(pugi::xml_node root, const Track& t, const TrackLabels& labels, int64_t frame_count) {
  if (t.points.empty()) return;
  pugi::xml_node track = root.append_child("track");
  track.append_attribute("id") = std::to_string(t.local_id - 1).c_str();
  track.append_attribute("label") = t.kind.c_str();
  track.append_attribute("source") = "auto";
  int64_t first = t.points.front().frame_index, last = t.points.back().frame_index;
  std::set<int64_t> frames;  // Where the state may change.
  for (const TrackPoint& p : t.points) frames.insert({p.frame_index, p.frame_index + 1});
  for (const ActionSegment* s : labels.segments()) {
    first = std::min(first, s->start_frame);
    last = std::max(last, s->end_frame);
    frames.insert({s->start_frame, s->end_frame + 1});
  }
  frames.insert(first);
  std::map<int64_t, const BoxPx*> box_at;
  for (const TrackPoint& p : t.points) box_at[p.frame_index] = &p.box;
  const BoxPx* held = &t.points.front().box;
  bool inside = false;
  std::string label;
  for (int64_t f : frames) {
    if (f < first) continue;
    if (f > last) {
      if (frame_count <= 0 || f < frame_count) AddBox(track, f, *held, true, kCvatNoAction);
      break;
    }
    auto it = box_at.find(f);
    const std::string now = labels.At(f);
    if (it != box_at.end()) {
      held = it->second;
      AddBox(track, f, *held, false, now);
      inside = true;
    } else if (inside || now != label || f == first) {
      AddBox(track, f, *held, true, now);
      inside = false;
    }
    label = now;
  }
}

void AddMeta(pugi::xml_node root, const VideoAnnotation& a, const std::set<std::string>& kinds,
             const std::set<std::string>& actions) {
  pugi::xml_node task = root.append_child("meta").append_child("task");
  const std::string name = std::filesystem::path(a.video).filename().string();
  task.append_child("name").text() = name.c_str();
  int64_t size = a.frame_count;
  for (const Track& t : a.tracks) {
    if (!t.points.empty()) size = std::max(size, t.points.back().frame_index + 1);
  }
  for (const ActionSegment& s : a.segments) size = std::max(size, s.end_frame + 1);
  task.append_child("size").text() = std::to_string(size).c_str();
  task.append_child("mode").text() = "interpolation";
  task.append_child("overlap").text() = "0";
  task.append_child("start_frame").text() = "0";
  task.append_child("stop_frame").text() = std::to_string(std::max<int64_t>(size - 1, 0)).c_str();
  task.append_child("frame_filter");
  std::string values = kCvatNoAction;
  for (const std::string& label : actions) values += "\n" + label;
  pugi::xml_node labels = task.append_child("labels");
  for (const std::string& kind : kinds) {
    pugi::xml_node label = labels.append_child("label");
    label.append_child("name").text() = kind.c_str();
    label.append_child("type").text() = "rectangle";
    pugi::xml_node attribute = label.append_child("attributes").append_child("attribute");
    attribute.append_child("name").text() = kCvatActionAttribute;
    attribute.append_child("mutable").text() = "True";
    attribute.append_child("input_type").text() = "select";
    attribute.append_child("default_value").text() = kCvatNoAction;
    attribute.append_child("values").text() = values.c_str();
  }
  if (a.width > 0 && a.height > 0) {
    pugi::xml_node original = task.append_child("original_size");
    original.append_child("width").text() = std::to_string(a.width).c_str();
    original.append_child("height").text() = std::to_string(a.height).c_str();
  }
  task.append_child("source").text() = name.c_str();
}

}  // namespace

StatusOr<std::string> FormatCvatXml(const VideoAnnotation& a) {
  VIDX_RETURN_IF_ERROR(ValidateAnnotation(a, "the annotation"));
  std::set<std::string> kinds, actions;
  std::map<int64_t, std::vector<const ActionSegment*>> by_track;
  for (const Track& t : a.tracks) kinds.insert(t.kind);
  for (const ActionSegment& s : a.segments) {
    if (s.label == kCvatNoAction) {
      return Status::InvalidArgument(std::string("the label '") + kCvatNoAction +
                                     "' means no action in CVAT files and cannot be written");
    }
    actions.insert(s.label);
    by_track[s.track_local_id].push_back(&s);
  }
  pugi::xml_document doc;
  pugi::xml_node root = doc.append_child("annotations");
  root.append_child("version").text() = "1.1";
  AddMeta(root, a, kinds, actions);
  for (const Track& t : a.tracks) AddTrack(root, t, TrackLabels(by_track[t.local_id]), a.frame_count);
  return SaveXml(doc);
}

// ----------------------------------------------------------------- reading

namespace {

struct CvatBox {
  int64_t frame = 0;  // Task frame.
  bool outside = false;
  BoxPx box;
  std::optional<std::string> action;
};

struct TaskFrames {
  int64_t start = 0;
  int64_t step = 1;
  int64_t Video(int64_t task_frame) const { return start + task_frame * step; }
};

StatusOr<TaskFrames> ReadMeta(const pugi::xml_node& root, const std::string& text, const std::string& source,
                              VideoAnnotation* a) {
  TaskFrames frames;
  pugi::xml_node meta = root.child("meta");
  pugi::xml_node task = meta.child("task") ? meta.child("task") : meta.child("job");
  if (!task) return frames;
  auto where = [&](const pugi::xml_node& n) { return source + ":" + std::to_string(XmlLine(text, n)); };
  if (pugi::xml_node n = task.child("size")) {
    VIDX_ASSIGN_OR_RETURN(a->frame_count, ParseXmlInteger(n.text().get(), 0, kMaxAnnotationFrame, where(n) + ": size"));
  }
  if (pugi::xml_node n = task.child("start_frame")) {
    VIDX_ASSIGN_OR_RETURN(frames.start,
                          ParseXmlInteger(n.text().get(), 0, kMaxAnnotationFrame, where(n) + ": start_frame"));
  }
  const std::string filter = task.child("frame_filter").text().get();
  if (filter.rfind("step=", 0) == 0) {
    VIDX_ASSIGN_OR_RETURN(frames.step, ParseXmlInteger(filter.substr(5), 1, 1000000,
                                                       where(task.child("frame_filter")) + ": frame_filter"));
  }
  if (pugi::xml_node size = task.child("original_size")) {
    VIDX_ASSIGN_OR_RETURN(int64_t w, ParseXmlInteger(size.child("width").text().get(), 0, 1 << 20,
                                                     where(size) + ": original_size width"));
    VIDX_ASSIGN_OR_RETURN(int64_t h, ParseXmlInteger(size.child("height").text().get(), 0, 1 << 20,
                                                     where(size) + ": original_size height"));
    a->width = static_cast<int>(w);
    a->height = static_cast<int>(h);
  }
  const std::string video = task.child("source").text().get();
  a->video = !video.empty() ? video : task.child("name").text().get();
  return frames;
}

StatusOr<CvatBox> ReadBox(const pugi::xml_node& node, const std::string& where) {
  CvatBox b;
  VIDX_ASSIGN_OR_RETURN(
      b.frame, ParseXmlInteger(node.attribute("frame").value(), 0, kMaxAnnotationFrame - 1, where + ": box frame"));
  const std::string outside = node.attribute("outside").value();
  b.outside = outside == "1" || outside == "true" || outside == "True";
  double c[4];
  const char* names[4] = {"xtl", "ytl", "xbr", "ybr"};
  for (int i = 0; i < 4; ++i) {
    VIDX_ASSIGN_OR_RETURN(c[i], ParseXmlNumber(node.attribute(names[i]).value(), where + ": box " + names[i]));
  }
  if (!(c[2] > c[0]) || !(c[3] > c[1])) return Status::Corrupt(where + ": box needs xbr > xtl and ybr > ytl");
  b.box = BoxPx{c[0], c[1], c[2] - c[0], c[3] - c[1]};
  for (pugi::xml_node attr : node.children("attribute")) {
    if (std::string(attr.attribute("name").value()) == kCvatActionAttribute) b.action = attr.text().get();
  }
  return b;
}

BoxPx Interpolate(const BoxPx& a, const BoxPx& b, double t) {
  return BoxPx{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.w + t * (b.w - a.w), a.h + t * (b.h - a.h)};
}

// Appends the segment [start, end] (video frames) of `label`, merged with the
// previous one when it continues it with the same label.
void AddRun(int64_t track_id, const std::string& label, int64_t start, int64_t end, VideoAnnotation* a) {
  if (label.empty() || label == kCvatNoAction) return;
  if (!a->segments.empty()) {
    ActionSegment& prev = a->segments.back();
    if (prev.track_local_id == track_id && prev.label == label && prev.end_frame + 1 >= start) {
      prev.end_frame = end;
      return;
    }
  }
  ActionSegment s;
  s.track_local_id = track_id;
  s.label = label;
  s.start_frame = start;
  s.end_frame = end;
  a->segments.push_back(s);
}

// Expands a track's keyframes into per-frame points and label runs.
Status ExpandTrack(Track* t, std::vector<CvatBox> boxes, const TaskFrames& frames, const std::string& where,
                   int64_t* total_boxes, VideoAnnotation* a) {
  std::sort(boxes.begin(), boxes.end(), [](const CvatBox& x, const CvatBox& y) { return x.frame < y.frame; });
  std::string label;
  for (size_t i = 0; i < boxes.size(); ++i) {
    const CvatBox& b = boxes[i];
    if (i > 0 && b.frame == boxes[i - 1].frame) {
      return Status::Corrupt(where + ": two boxes at frame " + std::to_string(b.frame));
    }
    if (b.action) label = *b.action;
    const bool last = i + 1 == boxes.size();
    if (last && b.outside) break;
    const int64_t next = last ? b.frame + 1 : boxes[i + 1].frame;
    if (!b.outside) {
      *total_boxes += next - b.frame;
      if (*total_boxes > kMaxAnnotationBoxes) {
        return Status::Corrupt(where + ": more than " + std::to_string(kMaxAnnotationBoxes) + " boxes in all");
      }
      for (int64_t f = b.frame; f < next; ++f) {
        TrackPoint p;
        p.frame_index = frames.Video(f);
        const bool between = !last && !boxes[i + 1].outside;
        p.box = between ? Interpolate(b.box, boxes[i + 1].box, double(f - b.frame) / double(next - b.frame)) : b.box;
        t->points.push_back(p);
      }
    }
    AddRun(t->local_id, label, frames.Video(b.frame), frames.Video(next - 1), a);
  }
  return Status::Ok();
}

}  // namespace

StatusOr<VideoAnnotation> ParseCvatXml(const std::string& text, const std::string& source) {
  pugi::xml_document doc;
  VIDX_ASSIGN_OR_RETURN(const pugi::xml_node root,
                        LoadXmlRoot(text, source, "annotations", "a CVAT XML file", "CVAT", &doc));
  VideoAnnotation a;
  VIDX_ASSIGN_OR_RETURN(const TaskFrames frames, ReadMeta(root, text, source, &a));
  if (frames.start > 0 || frames.step > 1) a.frame_count = frames.Video(a.frame_count);
  int64_t total_boxes = 0;
  for (pugi::xml_node node : root.children("track")) {
    const std::string where = source + ":" + std::to_string(XmlLine(text, node));
    if (static_cast<int64_t>(a.tracks.size()) >= kMaxAnnotationTracks) {
      return Status::Corrupt(where + ": more than " + std::to_string(kMaxAnnotationTracks) + " tracks");
    }
    VIDX_ASSIGN_OR_RETURN(int64_t id, ParseXmlInteger(node.attribute("id").value(), 0, kMaxAnnotationTracks * 1000,
                                                      where + ": track id"));
    std::vector<CvatBox> boxes;
    for (pugi::xml_node box : node.children("box")) {
      if (++total_boxes > kMaxAnnotationBoxes) {
        return Status::Corrupt(where + ": more than " + std::to_string(kMaxAnnotationBoxes) + " boxes in all");
      }
      VIDX_ASSIGN_OR_RETURN(CvatBox b, ReadBox(box, source + ":" + std::to_string(XmlLine(text, box))));
      boxes.push_back(std::move(b));
    }
    if (boxes.empty()) continue;  // A track of polygons, points, ...: not a box track.
    total_boxes -= static_cast<int64_t>(boxes.size());
    Track t;
    t.local_id = id + 1;
    t.kind = node.attribute("label").value();
    const size_t segments_before = a.segments.size();
    VIDX_RETURN_IF_ERROR(
        ExpandTrack(&t, std::move(boxes), frames, where + ": track " + std::to_string(id), &total_boxes, &a));
    if (t.points.empty()) {
      a.segments.resize(segments_before);  // Only outside keyframes: the object is never seen.
    } else {
      a.tracks.push_back(std::move(t));
    }
  }
  VIDX_RETURN_IF_ERROR(ValidateAnnotation(a, source));
  return a;
}

}  // namespace vidx
