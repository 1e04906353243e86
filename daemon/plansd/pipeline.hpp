// What plansd runs between its sources of measurements and its outputs, live and in a paced replay
// alike: storage, the filter thread and its sinks, the live stream, the API with the operator
// endpoints and the metrics, the main thread's loop (signals, the health from outside the filter,
// sd_notify) and the orderly stop. The sources differ: live the CAN and serial receivers
// (live.cpp), in a paced replay the feeder of the recorded lines (paced_replay.cpp).
#pragma once

#include <signal.h>

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "api/server.hpp"
#include "api/stream.hpp"
#include "bus/snapshot.hpp"
#include "daemon/config/config.hpp"
#include "daemon/core/filter_thread.hpp"
#include "daemon/core/log.hpp"
#include "daemon/core/systemd.hpp"
#include "daemon/plansd/operator.hpp"
#include "daemon/plansd/persistence.hpp"
#include "daemon/plansd/setup.hpp"
#include "outputs/gpsd_server.hpp"
#include "outputs/nmea_server.hpp"

namespace plans::plansd {

// A source of measurements: it pushes them into the filter's queue from its own thread.
class Source {
 public:
  virtual ~Source() = default;
  virtual void start() = 0;
  virtual void stop() = 0;
  // On the main thread, every tick: the source's links and their problems into `external`, and
  // whatever it does with the latest snapshot (the aiding sentence to the receiver).
  virtual void tick(const bus::Snapshot* latest, const config::DaemonConfig& running, bus::External& external) = 0;
  // A replay that has fed its last line; a live source never ends.
  virtual bool finished() const { return false; }
};

// Signals are taken synchronously by the main thread (Pipeline::run); every thread started after
// this inherits them blocked. Also ignores SIGXFSZ: a file-size limit reached by the database is a
// storage fault (EFBIG) that storage reports and recovers from, not a kill.
sigset_t block_signals();

// How a run differs from the live daemon's.
struct PipelineOptions {
  RecordClock record_clock = RecordClock::live;
  // The filter's bus clock and UTC − bus time before the receiver gives UTC; without a clock the
  // live ones (steady clock, the system clock's UTC).
  daemon::FilterThread::Clock clock;
  std::optional<std::chrono::microseconds> utc_minus_bus;
  std::string started;                        // the restart event at the start
  std::chrono::milliseconds tick{1000};       // the main loop's period (the watchdog may shorten it)
  bool stop_when_finished = false;            // stop once every source has finished (a paced replay)
  std::string finished = "sources finished";  // logged (and the stop's reason) when they have
  // SIGHUP: the configuration read again, applied to `running` (live: apply_reload).
  std::function<void(config::DaemonConfig& running)> on_hup;
};

class Pipeline {
 public:
  // Opens storage (resume or cold start), builds the filter thread with its sinks and the stream;
  // nothing runs yet. data must outlive the pipeline.
  Pipeline(const config::DaemonConfig& config, const Data& data, const api::AuthConfig& auth, daemon::Logger& log,
           PipelineOptions options);
  ~Pipeline();
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  daemon::FilterThread& filter() { return filter_; }
  // Before run(): started in the order added, after the filter; stopped in that order, before it.
  void add(std::unique_ptr<Source> source) { sources_.push_back(std::move(source)); }
  // Starts everything (the API last), waits for SIGTERM/SIGINT (or, with stop_when_finished, the
  // sources' end), stops in order: the API, the sources, the filter (its final state to storage).
  // Returns the exit status.
  int run(const sigset_t& signals, daemon::Notifier& notifier);

 private:
  void start_api();
  void start_outputs();
  bus::External external(const bus::Snapshot* latest);

  config::DaemonConfig config_;
  config::DaemonConfig running_;  // what SIGHUP has applied
  const api::AuthConfig auth_;
  daemon::Logger& log_;
  PipelineOptions options_;
  daemon::CoreConfig core_;
  Persistence storage_;  // decides resume or cold start into core_
  bus::SnapshotPublisher publisher_;
  // The live stream's subscribers: before the filter, which publishes its events and fixes to it.
  api::StreamHub stream_;
  daemon::FilterThread filter_;
  std::vector<std::unique_ptr<Source>> sources_;
  OperatorContext operator_context_;
  std::unique_ptr<api::ApiServer> server_;
  // For other vehicle software ([gpsd_out], [nmea_out]): each on its own thread, reading the snapshot.
  std::unique_ptr<outputs::GpsdServer> gpsd_out_;
  std::unique_ptr<outputs::NmeaServer> nmea_out_;
};

// The status line for systemd and the log: health, position, heading, speed, σ.
std::string status_line(const bus::Snapshot* s);

}  // namespace plans::plansd
