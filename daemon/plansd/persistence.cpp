#include "daemon/plansd/persistence.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "storage/resume.hpp"
#include "storage/schema.hpp"

namespace plans::plansd {

std::string vehicle_id() {
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  return host;
}

std::string config_fingerprint(const config::DaemonConfig& c) {
  // What a stored state depends on: the filter and the sensor layout, not where the API listens or
  // where the vehicle started (a resumed state replaces the start).
  config::DaemonConfig f = config::default_config();
  f.filter = c.filter;
  f.filter.start.reset();
  f.can.base_id = c.can.base_id;
  return storage::config_fingerprint(config::to_toml(f));
}

std::vector<AppliedCalibration> apply_calibrations(const storage::Reader& reader,
                                                   const std::optional<storage::SnapshotRow>& snapshot,
                                                   daemon::CoreConfig& core) {
  std::vector<AppliedCalibration> applied;
  for (auto kind : {storage::CalibrationKind::magnetic, storage::CalibrationKind::odometer_scale,
                    storage::CalibrationKind::gyro_misalignment}) {
    auto row = reader.latest_calibration(kind);
    if (!row) continue;
    storage::check(*row);
    const auto& v = row->values;
    char what[200];
    switch (kind) {
      case storage::CalibrationKind::magnetic:
        core.filter.magnetic_deviation = calibration::MagneticDeviation{v[0], v[1], v[2], v[3], v[4], v[5]};
        std::snprintf(what, sizeof what,
                      "flux-valve deviation c0 %.2f, a1 %.2f, b1 %.2f, a2 %.2f, b2 %.2f deg (site declination %.2f deg)",
                      v[0] / geodesy::deg, v[1] / geodesy::deg, v[2] / geodesy::deg, v[3] / geodesy::deg,
                      v[4] / geodesy::deg, v[5] / geodesy::deg);
        break;
      case storage::CalibrationKind::odometer_scale: {
        core.filter.dr.metres_per_pulse = v[0];
        // The resumed state carries the scale it had refined from the old calibration; a newer
        // calibration than the ones that state ran with replaces it.
        bool newer = false;
        if (core.resume && snapshot) {
          newer = std::none_of(snapshot->calibration.begin(), snapshot->calibration.end(),
                               [&](const storage::CalibrationRow& c) { return c == *row; });
          if (newer) core.resume->state.metres_per_pulse = v[0];
        }
        std::snprintf(what, sizeof what, "odometer scale %.6f m/pulse%s", v[0],
                      newer ? " (newer than the resumed state's: replaces its scale)" : "");
        break;
      }
      case storage::CalibrationKind::gyro_misalignment:
        core.filter.gyro_misalignment_rad = v[0];
        std::snprintf(what, sizeof what, "gyro misalignment %.3f deg", v[0] / geodesy::deg);
        break;
    }
    applied.push_back({*row, std::string(what) + ", " + row->method + ", obtained " + storage::iso8601(row->obtained)});
  }
  return applied;
}

Persistence::Persistence(const config::DaemonConfig& c, daemon::CoreConfig& core, daemon::Logger& log,
                         RecordClock clock)
    : path_(c.storage.database), vehicle_(vehicle_id()), fingerprint_(config_fingerprint(c)), clock_(clock) {
  std::error_code ec;
  std::filesystem::create_directories(path_.parent_path().empty() ? "." : path_.parent_path(), ec);
  storage::OpenOptions open;
  open.create_fresh_if_unusable = c.storage.create_fresh_if_unusable;
  open.vehicle_id = vehicle_;
  open.config_fingerprint = fingerprint_;
  // A database refused as unusable stops the start (the operator decides, unless configured to
  // start a fresh one). One that cannot be written now (read-only, disk full) does not: plansd
  // navigates, reads what it can, and the writer keeps retrying.
  std::string unwritable;
  try {
    auto opened = storage::open_or_create(path_, open);
    if (!opened.notice.empty()) log.warning("storage: " + opened.notice);
    log.info("storage: " + path_.string() + (opened.created ? " (created)" : ""));
  } catch (const storage::UnusableDatabase&) {
    throw;
  } catch (const storage::StorageError& e) {
    unwritable = e.what();
    log.err(std::string("storage: ") + e.what() + "; navigating without it until it can be written");
  }
  const auto now = std::chrono::floor<std::chrono::microseconds>(std::chrono::system_clock::now());
  std::optional<storage::Reader> reader;
  std::optional<storage::SnapshotRow> snapshot;
  try {
    reader.emplace(path_);
    snapshot = reader->latest_snapshot();
  } catch (const storage::StorageError& e) {
    if (unwritable.empty()) throw;  // opened a moment ago, unreadable now: not a state to guess in
    reader.reset();
    log.warning(std::string("storage: cannot read the saved state either: ") + e.what());
  }
  auto decision = storage::decide(snapshot, now,
                                  std::chrono::microseconds(std::llround(c.storage.resume_max_age_s * 1e6)),
                                  vehicle_, fingerprint_);
  if (!reader) decision.message = "cold start: the database cannot be read (" + unwritable + ")";
  if (decision.resume && decision.state) {
    core.resume = daemon::CoreConfig::Resume{*decision.state, decision.gap_s};
  }
  core.start_note = decision.message;
  log.notice(decision.message);
  const auto calibrations =
      reader ? apply_calibrations(*reader, decision.resume ? snapshot : std::nullopt, core) : std::vector<AppliedCalibration>{};
  for (const auto& applied : calibrations) {
    log.notice("calibration applied: " + applied.description);
    in_use_.push_back(applied.row);
  }
  // The operator's modes outlive a restart: what was set on drifting ice still holds.
  if (reader) {
    try {
      if (const auto modes = reader->operator_modes()) {
        core.operator_gyro_mode = modes->gyro_mode;
        core.odometer_invalid = modes->odometer_invalid;
        log.notice(std::string("operator modes restored: gyro mode ") +
                   (modes->gyro_mode ? std::string(nav::name(*modes->gyro_mode)) : std::string("as the unit reports")) +
                   ", odometer-invalid mode " + (modes->odometer_invalid ? "on" : "off"));
      }
    } catch (const storage::StorageError& e) {
      log.warning(std::string("storage: the operator's modes cannot be read, the unit's apply: ") + e.what());
    }
  }

  storage::WriterOptions w;
  w.database = path_;
  w.open = open;
  w.open.quick_check = false;  // just checked
  storage::RetentionPolicy retention;
  if (c.storage.retention_days > 0) {
    retention.max_age = std::chrono::microseconds(static_cast<std::int64_t>(c.storage.retention_days) * 86400LL * 1000000LL);
  }
  retention.max_bytes = static_cast<std::uint64_t>(c.storage.retention_max_mb) * 1024ULL * 1024ULL;
  w.retention = retention;
  // Retention's "now" is the newest track time stored (the receiver's UTC), so a replayed session
  // from another year is not pruned as it is written, and a wrong system clock prunes nothing it
  // should keep. Before the first track row: the system clock.
  w.clock = [this] {
    const std::int64_t us = newest_track_us_.load(std::memory_order_relaxed);
    return us != kNoTrack ? storage::from_us(us)
                          : std::chrono::floor<std::chrono::microseconds>(std::chrono::system_clock::now());
  };
  w.on_retention = [&log](const std::string& what) { log.notice("storage: " + what); };
  writer_ = std::make_unique<storage::Writer>(w);
  record(std::nullopt, decision.resume ? storage::EventKind::resume : storage::EventKind::cold_start, decision.message);
  for (const auto& applied : calibrations) {
    record(std::nullopt, storage::EventKind::calibration, "applied: " + applied.description);
  }
}

void Persistence::record(std::optional<storage::UtcTime> when, storage::EventKind kind, std::string detail) {
  if (clock_ == RecordClock::live) {
    writer_->push(storage::EventRow{when ? *when : std::chrono::floor<std::chrono::microseconds>(std::chrono::system_clock::now()),
                                    kind, std::move(detail)});
    return;
  }
  if (when) seen_utc(*when);
  const std::lock_guard lock(session_mutex_);
  if (!session_utc_) {
    held_.push_back(storage::EventRow{{}, kind, std::move(detail)});
    return;
  }
  writer_->push(storage::EventRow{when ? *when : *session_utc_, kind, std::move(detail)});
}

void Persistence::seen_utc(storage::UtcTime t) {
  if (clock_ != RecordClock::session) return;
  const std::lock_guard lock(session_mutex_);
  const bool first = !session_utc_;
  if (first || t > *session_utc_) session_utc_ = t;
  if (!first) return;
  for (auto& e : held_) {
    e.time = t;
    writer_->push(std::move(e));
  }
  held_.clear();
}

void Persistence::fix(const nav::FixReport& f, std::optional<bus::UtcTime> utc) {
  if (!utc) return;  // the fixes are keyed by UTC
  seen_utc(*utc);
  storage::FixRow r;
  r.time = *utc;
  r.source = f.type == nav::Fusion::transit  ? storage::FixSource::transit
             : f.type == nav::Fusion::manual ? storage::FixSource::manual
                                             : storage::FixSource::gnss;
  r.lat_deg = f.lat_rad / geodesy::deg, r.lon_deg = f.lon_rad / geodesy::deg;
  r.sigma_m = f.sigma_m;
  r.innovation_north_m = f.innovation_north_m, r.innovation_east_m = f.innovation_east_m;
  r.test_ratio = f.test_ratio;
  r.accepted = f.accepted;
  r.reason = f.reason;
  writer_->push(std::move(r));
}

void Persistence::event(const daemon::CoreEvent& e) {
  storage::EventKind kind = storage::EventKind::mode_change;
  switch (e.kind) {
    case daemon::CoreEventKind::mode_change: kind = storage::EventKind::mode_change; break;
    case daemon::CoreEventKind::dg_reset: kind = storage::EventKind::dg_reset; break;
    case daemon::CoreEventKind::sensor_fault: kind = storage::EventKind::sensor_fault; break;
    case daemon::CoreEventKind::sensor_recovery: kind = storage::EventKind::sensor_recovery; break;
    case daemon::CoreEventKind::odometer_invalid: kind = storage::EventKind::odometer_invalid; break;
    case daemon::CoreEventKind::start_position: kind = storage::EventKind::start_position; break;
  }
  // Before the receiver gives UTC: the system's clock live, the session's first UTC in a replay.
  record(e.time, kind, e.detail);
}

void Persistence::note(storage::EventKind kind, std::string detail, std::optional<bus::UtcTime> when) {
  record(when, kind, std::move(detail));
}

void Persistence::restart(const std::string& detail) { record(std::nullopt, storage::EventKind::restart, detail); }

Persistence::~Persistence() = default;

void Persistence::track(const daemon::TrackPoint& p) {
  if (!p.time) return;  // no UTC yet: the track is keyed by time
  seen_utc(*p.time);
  storage::TrackRow r;
  r.time = *p.time;
  r.lat_deg = p.lat_deg, r.lon_deg = p.lon_deg, r.height_m = p.height_m;
  r.heading_deg = std::fmod(std::fmod(p.heading_deg, 360.0) + 360.0, 360.0);
  r.speed_mps = std::abs(p.speed_mps), r.vn_mps = p.vn_mps, r.ve_mps = p.ve_mps;
  r.sigma_north_m = p.sigma_north_m, r.sigma_east_m = p.sigma_east_m, r.sigma_height_m = p.sigma_height_m;
  r.sigma_heading_deg = p.sigma_heading_deg;
  r.gyro_mode = std::string(storage::gyro_mode_name(p.gyro_mode));
  r.status = std::string(bus::name(p.health));
  const std::int64_t us = storage::to_us(r.time);
  if (us > newest_track_us_.load(std::memory_order_relaxed)) newest_track_us_.store(us, std::memory_order_relaxed);
  writer_->push(std::move(r));
}

void Persistence::step(const nav::SmootherStep& s, std::optional<bus::UtcTime> utc, bus::Health health) {
  writer_->push(storage::SmootherStepRow{utc, s, std::string(bus::name(health))});
}

void Persistence::state(const nav::NavigatorState& s, std::optional<bus::UtcTime> utc) {
  if (!utc) return;
  seen_utc(*utc);
  storage::SnapshotRow r;
  r.time = *utc;
  r.vehicle_id = vehicle_;
  r.config_fingerprint = fingerprint_;
  r.state = s;
  r.calibration = calibrations();
  writer_->push(std::move(r));
}

std::vector<storage::CalibrationRow> Persistence::calibrations() const {
  const std::lock_guard lock(in_use_mutex_);
  return in_use_;
}

void Persistence::calibrated(const storage::CalibrationRow& row, const std::string& detail) {
  storage::check(row);
  writer_->push(row);
  {
    const std::lock_guard lock(in_use_mutex_);
    std::erase_if(in_use_, [&](const storage::CalibrationRow& c) { return c.kind == row.kind; });
    in_use_.push_back(row);
  }
  record(row.obtained, storage::EventKind::calibration, "made: " + detail);
}

Journal journal(Persistence* storage, daemon::Logger& log) {
  Journal j;
  if (storage) {
    j.on_fix = [storage](const nav::FixReport& f, std::optional<bus::UtcTime> utc) { storage->fix(f, utc); };
    j.on_step = [storage](const nav::SmootherStep& s, std::optional<bus::UtcTime> utc, bus::Health h) {
      storage->step(s, utc, h);
    };
  }
  j.on_event = [storage, &log](const daemon::CoreEvent& e) {
    const std::string line = std::string(daemon::name(e.kind)) + ": " + e.detail;
    e.kind == daemon::CoreEventKind::sensor_fault ? log.warning(line) : log.notice(line);
    if (storage) storage->event(e);
  };
  return j;
}

std::tuple<bus::Health, std::vector<std::string>, std::string> Persistence::health(daemon::Logger& log) {
  const auto s = writer_->status();
  const auto now = std::chrono::steady_clock::now();
  // A removed or replaced file is noticed by the writer at its next commit, which opens it anew and
  // goes on at once: say so in the log, and in health for a while.
  if (s.recreations > recreations_seen_) {
    recreations_seen_ = s.recreations;
    recreated_at_ = now;
    recreated_why_ = "storage: " + s.last_fault + ": " + path_.string() + "; a new database file was started";
    log.warning(recreated_why_);
  }
  std::vector<std::string> problems;
  bus::Health health = bus::Health::ok;
  std::string state = "ok";
  if (recreated_at_ && now - *recreated_at_ < kRecreatedShown) {
    problems.push_back(recreated_why_);
    health = bus::Health::degraded;
  }
  if (!s.ok) {
    problems.push_back("storage: " + s.fault + " (" + std::to_string(s.pending_rows) + " rows waiting, " +
                       std::to_string(s.dropped_rows) + " dropped)");
    health = bus::Health::degraded;
    state = s.fault;
  }
  return {health, std::move(problems), std::move(state)};
}

bool Persistence::flush() {
  {
    // A session that never gave UTC: its events keep the system clock, and say so.
    const std::lock_guard lock(session_mutex_);
    const auto now = std::chrono::floor<std::chrono::microseconds>(std::chrono::system_clock::now());
    for (auto& e : held_) {
      e.time = now;
      e.detail += " (the session gave no UTC: stamped with the system clock)";
      writer_->push(std::move(e));
    }
    held_.clear();
  }
  return writer_->flush();
}

storage::WriterStatus Persistence::writer_status() const { return writer_->status(); }

api::TrackPage Persistence::query(std::optional<bus::UtcTime> since, std::optional<bus::UtcTime> until,
                                  int limit, bool smoothed) const {
  return records_.query(since, until, limit, smoothed);
}

}  // namespace plans::plansd
