// GeoJSON (RFC 7946) trajectories: a FeatureCollection with one Feature per
// track, its geometry the path walked, as a LineString (a Point for a
// one-box track):
//  - in ground coordinates, metres on the ground plane of the camera's world
//    frame (x, y), when every point of the track has a ground position (a
//    camera given or estimated; "estimated" says the metres are approximate);
//  - otherwise in image pixels of the video (x right, y down): the boxes'
//    bottom centres, where the person stands.
// These are local planar coordinates, not longitude and latitude: RFC 7946
// §4 leaves other reference systems to prior arrangement, stated here in the
// foreign member "vidx" of the collection and in each feature's properties:
//   "coordinates": "ground_m" | "image_px", "camera": "given" | "estimated" |
//   "none", "track", "kind", and per point "frames", "times_ms", "boxes"
//   ([x, y, w, h] px) and "velocity", with the track's action "segments"
//   ({label, start_frame, end_frame, start_ms, end_ms, score}), so that the
//   file reads back into the same boxes and segments.
#pragma once

#include <string>

#include "core/status.h"
#include "formats/annotation.h"

namespace vidx {

// The GeoJSON text of `annotation` (ValidateAnnotation must pass).
StatusOr<std::string> FormatGeoJsonTrajectories(const VideoAnnotation& annotation);

// Reads what FormatGeoJsonTrajectories writes: tracks from each feature's
// properties (frames, boxes, times_ms; ground positions from the geometry when
// its coordinates are ground_m) and their segments. Corrupt naming `source`
// and the feature for JSON that is not such a collection (wrong types, lists
// of different lengths, non-finite numbers, more than the limits of
// annotation.h); then ValidateAnnotation.
StatusOr<VideoAnnotation> ParseGeoJsonTrajectories(const std::string& text, const std::string& source);

}  // namespace vidx
