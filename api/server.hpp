// The HTTP server of plansd: GET /api/v1/position, /state, /health, /track, /fixes and /events
// (docs/interfaces.md) on its own thread, answering from the filter's latest published snapshot.
// cpp-httplib stays inside server.cpp, so including this header pulls in neither it nor OpenSSL.
#pragma once

#include <memory>
#include <string>
#include <thread>

#include "api/auth.hpp"
#include "api/endpoints.hpp"
#include "api/records.hpp"
#include "api/limits.hpp"
#include "api/metrics.hpp"
#include "api/stream.hpp"
#include "api/track.hpp"
#include "bus/snapshot.hpp"

namespace plans::api {

struct ApiConfig {
  std::string host = "127.0.0.1";  // address (or name) to listen on; "0.0.0.0" for every interface
  int port = 8947;                 // TCP port 1..65535; 0 picks a free (ephemeral) port
  ConnectionLimits connections{};  // api/limits.hpp
  int max_stream_clients = 16;      // GET /api/v1/stream subscribers at once; past it 503
  AuthConfig auth{};                // api/auth.hpp: the token writes (and off loopback, reads) need
};

// The live stream's `fix` and `event` frames, from whichever thread has them (the filter thread):
// built and queued only when someone is subscribed, never waiting for a subscriber.
void publish_fix(StreamHub& hub, const nav::FixReport& f, const std::optional<bus::UtcTime>& time);
void publish_event(StreamHub& hub, const std::optional<bus::UtcTime>& time, std::string_view kind,
                   std::string_view detail);

class ApiServer {
 public:
  // publisher, track and records (null: no storage, /track, /fixes, /events answer 503) must outlive
  // the server, and so must stream if given: the hub events and fixes are published to
  // (publish_fix/publish_event below), which may outlive the server so that the filter thread can
  // hold it; without one the server has its own, of config.max_stream_clients subscribers.
  ApiServer(const ApiConfig& config, const bus::SnapshotPublisher& publisher,
            const TrackSource* track = nullptr, const RecordSource* records = nullptr,
            StreamHub* stream = nullptr);
  ~ApiServer();  // stops
  ApiServer(const ApiServer&) = delete;
  ApiServer& operator=(const ApiServer&) = delete;

  // Binds and starts serving on a thread of its own; returns once requests are being accepted.
  // Throws std::runtime_error naming host:port when the address cannot be bound (port in use, not
  // an address of this machine), std::invalid_argument for a port outside 0..65535, and
  // std::logic_error if called twice.
  void start();
  // Stops accepting, finishes the requests in progress and joins the thread. Idempotent.
  void stop();
  // The bound port (the ephemeral one when configured with 0); 0 before start().
  int port() const { return port_; }
  StreamHub& stream();
  // Before start(): what /metrics adds beyond the snapshot (storage, bus queue, filter steps);
  // called on a worker thread at each scrape, so it must be thread-safe and quick.
  void set_metrics_source(DaemonMetricsSource source);
  // Before start(): an endpoint beyond route()'s (api/endpoints.hpp), matched first. Throws
  // std::logic_error after start or for a pattern added twice.
  void add(Endpoint endpoint);

 private:
  struct Impl;
  ApiConfig config_;
  std::unique_ptr<Impl> impl_;
  int port_ = 0;
  bool started_ = false;
  std::jthread thread_;  // joined before impl_ (the httplib server it runs) goes away
  std::jthread ticker_;  // the stream's 1 Hz position and its health frames
};

}  // namespace plans::api
