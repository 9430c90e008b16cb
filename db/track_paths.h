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

struct TrackFilter;

// Writes the simplified path of `track` (stored as `track_id`).
Status StoreTrackPath(Database* db, int64_t track_id, const Track& track);

// The id list of a filter as a JSON array, bound as one value and expanded
// by json_each, so the statement text never depends on the list.
std::string IdsJson(const std::vector<int64_t>& ids);

// The WHERE fragments of a TrackFilter over `tracks t` (parameters ?1..?5),
// appended to `sql`, and their values bound to a statement made from it.
void AppendTrackFilterSql(const TrackFilter& filter, std::string* sql);
void BindTrackFilter(const TrackFilter& filter, Statement* s);

}  // namespace vidx
