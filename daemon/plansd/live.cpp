#include "daemon/plansd/live.hpp"

#include <signal.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <memory>
#include <optional>
#include <string>

#include "api/server.hpp"
#include "bridges/nmea/encoder.hpp"
#include "bridges/serial/serial_link.hpp"
#include "bridges/socketcan/can_receiver.hpp"
#include "daemon/core/filter_thread.hpp"
#include "daemon/core/ingest.hpp"
#include "daemon/core/recorder.hpp"
#include "daemon/core/systemd.hpp"
#include "daemon/plansd/pipeline.hpp"

namespace plans::plansd {

namespace {

std::chrono::microseconds utc_now() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch());
}

// A link that is not up is a problem of its own (the sensors behind it fall silent too).
void link_down(bus::External& e, std::string why) {
  e.problems.push_back(std::move(why));
  if (e.health == bus::Health::ok) e.health = bus::Health::degraded;
}

// $PPLVH from the snapshot: the filter's velocity and height, stamped with the solution's UTC.
std::optional<std::string> aiding_sentence(const bus::Snapshot& s) {
  if (!s.initialised || !s.time) return std::nullopt;
  const auto day = std::chrono::floor<std::chrono::days>(*s.time);
  nmea::Plvh v;
  v.time_of_day_s = std::chrono::duration<double>(*s.time - day).count();
  v.vn_mps = s.aiding.vn_mps;
  v.ve_mps = s.aiding.ve_mps;
  v.alt_msl_m = s.aiding.height_msl_m;
  return nmea::encode(v);
}

}  // namespace

std::vector<std::string> apply_reload(const config::DaemonConfig& next, config::DaemonConfig& running,
                                      daemon::SessionRecorder* recorder, daemon::Logger& log) {
  if (next.log.level != running.log.level) {
    log.set_threshold(log_threshold(next.log.level));
    log.notice("SIGHUP: log level " + std::string(config::name(next.log.level)));
    running.log = next.log;
  }
  if (next.receiver.aiding != running.receiver.aiding) {
    running.receiver.aiding = next.receiver.aiding;
    log.notice(std::string("SIGHUP: aiding to the receiver ") + (next.receiver.aiding ? "on" : "off"));
  }
  std::vector<std::string> restart;
  if (recorder && !next.record.dir.empty() && next.record.dir != running.record.dir) {
    recorder->move_to(next.record.dir);  // throws naming the path, and keeps the old one
    running.record = next.record;
    log.notice("SIGHUP: recording into " + next.record.dir.string());
  } else if (recorder) {
    recorder->reopen();
    log.notice("SIGHUP: recording files reopened");
  }
  if ((recorder == nullptr) != next.record.dir.empty()) restart.push_back("[record] dir");
  auto same_but = [](config::ReceiverConfig a, config::ReceiverConfig b) {
    a.aiding = b.aiding;
    return a == b;
  };
  if (!(next.can == running.can)) restart.push_back("[can]");
  if (!same_but(next.receiver, running.receiver)) restart.push_back("[receiver]");
  if (!(next.filter == running.filter)) restart.push_back("[filter]");
  if (!(next.bus == running.bus)) restart.push_back("[bus]");
  if (!(next.api == running.api)) restart.push_back("[api]");
  if (!(next.storage == running.storage)) restart.push_back("[storage]");
  if (!(next.gpsd_out == running.gpsd_out)) restart.push_back("[gpsd_out]");
  if (!(next.nmea_out == running.nmea_out)) restart.push_back("[nmea_out]");
  for (auto& r : restart) r += " changed: needs a restart to take effect";
  return restart;
}

namespace {

// The CAN bus through SocketCAN: frames decoded by the ingest, stamped with their kernel receive
// time (the bus clock), recorded when [record] dir is set.
class CanSource : public Source {
 public:
  CanSource(const config::DaemonConfig& c, daemon::FilterThread& filter, daemon::SessionRecorder* recorder,
            daemon::Logger& log) {
    socketcan::ReceiverConfig rc;
    rc.socket.interface = c.can.interface;
    for (std::uint32_t i = 0; i < 6; ++i) rc.socket.ids.push_back({c.can.base_id + i, false});
    rc.backoff.initial = std::chrono::milliseconds(c.can.reopen_backoff_initial_ms);
    rc.backoff.max = std::chrono::milliseconds(c.can.reopen_backoff_max_ms);
    auto ingest = std::make_shared<daemon::CanIngest>(can::Layout(c.can.base_id));
    auto scratch = std::make_shared<std::vector<bus::Measurement>>();
    can_ = std::make_unique<socketcan::CanReceiver>(
        rc,
        [&filter, recorder, ingest, scratch](const socketcan::ReceivedFrame& f) {
          if (recorder) {
            const auto when = f.kernel_time ? std::chrono::duration_cast<std::chrono::microseconds>(
                                                  f.kernel_time->time_since_epoch())
                                            : utc_now();
            recorder->can(when, f.frame);
          }
          ingest->frame(daemon::bus_time_of(f.receive_time), f.frame, *scratch);
          for (auto& m : *scratch) filter.queue().push(std::move(m));
          scratch->clear();
        },
        [&log, ingest](const socketcan::ReceiverStatus& s) {
          if (s.state == socketcan::LinkState::up) {
            ingest->reset_counters();  // frames were lost while it was away: not the sensors' fault
            log.notice("CAN " + s.interface + " up");
          } else if (s.state == socketcan::LinkState::down) {
            log.warning("CAN " + s.interface + " down: " + s.reason);
          }
        });
  }
  void start() override { can_->start(); }
  void stop() override { can_->stop(); }
  void tick(const bus::Snapshot*, const config::DaemonConfig&, bus::External& e) override {
    const auto st = can_->stats();
    const auto status = can_->status();
    e.links.can = {std::string(socketcan::to_string(status.state)), st.connects, st.losses, st.drops, 0};
    if (status.state != socketcan::LinkState::up) {
      link_down(e, "CAN " + status.interface + " " + std::string(socketcan::to_string(status.state)) +
                       (status.reason.empty() ? "" : ": " + status.reason));
    }
  }

 private:
  std::unique_ptr<socketcan::CanReceiver> can_;
};

// The receiver on its serial port: bytes framed into NMEA sentences by the ingest, recorded when
// [record] dir is set; the aiding sentence written to it once a tick when [receiver] aiding is on.
class SerialSource : public Source {
 public:
  SerialSource(const config::DaemonConfig& c, daemon::FilterThread& filter, daemon::SessionRecorder* recorder,
               daemon::Logger& log) {
    serial::LinkConfig lc;
    lc.port.device = c.receiver.device;
    lc.port.baud_bps = static_cast<std::uint32_t>(c.receiver.baud);
    auto ingest = std::make_shared<daemon::NmeaIngest>();
    auto scratch = std::make_shared<std::vector<bus::Measurement>>();
    auto lines = std::make_shared<std::vector<std::string>>();
    receiver_ = std::make_unique<serial::SerialLink>(
        lc,
        [&filter, recorder, ingest, scratch, lines](std::span<const std::byte> bytes,
                                                    serial::MonotonicClock::time_point when) {
          const std::string_view chunk(reinterpret_cast<const char*>(bytes.data()), bytes.size());
          ingest->bytes(daemon::bus_time_of(when), chunk, *scratch, recorder ? lines.get() : nullptr);
          for (auto& m : *scratch) filter.queue().push(std::move(m));
          scratch->clear();
          if (recorder) {
            const auto now = utc_now();
            for (const auto& l : *lines) recorder->nmea(now, l);
            lines->clear();
          }
        },
        [&log](const serial::LinkStatus& s) {
          if (s.state == serial::LinkState::connected) log.notice("receiver " + s.device + " connected");
          if (s.state == serial::LinkState::disconnected) log.warning("receiver " + s.device + ": " + s.reason);
        });
  }
  void start() override { receiver_->start(); }
  void stop() override { receiver_->stop(); }
  void tick(const bus::Snapshot* latest, const config::DaemonConfig& running, bus::External& e) override {
    if (running.receiver.aiding && latest) {
      if (auto line = aiding_sentence(*latest)) receiver_->write_line(*line);
    }
    const auto st = receiver_->stats();
    e.links.receiver = {std::string(serial::to_string(receiver_->state())), st.connects,
                        st.read_errors + st.write_errors, 0, st.write_drops};
    if (receiver_->state() != serial::LinkState::connected) {
      link_down(e, "receiver " + running.receiver.device + " " + std::string(serial::to_string(receiver_->state())));
    }
  }

 private:
  std::unique_ptr<serial::SerialLink> receiver_;
};

}  // namespace

int run_live(const config::DaemonConfig& c, daemon::Logger& log, const Reload& reload) {
  const sigset_t signals = block_signals();
  daemon::Notifier notifier;
  const api::AuthConfig auth = c.api.enabled ? api_auth(c.api, log) : api::AuthConfig{};
  const auto data = load_data(c);
  log.info("magnetic model " + data->model.name() + ", elevation map with " +
           std::to_string(data->map.tiles().size()) + " tiles");
  std::unique_ptr<daemon::SessionRecorder> recorder;
  if (!c.record.dir.empty()) {
    recorder = std::make_unique<daemon::SessionRecorder>(c.record.dir, c.can.interface);
    log.notice("recording the raw traffic into " + c.record.dir.string());
  }
  PipelineOptions options;
  options.started = std::string("plansd ") + PLANS_VERSION + " started";
  options.on_hup = [&reload, &recorder, &log](config::DaemonConfig& running) {
    try {
      const auto next = reload ? reload() : running;
      for (const auto& line : apply_reload(next, running, recorder.get(), log)) log.warning("SIGHUP: " + line);
    } catch (const std::exception& e) {
      log.err(std::string("SIGHUP: keeping the running configuration: ") + e.what());
    }
  };
  Pipeline pipeline(c, *data, auth, log, std::move(options));
  if (c.can.enabled) pipeline.add(std::make_unique<CanSource>(c, pipeline.filter(), recorder.get(), log));
  if (!c.receiver.device.empty()) {
    pipeline.add(std::make_unique<SerialSource>(c, pipeline.filter(), recorder.get(), log));
  }
  return pipeline.run(signals, notifier);
}

}  // namespace plans::plansd
