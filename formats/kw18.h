// KW18, the track text format of KWIVER and VIAME: one line per box, fields
// separated by spaces, lines starting with '#' are comments:
//   1 track id, 2 track length (boxes), 3 frame number, 4-5 tracking-plane
//   location x y, 6-7 velocity x y, 8-9 image location x y, 10-13 image box
//   top-left x y, bottom-right x y, 14 box area, 15-17 world location x y z,
//   18 timestamp (s), 19 confidence.
// vidx writes the image location as the box's bottom centre (the foot
// point), the tracking plane and the world location in metres on the ground
// when the camera gives them (else the image location and 0 0 0), the
// velocity of the stored point, and the covered fraction as confidence.
// KW18 holds tracks only, no action segments.
#pragma once

#include <string>

#include "core/status.h"
#include "formats/annotation.h"

namespace vidx {

// The KW18 text of the tracks of `annotation` (ValidateAnnotation must pass),
// with a header comment naming the columns; coordinates in the shortest form
// that reads back exactly. Track id = local id.
StatusOr<std::string> FormatKw18(const VideoAnnotation& annotation);

// Reads KW18: at least the 13 first fields of a line (18 or 19 usual);
// track id and frame non-negative integers, the box finite with BR > TL; the
// timestamp (field 18, seconds) when present. Track ids keep their value, or
// all shift by one when the file uses id 0 (vidx's ids start at 1). Corrupt
// "<source>:<line>: ..." for a malformed line, a frame twice in one track, or
// more than the limits of annotation.h; then ValidateAnnotation.
StatusOr<VideoAnnotation> ParseKw18(const std::string& text, const std::string& source);

}  // namespace vidx
