#include "formats/elan.h"

#include <cmath>
#include <ctime>
#include <filesystem>
#include <map>

#include "core/limits.h"
#include "formats/xml.h"

namespace vidx {
namespace {

constexpr const char* kLinguisticType = "vidx-action";

std::string IsoNow() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof(buffer), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

std::string MimeType(const std::string& video) {
  const std::string ext = std::filesystem::path(video).extension().string();
  if (ext == ".mp4" || ext == ".m4v") return "video/mp4";
  if (ext == ".avi") return "video/x-msvideo";
  if (ext == ".mov") return "video/quicktime";
  if (ext == ".mpg" || ext == ".mpeg") return "video/mpeg";
  return "video/*";
}

int64_t Ms(int64_t frame, double fps) { return std::llround(static_cast<double>(frame) * 1000.0 / fps); }

}  // namespace

StatusOr<std::string> FormatElan(const VideoAnnotation& a, double fps) {
  if (!(fps > 0) || !std::isfinite(fps)) return Status::InvalidArgument("ELAN needs the video's frame rate");
  VIDX_RETURN_IF_ERROR(ValidateAnnotation(a, "the annotation"));
  pugi::xml_document doc;
  pugi::xml_node root = doc.append_child("ANNOTATION_DOCUMENT");
  root.append_attribute("AUTHOR") = "vidx";
  root.append_attribute("DATE") = IsoNow().c_str();
  root.append_attribute("FORMAT") = "3.0";
  root.append_attribute("VERSION") = "3.0";
  root.append_attribute("xmlns:xsi") = "http://www.w3.org/2001/XMLSchema-instance";
  root.append_attribute("xsi:noNamespaceSchemaLocation") = "http://www.mpi.nl/tools/elan/EAFv3.0.xsd";
  pugi::xml_node header = root.append_child("HEADER");
  header.append_attribute("MEDIA_FILE") = "";
  header.append_attribute("TIME_UNITS") = "milliseconds";
  if (!a.video.empty()) {
    pugi::xml_node media = header.append_child("MEDIA_DESCRIPTOR");
    const std::string url = std::filesystem::path(a.video).is_absolute() ? "file://" + a.video : a.video;
    media.append_attribute("MEDIA_URL") = url.c_str();
    media.append_attribute("MIME_TYPE") = MimeType(a.video).c_str();
  }
  pugi::xml_node time_order = root.append_child("TIME_ORDER");
  std::map<int64_t, std::vector<const ActionSegment*>> by_track;
  for (const ActionSegment& s : a.segments) by_track[s.track_local_id].push_back(&s);
  int64_t slot = 0, annotation = 0;
  auto add_slot = [&](int64_t ms) {
    const std::string id = "ts" + std::to_string(++slot);
    pugi::xml_node ts = time_order.append_child("TIME_SLOT");
    ts.append_attribute("TIME_SLOT_ID") = id.c_str();
    ts.append_attribute("TIME_VALUE") = std::to_string(ms).c_str();
    return id;
  };
  for (const auto& [track, segments] : by_track) {
    pugi::xml_node tier = root.append_child("TIER");
    tier.append_attribute("LINGUISTIC_TYPE_REF") = kLinguisticType;
    tier.append_attribute("TIER_ID") = ("person " + std::to_string(track)).c_str();
    for (const ActionSegment* s : segments) {
      pugi::xml_node aa = tier.append_child("ANNOTATION").append_child("ALIGNABLE_ANNOTATION");
      aa.append_attribute("ANNOTATION_ID") = ("a" + std::to_string(++annotation)).c_str();
      aa.append_attribute("TIME_SLOT_REF1") = add_slot(Ms(s->start_frame, fps)).c_str();
      aa.append_attribute("TIME_SLOT_REF2") = add_slot(Ms(s->end_frame + 1, fps)).c_str();
      aa.append_child("ANNOTATION_VALUE").text() = s->label.c_str();
    }
  }
  pugi::xml_node type = root.append_child("LINGUISTIC_TYPE");
  type.append_attribute("GRAPHIC_REFERENCES") = "false";
  type.append_attribute("LINGUISTIC_TYPE_ID") = kLinguisticType;
  type.append_attribute("TIME_ALIGNABLE") = "true";
  return SaveXml(doc);
}

namespace {

// "person 12" or "12" -> 12.
StatusOr<int64_t> TierTrack(const std::string& tier_id, const std::string& where) {
  std::string digits = tier_id;
  if (digits.rfind("person", 0) == 0) digits = digits.substr(6);
  return ParseXmlInteger(digits, 1, kMaxAnnotationTracks * 1000,
                         where + ": tier '" + Printable(tier_id) + "' should be named 'person N' (N the track)");
}

}  // namespace

StatusOr<VideoAnnotation> ParseElan(const std::string& text, double fps, const std::string& source) {
  if (!(fps > 0) || !std::isfinite(fps)) return Status::InvalidArgument("ELAN needs the video's frame rate");
  pugi::xml_document doc;
  VIDX_ASSIGN_OR_RETURN(const pugi::xml_node root,
                        LoadXmlRoot(text, source, "ANNOTATION_DOCUMENT", "an ELAN file", "ELAN", &doc));
  std::map<std::string, std::optional<double>> slots;
  for (pugi::xml_node ts : root.child("TIME_ORDER").children("TIME_SLOT")) {
    if (static_cast<int64_t>(slots.size()) >= 2 * kMaxAnnotationBoxes)
      return Status::Corrupt(source + ": too many time slots");
    const std::string where = source + ":" + std::to_string(XmlLine(text, ts));
    std::optional<double> ms;
    if (ts.attribute("TIME_VALUE")) {
      VIDX_ASSIGN_OR_RETURN(ms, ParseXmlNumber(ts.attribute("TIME_VALUE").value(), where + ": TIME_VALUE"));
      if (*ms < 0 || *ms > 1000.0 * kMaxAnnotationFrame / fps)
        return Status::Corrupt(where + ": TIME_VALUE out of range");
    }
    slots[ts.attribute("TIME_SLOT_ID").value()] = ms;
  }
  VideoAnnotation a;
  a.fps = fps;
  for (pugi::xml_node tier : root.children("TIER")) {
    const std::string where = source + ":" + std::to_string(XmlLine(text, tier));
    if (!tier.find_child([](pugi::xml_node n) { return n.child("ALIGNABLE_ANNOTATION"); })) continue;
    VIDX_ASSIGN_OR_RETURN(int64_t track, TierTrack(tier.attribute("TIER_ID").value(), where));
    for (pugi::xml_node ann : tier.children("ANNOTATION")) {
      pugi::xml_node aa = ann.child("ALIGNABLE_ANNOTATION");
      const std::string label = aa.child("ANNOTATION_VALUE").text().get();
      if (!aa || label.empty()) continue;
      const std::string at = source + ":" + std::to_string(XmlLine(text, aa));
      auto t1 = slots.find(aa.attribute("TIME_SLOT_REF1").value());
      auto t2 = slots.find(aa.attribute("TIME_SLOT_REF2").value());
      if (t1 == slots.end() || t2 == slots.end())
        return Status::Corrupt(at + ": refers to a time slot that does not exist");
      if (!t1->second || !t2->second) continue;
      if (static_cast<int64_t>(a.segments.size()) >= kMaxAnnotationBoxes)
        return Status::Corrupt(at + ": too many annotations");
      ActionSegment s;
      s.track_local_id = track;
      s.label = label;
      s.start_frame = std::llround(*t1->second * fps / 1000.0);
      s.end_frame = std::llround(*t2->second * fps / 1000.0) - 1;
      if (s.end_frame < s.start_frame) return Status::Corrupt(at + ": ends before it starts (or within one frame)");
      s.start_ms = static_cast<double>(s.start_frame) * 1000.0 / fps;
      s.end_ms = static_cast<double>(s.end_frame) * 1000.0 / fps;
      a.segments.push_back(s);
    }
  }
  VIDX_RETURN_IF_ERROR(ValidateAnnotation(a, source));
  return a;
}

}  // namespace vidx
