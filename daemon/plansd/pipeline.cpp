#include "daemon/plansd/pipeline.hpp"

#include <cmath>
#include <cstdio>
#include <ctime>

namespace plans::plansd {

using geodesy::deg;

sigset_t block_signals() {
  sigset_t signals;
  sigemptyset(&signals);
  for (int s : {SIGTERM, SIGINT, SIGHUP}) sigaddset(&signals, s);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  ::signal(SIGXFSZ, SIG_IGN);
  return signals;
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

Pipeline::Pipeline(const config::DaemonConfig& c, const Data& data, const api::AuthConfig& auth, daemon::Logger& log,
                   PipelineOptions options)
    : config_(c), running_(c), auth_(auth), log_(log), options_(std::move(options)), core_(core_config(c)),
      storage_(c, core_, log, options_.record_clock), stream_(c.api.max_stream_clients),
      filter_(core_, &data.model, &data.map, c.bus.queue_capacity,
              std::chrono::microseconds(std::llround(c.bus.reorder_window_s * 1e6)), publisher_,
              [this](const daemon::TrackPoint& p) { storage_.track(p); }),
      operator_context_{config_, filter_, storage_, publisher_, stream_, log_} {
  if (options_.clock) filter_.set_clock(options_.clock, options_.utc_minus_bus);
  filter_.set_state_sink([this](const nav::NavigatorState& s, std::optional<bus::UtcTime> utc) {
    storage_.state(s, utc);
  });
  auto journal = plansd::journal(&storage_, log_);
  filter_.set_fix_sink([this, on_fix = std::move(journal.on_fix)](const nav::FixReport& f,
                                                                  std::optional<bus::UtcTime> utc) {
    if (on_fix) on_fix(f, utc);
    api::publish_fix(stream_, f, utc);
  });
  filter_.set_event_sink([this, on_event = std::move(journal.on_event)](const daemon::CoreEvent& e) {
    on_event(e);
    api::publish_event(stream_, e.time, daemon::name(e.kind), e.detail);
  });
  filter_.set_step_sink(std::move(journal.on_step));
}

Pipeline::~Pipeline() = default;

void Pipeline::start_api() {
  if (!config_.api.enabled) return;
  api::ApiConfig ac{config_.api.listen.host, config_.api.listen.port};
  ac.max_stream_clients = config_.api.max_stream_clients;
  ac.auth = auth_;
  server_ = std::make_unique<api::ApiServer>(ac, publisher_, &storage_, &storage_.records(), &stream_);
  add_operator_endpoints(*server_, operator_context_);
  server_->set_metrics_source([this] {
    api::DaemonMetrics m;
    const auto w = storage_.writer_status();
    m.storage = api::DaemonMetrics::Storage{w.rows_written, w.dropped_rows, w.pending_rows, w.ok};
    m.bus_queue = api::DaemonMetrics::Queue{filter_.queue().depth(), filter_.queue().capacity()};
    const auto steps = filter_.step_stats();
    m.filter_steps = api::DaemonMetrics::Steps{steps.steps, steps.seconds_total, steps.seconds_max};
    return m;
  });
  server_->start();
  log_.info("API listening on " + config::format_listen_address(config_.api.listen) + " (port " +
            std::to_string(server_->port()) + ")");
}

void Pipeline::start_outputs() {
  const auto listen = [](const config::ListenAddress& a, int max_clients) {
    outputs::ListenConfig l;
    l.host = a.host;
    l.port = a.port;
    l.max_clients = max_clients;
    return l;
  };
  if (config_.gpsd_out.enabled) {
    gpsd_out_ = std::make_unique<outputs::GpsdServer>(listen(config_.gpsd_out.listen, config_.gpsd_out.max_clients),
                                                      publisher_, PLANS_VERSION, "plansd " PLANS_VERSION);
    gpsd_out_->start();
    log_.info("gpsd protocol listening on " + config::format_listen_address(config_.gpsd_out.listen) + " (port " +
              std::to_string(gpsd_out_->port()) + ")");
  }
  if (config_.nmea_out.enabled) {
    nmea_out_ = std::make_unique<outputs::NmeaServer>(listen(config_.nmea_out.listen, config_.nmea_out.max_clients),
                                                      publisher_);
    nmea_out_->start();
    log_.info("NMEA 0183 out listening on " + config::format_listen_address(config_.nmea_out.listen) + " (port " +
              std::to_string(nmea_out_->port()) + ")");
  }
}

bus::External Pipeline::external(const bus::Snapshot* latest) {
  auto [health, problems, state] = storage_.health(log_);
  bus::External e{health, std::move(problems), std::move(state), {}, std::nullopt};
  if (gpsd_out_) e.links.gpsd_out = gpsd_out_->health();
  if (nmea_out_) e.links.nmea_out = nmea_out_->health();
  for (auto& s : sources_) s->tick(latest, running_, e);
  return e;
}

int Pipeline::run(const sigset_t& signals, daemon::Notifier& notifier) {
  storage_.restart(options_.started);
  filter_.start();
  for (auto& s : sources_) s->start();
  start_outputs();
  start_api();

  notifier.ready("started");
  log_.notice("plansd started");
  const auto watchdog = notifier.watchdog_interval();
  auto tick = options_.tick;
  if (watchdog) tick = std::min(tick, std::chrono::duration_cast<std::chrono::milliseconds>(*watchdog / 3));
  int exit_status = 0;
  std::string stop_reason = "stopping";
  bool finished = false;
  auto last_status = std::chrono::steady_clock::now() - std::chrono::hours(1);
  for (;;) {
    const timespec timeout{static_cast<time_t>(tick.count() / 1000), static_cast<long>(tick.count() % 1000) * 1000000L};
    siginfo_t info{};
    const int sig = sigtimedwait(&signals, &info, &timeout);
    if (sig == SIGTERM || sig == SIGINT) {
      stop_reason = std::string("stopping on ") + (sig == SIGTERM ? "SIGTERM" : "SIGINT");
      log_.notice(stop_reason);
      break;
    }
    if (sig == SIGHUP) {
      notifier.reloading();
      if (options_.on_hup) options_.on_hup(running_);
      notifier.ready("reloaded");
    }
    const auto snap = publisher_.latest();
    filter_.set_external(external(snap.get()));
    notifier.watchdog();
    if (std::chrono::steady_clock::now() - last_status >= std::chrono::seconds(10)) {
      last_status = std::chrono::steady_clock::now();
      notifier.status(status_line(snap.get()));
    }
    if (!finished && !sources_.empty() &&
        std::all_of(sources_.begin(), sources_.end(), [](const auto& s) { return s->finished(); })) {
      finished = true;
      log_.notice(options_.finished);
      if (options_.stop_when_finished) {
        stop_reason = options_.finished;
        break;
      }
      storage_.restart(options_.finished);
    }
  }
  notifier.stopping();
  storage_.restart(stop_reason);
  if (server_) server_->stop();
  if (gpsd_out_) gpsd_out_->stop();
  if (nmea_out_) nmea_out_->stop();
  for (auto& s : sources_) s->stop();
  filter_.stop();  // its final state goes to storage
  if (!storage_.flush()) log_.warning("storage: not everything could be written before the stop");
  log_.notice("final state: " + status_line(filter_.final_snapshot().get()));
  return exit_status;
}

}  // namespace plans::plansd
