#pragma once
// The archive's schema and its versioned migrations. `schema_version` holds the number of
// migrations applied; a new migration is appended to the list, never edited.

#include <cstdint>
#include <string>

#include "storage/sqlite_db.h"

namespace lass::storage {

// Samples per sample_blocks row at most: a page of samples decodes one or two blocks.
constexpr std::uint32_t kBlockSamples = 256;
// Inserts one block: run_id, first_seq, last_seq, t_min_s, t_max_s, layout_id, data.
extern const char* const kInsertBlock;
// The id of a layout in sample_layouts (storage/sample_codec.h), inserted when new.
std::int64_t layout_id(Connection& db, const std::string& fields_json);

// The schema version this build writes.
int latest_schema_version();

// Applies every migration beyond the database's version, each in its own transaction.
// Throws StorageError for a database newer than this build.
void migrate(Connection& db);

}  // namespace lass::storage
