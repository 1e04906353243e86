// GET /metrics: the Prometheus text exposition format 0.0.4, every name prefixed plans_ (api/README.md
// lists them). Pure: built from the latest snapshot, the API's own counters and what the daemon
// adds (storage, the bus queue, the filter's step time), no I/O.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "bus/snapshot.hpp"

namespace plans::api {

// What plansd knows beyond the snapshot; each part is absent when there is none (no storage, ...).
struct DaemonMetrics {
  struct Storage {
    std::uint64_t rows_written = 0, rows_dropped = 0;
    std::uint64_t rows_waiting = 0;
    bool ok = true;
  };
  struct Queue {
    std::uint64_t depth = 0, capacity = 0;
  };
  struct Steps {
    std::uint64_t count = 0;
    double seconds_total = 0, seconds_max = 0;
  };
  std::optional<Storage> storage;
  std::optional<Queue> bus_queue;
  std::optional<Steps> filter_steps;
};
using DaemonMetricsSource = std::function<DaemonMetrics()>;

// The API server's own counters: answers by status code (100..599), connections, the stream.
struct ApiCounters {
  std::array<std::uint64_t, 600> responses{};
  std::uint64_t connections_accepted = 0, connections_refused = 0, request_timeouts = 0;
  int connections_open = 0;
  int stream_clients = 0;
  long long stream_dropped = 0;
};

// snapshot may be null (before the filter's first).
std::string metrics_text(const bus::Snapshot* snapshot, const ApiCounters& api, const DaemonMetrics& daemon);

}  // namespace plans::api
