// Indexes made from synthetic videos (tests/support/synthetic_scene.h)
// without tracking, for the tests of the commands that read an index.
#pragma once

#include <string>

#include "core/status.h"
#include "db/index_db.h"
#include "tests/support/synthetic_scene.h"

namespace vidx::testing {

// The index data of `video` written at `path`: its path, frame rate and a
// placeholder fingerprint; no tracks or segments yet.
VideoIndexData SyntheticIndexData(const SyntheticVideo& video, const std::string& path);

// Stores `data` in the index at `db_path` (created if missing), then closes it.
Status StoreInIndex(const std::string& db_path, const VideoIndexData& data);

}  // namespace vidx::testing
