// Which action model a command uses: `--model SPEC` where SPEC is
//   (empty)   the default model that ships with vidx (models/README.md),
//   none      no action recognition,
//   N         model id N in the index (`vidx models`),
//   NAME      the newest version of the model called NAME in the index,
//   FILE      a model file from `vidx train` (stored in the index on first use,
//             so that segments record which model made them).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "core/status.h"
#include "db/index_db.h"
#include "indexer/recognition.h"

namespace vidx {

// Where the default model is looked for, first hit wins: $VIDX_DEFAULT_MODEL,
// then <dir of the running binary>/../models/default.vidxmodel (build tree),
// then <dir>/../share/vidx/default.vidxmodel (installed). Empty if none exists.
std::string FindDefaultModelFile();

// Resolves SPEC (see above) against `db`, storing a file model in the index
// when needed. Returns a setup without classifier for "none". Errors: an id
// or name not in the index, an unreadable/corrupt/incompatible model file,
// no default model (with what to do).
StatusOr<ActionModelSetup> ResolveActionModel(IndexDb* db, const std::string& spec);

}  // namespace vidx
