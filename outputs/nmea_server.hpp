// NMEA 0183 over TCP ([nmea_out]; docs/integration.md): every epoch (outputs/fix.hpp EpochClock) the
// sentences of outputs/nmea_out.hpp, CR LF ended, to every connected client (OpenCPN, Signal K,
// gpsd, a logger). What a client sends is read and ignored. Its own thread (a TcpFanout).
#pragma once

#include "outputs/gpsd_server.hpp"

namespace plans::outputs {

class NmeaServer final : public FanoutHandler {
 public:
  NmeaServer(const ListenConfig& config, const bus::SnapshotPublisher& publisher, FanoutLimits limits = {});
  void start() { fanout_.start(); }
  void stop() { fanout_.stop(); }
  std::uint16_t port() const { return fanout_.port(); }
  bus::OutputHealth health() const { return fanout_.health(); }

  void on_connect(ClientId) override {}
  void on_line(ClientId, std::string_view) override {}
  void on_close(ClientId) override {}
  void on_tick(std::chrono::steady_clock::time_point now) override;

 private:
  const bus::SnapshotPublisher& publisher_;
  EpochClock epochs_;
  TcpFanout fanout_;
};

}  // namespace plans::outputs
