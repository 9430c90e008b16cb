// Inside db/: storing a track's simplified path with the track, and helpers
// IndexDb's files share.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/status.h"
#include "core/types.h"
#include "db/sqlite.h"

namespace vidx {

// Writes the simplified path of `track` (stored as `track_id`).
Status StoreTrackPath(Database* db, int64_t track_id, const Track& track);

// The id list of a filter as a JSON array, bound as one value and expanded
// by json_each, so the statement text never depends on the list.
std::string IdsJson(const std::vector<int64_t>& ids);

}  // namespace vidx
