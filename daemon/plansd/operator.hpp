// The operator's endpoints of the API (docs/interfaces.md "Operator functions", "Live and
// exports"): what plansd adds to the read-only core of api/routes.hpp, wired to the filter thread,
// storage and the live stream. Each feature has its add_*_endpoints in its own file of this folder;
// add_operator_endpoints calls them all before the server starts.
#pragma once

#include "api/server.hpp"
#include "api/stream.hpp"
#include "bus/snapshot.hpp"
#include "daemon/config/config.hpp"
#include "daemon/core/filter_thread.hpp"
#include "daemon/core/log.hpp"

namespace plans::plansd {

class Persistence;

// What the endpoints reach. Everything outlives the server (run_live's locals).
struct OperatorContext {
  const config::DaemonConfig& config;
  daemon::FilterThread& filter;       // commands run on the filter thread: filter.call(...)
  Persistence& storage;               // the database (its path: config.storage.database)
  const bus::SnapshotPublisher& publisher;
  api::StreamHub& stream;
  daemon::Logger& log;
};

void add_operator_endpoints(api::ApiServer& server, OperatorContext& context);
// POST /api/v1/calibration/magnetic and /survey: the calibration drives (calibration_drives.cpp).
void add_calibration_drive_endpoints(api::ApiServer& server, OperatorContext& context);

// The features' parts (one file each).
void add_export_endpoints(api::ApiServer& server, OperatorContext& context);  // exports.cpp

}  // namespace plans::plansd
