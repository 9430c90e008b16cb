// One video's annotation as annotation tools and other trackers exchange it:
// the people's boxes frame by frame (tracks) and labelled action segments
// along them. The readers and writers of CVAT XML (cvat_xml.h), KW18
// (kw18.h), GeoJSON trajectories (geojson.h) and ELAN (elan.h) convert to and
// from this type, so every format meets the index's types in one place.
//
// Boxes are image pixels of the video (core/types.h); frames are 0-based
// decoded frame indices, segment frames inclusive.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/status.h"
#include "core/types.h"

namespace vidx {

struct VideoAnnotation {
  std::string video;  // The video's path or file name as the file gives it; may be empty.
  int width = 0;      // Frame size, px; 0 when the file does not say.
  int height = 0;
  int64_t frame_count = 0;  // Frames of the video; 0 when the file does not say.
  double fps = 0;           // Frames per second; 0 when the file does not say.
  // The camera behind the tracks' ground positions (TrackPoint::world_*_m):
  // "given" (a calibration), "estimated" (from the footage, approximate
  // metres), or empty when there is none.
  std::string camera;
  std::vector<Track> tracks;            // Points ordered by frame; local ids unique and >= 1.
  std::vector<ActionSegment> segments;  // Each on a track: track_local_id names one of `tracks` (if any).
};

// Limits on annotation files, checked while reading, before anything is
// allocated from a count the file claims: 10^5 tracks, 10^7 boxes in all,
// frame indices below 10^9 (more than a year at 30 fps).
inline constexpr int64_t kMaxAnnotationTracks = 100000;
inline constexpr int64_t kMaxAnnotationBoxes = 10000000;
inline constexpr int64_t kMaxAnnotationFrame = 1000000000;

// Corrupt naming `source` unless: track ids are >= 1 and unique; each track's
// frames are in [0, kMaxAnnotationFrame) and strictly increasing; every box
// is finite with w, h > 0 and |coordinates| <= kMaxCoordinatePx; segment
// labels pass CheckLabel; segment frames satisfy 0 <= start <= end <
// kMaxAnnotationFrame; each segment names an existing track; and the
// segments of one track do not overlap.
Status ValidateAnnotation(const VideoAnnotation& annotation, const std::string& source);

// Sets each segment's start_ms and end_ms from its frames (frame * 1000 / fps)
// when fps > 0, and each track point's timestamp_ms likewise.
void FillTimesFromFrames(double fps, VideoAnnotation* annotation);

// The file formats, by file name extension: .xml (CVAT for video 1.1), .kw18,
// .geojson, .eaf (ELAN). kNone for any other name.
enum class AnnotationFormat { kNone, kCvatXml, kKw18, kGeoJson, kElan };
AnnotationFormat AnnotationFormatOf(const std::string& path);
const char* AnnotationFormatName(AnnotationFormat format);

// The text of `annotation` in `format` (cvat_xml.h, kw18.h, geojson.h,
// elan.h; ELAN with annotation.fps), or the writer's error.
StatusOr<std::string> FormatAnnotation(const VideoAnnotation& annotation, AnnotationFormat format);

// Reads an annotation file in the format its extension names, through
// ReadTextFile (regular files of at most kMaxTextFileBytes). `fps` (> 0) gives
// frame times where the file has none, and turns ELAN's times into frames
// (ELAN needs it). InvalidArgument for an unknown extension or a missing fps
// for ELAN; the reader's Corrupt naming the file otherwise.
StatusOr<VideoAnnotation> ReadAnnotationFile(const std::string& path, double fps = 0);

}  // namespace vidx
