// plansd: the PLANS navigation daemon.
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "daemon/config/config.hpp"
#include "daemon/core/log.hpp"
#include "daemon/core/replay.hpp"
#include "daemon/plansd/live.hpp"
#include "daemon/plansd/paced_replay.hpp"
#include "daemon/plansd/persistence.hpp"
#include "daemon/plansd/replay_report.hpp"
#include "daemon/plansd/setup.hpp"

namespace {

constexpr const char* kUsage = R"(usage: plansd [--config FILE] [--record DIR] [--listen HOST:PORT] [--db FILE]
       plansd --replay DIR [--config FILE] [--db FILE] [--track-csv FILE] [--lenient]
       plansd --replay DIR --pace X [--hold] [--config FILE] [--db FILE] [--listen HOST:PORT] [--lenient]
       plansd --check-config FILE
       plansd --print-config [--config FILE]

The PLANS navigation daemon: dead reckoning from the gyro and odometer (SocketCAN), blended with the
flux valve, barometer, elevation map and satellite fixes (serial NMEA receiver) by an 8-state
extended Kalman filter; the solution is served over HTTP/JSON (default 127.0.0.1:8947, /api/v1).

  --config FILE       configuration (TOML; every key and default: /etc/plans/plansd.toml).
                      Default /etc/plans/plansd.toml when it exists, else the built-in defaults.
  --record DIR        also write the raw traffic to DIR/can.log and DIR/nmea.log (replayable)
  --listen HOST:PORT  the API's address, overriding [api] listen
  --db FILE           the SQLite database, overriding [storage] database (default
                      /var/lib/plans/plans.db); with --replay the session is stored in it
  --replay DIR        run a recorded session (DIR/can.log, DIR/nmea.log; DIR/session.toml is read as
                      the configuration when --config is not given) as fast as the CPU allows, then
                      exit; prints a summary on stderr: lines read and refused per file and
                      reason (the first 5 of each named with their line numbers), frames and
                      sentences the decoders rejected, and the session time of the accepted lines.
                      A line is refused when it cannot be read (timestamp, frame, prefix) or its
                      timestamp goes back by more than [bus] reorder_window_s; exit status 1 then
  --pace X            with --replay: replay the session at X times real time (X > 0: 1 as recorded,
                      60 a minute a second) with everything up as live: the API (its stream and
                      operator endpoints), storage and the filter thread on the session's clock
                      (the recorded time, held back to the feed so no line is ever late). Exits at
                      the end with the fast replay's summary and exit status. /api/v1/health carries
                      `replay` (lines read, refused and rejected per file and reason). Stored in
                      --db FILE; without it in a temporary database removed at exit: a replay never
                      writes the configured [storage] database (the vehicle's own record)
  --hold              with --pace: after the last line stay up, answering on the final state, until
                      SIGTERM or SIGINT (exit status as without --hold)
  --lenient           with --replay: exit 0 even when lines were refused (still reported)
  --track-csv FILE    with --replay (not --pace): write the fused 1 Hz track as CSV ("-" for stdout), one row per
                      track point once the session has given UTC (docs/interfaces.md, "Track CSV")
  --check-config FILE validate the configuration and exit (0 valid, 1 invalid: every error listed)
  --print-config      print the effective configuration as TOML and exit
  --help, --version

API (under /api/v1; every endpoint with its bodies and answers: GET /api/v1/openapi.json, api/README.md):
  reads (GET)  position, state, health, track?since=&until=&limit=&smoothed=, fixes, events (paged
               like track), track.geojson, track.gpx, waypoints, waypoints/ID, waypoints.gpx, route,
               steer, mode, calibration, openapi.json; stream (Server-Sent Events: position and steer
               1 Hz, health, event, fix; at most [api] max_stream_clients); /metrics (Prometheus text)
  writes       POST waypoints, waypoints.gpx (import), fix (manual fix), start (start position),
               mode (gyro, odometer_invalid), dg-reset, calibration/magnetic and calibration/survey
               ({"action": "start"|"stop"|"cancel"}); PUT waypoints/ID, route; DELETE waypoints/ID
Writes need "Authorization: Bearer TOKEN", the contents of [api] token_file (default
/etc/plans/api-token; plansctl reads it): none 401, wrong 403. Off a loopback address reads need it
too, and plansd refuses to start there without a token file. Bodies are JSON (at most 64 KiB; GPX at
most 4 MiB) and unknown fields are a 400 naming them. A connection that has not sent its whole
request within 2 s is closed; past 1024 open connections a new one is answered 503 at once.

For other vehicle software (docs/integration.md; off unless enabled, live and with --pace):
  [gpsd_out] the gpsd protocol (default 127.0.0.1:2948): gpspipe -w 127.0.0.1:2948, cgps, Python's
             gps module read TPV (status 6 GNSS-aided, 5 dead reckoning) and ATT each second
  [nmea_out] NMEA 0183 over TCP (default 127.0.0.1:10110; OpenCPN, Signal K): talker IN, GGA, RMC,
             HDT, VTG, GST, ZDA each second
/api/v1/health `links.gpsd_out`, `links.nmea_out`: state, port, clients, messages sent, drops.

Signals: SIGTERM/SIGINT stop gracefully; SIGHUP reads the configuration again and applies what can
change while running ([log] level, [receiver] aiding, [record] dir; the recording's files are
reopened, for logrotate); other changes are logged as needing a restart.
Logs go to stderr with syslog priority prefixes (journald shows the levels).
Exit status: 0 done, 1 failed (bad configuration, data or input; with --replay also a refused
line), 2 bad usage.
)";

struct Options {
  std::optional<std::filesystem::path> config, record, replay, track_csv, check, db;
  std::optional<std::string> listen;
  std::optional<double> pace;
  bool print_config = false;
  bool lenient = false;
  bool hold = false;
};

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// --pace X: recorded seconds per wall second, a finite number > 0.
double pace_value(const std::string& text) {
  std::size_t used = 0;
  double x = 0;
  try {
    x = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(x)) throw UsageError("--pace needs a number, not '" + text + "'");
  if (x <= 0) throw UsageError("--pace must be > 0 (recorded seconds per second), not " + text);
  return x;
}

Options parse(const std::vector<std::string>& args) {
  Options o;
  const std::map<std::string, std::optional<std::filesystem::path> Options::*> paths{
      {"--config", &Options::config}, {"--record", &Options::record}, {"--replay", &Options::replay},
      {"--track-csv", &Options::track_csv}, {"--check-config", &Options::check}, {"--db", &Options::db}};
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--print-config" || a == "--lenient" || a == "--hold") {
      (a == "--lenient" ? o.lenient : a == "--hold" ? o.hold : o.print_config) = true;
      continue;
    }
    const bool is_listen = a == "--listen", is_pace = a == "--pace";
    const auto p = paths.find(a);
    if (p == paths.end() && !is_listen && !is_pace) throw UsageError("unknown option '" + a + "'");
    if (i + 1 >= args.size() || args[i + 1].empty()) throw UsageError(a + " needs a value");
    if (is_listen) {
      o.listen = args[++i];
    } else if (is_pace) {
      if (o.pace) throw UsageError("--pace given twice");
      o.pace = pace_value(args[++i]);
    } else {
      if (o.*(p->second)) throw UsageError(a + " given twice");
      o.*(p->second) = std::filesystem::path(args[++i]);
    }
  }
  if (o.track_csv && !o.replay) throw UsageError("--track-csv needs --replay");
  if (o.lenient && !o.replay) throw UsageError("--lenient needs --replay");
  if (o.pace && !o.replay) throw UsageError("--pace needs --replay");
  if (o.hold && !o.pace) throw UsageError("--hold needs --pace");
  if (o.pace && o.track_csv) throw UsageError("--track-csv is the fast replay's (without --pace): the API's /track serves a paced one");
  if (o.check && (o.replay || o.record || o.print_config)) throw UsageError("--check-config stands alone");
  if (o.replay && o.record) throw UsageError("--record and --replay exclude each other");
  return o;
}

plans::config::DaemonConfig configuration(const Options& o) {
  namespace fs = std::filesystem;
  std::optional<fs::path> file = o.config;
  if (!file && o.replay && fs::exists(*o.replay / "session.toml")) file = *o.replay / "session.toml";
  if (!file && !o.replay && fs::exists("/etc/plans/plansd.toml")) file = "/etc/plans/plansd.toml";
  auto c = file ? plans::config::load_config(*file) : plans::config::default_config();
  if (o.listen) c.api.listen = plans::config::parse_listen_address(*o.listen);
  if (o.record) c.record.dir = *o.record;
  if (o.db) c.storage.database = *o.db;
  return c;
}

int replay(const Options& o, const plans::config::DaemonConfig& c, plans::daemon::Logger& log) {
  using namespace plans;
  const auto data = plansd::load_data(c);
  std::ofstream file;
  std::ostream* csv = nullptr;
  if (o.track_csv) {
    if (*o.track_csv == "-") {
      csv = &std::cout;
    } else {
      file.open(*o.track_csv);
      if (!file) throw std::runtime_error("cannot write " + o.track_csv->string());
      csv = &file;
    }
    *csv << daemon::track_csv_header() << "\n";
  }
  daemon::ReplayOptions ro;
  ro.dir = *o.replay;
  ro.core = plansd::core_config(c);
  ro.layout = can::Layout(c.can.base_id);
  ro.reorder_window = std::chrono::microseconds(std::llround(c.bus.reorder_window_s * 1e6));
  ro.model = &data->model;
  ro.map = &data->map;
  // With --db the session is also stored, as plansd would have stored it live.
  std::unique_ptr<plansd::Persistence> storage;
  if (o.db) storage = std::make_unique<plansd::Persistence>(c, ro.core, log, plansd::RecordClock::session);
  ro.on_track = [csv, &storage](const daemon::TrackPoint& p) {
    // Before the session gives UTC a point has no time: the CSV, like the track table, starts at UTC.
    if (csv && p.time) *csv << daemon::track_csv_line(p) << "\n";
    if (storage) storage->track(p);
  };
  if (storage) {
    ro.on_state = [&storage](const nav::NavigatorState& s, std::optional<bus::UtcTime> utc) { storage->state(s, utc); };
  }
  auto journal = plansd::journal(storage.get(), log);
  ro.on_fix = std::move(journal.on_fix);
  ro.on_event = std::move(journal.on_event);
  if (storage) storage->restart(std::string("plansd ") + PLANS_VERSION + " replay of " + o.replay->string() + " started");
  ro.on_step = std::move(journal.on_step);
  const auto r = daemon::replay(ro);
  if (storage) storage->restart("replay of " + o.replay->string() + " finished");
  if (storage && !storage->flush()) log.warning("storage: not everything could be written");
  if (csv) csv->flush();
  const auto refused = plansd::log_replay_summary(r, *o.replay, log);
  if (r.final_snapshot && r.final_snapshot->initialised) {
    const auto& s = *r.final_snapshot;
    char summary[320];
    std::snprintf(summary, sizeof summary, "final: %.6f %.6f, heading %.2f deg, sigma %.0f/%.0f m, %s",
                  s.solution.position.lat_rad / geodesy::deg, s.solution.position.lon_rad / geodesy::deg,
                  s.solution.heading_rad / geodesy::deg, s.solution.sigma_north_m, s.solution.sigma_east_m,
                  std::string(bus::name(s.health)).c_str());
    log.notice(summary);
  } else {
    log.warning("the filter never started: no start position in the configuration and no fix in the session");
  }
  return plansd::replay_exit_status(refused, o.lenient, log);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace plans;
  const std::vector<std::string> args(argv + 1, argv + argc);
  for (const auto& a : args) {
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return 0;
    }
    if (a == "--version") {
      std::cout << "plansd " PLANS_VERSION "\n";
      return 0;
    }
  }
  daemon::Logger log(std::cerr);
  Options o;
  try {
    o = parse(args);
  } catch (const UsageError& e) {
    std::cerr << "plansd: " << e.what() << "\n(see 'plansd --help')\n";
    return 2;
  }
  try {
    if (o.check) {
      config::load_config(*o.check);
      std::cout << o.check->string() << ": valid\n";
      return 0;
    }
    const auto c = configuration(o);
    if (o.print_config) {
      std::cout << config::to_toml(c);
      return 0;
    }
    log.set_threshold(plansd::log_threshold(c.log.level));
    if (o.replay && o.pace) return plansd::run_paced(c, {*o.replay, *o.pace, o.hold, o.lenient, o.db}, log);
    if (o.replay) return replay(o, c, log);
    return plansd::run_live(c, log, [&o] { return configuration(o); });
  } catch (const config::ConfigError& e) {
    std::cerr << e.what() << (std::string(e.what()).ends_with("\n") ? "" : "\n");
    return 1;
  } catch (const std::exception& e) {
    log.err(std::string("plansd: ") + e.what());
    return 1;
  }
}
