// Writing plansctl smooth's output: the smoothed track beside the filter's (table smoothed_track).
#pragma once

#include <filesystem>
#include <span>

#include "storage/rows.hpp"

namespace plans::storage {

// Replaces the smoothed rows between the first and the last row's time (inclusive) by these, in one
// transaction, on the database at path (opened, and migrated if older, as the writer does; it may be
// in use by a running plansd). Rows oldest first. Returns how many were replaced.
std::int64_t replace_smoothed_track(const std::filesystem::path& path, std::span<const TrackRow> rows);

}  // namespace plans::storage
