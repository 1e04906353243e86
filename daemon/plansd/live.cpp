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
#include "daemon/plansd/operator.hpp"
#include "daemon/plansd/persistence.hpp"
#include "daemon/plansd/setup.hpp"

namespace plans::plansd {

namespace {

using geodesy::deg;

std::chrono::microseconds utc_now() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch());
}

std::string status_line(const bus::Snapshot* s) {
  if (s == nullptr) return "not started";
  if (!s->initialised) {
    std::string line = "not navigating";
    for (std::size_t i = 0; i < s->problems.size(); ++i) line += (i == 0 ? ": " : "; ") + s->problems[i];
    return line;
  }
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s: %.5f %.5f, heading %.1f deg, %.1f km/h, sigma %.0f m",
                std::string(bus::name(s->health)).c_str(), s->solution.position.lat_rad / deg,
                s->solution.position.lon_rad / deg, s->solution.heading_rad / deg, s->solution.speed_mps * 3.6,
                std::hypot(s->solution.sigma_north_m, s->solution.sigma_east_m));
  return buf;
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
  for (auto& r : restart) r += " changed: needs a restart to take effect";
  return restart;
}

int run_live(const config::DaemonConfig& c, daemon::Logger& log, const Reload& reload) {
  config::DaemonConfig running = c;  // what SIGHUP has applied
  // Signals are taken synchronously by this thread; every other thread inherits them blocked.
  sigset_t signals;
  sigemptyset(&signals);
  for (int s : {SIGTERM, SIGINT, SIGHUP}) sigaddset(&signals, s);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  // A file-size limit (RLIMIT_FSIZE) reached by the database must be a storage fault (EFBIG), which
  // storage reports and recovers from, not the default SIGXFSZ that kills the daemon.
  ::signal(SIGXFSZ, SIG_IGN);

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

  auto core = core_config(c);
  Persistence storage(c, core, log);  // decides resume or cold start into core
  bus::SnapshotPublisher publisher;
  // The live stream's subscribers: before the filter, which publishes its events and fixes to it.
  api::StreamHub stream(c.api.max_stream_clients);
  daemon::FilterThread filter(core, &data->model, &data->map, c.bus.queue_capacity,
                              std::chrono::microseconds(std::llround(c.bus.reorder_window_s * 1e6)), publisher,
                              [&storage](const daemon::TrackPoint& p) { storage.track(p); });
  filter.set_state_sink([&storage](const nav::NavigatorState& s, std::optional<bus::UtcTime> utc) {
    storage.state(s, utc);
  });
  {
    auto journal = plansd::journal(&storage, log);
    filter.set_fix_sink([&stream, on_fix = std::move(journal.on_fix)](const nav::FixReport& f,
                                                                      std::optional<bus::UtcTime> utc) {
      if (on_fix) on_fix(f, utc);
      api::publish_fix(stream, f, utc);
    });
    filter.set_event_sink([&stream, on_event = std::move(journal.on_event)](const daemon::CoreEvent& e) {
      on_event(e);
      api::publish_event(stream, e.time, daemon::name(e.kind), e.detail);
    });
    filter.set_step_sink(std::move(journal.on_step));
  }
  storage.restart(std::string("plansd ") + PLANS_VERSION + " started");
  filter.start();

  std::unique_ptr<socketcan::CanReceiver> can;
  if (c.can.enabled) {
    socketcan::ReceiverConfig rc;
    rc.socket.interface = c.can.interface;
    for (std::uint32_t i = 0; i < 6; ++i) rc.socket.ids.push_back({c.can.base_id + i, false});
    rc.backoff.initial = std::chrono::milliseconds(c.can.reopen_backoff_initial_ms);
    rc.backoff.max = std::chrono::milliseconds(c.can.reopen_backoff_max_ms);
    auto ingest = std::make_shared<daemon::CanIngest>(can::Layout(c.can.base_id));
    auto scratch = std::make_shared<std::vector<bus::Measurement>>();
    can = std::make_unique<socketcan::CanReceiver>(
        rc,
        [&filter, &recorder, ingest, scratch](const socketcan::ReceivedFrame& f) {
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
    can->start();
  }

  std::unique_ptr<serial::SerialLink> receiver;
  if (!c.receiver.device.empty()) {
    serial::LinkConfig lc;
    lc.port.device = c.receiver.device;
    lc.port.baud_bps = static_cast<std::uint32_t>(c.receiver.baud);
    auto ingest = std::make_shared<daemon::NmeaIngest>();
    auto scratch = std::make_shared<std::vector<bus::Measurement>>();
    auto lines = std::make_shared<std::vector<std::string>>();
    receiver = std::make_unique<serial::SerialLink>(
        lc,
        [&filter, &recorder, ingest, scratch, lines](std::span<const std::byte> bytes,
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
    receiver->start();
  }

  std::unique_ptr<api::ApiServer> server;
  OperatorContext operator_context{c, filter, storage, publisher, stream, log};
  if (c.api.enabled) {
    api::ApiConfig ac{c.api.listen.host, c.api.listen.port};
    ac.max_stream_clients = c.api.max_stream_clients;
    ac.auth = auth;
    server = std::make_unique<api::ApiServer>(ac, publisher, &storage, &storage.records(), &stream);
    add_operator_endpoints(*server, operator_context);
    server->set_metrics_source([&storage, &filter] {
      api::DaemonMetrics m;
      const auto w = storage.writer_status();
      m.storage = api::DaemonMetrics::Storage{w.rows_written, w.dropped_rows, w.pending_rows, w.ok};
      m.bus_queue = api::DaemonMetrics::Queue{filter.queue().depth(), filter.queue().capacity()};
      const auto steps = filter.step_stats();
      m.filter_steps = api::DaemonMetrics::Steps{steps.steps, steps.seconds_total, steps.seconds_max};
      return m;
    });
    server->start();
    log.info("API listening on " + config::format_listen_address(c.api.listen) + " (port " +
             std::to_string(server->port()) + ")");
  }

  notifier.ready("started");
  log.notice("plansd started");
  const auto watchdog = notifier.watchdog_interval();
  auto tick = std::chrono::milliseconds(1000);
  if (watchdog) tick = std::min(tick, std::chrono::duration_cast<std::chrono::milliseconds>(*watchdog / 3));
  int exit_status = 0;
  std::string stop_reason = "stopping";
  auto last_status = std::chrono::steady_clock::now() - std::chrono::hours(1);
  for (;;) {
    const timespec timeout{static_cast<time_t>(tick.count() / 1000), static_cast<long>(tick.count() % 1000) * 1000000L};
    siginfo_t info{};
    const int sig = sigtimedwait(&signals, &info, &timeout);
    if (sig == SIGTERM || sig == SIGINT) {
      stop_reason = std::string("stopping on ") + (sig == SIGTERM ? "SIGTERM" : "SIGINT");
      log.notice(stop_reason);
      break;
    }
    if (sig == SIGHUP) {
      notifier.reloading();
      try {
        const auto next = reload ? reload() : running;
        for (const auto& line : apply_reload(next, running, recorder.get(), log)) log.warning("SIGHUP: " + line);
      } catch (const std::exception& e) {
        log.err(std::string("SIGHUP: keeping the running configuration: ") + e.what());
      }
      notifier.ready("reloaded");
    }
    const auto snap = publisher.latest();
    if (receiver && running.receiver.aiding && snap) {
      if (auto line = aiding_sentence(*snap)) receiver->write_line(*line);
    }
    {
      auto [health, problems, state] = storage.health(log);
      bus::External e{health, std::move(problems), std::move(state), {}};
      // A link that is not up is a problem of its own (the sensors behind it fall silent too).
      auto link_down = [&e](std::string why) {
        e.problems.push_back(std::move(why));
        if (e.health == bus::Health::ok) e.health = bus::Health::degraded;
      };
      if (can) {
        const auto st = can->stats();
        const auto status = can->status();
        e.links.can = {std::string(socketcan::to_string(status.state)), st.connects, st.losses, st.drops, 0};
        if (status.state != socketcan::LinkState::up) {
          link_down("CAN " + status.interface + " " + std::string(socketcan::to_string(status.state)) +
                    (status.reason.empty() ? "" : ": " + status.reason));
        }
      }
      if (receiver) {
        const auto st = receiver->stats();
        e.links.receiver = {std::string(serial::to_string(receiver->state())), st.connects,
                            st.read_errors + st.write_errors, 0, st.write_drops};
        if (receiver->state() != serial::LinkState::connected) {
          link_down("receiver " + running.receiver.device + " " +
                    std::string(serial::to_string(receiver->state())));
        }
      }
      filter.set_external(std::move(e));
    }
    notifier.watchdog();
    if (std::chrono::steady_clock::now() - last_status >= std::chrono::seconds(10)) {
      last_status = std::chrono::steady_clock::now();
      notifier.status(status_line(snap.get()));
    }
  }
  notifier.stopping();
  storage.restart(stop_reason);
  if (server) server->stop();
  if (can) can->stop();
  if (receiver) receiver->stop();
  filter.stop();  // its final state goes to storage
  if (!storage.flush()) log.warning("storage: not everything could be written before the stop");
  log.notice("final state: " + status_line(filter.final_snapshot().get()));
  return exit_status;
}

}  // namespace plans::plansd
