// plansd --replay DIR --pace X [--hold]: a recorded session replayed at X × real time through
// everything the live daemon runs (Pipeline: the filter thread, storage, the API with the live stream
// and the operator endpoints), the recording's lines fed by a thread as the session's virtual clock
// reaches them. For dashboards, integration tests and demos.
#pragma once

#include <filesystem>
#include <optional>

#include "daemon/config/config.hpp"
#include "daemon/core/log.hpp"

namespace plans::plansd {

struct PacedReplay {
  std::filesystem::path dir;
  double pace = 1;  // recorded seconds per wall second, > 0
  bool hold = false;     // stay up after the last line until SIGTERM/SIGINT
  bool lenient = false;  // exit 0 even when lines were refused
  // Where the session is stored; without it a temporary database, removed at exit (the configured
  // one, the vehicle's own record, is never written by a replay).
  std::optional<std::filesystem::path> db;
};

// Returns the exit status: 1 when lines were refused (unless lenient), else 0.
int run_paced(const config::DaemonConfig& config, const PacedReplay& replay, daemon::Logger& log);

}  // namespace plans::plansd
