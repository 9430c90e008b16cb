// A zones file: named places drawn after indexing, as a GeoJSON
// FeatureCollection (RFC 7946) of Polygon features (zones) and LineString
// features (lines to count crossings of), each with a unique "name" property.
//
//   {"type": "FeatureCollection", "units": "px",
//    "features": [
//      {"type": "Feature", "properties": {"name": "door", "directions": ["in", "out"]},
//       "geometry": {"type": "LineString", "coordinates": [[400, 300], [520, 300]]}},
//      {"type": "Feature", "properties": {"name": "counter"},
//       "geometry": {"type": "Polygon", "coordinates": [[[10, 10], [200, 10], [200, 90], [10, 10]]]}}]}
//
// "units" (a foreign member) is "px" (the default: the video's own image
// pixels, x right, y down) or "m" (ground metres in the camera's world frame;
// needs a camera given or estimated when indexing). A line's "directions" name
// its two crossing directions: the first is from the left of the line to its
// right as seen facing from its first vertex towards its last (in the image),
// the second the other way; default "forward", "backward". Polygon holes are
// refused; vertex counts and coordinates are bounded (core/limits.h).
#pragma once

#include <string>
#include <vector>

#include "core/status.h"

namespace vidx {

struct PlacePoint {
  double x = 0;
  double y = 0;
};

enum class PlaceUnits { kImagePx, kGroundM };

struct Place {
  std::string name;
  bool is_line = false;             // LineString (else a Polygon zone).
  std::vector<PlacePoint> points;   // A zone's ring without the closing vertex.
  std::string forward = "forward";  // Lines: left-to-right crossing name.
  std::string backward = "backward";
};

struct PlaceSet {
  PlaceUnits units = PlaceUnits::kImagePx;
  std::vector<Place> places;
  std::string source;  // The file, for messages.

  std::vector<const Place*> Zones() const;
  std::vector<const Place*> Lines() const;
  const Place* Find(const std::string& name) const;
};

// Parses the text; errors name `source`, the feature and the field at fault.
StatusOr<PlaceSet> ParsePlacesGeoJson(const std::string& text, const std::string& source);
// Reads and parses a zones file (a readable regular file, size bounded).
StatusOr<PlaceSet> ReadPlacesFile(const std::string& path);

const char* PlaceUnitsName(PlaceUnits units);

}  // namespace vidx
