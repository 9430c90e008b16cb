#include "formats/annotation.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "core/enum_names.h"
#include "core/files.h"
#include "core/limits.h"
#include "formats/cvat_xml.h"
#include "formats/elan.h"
#include "formats/geojson.h"
#include "formats/kw18.h"

namespace vidx {
namespace {

bool FiniteCoordinate(double v) { return std::isfinite(v) && std::abs(v) <= kMaxCoordinatePx; }

Status ValidateTrack(const Track& t, const std::string& where) {
  int64_t previous = -1;
  for (const TrackPoint& p : t.points) {
    const std::string at = where + " frame " + std::to_string(p.frame_index);
    if (p.frame_index < 0 || p.frame_index >= kMaxAnnotationFrame) {
      return Status::Corrupt(where + ": frame " + std::to_string(p.frame_index) + " is out of range");
    }
    if (p.frame_index <= previous) return Status::Corrupt(at + ": frames are not increasing (two boxes in one frame?)");
    previous = p.frame_index;
    if (!FiniteCoordinate(p.box.x) || !FiniteCoordinate(p.box.y) || !FiniteCoordinate(p.box.w) ||
        !FiniteCoordinate(p.box.h)) {
      return Status::Corrupt(at + ": box coordinates must be finite and within " +
                             std::to_string(static_cast<int64_t>(kMaxCoordinatePx)) + " px");
    }
    if (!(p.box.w > 0) || !(p.box.h > 0)) return Status::Corrupt(at + ": box needs a width and height > 0");
  }
  return Status::Ok();
}

}  // namespace

Status ValidateAnnotation(const VideoAnnotation& a, const std::string& source) {
  if (static_cast<int64_t>(a.tracks.size()) > kMaxAnnotationTracks) {
    return Status::Corrupt(source + ": more than " + std::to_string(kMaxAnnotationTracks) + " tracks");
  }
  std::map<int64_t, const Track*> by_id;
  for (const Track& t : a.tracks) {
    const std::string where = source + ": track " + std::to_string(t.local_id);
    if (t.local_id < 1) return Status::Corrupt(where + ": track ids must be >= 1");
    if (!by_id.emplace(t.local_id, &t).second) return Status::Corrupt(where + " appears twice");
    VIDX_RETURN_IF_ERROR(ValidateTrack(t, where));
  }
  std::map<int64_t, std::vector<const ActionSegment*>> on_track;
  for (const ActionSegment& s : a.segments) {
    const std::string where = source + ": segment of track " + std::to_string(s.track_local_id) + " at frame " +
                              std::to_string(s.start_frame);
    Status label = CheckLabel(s.label, "its label");
    if (!label.ok()) return Status::Corrupt(where + ": " + label.message());
    if (s.start_frame < 0 || s.end_frame < s.start_frame || s.end_frame >= kMaxAnnotationFrame) {
      return Status::Corrupt(where + ": needs 0 <= start_frame <= end_frame < " + std::to_string(kMaxAnnotationFrame));
    }
    if (!a.tracks.empty() && by_id.count(s.track_local_id) == 0) return Status::Corrupt(where + ": no such track");
    on_track[s.track_local_id].push_back(&s);
  }
  for (auto& [id, segments] : on_track) {
    std::sort(segments.begin(), segments.end(),
              [](const ActionSegment* x, const ActionSegment* y) { return x->start_frame < y->start_frame; });
    for (size_t i = 1; i < segments.size(); ++i) {
      if (segments[i]->start_frame <= segments[i - 1]->end_frame) {
        return Status::Corrupt(source + ": segments of track " + std::to_string(id) + " overlap at frame " +
                               std::to_string(segments[i]->start_frame));
      }
    }
  }
  return Status::Ok();
}

void FillTimesFromFrames(double fps, VideoAnnotation* a) {
  if (!(fps > 0)) return;
  for (Track& t : a->tracks) {
    for (TrackPoint& p : t.points) p.timestamp_ms = static_cast<double>(p.frame_index) * 1000.0 / fps;
  }
  for (ActionSegment& s : a->segments) {
    s.start_ms = static_cast<double>(s.start_frame) * 1000.0 / fps;
    s.end_ms = static_cast<double>(s.end_frame) * 1000.0 / fps;
  }
}

AnnotationFormat AnnotationFormatOf(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".xml") return AnnotationFormat::kCvatXml;
  if (ext == ".kw18") return AnnotationFormat::kKw18;
  if (ext == ".geojson") return AnnotationFormat::kGeoJson;
  if (ext == ".eaf") return AnnotationFormat::kElan;
  return AnnotationFormat::kNone;
}

const char* AnnotationFormatName(AnnotationFormat format) {
  static constexpr EnumName<AnnotationFormat> kNames[] = {{AnnotationFormat::kCvatXml, "CVAT XML"},
                                                          {AnnotationFormat::kKw18, "KW18"},
                                                          {AnnotationFormat::kGeoJson, "GeoJSON"},
                                                          {AnnotationFormat::kElan, "ELAN"}};
  return NameIn(kNames, format, "unknown");
}

StatusOr<std::string> FormatAnnotation(const VideoAnnotation& annotation, AnnotationFormat format) {
  switch (format) {
    case AnnotationFormat::kCvatXml:
      return FormatCvatXml(annotation);
    case AnnotationFormat::kKw18:
      return FormatKw18(annotation);
    case AnnotationFormat::kGeoJson:
      return FormatGeoJsonTrajectories(annotation);
    case AnnotationFormat::kElan:
      return FormatElan(annotation, annotation.fps);
    case AnnotationFormat::kNone:
      break;
  }
  return Status::InvalidArgument("no annotation format given");
}

StatusOr<VideoAnnotation> ReadAnnotationFile(const std::string& path, double fps) {
  const AnnotationFormat format = AnnotationFormatOf(path);
  if (format == AnnotationFormat::kNone) {
    return Status::InvalidArgument(path + ": not an annotation file (.xml CVAT, .kw18, .geojson or .eaf ELAN)");
  }
  if (format == AnnotationFormat::kElan && !(fps > 0)) {
    return Status::InvalidArgument(path + ": ELAN holds times, not frames; the video's frame rate is needed");
  }
  VIDX_ASSIGN_OR_RETURN(const std::string text, ReadTextFile(path, "annotation file"));
  StatusOr<VideoAnnotation> read = Status::Internal("unreachable");
  switch (format) {
    case AnnotationFormat::kCvatXml:
      read = ParseCvatXml(text, path);
      break;
    case AnnotationFormat::kKw18:
      read = ParseKw18(text, path);
      break;
    case AnnotationFormat::kGeoJson:
      read = ParseGeoJsonTrajectories(text, path);
      break;
    case AnnotationFormat::kElan:
      read = ParseElan(text, fps, path);
      break;
    case AnnotationFormat::kNone:
      break;
  }
  if (!read.ok()) return read.status();
  if (read->fps <= 0) read->fps = fps;
  // CVAT XML holds frames only; the other formats carry their own times.
  if (format == AnnotationFormat::kCvatXml) FillTimesFromFrames(read->fps, &*read);
  return read;
}

}  // namespace vidx
