// The index schema as numbered migrations keyed on PRAGMA user_version.
// Migration k takes a schema at version k-1 to version k; each runs in its
// own transaction. Never edit a released migration: add a new one.
#pragma once

#include <vector>

namespace vidx {

struct Migration {
  int version;
  const char* sql;
};

// All migrations, in increasing version order.
const std::vector<Migration>& IndexMigrations();
// The schema version this binary writes (the last migration's version).
int LatestSchemaVersion();
// PRAGMA application_id of a vidx index ("vidx" in ASCII).
inline constexpr int kVidxApplicationId = 0x76696478;

}  // namespace vidx
