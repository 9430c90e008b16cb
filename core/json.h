// Parsing JSON from outside input (scene files, stored boxes, sidecars):
// bounded nesting, bounded arrays and objects, and errors without raw bytes
// of the input.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "core/limits.h"
#include "core/status.h"

namespace vidx {

// Bounds checked while parsing, before the bounded value is built: a
// document past them is refused after reading at most that much of it.
struct JsonLimits {
  int max_depth = kMaxJsonDepth;
  // Items of any one array, or members of any one object.
  size_t max_items = kMaxJsonItems;
};

// Files of polygons (scene files, zones): no list is longer than a polygon's
// vertices, so a huge polygon is refused before it is read whole.
inline constexpr JsonLimits kPolygonFileLimits{kMaxJsonDepth,
                                               kMaxPolygonVertices > kMaxPolygons ? kMaxPolygonVertices : kMaxPolygons};

// The document in `text`, or Corrupt naming `source`, the position and what
// was wrong (input bytes in the message escaped with Printable).
StatusOr<nlohmann::json> ParseJsonText(const std::string& text, const std::string& source,
                                       const JsonLimits& limits = JsonLimits());

}  // namespace vidx
