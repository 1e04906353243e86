#include "daemon/plansd/persistence.hpp"

#include <unistd.h>

#include <cmath>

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

Persistence::Persistence(const config::DaemonConfig& c, daemon::CoreConfig& core, daemon::Logger& log)
    : path_(c.storage.database), vehicle_(vehicle_id()), fingerprint_(config_fingerprint(c)) {
  std::error_code ec;
  std::filesystem::create_directories(path_.parent_path().empty() ? "." : path_.parent_path(), ec);
  storage::OpenOptions open;
  open.create_fresh_if_unusable = c.storage.create_fresh_if_unusable;
  open.vehicle_id = vehicle_;
  open.config_fingerprint = fingerprint_;
  {
    auto opened = storage::open_or_create(path_, open);
    if (!opened.notice.empty()) log.warning("storage: " + opened.notice);
    log.info("storage: " + path_.string() + (opened.created ? " (created)" : ""));
  }
  const storage::Reader reader(path_);
  const auto now = std::chrono::floor<std::chrono::microseconds>(std::chrono::system_clock::now());
  const auto decision = storage::decide(reader.latest_snapshot(), now,
                                        std::chrono::microseconds(std::llround(c.storage.resume_max_age_s * 1e6)),
                                        vehicle_, fingerprint_);
  if (decision.resume && decision.state) {
    core.resume = daemon::CoreConfig::Resume{*decision.state, decision.gap_s};
  }
  core.start_note = decision.message;
  log.notice(decision.message);

  storage::WriterOptions w;
  w.database = path_;
  w.open = open;
  w.open.quick_check = false;  // just checked
  storage::RetentionPolicy retention;
  retention.max_age = std::chrono::microseconds(static_cast<std::int64_t>(c.storage.retention_days) * 86400LL * 1000000LL);
  retention.max_bytes = static_cast<std::uint64_t>(c.storage.retention_max_mb) * 1024ULL * 1024ULL;
  w.retention = retention;
  writer_ = std::make_unique<storage::Writer>(w);
  writer_->push(storage::EventRow{now, decision.resume ? storage::EventKind::resume : storage::EventKind::cold_start,
                                  decision.message});
}

Persistence::~Persistence() = default;

void Persistence::track(const daemon::TrackPoint& p) {
  if (!p.time) return;  // no UTC yet: the track is keyed by time
  storage::TrackRow r;
  r.time = *p.time;
  r.lat_deg = p.lat_deg, r.lon_deg = p.lon_deg, r.height_m = p.height_m;
  r.heading_deg = std::fmod(std::fmod(p.heading_deg, 360.0) + 360.0, 360.0);
  r.speed_mps = std::abs(p.speed_mps), r.vn_mps = p.vn_mps, r.ve_mps = p.ve_mps;
  r.sigma_north_m = p.sigma_north_m, r.sigma_east_m = p.sigma_east_m, r.sigma_height_m = p.sigma_height_m;
  r.sigma_heading_deg = p.sigma_heading_deg;
  r.gyro_mode = std::string(storage::gyro_mode_name(p.gyro_mode));
  r.status = std::string(bus::name(p.health));
  writer_->push(std::move(r));
}

void Persistence::state(const nav::NavigatorState& s, std::optional<bus::UtcTime> utc) {
  if (!utc) return;
  storage::SnapshotRow r;
  r.time = *utc;
  r.vehicle_id = vehicle_;
  r.config_fingerprint = fingerprint_;
  r.state = s;
  writer_->push(std::move(r));
}

std::tuple<bus::Health, std::vector<std::string>, std::string> Persistence::health() const {
  const auto s = writer_->status();
  if (s.ok) return {bus::Health::ok, {}, "ok"};
  std::string line = "storage: " + s.fault + " (" + std::to_string(s.pending_rows) + " rows waiting, " +
                     std::to_string(s.dropped_rows) + " dropped)";
  return {bus::Health::degraded, {line}, s.fault};
}

bool Persistence::flush() { return writer_->flush(); }

api::TrackPage Persistence::query(std::optional<bus::UtcTime> since, std::optional<bus::UtcTime> until,
                                  int limit) const {
  const storage::Reader reader(path_);
  const auto page = reader.query_track(since, until, limit);
  api::TrackPage out;
  for (const auto& r : page.rows) {
    out.points.push_back({r.time, r.lat_deg, r.lon_deg, r.height_m, r.heading_deg, r.speed_mps, r.sigma_north_m,
                          r.sigma_east_m});
  }
  out.next_since = page.next_since;
  return out;
}

}  // namespace plans::plansd
