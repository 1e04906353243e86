// plansd's memory: the SQLite database (storage/) wired to the filter. At start it opens (or
// refuses) the file and decides whether to resume from the latest snapshot; while running the
// filter's 1 Hz track and periodic full state go to the writer thread; the API's /track reads it.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "api/track.hpp"
#include "daemon/config/config.hpp"
#include "daemon/core/filter_core.hpp"
#include "daemon/core/log.hpp"
#include "storage/reader.hpp"
#include "storage/writer.hpp"
#include "tools/records/stored_records.hpp"

namespace plans::plansd {

// Which clock the rows' times are on. live: the receiver's UTC, and the system clock for what comes
// before it (start-up events, events before the first UTC). session (a replay): the session's UTC
// only; what comes before the session's first UTC is stamped with that first UTC, so every row of a
// replayed session lies inside the session's time.
enum class RecordClock { live, session };

class Persistence : public api::TrackSource {
 public:
  // Opens or creates the database (throws storage::UnusableDatabase with a clear message when it is
  // refused), decides the start (resume or cold start, written into core), starts the writer.
  Persistence(const config::DaemonConfig& config, daemon::CoreConfig& core, daemon::Logger& log,
              RecordClock clock = RecordClock::live);
  ~Persistence() override;

  void track(const daemon::TrackPoint& p);
  void state(const nav::NavigatorState& s, std::optional<bus::UtcTime> utc);
  void fix(const nav::FixReport& f, std::optional<bus::UtcTime> utc);
  void event(const daemon::CoreEvent& e);
  void step(const nav::SmootherStep& s, std::optional<bus::UtcTime> utc, bus::Health health);
  // The daemon starting or stopping (a restart event), with why.
  void restart(const std::string& detail);
  // An event of the daemon's own (not the filter's), e.g. a waypoint reached; `when` is the
  // solution's UTC (none: the system clock, as for the filter's events before UTC).
  void note(storage::EventKind kind, std::string detail, std::optional<bus::UtcTime> when);
  // The calibrations the filter was given at start (the latest of each kind in the database).
  // The calibrations in use: those given at start, each replaced by a calibration made since.
  std::vector<storage::CalibrationRow> calibrations() const;
  // A calibration made while running (a calibration drive): stored, an event recorded ("made: " +
  // detail), and in use from now on (the snapshots say so; it replaces the one of its kind).
  void calibrated(const storage::CalibrationRow& row, const std::string& detail);
  // For the filter's health: the writer's state as (health, problems, "ok" or the fault). A new file
  // started because the old one was removed is logged once and shown for a minute.
  std::tuple<bus::Health, std::vector<std::string>, std::string> health(daemon::Logger& log);
  bool flush();
  storage::WriterStatus writer_status() const;  // for /metrics: rows written, waiting, dropped
  api::TrackPage query(std::optional<bus::UtcTime> since, std::optional<bus::UtcTime> until, int limit,
                       bool smoothed) const override;
  // The stored fixes and events, for the API's /fixes and /events.
  const records::StoredRecords& records() const { return records_; }

 private:
  std::filesystem::path path_;
  records::StoredRecords records_{path_};
  std::string vehicle_, fingerprint_;
  mutable std::mutex in_use_mutex_;  // calibrated() and state() on the filter thread, readers anywhere
  std::vector<storage::CalibrationRow> in_use_;
  static constexpr std::int64_t kNoTrack = std::numeric_limits<std::int64_t>::min();
  std::atomic<std::int64_t> newest_track_us_{kNoTrack};  // UTC µs of the newest track row pushed
  static constexpr std::chrono::seconds kRecreatedShown{60};
  std::uint64_t recreations_seen_ = 0;
  std::optional<std::chrono::steady_clock::time_point> recreated_at_;
  std::string recreated_why_;
  // An event for the record: stamped now (live) or held until the session's first UTC (session).
  void record(std::optional<storage::UtcTime> when, storage::EventKind kind, std::string detail);
  void seen_utc(storage::UtcTime t);  // session clock: the first UTC releases the held events

  RecordClock clock_;
  std::mutex session_mutex_;
  std::optional<storage::UtcTime> session_utc_;  // the latest session UTC seen
  std::vector<storage::EventRow> held_;          // events before the session's first UTC
  std::unique_ptr<storage::Writer> writer_;  // last: its thread calls the clock above
};

// Puts the latest calibration of each kind into the filter's configuration (and, when one is newer
// than the resumed state's, the odometer scale into that state); returns what was applied, each
// with a line for the log. `snapshot` is the state being resumed (its calibrations in use), if any.
struct AppliedCalibration {
  storage::CalibrationRow row;
  std::string description;
};
std::vector<AppliedCalibration> apply_calibrations(const storage::Reader& reader,
                                                   const std::optional<storage::SnapshotRow>& snapshot,
                                                   daemon::CoreConfig& core);

// What plansd does with the filter's fixes and events, live and in a replay: they go to storage (if
// any) and the events to the log too (a sensor fault as a warning, the rest as notices).
struct Journal {
  daemon::FilterCore::FixSink on_fix;
  daemon::FilterCore::EventSink on_event;
  daemon::FilterCore::StepSink on_step;  // the smoother's record, to storage
};
Journal journal(Persistence* storage, daemon::Logger& log);

// Which vehicle and which configuration a snapshot belongs to.
std::string vehicle_id();
std::string config_fingerprint(const config::DaemonConfig& c);

}  // namespace plans::plansd
