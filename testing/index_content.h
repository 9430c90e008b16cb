// Test support: what an index holds, as text, for comparing two indexes.
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include "core/status.h"

namespace vidx::testing {

// Per video path: its status and stream facts, its tracks (local id, kind,
// frames, every point's box) and its segments (track, label, frames, score),
// in a fixed order and without row ids, so that two indexes of the same
// videos compare equal however their ids were assigned. Empty on error.
std::map<std::string, std::string> VideoContent(const std::string& db_path);

// Every row of every table, ids included, ordered by the first columns: two
// dumps are equal when nothing in the index changed.
std::string DumpIndex(const std::string& db_path);

// Writes a synthetic shard index at `path`, as `vidx index --shard K/N`
// would: one finished run of part `shard` ("K/N"), a model, and `videos`
// videos (/archive/cam<i % 8>/video<first_video + i>.mp4), each with
// `segments_per_video` segments over tracks of `points_per_track` points (a
// track per 10 segments). Values are spread deterministically from the
// video number; only the row counts matter to the benchmarks.
Status WriteSyntheticShard(const std::string& path, const std::string& shard, int first_video, int videos,
                           int segments_per_video, int points_per_track);

}  // namespace vidx::testing
