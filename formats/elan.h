// ELAN annotation documents (.eaf, EAF 3.0, the Max Planck Institute's tool
// for behavioural and linguistic annotation of video): one time-aligned
// tier per person, "person N" for track N, each annotation an action label
// over a time interval. Times are milliseconds from the start of the video;
// segment frames become the interval [start_frame / fps, (end_frame + 1) /
// fps), so an interval covers its frames. The file links the video
// (MEDIA_DESCRIPTOR). ELAN holds no boxes: tracks are left empty.
#pragma once

#include <string>

#include "core/status.h"
#include "formats/annotation.h"

namespace vidx {

// The EAF text of the segments of `annotation`, with `fps` (> 0) turning
// frames into times (InvalidArgument without it). Tiers are named
// "person <track>"; ValidateAnnotation must pass.
StatusOr<std::string> FormatElan(const VideoAnnotation& annotation, double fps);

// Reads the time-aligned annotations of an EAF file: tiers named "person N"
// (or just "N") give segments of track N, with frames round(ms * fps /
// 1000) for the start and round(ms * fps / 1000) - 1 for the end (`fps` > 0).
// Annotations on unaligned time slots, empty values, and reference tiers are
// skipped. Corrupt naming `source` and the line for XML that is not an
// ANNOTATION_DOCUMENT, a tier naming no person, a time slot reference that
// does not exist, an end before the start, or more than the limits of
// annotation.h; then ValidateAnnotation.
StatusOr<VideoAnnotation> ParseElan(const std::string& text, double fps, const std::string& source);

}  // namespace vidx
