// The gpsd protocol server ([gpsd_out]; docs/integration.md): gpsd clients (gpspipe, cgps,
// python3-gps, libgps programs) connect to it as to gpsd itself. On connect a VERSION object; it
// answers ?VERSION, ?DEVICES, ?DEVICE, ?WATCH and ?POLL; a watching client gets a TPV and an ATT
// each epoch (outputs/fix.hpp EpochClock), and with "nmea":true the [nmea_out] sentences too. Its
// own thread (a TcpFanout), off the API's; it only reads the filter's published snapshot.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "bus/snapshot.hpp"
#include "outputs/fix.hpp"
#include "outputs/gpsd_json.hpp"
#include "outputs/tcp_fanout.hpp"

namespace plans::outputs {

struct ListenConfig {
  std::string host = "127.0.0.1";
  std::uint16_t port = 0;  // 0: any free port (tests)
  int max_clients = 32;
};

class GpsdServer final : public FanoutHandler {
 public:
  // Listens at once (throws std::runtime_error naming the address); release and rev go into VERSION.
  GpsdServer(const ListenConfig& config, const bus::SnapshotPublisher& publisher, std::string release,
             std::string rev, FanoutLimits limits = {});
  void start() { fanout_.start(); }
  void stop() { fanout_.stop(); }
  std::uint16_t port() const { return fanout_.port(); }
  bus::OutputHealth health() const { return fanout_.health(); }

  void on_connect(ClientId id) override;
  void on_line(ClientId id, std::string_view line) override;
  void on_close(ClientId id) override;
  void on_tick(std::chrono::steady_clock::time_point now) override;

 private:
  void reply(ClientId id, const gpsd::Json& j) { fanout_.send(id, gpsd::line(j)); }

  const bus::SnapshotPublisher& publisher_;
  const std::string release_, rev_;
  std::map<ClientId, gpsd::Watch> watches_;
  std::optional<bus::UtcTime> activated_;  // the first time the solution had a UTC time
  EpochClock epochs_;
  TcpFanout fanout_;  // last: its thread calls back into the members above
};

}  // namespace plans::outputs
