// The API server's connection model in numbers (api/README.md, "Connections"). No HTTP library
// here: server.hpp includes it.
#pragma once

#include <chrono>

namespace plans::api {

struct ConnectionLimits {
  // One thread per open connection, up to this many; past it a connection gets a 503 at once and
  // is closed.
  int max_connections = 1024;
  // A request's head and body must have arrived within this of its first byte (a total, not per
  // read: a client that dribbles a byte at a time is closed too).
  std::chrono::milliseconds request_timeout{2000};
  // An idle keep-alive connection is closed after this.
  std::chrono::milliseconds keep_alive_timeout{5000};
  // Requests served on one connection before it is closed (the last answer says Connection: close).
  int keep_alive_max_requests = 100000;
  // An answer that cannot be written within this (a client that stopped reading) ends its connection.
  std::chrono::milliseconds write_timeout{5000};
};

}  // namespace plans::api
