// CVAT's "CVAT for video 1.1" XML (CVAT documentation, "XML annotation
// format", version 1.1, video tasks): <annotations> with <version>1.1, a
// <meta><task> (size, mode interpolation, start_frame, stop_frame,
// frame_filter, labels with their attributes, original_size, source), then
// one <track id label source> per object holding <box frame outside occluded
// keyframe xtl ytl xbr ybr z_order> elements.
//
// Action segments are the track's mutable select attribute "action"
// (kCvatActionAttribute) on every box: the value holds from its box to the
// next one, so a segment is a run of frames of one value; "none" (or empty)
// is no action. Annotators correct the labels frame by frame in CVAT's UI.
//
// Track label = the track's kind ("pedestrian", ...); CVAT track id =
// vidx local id - 1 (CVAT numbers tracks from 0).
#pragma once

#include <string>

#include "core/status.h"
#include "formats/annotation.h"

namespace vidx {

inline constexpr const char* kCvatActionAttribute = "action";
inline constexpr const char* kCvatNoAction = "none";

// The XML text of `annotation` (ValidateAnnotation must pass; a segment
// labelled "none" cannot be written: InvalidArgument). Every box of a track is
// a keyframe. A frame of a track's span without a box (the person unseen, or
// a segment reaching past the boxes) is an outside keyframe at the first such
// frame and wherever the label changes there; each track ends with an outside
// keyframe after its last frame (unless that is past the video's end).
// Coordinates are written in the shortest form that reads back exactly.
StatusOr<std::string> FormatCvatXml(const VideoAnnotation& annotation);

// Reads CVAT for video XML as CVAT exports it (every frame listed) or as a
// person writes it (keyframes only): between two keyframes where the object
// is inside, boxes are interpolated linearly as CVAT does; before an outside
// keyframe the last box is kept; an outside keyframe starts frames without
// the object; the track ends at its last box. Task frame n is video frame
// start_frame + n * step (meta frame_filter "step=K"). Shapes other than
// boxes, and tags, are ignored. Corrupt naming `source` and the line for
// malformed XML, another root element than <annotations>, a box without
// numeric coordinates or with xbr <= xtl, a frame twice in one track, or more
// than the limits of annotation.h; then ValidateAnnotation.
StatusOr<VideoAnnotation> ParseCvatXml(const std::string& text, const std::string& source);

}  // namespace vidx
