#include "daemon/plansd/paced_replay.hpp"

#include <stdlib.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "daemon/core/paced.hpp"
#include "daemon/plansd/pipeline.hpp"
#include "daemon/plansd/replay_report.hpp"

namespace plans::plansd {

namespace {

// The recorded lines as the pipeline's one source; its counts go to /health's `replay`.
class PacedSource : public Source {
 public:
  PacedSource(daemon::SessionReader& reader, daemon::PacedClock& clock, std::chrono::microseconds window,
              const std::filesystem::path& dir, daemon::FilterThread& filter)
      : feeder_(reader, clock, window, dir.string(), [&filter](bus::Measurement m) { filter.queue().push(std::move(m)); }) {}
  void start() override { feeder_.start(); }
  void stop() override { feeder_.stop(); }
  void tick(const bus::Snapshot*, const config::DaemonConfig&, bus::External& e) override { e.replay = feeder_.status(); }
  bool finished() const override { return feeder_.finished(); }
  daemon::ReplayResult result() const { return feeder_.result(); }

 private:
  daemon::PacedFeeder feeder_;
};

// A database of its own for a replay without --db, in a fresh temporary directory removed at exit.
class TemporaryDatabase {
 public:
  TemporaryDatabase() {
    std::string pattern = (std::filesystem::temp_directory_path() / "plansd-replay-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) {
      throw std::runtime_error("cannot create a temporary directory like " + pattern + " for the replay's database");
    }
    dir_ = pattern;
  }
  ~TemporaryDatabase() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  TemporaryDatabase(const TemporaryDatabase&) = delete;
  TemporaryDatabase& operator=(const TemporaryDatabase&) = delete;
  std::filesystem::path path() const { return dir_ / "plans.db"; }

 private:
  std::filesystem::path dir_;
};

std::string pace_text(double pace) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%gx", pace);
  return buf;
}

}  // namespace

int run_paced(const config::DaemonConfig& config, const PacedReplay& replay, daemon::Logger& log) {
  const sigset_t signals = block_signals();
  daemon::Notifier notifier;
  config::DaemonConfig c = config;
  c.record.dir.clear();  // a replay is not recorded again
  std::optional<TemporaryDatabase> temporary;
  if (replay.db) {
    c.storage.database = *replay.db;
  } else {
    temporary.emplace();
    c.storage.database = temporary->path();
    log.notice("storing the replayed session in " + c.storage.database.string() +
               ", removed at exit (--db FILE keeps it)");
  }
  const api::AuthConfig auth = c.api.enabled ? api_auth(c.api, log) : api::AuthConfig{};
  const auto data = load_data(c);
  const auto window = std::chrono::microseconds(std::llround(c.bus.reorder_window_s * 1e6));
  daemon::SessionReader reader(replay.dir, can::Layout(c.can.base_id), window);
  // An empty session starts and ends at once, on a clock that never moves.
  daemon::PacedClock clock(reader.peek().value_or(bus::BusTime{}), replay.pace, window);

  PipelineOptions options;
  options.record_clock = RecordClock::session;
  options.clock = [&clock] { return clock.now(); };
  // The recording's timestamps are Unix time (candump -l's, and the session recorder's): until the
  // recorded receiver gives UTC, they are the session's UTC, as the system clock is live.
  options.utc_minus_bus = std::chrono::microseconds(0);
  const std::string what = "replay of " + replay.dir.string() + " at " + pace_text(replay.pace) + " real time";
  options.started = std::string("plansd ") + PLANS_VERSION + " " + what + " started";
  // The end of the feed is noticed within a tick: a short one, so the replay ends on time.
  options.tick = std::chrono::milliseconds(100);
  options.stop_when_finished = !replay.hold;
  options.finished = what + " finished" + (replay.hold ? ": holding the final state until SIGTERM or SIGINT" : "");
  Pipeline pipeline(c, *data, auth, log, std::move(options));
  auto source = std::make_unique<PacedSource>(reader, clock, window, replay.dir, pipeline.filter());
  const PacedSource& feed = *source;
  pipeline.add(std::move(source));
  pipeline.run(signals, notifier);
  const auto refused = log_replay_summary(feed.result(), replay.dir, log);
  return replay_exit_status(refused, replay.lenient, log);
}

}  // namespace plans::plansd
