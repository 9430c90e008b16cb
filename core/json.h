// Parsing JSON from outside input (scene files, stored boxes, sidecars):
// bounded nesting (kMaxJsonDepth) and errors without raw bytes of the input.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "core/limits.h"
#include "core/status.h"

namespace vidx {

// The document in `text`, or Corrupt naming `source`, the position and what
// was wrong (input bytes in the message escaped with Printable).
StatusOr<nlohmann::json> ParseJsonText(const std::string& text, const std::string& source);

}  // namespace vidx
