// The track filters shared by `vidx tracks` and `vidx export tracks`.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "cli/cli.h"
#include "db/index_db.h"

namespace vidx {

struct TrackQueryOptions {
  std::string video;  // Video id, path or file name; empty = all.
  double min_duration_s = 0;
  std::string from;  // Time the user typed; empty = open.
  std::string to;
  std::string kind;
  int64_t limit = -1;
};

void AddTrackQueryOptions(CLI::App* sub, TrackQueryOptions* o);

// Checks the values the user typed (times, ranges) without the index, so
// that usage errors are reported as such before any file is opened.
Status ValidateTrackQuery(const TrackQueryOptions& o);

// Validates the options and turns them into a filter for `db`. An unknown
// video is an error (kNotFound) naming what the user typed.
StatusOr<TrackFilter> BuildTrackFilter(IndexDb* db, const TrackQueryOptions& o);
// The same for the commands about people: tracks of kind pedestrian unless
// --kind names another.
StatusOr<TrackFilter> BuildPeopleFilter(IndexDb* db, const TrackQueryOptions& o);

}  // namespace vidx
