#include "outputs/gpsd_server.hpp"

#include "outputs/nmea_out.hpp"

namespace plans::outputs {

GpsdServer::GpsdServer(const ListenConfig& config, const bus::SnapshotPublisher& publisher, std::string release,
                       std::string rev, FanoutLimits limits)
    : publisher_(publisher), release_(std::move(release)), rev_(std::move(rev)),
      fanout_("gpsd_out", config.host, config.port,
              [&] {
                limits.max_clients = config.max_clients;
                return limits;
              }(),
              *this) {}

void GpsdServer::on_connect(ClientId id) {
  watches_[id] = gpsd::Watch{};
  reply(id, gpsd::version(release_, rev_));
}

void GpsdServer::on_close(ClientId id) { watches_.erase(id); }

void GpsdServer::on_line(ClientId id, std::string_view line) {
  const gpsd::Parsed parsed = gpsd::parse_request(line);
  for (const gpsd::Command& c : parsed.commands) {
    if (c.name == "VERSION") {
      reply(id, gpsd::version(release_, rev_));
    } else if (c.name == "DEVICES") {
      reply(id, gpsd::devices(activated_));
    } else if (c.name == "DEVICE") {
      reply(id, gpsd::device(activated_));
    } else if (c.name == "WATCH") {
      gpsd::Watch& w = watches_[id];
      if (c.argument) {
        if (const auto problem = gpsd::apply_watch(w, *c.argument)) {
          reply(id, gpsd::error(*problem));
          continue;
        }
      }
      // gpsd answers a watch with the devices it will report from, then the watch in force.
      if (w.enable) reply(id, gpsd::devices(activated_));
      reply(id, gpsd::watch(w));
    } else if (c.name == "POLL") {
      const auto snap = publisher_.latest();
      reply(id, gpsd::poll(output_fix(snap.get()), snap != nullptr));
    } else {
      reply(id, gpsd::error("Unrecognized request '" + c.name + "'"));
    }
  }
  if (parsed.error) reply(id, gpsd::error(*parsed.error));
}

void GpsdServer::on_tick(std::chrono::steady_clock::time_point now) {
  const auto snap = publisher_.latest();
  if (!epochs_.due(snap.get(), now)) return;
  const OutputFix fix = output_fix(snap.get());
  if (!activated_ && fix.time) activated_ = fix.time;
  std::string json = gpsd::line(gpsd::tpv(fix));
  int json_messages = 1;
  if (const auto a = gpsd::att(fix)) {
    json += gpsd::line(*a);
    ++json_messages;
  }
  std::string nmea;
  int nmea_messages = 0;
  bool nmea_built = false;
  fanout_.for_each_client([&](ClientId id) {
    const gpsd::Watch& w = watches_[id];
    if (!w.enable) return;
    if (w.json) fanout_.send(id, json, json_messages);
    if (w.nmea) {
      if (!nmea_built) {
        for (const std::string& s : nmea_sentences(fix)) {
          nmea += s + "\r\n";
          ++nmea_messages;
        }
        nmea_built = true;
      }
      if (nmea_messages > 0) fanout_.send(id, nmea, nmea_messages);
    }
  });
}

}  // namespace plans::outputs
