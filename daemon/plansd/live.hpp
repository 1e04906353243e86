// plansd's live mode: the composition root. It builds and wires the bridges (SocketCAN, serial),
// the bus and filter thread, the session recorder, the HTTP API and the systemd protocol, then waits
// for signals: SIGTERM/SIGINT stop gracefully (the filter drains the bus and publishes its final
// state), SIGHUP reopens the recording's files.
#pragma once

#include "daemon/config/config.hpp"
#include "daemon/core/log.hpp"

namespace plans::plansd {

// Returns the exit status.
int run_live(const config::DaemonConfig& config, daemon::Logger& log);

}  // namespace plans::plansd
