#include "daemon/core/filter_core.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <type_traits>

#include "filter/overloaded.hpp"

namespace plans::daemon {

namespace {

using geodesy::deg;
constexpr double kRateWindow_s = 10.0;
constexpr double kAttitudeMaxAge_s = 1.0;
constexpr double kSilentAdvance_s = 0.5;  // no odometer for this long: advance on the other inputs  // older attitude is not used to level MAG3 or for pitch

double decimal_year(bus::UtcTime t) {
  const auto days = std::chrono::floor<std::chrono::days>(t);
  const std::chrono::year_month_day ymd{days};
  const auto start = std::chrono::sys_days{ymd.year() / 1 / 1};
  const auto next = std::chrono::sys_days{(ymd.year() + std::chrono::years{1}) / 1 / 1};
  return static_cast<int>(ymd.year()) + std::chrono::duration<double>(t - start).count() /
                                            std::chrono::duration<double>(next - start).count();
}

// Magnetic heading from a 3-axis magnetometer levelled with pitch and roll (x fwd, y right, z down).
double levelled_heading(const bus::MagneticFieldSample& b, const bus::AttitudeSample& a) {
  const double cp = std::cos(a.pitch_rad), sp = std::sin(a.pitch_rad);
  const double cr = std::cos(a.roll_rad), sr = std::sin(a.roll_rad);
  const double xh = b.bx_nt * cp + b.by_nt * sr * sp + b.bz_nt * cr * sp;
  const double yh = b.by_nt * cr - b.bz_nt * sr;
  const double h = std::atan2(-yh, xh);
  return h < 0 ? h + 2 * geodesy::pi : h;
}

// The sensor's own fault flag, for the sensors that send one.
std::optional<bool> fault_flag(const bus::Payload& p) {
  return std::visit(Overloaded{
                        [](const bus::OdometerSample& o) -> std::optional<bool> { return o.reading.fault; },
                        [](const bus::GyroSample& g) -> std::optional<bool> { return g.fault; },
                        [](const bus::MagneticHeadingSample& h) -> std::optional<bool> { return h.fault; },
                        [](const bus::MagneticFieldSample& b) -> std::optional<bool> { return b.fault; },
                        [](const bus::AttitudeSample& a) -> std::optional<bool> { return a.fault; },
                        [](const bus::BaroSample& b) -> std::optional<bool> { return b.fault; },
                        [](const auto&) -> std::optional<bool> { return std::nullopt; },
                    },
                    p);
}

}  // namespace

std::string_view name(CoreEventKind kind) {
  switch (kind) {
    case CoreEventKind::mode_change:
      return "mode_change";
    case CoreEventKind::dg_reset:
      return "dg_reset";
    case CoreEventKind::sensor_fault:
      return "sensor_fault";
    case CoreEventKind::sensor_recovery:
      return "sensor_recovery";
    case CoreEventKind::odometer_invalid:
      return "odometer_invalid";
    case CoreEventKind::start_position:
      return "start_position";
  }
  return "unknown";
}

FilterCore::FilterCore(CoreConfig config, const geomag::MagneticModel* model, const terrain::ElevationMap* map,
                       SnapshotSink on_snapshot, TrackSink on_track)
    : config_(std::move(config)), model_(model), map_(map), on_snapshot_(std::move(on_snapshot)),
      on_track_(std::move(on_track)) {
  operator_mode_ = config_.operator_gyro_mode;
  odometer_invalid_ = config_.odometer_invalid;
}

void FilterCore::count(bus::SensorId s, bool good, bus::BusTime t) {
  auto& h = health_[static_cast<std::size_t>(s)];
  ++h.frames;
  if (!good) {
    ++h.errors;
    return;
  }
  count_good(s, t);
}

void FilterCore::count_good(bus::SensorId s, bus::BusTime t) {
  auto& h = health_[static_cast<std::size_t>(s)];
  if (h.last_good == t && !h.recent.empty() && h.recent.back() == t) return;  // one frame, one rate tick
  h.last_good = t;
  h.recent.push_back(t);
  const auto window = bus::bus_time(kRateWindow_s).time_since_epoch();
  while (!h.recent.empty() && t - h.recent.front() > window) h.recent.pop_front();
}

void FilterCore::start_at(double t_s, const geodesy::Position& p, double sigma_m) {
  nav::NavigatorConfig c = config_.filter;
  c.initial_position_sigma_m = std::max(c.initial_position_sigma_m, sigma_m);
  nav_.emplace(c, p, t_s, model_, map_, config_.late);
  last_advance_s_ = t_s;
  started();
}

std::optional<bus::UtcTime> FilterCore::utc_at(bus::BusTime t) const {
  const auto offset = utc_offset_ ? utc_offset_ : utc_fallback_;
  if (!offset) return std::nullopt;
  return bus::UtcTime(t.time_since_epoch() + *offset);
}

void FilterCore::on_utc(bus::BusTime t, bus::UtcTime utc) {
  utc_offset_ = utc.time_since_epoch() - t.time_since_epoch();
  if (nav_) nav_->set_decimal_year(decimal_year(utc));
  config_.filter.decimal_year = decimal_year(utc);
}

void FilterCore::start_if_configured(double t_s) {
  if (nav_) return;
  if (config_.resume) {
    // The stored state, as if taken gap_s before this first time.
    nav::NavigatorState state = config_.resume->state;
    state.time_s = t_s - config_.resume->gap_s;
    nav_.emplace(nav::LateFixNavigator::resume(config_.filter, state, t_s, model_, map_, config_.late));
    last_advance_s_ = t_s;
    started();
  } else if (config_.start) {
    start_at(t_s, *config_.start, 0.0);
  }
}

void FilterCore::take(const bus::Measurement& m) {
  if (now_ && m.time < *now_) return;  // the Reorderer guarantees the order; a bug otherwise
  now_ = m.time;
  if (!first_) first_ = m.time;
  const bool rejected = std::holds_alternative<bus::Rejected>(m.payload);
  if (!m.counts_as_frame) {
    if (!rejected) count_good(bus::sensor_of(m.payload), m.time);  // the same frame: its time only
  } else if (!rejected || !std::get<bus::Rejected>(m.payload).counter_only) {
    count(bus::sensor_of(m.payload), !rejected, m.time);
  } else {
    ++health_[static_cast<std::size_t>(std::get<bus::Rejected>(m.payload).sensor)].errors;
  }
  if (const auto fault = fault_flag(m.payload)) flagged(bus::sensor_of(m.payload), *fault, m.time);
  const double t_s = bus::seconds(m.time);
  start_if_configured(t_s);
  dispatch(t_s, m.payload);
  // Without odometer readings the filter is still advanced (and the odometer's silence noticed).
  if (nav_ && t_s - last_advance_s_ >= kSilentAdvance_s) {
    nav_->on_time(t_s);
    last_advance_s_ = t_s;
  }
  watch(m.time);
  drain_steps();
  emit(m.time);
}

void FilterCore::apply_magnetic_deviation(const calibration::MagneticDeviation& deviation) {
  config_.filter.magnetic_deviation = deviation;
  if (nav_) nav_->set_magnetic_deviation(deviation);
}

void FilterCore::apply_gyro_misalignment(double misalignment_rad) {
  config_.filter.gyro_misalignment_rad = misalignment_rad;
  if (nav_) nav_->set_gyro_misalignment(misalignment_rad);
}

void FilterCore::apply_metres_per_pulse(double metres_per_pulse) {
  config_.filter.dr.metres_per_pulse = metres_per_pulse;
  if (nav_) nav_->set_metres_per_pulse(metres_per_pulse);
}

void FilterCore::drain_steps() {
  if (!nav_) return;
  auto steps = nav_->take_steps();
  if (!on_step_ || steps.empty()) return;
  std::vector<std::string> ignored;
  const bus::Health health = assess(ignored);
  for (const auto& s : steps) on_step_(s, utc_at(bus::bus_time(s.t_s)), health);
}

void FilterCore::advance(bus::BusTime t) {
  if (now_ && t <= *now_) return;
  now_ = t;
  if (!first_) first_ = t;
  start_if_configured(bus::seconds(t));
  // Only when the odometer has fallen silent: between its readings the filter is advanced by them.
  if (nav_ && bus::seconds(t) - last_advance_s_ >= kSilentAdvance_s) {
    nav_->on_time(bus::seconds(t));
    last_advance_s_ = bus::seconds(t);
  }
  watch(t);
  drain_steps();
  emit(t);
}

nav::FixReport FilterCore::started_by_fix(nav::Fusion type, double t_s, double lat_rad, double lon_rad,
                                          double sigma_m) {
  nav::FixReport r;
  r.type = type, r.t_s = t_s, r.lat_rad = lat_rad, r.lon_rad = lon_rad, r.sigma_m = sigma_m;
  r.innovation_north_m = r.innovation_east_m = std::numeric_limits<double>::quiet_NaN();  // nothing to compare with
  r.accepted = true;
  if (on_fix_) on_fix_(r, utc_at(bus::bus_time(t_s)));
  return r;
}

void FilterCore::event(bus::BusTime t, CoreEventKind kind, std::string detail) {
  if (on_event_) on_event_(CoreEvent{t, utc_at(t), kind, std::move(detail)});
}

void FilterCore::flagged(bus::SensorId s, bool fault, bus::BusTime t) {
  bool& was = flagged_[static_cast<std::size_t>(s)];
  if (fault == was) return;
  was = fault;
  event(t, fault ? CoreEventKind::sensor_fault : CoreEventKind::sensor_recovery,
        std::string(bus::name(s)) + (fault ? " reports a fault" : " fault cleared"));
}

void FilterCore::watch(bus::BusTime t) {
  if (!nav_) return;
  if (const auto& fix = nav_->last_fix(); fix && fix->sequence > fixes_reported_) {
    fixes_reported_ = fix->sequence;
    if (on_fix_) on_fix_(*fix, utc_at(bus::bus_time(fix->t_s)));
  }
  const auto& s = nav_->status();
  if (mode_ && *mode_ != s.mode) {
    std::string why = s.dg_fallback ? " (above the gyrocompass latitude limit)" : "";
    event(t, CoreEventKind::mode_change,
          "gyro mode " + std::string(nav::name(*mode_)) + " -> " + std::string(nav::name(s.mode)) + why);
  }
  mode_ = s.mode;
  if (s.dg_resets > dg_resets_) {
    char detail[96];
    std::snprintf(detail, sizeof detail, "DG reset %ld: heading adjustment now %.3f deg", s.dg_resets,
                  nav_->state().heading_adjustment_rad / deg);
    event(t, CoreEventKind::dg_reset, detail);
  }
  dg_resets_ = s.dg_resets;
  for (int i = 0; i < nav::kSensors; ++i) {
    const auto& sensor = s.sensors[static_cast<std::size_t>(i)];
    const bool silent = sensor.stale && sensor.last_s.has_value();  // never heard is not a fault
    bool& was = silent_[static_cast<std::size_t>(i)];
    if (silent == was) continue;
    was = silent;
    char detail[96];
    const auto which = std::string(nav::name(static_cast<nav::Sensor>(i)));
    if (silent) {
      std::snprintf(detail, sizeof detail, "%s silent for %.1f s", which.c_str(), bus::seconds(t) - *sensor.last_s);
    } else {
      std::snprintf(detail, sizeof detail, "%s heard again", which.c_str());
    }
    event(t, silent ? CoreEventKind::sensor_fault : CoreEventKind::sensor_recovery, detail);
  }
}

void FilterCore::dispatch(double t_s, const bus::Payload& p) {
  const auto before = nav_ ? nav_->status().fusion : std::array<nav::FusionStatus, nav::kFusionTypes>{};
  std::visit(
      Overloaded{
          [&](const bus::OdometerSample& o) {
            if (!nav_) return;  // no start position yet: waiting for a fix
            std::optional<double> pitch;
            if (attitude_ && !attitude_->fault && attitude_time_ &&
                t_s - bus::seconds(*attitude_time_) <= kAttitudeMaxAge_s) {
              pitch = attitude_->pitch_rad;
            }
            const auto step = nav_->on_odometer(t_s, o.reading, pitch);
            last_advance_s_ = t_s;
            const auto& n = nav_->navigator();
            drive_.on_odometer(step, config_.filter.dr.metres_per_pulse, n.dead_reckoner().metres_per_pulse(),
                               n.gyro_heading_rad());
          },
          [&](const bus::GyroSample& g) {
            if (!nav_) {
              gyro_ = g, gyro_s_ = t_s;  // for the start
              return;
            }
            nav_->on_gyro(t_s, g.heading_rad, g.mode, g.fault);
            if (!g.fault && g.mode != nav::GyroMode::off) {
              const auto& n = nav_->navigator();
              drive_.on_gyro(t_s, n.dead_reckoner().dr_heading_rad(n.gyro_heading_rad()));
            }
          },
          [&](const bus::MagneticHeadingSample& h) {
            if (!nav_ || h.fault) return;
            nav_->on_magnetic_heading(t_s, h.magnetic_heading_rad);
            drive_.on_flux(t_s, h.magnetic_heading_rad);
          },
          [&](const bus::MagneticFieldSample& b) {
            if (!nav_ || b.fault || !attitude_ || attitude_->fault || !attitude_time_ ||
                t_s - bus::seconds(*attitude_time_) > kAttitudeMaxAge_s) {
              return;  // a strapdown magnetometer needs the attitude to give a heading
            }
            nav_->on_magnetic_heading(t_s, levelled_heading(b, *attitude_));
          },
          [&](const bus::AttitudeSample& a) {
            attitude_ = a;
            attitude_time_ = bus::bus_time(t_s);
          },
          [&](const bus::BaroSample& b) {
            if (nav_ && !b.fault) nav_->on_baro(t_s, b.pressure_pa);
          },
          [&](const bus::GnssPosition& g) {
            if (!nav_) {
              const double sigma = g.sigma ? std::max(g.sigma->north_m, g.sigma->east_m)
                                           : g.hdop * config_.filter.gnss_sigma_per_hdop_m;
              start_at(t_s, {g.lat_rad, g.lon_rad, g.height_msl_m.value_or(0.0)}, sigma);
              started_by_fix(nav::Fusion::gnss_position, t_s, g.lat_rad, g.lon_rad, sigma);
              last_gnss_fix_ = bus::bus_time(t_s);
              return;
            }
            if (g.sigma) {
              nav_->on_gnss_position(t_s, g.lat_rad, g.lon_rad, g.height_msl_m, *g.sigma);
            } else {
              nav_->on_gnss_position(t_s, g.lat_rad, g.lon_rad, g.height_msl_m, g.hdop, g.vdop);
            }
          },
          [&](const bus::GnssVelocity& v) {
            if (nav_) nav_->on_gnss_velocity(t_s, v.vn_mps, v.ve_mps);
          },
          [&](const bus::TransitFix& f) {
            const auto offset = utc_offset_ ? utc_offset_ : utc_fallback_;
            if (!offset) {
              ++health_[static_cast<std::size_t>(bus::SensorId::receiver)].errors;  // no UTC to place it
              return;
            }
            const double tca_s = bus::seconds(bus::BusTime(f.closest_approach.time_since_epoch() - *offset));
            if (!nav_) {
              const double sigma = f.static_sigma_m.value_or(config_.filter.transit_static_sigma_m);
              start_at(t_s, {f.lat_rad, f.lon_rad, 0.0}, sigma);
              started_by_fix(nav::Fusion::transit, tca_s, f.lat_rad, f.lon_rad, sigma);
              return;
            }
            nav_->on_transit_fix(tca_s, f.lat_rad, f.lon_rad, f.max_elevation_rad, f.direction, f.side,
                                 f.static_sigma_m);
          },
          [&](const bus::UtcTick& u) { on_utc(bus::bus_time(t_s), u.utc); },
          [&](const bus::Rejected&) {},
      },
      p);
  if (!nav_) return;
  const auto& after = nav_->status().fusion;
  for (auto f : {nav::Fusion::gnss_position, nav::Fusion::transit}) {
    const auto i = static_cast<std::size_t>(f);
    if (after[i].accepted > before[i].accepted) last_fix_ = bus::bus_time(t_s);
  }
  const auto gnss = static_cast<std::size_t>(nav::Fusion::gnss_position);
  if (after[gnss].accepted > before[gnss].accepted) last_gnss_fix_ = bus::bus_time(t_s);
}

bus::Health FilterCore::assess(std::vector<std::string>& problems) const {
  bus::Health h = bus::Health::ok;
  auto worse = [&](bus::Health to, std::string why) {
    if (static_cast<int>(to) > static_cast<int>(h)) h = to;
    problems.push_back(std::move(why));
  };
  for (const auto& p : external_.problems) worse(external_.health, p);
  if (!nav_) worse(bus::Health::fault, "no start position: waiting for a fix");
  // A configured sensor never heard, once it has had its timeout to speak.
  for (const bus::SensorId id : config_.expected) {
    if (health_[static_cast<std::size_t>(id)].last_good || !now_ || !first_) continue;
    const nav::Sensor watched = id == bus::SensorId::odometer ? nav::Sensor::odometer
                                : id == bus::SensorId::gyro   ? nav::Sensor::gyro
                                : id == bus::SensorId::baro   ? nav::Sensor::baro
                                : id == bus::SensorId::receiver ? nav::Sensor::gnss
                                                                : nav::Sensor::magnetic;
    if (bus::seconds(*now_) - bus::seconds(*first_) <= config_.filter.sensor_timeout_s[static_cast<std::size_t>(watched)]) {
      continue;
    }
    const bool needed = id == bus::SensorId::odometer || id == bus::SensorId::gyro;
    worse(needed ? bus::Health::fault : bus::Health::degraded, std::string(bus::name(id)) + ": never heard");
  }
  if (!nav_) return h;
  const auto& s = nav_->status();
  // Silent after being heard (never heard is said above, for a configured sensor).
  for (const auto& [sensor, id] : {std::pair{nav::Sensor::odometer, bus::SensorId::odometer},
                                  std::pair{nav::Sensor::gyro, bus::SensorId::gyro}}) {
    const auto& in = s.sensors[static_cast<std::size_t>(sensor)];
    if (!in.stale) continue;
    if (!in.last_s) {
      if (std::find(config_.expected.begin(), config_.expected.end(), id) == config_.expected.end()) {
        worse(bus::Health::fault, std::string(bus::name(id)) + ": never heard");
      }
      continue;
    }
    worse(bus::Health::fault, std::string(bus::name(id)) + " silent");
  }
  if (!s.gyro_settled) worse(bus::Health::degraded, "gyrocompass settling");
  if (!s.heading_initialised) worse(bus::Health::degraded, "heading not yet initialised");
  if (s.magnetic_deweighted) worse(bus::Health::degraded, "horizontal field too weak: magnetic heading not used");
  if (s.odometer_invalid) worse(bus::Health::degraded, "odometer-invalid mode");
  if (bus_stats_.overflow > 0) worse(bus::Health::degraded, "bus overflow: measurements dropped");
  return h;
}

std::shared_ptr<const bus::Snapshot> FilterCore::with_external(const bus::Snapshot& last) const {
  auto s = std::make_shared<bus::Snapshot>(last);
  s->storage = external_.storage;
  s->links = external_.links;
  s->replay = external_.replay;
  s->problems.clear();
  s->health = assess(s->problems);
  return s;
}

std::shared_ptr<const bus::Snapshot> FilterCore::snapshot() const {
  auto s = std::make_shared<bus::Snapshot>();
  s->bus_time_s = now_ ? bus::seconds(*now_) : 0.0;
  if (now_) s->time = utc_at(*now_);
  s->health = assess(s->problems);
  s->bus = bus_stats_;
  s->start = config_.start_note;
  s->storage = external_.storage;
  s->links = external_.links;
  s->replay = external_.replay;
  for (int i = 0; i < bus::kSensorIds; ++i) {
    const auto& h = health_[static_cast<std::size_t>(i)];
    auto& o = s->sensors[static_cast<std::size_t>(i)];
    o.frames = h.frames;
    o.errors = h.errors;
    if (h.last_good && now_) o.last_age_s = bus::seconds(*now_) - bus::seconds(*h.last_good);
    o.rate_hz = static_cast<double>(h.recent.size()) / kRateWindow_s;
  }
  if (!nav_) {
    for (auto& in : s->navigator.sensors) in.stale = true;  // not heard by a filter: none is fresh
  }
  if (nav_) {
    s->initialised = true;
    s->solution = nav_->solution();
    s->aiding = nav_->aiding();
    s->navigator = nav_->status();
    s->gyro_mode = s->navigator.mode;
    s->x = nav_->navigator().ekf().x();
    s->P = nav_->navigator().ekf().P();
    if (last_fix_ && now_) s->last_fix_age_s = bus::seconds(*now_) - bus::seconds(*last_fix_);
    if (last_gnss_fix_ && now_) s->last_gnss_fix_age_s = bus::seconds(*now_) - bus::seconds(*last_gnss_fix_);
  }
  return s;
}

void FilterCore::emit_state() {
  if (on_state_ && nav_ && now_) on_state_(nav_->state(), utc_at(*now_));
  if (nav_) {
    nav_->close_step();
    drain_steps();
  }
}

void FilterCore::emit(bus::BusTime t) {
  const double ts = bus::seconds(t);
  if (on_state_ && nav_ && ts - last_state_s_ >= config_.state_interval_s) {
    last_state_s_ = ts;
    on_state_(nav_->state(), utc_at(t));
  }
  if (on_snapshot_ && ts - last_publish_s_ >= config_.publish_interval_s) {
    last_publish_s_ = ts;
    on_snapshot_(snapshot());
  }
  if (on_track_ && nav_ && ts - last_track_s_ >= config_.track_interval_s) {
    // On whole multiples of the interval, so two runs of one recording give the same points.
    last_track_s_ = std::floor(ts / config_.track_interval_s) * config_.track_interval_s;
    const auto sol = nav_->solution();
    TrackPoint p;
    p.bus_time = t;
    p.time = utc_at(t);
    p.lat_deg = sol.position.lat_rad / deg, p.lon_deg = sol.position.lon_rad / deg;
    p.height_m = sol.position.height_m;
    p.heading_deg = sol.heading_rad / deg, p.speed_mps = sol.speed_mps;
    p.vn_mps = sol.vn_mps, p.ve_mps = sol.ve_mps;
    p.sigma_north_m = sol.sigma_north_m, p.sigma_east_m = sol.sigma_east_m;
    p.sigma_height_m = sol.sigma_height_m, p.sigma_heading_deg = sol.sigma_heading_rad / deg;
    p.gyro_mode = nav_->status().mode;
    std::vector<std::string> ignored;
    p.health = assess(ignored);
    on_track_(p);
  }
}

std::string iso8601(bus::UtcTime t) {
  const auto ms = std::chrono::floor<std::chrono::milliseconds>(t);
  const auto days = std::chrono::floor<std::chrono::days>(ms);
  const std::chrono::year_month_day ymd{days};
  const std::chrono::hh_mm_ss hms{ms - days};
  char buf[40];
  std::snprintf(buf, sizeof buf, "%04d-%02u-%02uT%02ld:%02ld:%02ld.%03ldZ", static_cast<int>(ymd.year()),
                static_cast<unsigned>(ymd.month()), static_cast<unsigned>(ymd.day()),
                static_cast<long>(hms.hours().count()), static_cast<long>(hms.minutes().count()),
                static_cast<long>(hms.seconds().count()), static_cast<long>(hms.subseconds().count()));
  return buf;
}

std::string track_csv_header() {
  return "time,lat_deg,lon_deg,height_m,heading_deg,speed_mps,sigma_north_m,sigma_east_m";
}

std::string track_csv_line(const TrackPoint& p) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s,%.7f,%.7f,%.1f,%.2f,%.2f,%.1f,%.1f",
                p.time ? iso8601(*p.time).c_str() : "", p.lat_deg, p.lon_deg, p.height_m, p.heading_deg,
                p.speed_mps, p.sigma_north_m, p.sigma_east_m);
  return buf;
}

}  // namespace plans::daemon
