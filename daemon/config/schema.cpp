#include "daemon/config/schema.hpp"

#include <cmath>
#include <cstdio>

#include "daemon/config/text_checks.hpp"

namespace plans::config::detail {

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  const bool above = min_open ? v > min : v >= min;
  const bool below = max_open ? v < max : v <= max;
  return above && below;
}

namespace {
std::string plain(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}
}  // namespace

std::string Range::describe() const {
  const bool low = std::isfinite(min), high = std::isfinite(max);
  if (low && high) {
    return "a number in " + std::string(min_open ? "(" : "[") + plain(min) + ", " + plain(max) +
           (max_open ? ")" : "]");
  }
  if (low) return "a number " + std::string(min_open ? "> " : ">= ") + plain(min);
  if (high) return "a number " + std::string(max_open ? "< " : "<= ") + plain(max);
  return "a number";
}

Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
Range non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
Range closed(double min, double max) { return {min, max, false, false}; }
Range open(double min, double max) { return {min, max, true, true}; }
Range left_open(double min, double max) { return {min, max, true, false}; }

bool IntRule::contains(long long v) const {
  if (!allowed.empty()) {
    for (const long long a : allowed) {
      if (a == v) return true;
    }
    return false;
  }
  return v >= min && v <= max;
}

std::string format_integer(long long v, bool hex) {
  char buf[32];
  if (hex && v >= 0) {
    std::snprintf(buf, sizeof buf, "0x%llX", static_cast<unsigned long long>(v));
  } else {
    std::snprintf(buf, sizeof buf, "%lld", v);
  }
  return buf;
}

std::string IntRule::describe() const {
  if (!allowed.empty()) {
    std::string s = "one of ";
    for (std::size_t i = 0; i < allowed.size(); ++i) {
      if (i > 0) s += ", ";
      s += format_integer(allowed[i], hex);
    }
    return s;
  }
  return "an integer in [" + format_integer(min, hex) + ", " + format_integer(max, hex) + "]";
}

namespace {

IntRule ints(long long min, long long max) { return {min, max, {}, false}; }

void can(Visitor& v, CanConfig& c) {
  v.text("interface", c.interface,
         "a network interface name (1-15 characters, no '/', ':' or space)", check_interface_name);
  // The six frames occupy base_id … base_id + 5 of the 11-bit identifier space.
  v.whole("base_id", c.base_id, IntRule{0, 0x7FF - 5, {}, true});
  v.boolean("enabled", c.enabled);
  v.whole("reopen_backoff_initial_ms", c.reopen_backoff_initial_ms, ints(1, 3'600'000));
  v.whole("reopen_backoff_max_ms", c.reopen_backoff_max_ms, ints(1, 3'600'000));
  v.check(c.reopen_backoff_initial_ms <= c.reopen_backoff_max_ms,
          {"reopen_backoff_initial_ms", "reopen_backoff_max_ms"},
          "reopen_backoff_initial_ms must not exceed reopen_backoff_max_ms");
}

// [gpsd_out] and [nmea_out]: enabled, listen, max_clients.
void output(Visitor& v, bool& enabled, ListenAddress& address, int& max_clients) {
  v.boolean("enabled", enabled);
  const std::string before = format_listen_address(address);
  std::string listen = before;
  v.text("listen", listen, "\"HOST:PORT\" or \"[IPv6]:PORT\"", check_listen_address);
  if (listen != before) address = parse_listen_address(listen);  // checked by the reader
  v.whole("max_clients", max_clients, ints(1, 1024));
}

void receiver(Visitor& v, ReceiverConfig& c) {
  v.text("device", c.device, "an absolute device path, or \"\" for no receiver", check_device_path);
  v.whole("baud", c.baud,
          IntRule{0, 0, {4800, 9600, 19200, 38400, 57600, 115200, 230400, 460800}, false});
  v.boolean("aiding", c.aiding);
}

void dead_reckoning(Visitor& v, nav::DeadReckoningConfig& c) {
  v.number("metres_per_pulse", c.metres_per_pulse, positive());
  static const std::array<Visitor::Named<geodesy::Ellipsoid>, 2> ellipsoids{
      {{"wgs84", geodesy::Ellipsoid::wgs84()}, {"wgs72", geodesy::Ellipsoid::wgs72()}}};
  v.one_of("ellipsoid", c.ellipsoid, ellipsoids);
  v.number("max_interval_s", c.max_interval_s, positive());
  v.number("max_speed_mps", c.max_speed_mps, positive());
}

void process(Visitor& v, nav::ProcessModel& c) {
  v.markov("map_height", c.map_height, "sigma_m", as_is);
  v.markov("baro_height", c.baro_height, "sigma_m", as_is);
  v.markov("mag_heading", c.mag_heading, "sigma_deg", degrees);
  v.markov("gyro_drift", c.gyro_drift, "sigma_deg_per_h", degrees_per_hour);
  v.markov("gyro_heading", c.gyro_heading, "sigma_deg", degrees);
  v.markov("speed_factor", c.speed_factor, "sigma", as_is);
  v.number("position_walk_m2_per_s", c.position_walk_m2_per_s, non_negative());
}

void filter(Visitor& v, FilterConfig& f) {
  nav::NavigatorConfig& c = f.navigator;
  static const std::array<Visitor::Named<std::string>, 3> models{
      {{"wmm2025", "wmm2025"}, {"wmm2020", "wmm2020"}, {"igrf14", "igrf14"}}};
  v.one_of("magnetic_model", f.magnetic_model, models);
  static const std::array<Visitor::Named<nav::GyroMode>, 2> modes{
      {{"gyrocompass", nav::GyroMode::gyrocompass}, {"directional", nav::GyroMode::directional}}};
  v.one_of("initial_mode", c.initial_mode, modes);
  v.boolean("heading_known_at_start", c.heading_known_at_start);
  v.number("late_fix_checkpoint_s", f.late_fix.checkpoint_interval_s, positive());

  v.number("dg_fallback_latitude_deg", c.dg_fallback_latitude_deg, closed(0, 90));
  v.number("dg_reset_interval_s", c.dg_reset_interval_s, positive());
  v.number("gyrocompass_error_deg", c.gyrocompass_error_rad, left_open(0, 180), degrees);
  v.number("settle_window_s", c.settle_window_s, positive());
  v.number("settle_spread_deg", c.settle_spread_rad, left_open(0, 180), degrees);
  v.number("odometer_invalid_walk_m2_per_s", c.odometer_invalid_walk_m2_per_s, non_negative());

  v.number("initial_position_sigma_m", c.initial_position_sigma_m, positive());
  v.number("initial_heading_sigma_deg", c.initial_heading_sigma_rad, left_open(0, 180), degrees);
  v.number("initial_scale_sigma", c.initial_scale_sigma, left_open(0, 1));
  v.number("initial_drift_sigma_deg_per_h", c.initial_drift_sigma_rad_per_s, positive(),
           degrees_per_hour);

  v.whole("magnetic_prefilter_samples", c.magnetic_prefilter_samples, ints(1, 3600));
  v.number("min_horizontal_field_nt", c.min_horizontal_field_nt, non_negative());
  v.number("field_variation_nt", c.field_variation_nt, non_negative());
  v.number("decimal_year", c.decimal_year, closed(1900, 2100));
  v.number("field_refresh_m", c.field_refresh_m, positive());
  v.number("field_refresh_s", c.field_refresh_s, positive());

  static const std::array<Visitor::Named<atmosphere::StandardAtmosphere>, 2> atmospheres{
      {{"icao", atmosphere::StandardAtmosphere::icao()},
       {"report_1986", atmosphere::StandardAtmosphere::report_1986()}}};
  v.one_of("atmosphere", c.atmosphere, atmospheres);
  v.number("map_baro_interval_s", c.map_baro_interval_s, positive());
  v.number("map_baro_white_sigma_m", c.map_baro_white_sigma_m, positive());
  v.number("map_floor_msl_m", c.map_floor_msl_m, closed(-11000, 9000));
  v.number("gnss_sigma_per_vdop_m", c.gnss_sigma_per_vdop_m, positive());

  v.number("drift_interval_s", c.drift_interval_s, positive());
  v.number("drift_rate_sigma_deg_per_h", c.drift_rate_sigma_rad_per_s, positive(),
           degrees_per_hour);

  v.number("gnss_sigma_per_hdop_m", c.gnss_sigma_per_hdop_m, positive());
  v.number("gnss_velocity_sigma_mps", c.gnss_velocity_sigma_mps, positive());
  v.number("speed_window_s", c.speed_window_s, positive());
  v.number("transit_static_sigma_m", c.transit_static_sigma_m, positive());
  v.number("transit_max_age_s", c.transit_max_age_s, positive());

  bool has_start = f.start.has_value();
  geodesy::Position start = f.start.value_or(geodesy::Position{});
  v.optional_table("start", has_start, [&] {
    v.number("lat_deg", start.lat_rad, closed(-90, 90), degrees, true);
    v.number("lon_deg", start.lon_rad, closed(-180, 180), degrees, true);
    v.number("height_m", start.height_m, closed(-1000, 10000));
  });
  f.start = has_start ? std::optional(start) : std::nullopt;

  v.table("dr", [&] { dead_reckoning(v, c.dr); });
  v.table("process", [&] { process(v, c.process); });
  v.table("magnetic_noise", [&] {
    v.number("low_latitude_field_nt", c.magnetic_noise.low_latitude_field_nt, positive());
    v.number("low_latitude_noise_deg", c.magnetic_noise.low_latitude_noise_rad, left_open(0, 180),
             degrees);
    v.number("gimbal_coefficient_nt_s_per_m", c.magnetic_noise.gimbal_coefficient_nt_s_per_m,
             non_negative());
  });
  v.table("transit_model", [&] {
    transit::TransitModel& t = c.transit_model;
    v.number("min_fix_elevation_deg", t.min_fix_elevation_rad, open(0, 90), degrees);
    v.number("max_fix_elevation_deg", t.max_fix_elevation_rad, open(0, 90), degrees);
    v.check(t.min_fix_elevation_rad < t.max_fix_elevation_rad,
            {"min_fix_elevation_deg", "max_fix_elevation_deg"},
            "min_fix_elevation_deg must be below max_fix_elevation_deg");
    v.whole("min_intervals", t.min_intervals, ints(3, 100));  // three unknowns need three counts
    v.number("max_position_dop", t.max_position_dop, positive());
  });
  v.table("gate_sigma", [&] {
    for (int i = 0; i < nav::kFusionTypes; ++i) {
      v.number(nav::name(static_cast<nav::Fusion>(i)), c.gate_sigma[static_cast<std::size_t>(i)],
               non_negative());
    }
  });
  v.table("sensor_timeout_s", [&] {
    for (int i = 0; i < nav::kSensors; ++i) {
      v.number(nav::name(static_cast<nav::Sensor>(i)),
               c.sensor_timeout_s[static_cast<std::size_t>(i)], positive());
    }
  });
}

}  // namespace

void walk(Visitor& v, DaemonConfig& c) {
  v.table("can", [&] { can(v, c.can); });
  v.table("receiver", [&] { receiver(v, c.receiver); });
  v.table("filter", [&] { filter(v, c.filter); });
  v.table("bus", [&] {
    v.whole("queue_capacity", c.bus.queue_capacity, ints(1, 1 << 24));
    v.number("reorder_window_s", c.bus.reorder_window_s, closed(0, 60));
  });
  v.table("api", [&] {
    v.boolean("enabled", c.api.enabled);
    const std::string before = format_listen_address(c.api.listen);
    std::string listen = before;
    v.text("listen", listen, "\"HOST:PORT\" or \"[IPv6]:PORT\"", check_listen_address);
    if (listen != before) c.api.listen = parse_listen_address(listen);  // checked by the reader
    v.whole("max_stream_clients", c.api.max_stream_clients, ints(1, 1024));
    std::string token_file = c.api.token_file.string();
    v.text("token_file", token_file, "a file path, or \"\" for no token (writes refused)", nullptr);
    c.api.token_file = token_file;
  });
  v.table("storage", [&] {
    StorageConfig& s = c.storage;
    std::string database = s.database.string();
    v.text("database", database, "a non-empty path", check_not_empty);
    s.database = database;
    v.number("track_interval_s", s.track_interval_s, positive());
    v.number("snapshot_interval_s", s.snapshot_interval_s, positive());
    v.number("resume_max_age_s", s.resume_max_age_s, positive());
    v.whole("retention_days", s.retention_days, ints(0, 36500));
    v.whole("retention_max_mb", s.retention_max_mb, ints(1, 1 << 30));
    v.boolean("create_fresh_if_unusable", s.create_fresh_if_unusable);
  });
  v.table("log", [&] {
    static const std::array<Visitor::Named<LogLevel>, 5> levels{{{"debug", LogLevel::debug},
                                                                 {"info", LogLevel::info},
                                                                 {"notice", LogLevel::notice},
                                                                 {"warning", LogLevel::warning},
                                                                 {"err", LogLevel::err}}};
    v.one_of("level", c.log.level, levels);
  });
  v.table("record", [&] {
    std::string dir = c.record.dir.string();
    v.text("dir", dir, "a directory path, or \"\" for no recording", nullptr);
    c.record.dir = dir;
  });
  v.table("gpsd_out", [&] { output(v, c.gpsd_out.enabled, c.gpsd_out.listen, c.gpsd_out.max_clients); });
  v.table("nmea_out", [&] { output(v, c.nmea_out.enabled, c.nmea_out.listen, c.nmea_out.max_clients); });
}

}  // namespace plans::config::detail
