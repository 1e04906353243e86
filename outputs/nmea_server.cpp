#include "outputs/nmea_server.hpp"

#include "outputs/nmea_out.hpp"

namespace plans::outputs {

NmeaServer::NmeaServer(const ListenConfig& config, const bus::SnapshotPublisher& publisher, FanoutLimits limits)
    : publisher_(publisher),
      fanout_("nmea_out", config.host, config.port,
              [&] {
                limits.max_clients = config.max_clients;
                return limits;
              }(),
              *this) {}

void NmeaServer::on_tick(std::chrono::steady_clock::time_point now) {
  const auto snap = publisher_.latest();
  if (!epochs_.due(snap.get(), now)) return;
  std::string text;
  int count = 0;
  for (const std::string& s : nmea_sentences(output_fix(snap.get()))) {
    text += s + "\r\n";
    ++count;
  }
  if (count == 0) return;
  fanout_.for_each_client([&](ClientId id) { fanout_.send(id, text, count); });
}

}  // namespace plans::outputs
