// What plansd says at the end of a replay, fast or paced: the refused and rejected lines (the first
// of each named), the counts per file and reason, the session time against the wall time, and the
// exit status the refusals give.
#pragma once

#include <cstdint>
#include <filesystem>

#include "daemon/core/log.hpp"
#include "daemon/core/replay.hpp"

namespace plans::plansd {

// Logs the account of the replay of `dir`; returns the number of lines refused.
std::uint64_t log_replay_summary(const daemon::ReplayResult& r, const std::filesystem::path& dir,
                                 daemon::Logger& log);
// 1 when lines were refused (logged as such), unless lenient; else 0.
int replay_exit_status(std::uint64_t refused, bool lenient, daemon::Logger& log);

}  // namespace plans::plansd
