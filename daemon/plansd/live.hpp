// plansd's live mode: the composition root. It builds and wires the bridges (SocketCAN, serial),
// the bus and filter thread, the session recorder, the HTTP API and the systemd protocol, then waits
// for signals: SIGTERM/SIGINT stop gracefully (the filter drains the bus and publishes its final
// state); SIGHUP reads the configuration again and applies what can change while running.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "daemon/config/config.hpp"
#include "daemon/core/log.hpp"
#include "daemon/core/recorder.hpp"

namespace plans::plansd {

// Reads the configuration again as at start (throws config::ConfigError naming what is wrong).
using Reload = std::function<config::DaemonConfig()>;
// Returns the exit status.
int run_live(const config::DaemonConfig& config, daemon::Logger& log, const Reload& reload = {});

// SIGHUP's work: `next` is the configuration read again, `running` what runs now. Applies the log
// level and the aiding flag into `running` and log, moves or reopens the recording, and returns one
// line per section that changed but needs a restart ("[filter] changed: needs a restart").
std::vector<std::string> apply_reload(const config::DaemonConfig& next, config::DaemonConfig& running,
                                      daemon::SessionRecorder* recorder, daemon::Logger& log);

}  // namespace plans::plansd
