#include "sim/record.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "bridges/can/candump_log.hpp"
#include "bridges/nmea/clock.hpp"
#include "bridges/nmea/encoder.hpp"
#include "filter/geodesy.hpp"

namespace plans::sim {

using geodesy::deg;

namespace {

constexpr std::int64_t kMicro = 1'000'000;
constexpr std::int64_t kDayUs = 86'400 * kMicro;
constexpr const char* kInterface = "can0";
// The flux valve's sine and cosine outputs, counts: near full scale of an i16, as a synchro-to-digital
// converter would deliver them; the heading is their ratio, so the scale itself carries nothing.
constexpr double kFluxAmplitude = 30000.0;
// What the simulated receiver says about its constellation: the sim models the fix's errors through
// the DOPs, not satellites, so the count and the ids (a plausible GPS set) are constants.
constexpr int kSatellites = 8;
constexpr std::array<int, kSatellites> kSatelliteIds{3, 6, 9, 12, 17, 19, 22, 28};

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

// A TOML float: always with a decimal point, so "65" does not become an integer, without trailing zeros.
std::string toml_float(double v, int max_decimals) {
  std::string s = fixed(v, max_decimals);
  while (s.size() > 1 && s.back() == '0') s.pop_back();
  if (s.back() == '.') s.push_back('0');
  if (s == "-0.0") s = "0.0";
  return s;
}

double wrap_360(double angle_deg) {
  const double w = std::fmod(angle_deg, 360.0);
  return w < 0 ? w + 360.0 : w;
}

// The UTC calendar date and time of day of a session time.
struct Utc {
  nmea::Date date;
  double time_of_day_s = 0;
};
Utc utc_of(std::int64_t unix_us) {
  const std::int64_t day = (unix_us >= 0 ? unix_us : unix_us - (kDayUs - 1)) / kDayUs;  // floor
  const std::chrono::year_month_day ymd{std::chrono::sys_days{std::chrono::days{day}}};
  Utc u;
  u.date = {static_cast<int>(ymd.year()), static_cast<int>(static_cast<unsigned>(ymd.month())),
            static_cast<int>(static_cast<unsigned>(ymd.day()))};
  u.time_of_day_s = static_cast<double>(unix_us - day * kDayUs) / static_cast<double>(kMicro);
  return u;
}

can::GyroMode can_mode(nav::GyroMode mode) {
  switch (mode) {
    case nav::GyroMode::off: return can::GyroMode::off;
    case nav::GyroMode::settling: return can::GyroMode::settling;
    case nav::GyroMode::gyrocompass: return can::GyroMode::gyrocompass;
    case nav::GyroMode::directional: return can::GyroMode::directional;
  }
  return can::GyroMode::off;
}

const char* mode_name(nav::GyroMode mode) {
  switch (mode) {
    case nav::GyroMode::off: return "off";
    case nav::GyroMode::settling: return "settling";
    case nav::GyroMode::gyrocompass: return "gyrocompass";
    case nav::GyroMode::directional: return "directional";
  }
  return "off";
}

}  // namespace

std::chrono::sys_seconds session_epoch(double decimal_year) {
  // The receiver's RMC carries a two-digit year read as 1980–2079, and a session must hold RMCs.
  if (!std::isfinite(decimal_year) || decimal_year < 1980.0 || decimal_year >= 2080.0) {
    throw std::invalid_argument("scenario epoch: decimal year " + fixed(decimal_year, 4) +
                                " is outside 1980–2079 (the years an RMC can carry)");
  }
  using namespace std::chrono;
  const int y = static_cast<int>(std::floor(decimal_year));
  const sys_days jan1{year{y} / January / 1};
  const auto days_in_year = (sys_days{year{y + 1} / January / 1} - jan1).count();
  // The small allowance makes the inverse exact for geomag::decimal_year's own quotients
  // ((day − 1) / 365 can come back a hair below the whole day).
  const double day_index = std::floor((decimal_year - y) * static_cast<double>(days_in_year) + 1e-6);
  return sys_seconds{jan1 + days{static_cast<long>(day_index)}};
}

namespace {
std::int64_t epoch_us(std::chrono::sys_seconds epoch) {
  const auto s = epoch.time_since_epoch().count();
  if (s < 0) throw std::invalid_argument("session epoch before 1970: a candump log cannot hold it");
  return static_cast<std::int64_t>(s) * kMicro;
}
}  // namespace

SessionRecorder::File SessionRecorder::open(const std::filesystem::path& path) {
  File f;
  f.path = path;
  f.out.open(path, std::ios::binary | std::ios::trunc);
  if (!f.out) throw std::runtime_error("cannot write '" + path.string() + "': " + std::strerror(errno));
  return f;
}

SessionRecorder::SessionRecorder(const std::filesystem::path& dir, std::chrono::sys_seconds epoch)
    : epoch_us_(epoch_us(epoch)),
      can_(open(dir / "can.log")),
      nmea_(open(dir / "nmea.log")),
      truth_(open(dir / "truth.csv")) {
  write(truth_, "time,lat_deg,lon_deg,height_m,heading_deg,speed_mps");
}

void SessionRecorder::write(File& f, const std::string& line) {
  f.out << line << '\n';
  if (!f.out) throw std::runtime_error("cannot write '" + f.path.string() + "': write failed");
  f.bytes += static_cast<long long>(line.size()) + 1;
}

std::int64_t SessionRecorder::unix_us(double t_s) const {
  return epoch_us_ + std::llround(t_s * static_cast<double>(kMicro));
}

std::string SessionRecorder::stamp(double t_s) const {
  const std::int64_t us = unix_us(t_s);
  char buf[48];
  // The candump format (10-digit zero-padded seconds), so both logs read alike.
  std::snprintf(buf, sizeof buf, "(%010lld.%06lld) ", static_cast<long long>(us / kMicro),
                static_cast<long long>(us % kMicro));
  return buf;
}

std::uint8_t SessionRecorder::next_counter(can::MessageKind kind) {
  return counters_[static_cast<std::size_t>(kind)]++;
}

void SessionRecorder::can_frame(double t_s, const can::RawFrame& frame) {
  can::LogRecord r;
  r.time = can::LogTime{std::chrono::microseconds{unix_us(t_s)}};
  r.interface = kInterface;
  r.frame = frame;
  write(can_, can::format_candump_line(r));
  ++counts_.frames;
}

void SessionRecorder::odometer(double t_s, const nav::OdometerReading& reading) {
  can::Odometer m;
  m.pulse_count = reading.pulse_count;
  m.sensor_time_ms = reading.sensor_time_ms;
  m.reverse = reading.reverse;
  m.fault = reading.fault;
  can_frame(t_s, can::encode(layout_, m, next_counter(can::MessageKind::odometer)));
}

void SessionRecorder::gyro(double t_s, double heading_rad, nav::GyroMode mode, bool settled) {
  can::Gyro m;
  m.heading_deg = heading_rad / deg;
  // The simulated gyro models its heading only; the contract's 0x8000 says "no rate".
  m.turn_rate_dps.reset();
  m.mode = can_mode(mode);
  m.settled = settled;
  can_frame(t_s, can::encode(layout_, m, next_counter(can::MessageKind::gyro)));
}

void SessionRecorder::fluxvalve(double t_s, double magnetic_heading_rad) {
  can::Fluxvalve m;
  m.sin_raw = static_cast<std::int16_t>(std::lround(kFluxAmplitude * std::sin(magnetic_heading_rad)));
  m.cos_raw = static_cast<std::int16_t>(std::lround(kFluxAmplitude * std::cos(magnetic_heading_rad)));
  can_frame(t_s, can::encode(layout_, m, next_counter(can::MessageKind::fluxvalve)));
}

void SessionRecorder::baro(double t_s, double pressure_pa, double temperature_c) {
  can::Baro m;
  m.pressure_pa = pressure_pa;
  m.temperature_c = temperature_c;
  can_frame(t_s, can::encode(layout_, m, next_counter(can::MessageKind::baro)));
}

void SessionRecorder::gnss(double t_s, const GnssReading& fix) {
  const Utc utc = utc_of(unix_us(t_s));
  const double lat_deg = fix.lat_rad / deg;
  const double lon_deg = geodesy::wrap_lon_rad(fix.lon_rad) / deg;
  const std::string at = stamp(t_s);

  nmea::Gga gga;
  gga.time_of_day_s = utc.time_of_day_s;
  gga.lat_deg = lat_deg, gga.lon_deg = lon_deg;
  gga.fix_quality = 1;
  gga.satellites = kSatellites;
  gga.hdop = fix.hdop;
  // The sim's heights are above the geoid; a zero separation keeps alt + sep = the same height.
  gga.alt_msl_m = fix.height_msl_m;
  gga.geoid_sep_m = 0.0;
  write(nmea_, at + nmea::encode(gga));

  nmea::Rmc rmc;
  rmc.time_of_day_s = utc.time_of_day_s;
  rmc.valid = true;
  rmc.lat_deg = lat_deg, rmc.lon_deg = lon_deg;
  rmc.speed_mps = std::hypot(fix.vn_mps, fix.ve_mps);
  rmc.track_deg = wrap_360(std::atan2(fix.ve_mps, fix.vn_mps) / deg);
  rmc.date = utc.date;
  rmc.mode = 'A';
  write(nmea_, at + nmea::encode(rmc));

  nmea::Gst gst;
  gst.time_of_day_s = utc.time_of_day_s;
  gst.sigma_major_m = std::max(fix.sigma_north_m, fix.sigma_east_m);
  gst.sigma_minor_m = std::min(fix.sigma_north_m, fix.sigma_east_m);
  gst.orientation_deg = fix.sigma_north_m >= fix.sigma_east_m ? 0.0 : 90.0;
  gst.sigma_lat_m = fix.sigma_north_m;
  gst.sigma_lon_m = fix.sigma_east_m;
  gst.sigma_alt_m = fix.sigma_up_m;
  write(nmea_, at + nmea::encode(gst));

  nmea::Gsa gsa;
  gsa.selection = 'A';
  gsa.fix_type = 3;
  gsa.satellite_ids.assign(kSatelliteIds.begin(), kSatelliteIds.end());
  gsa.pdop = std::hypot(fix.hdop, fix.vdop);
  gsa.hdop = fix.hdop;
  gsa.vdop = fix.vdop;
  write(nmea_, at + nmea::encode(gsa));
  counts_.sentences += 4;
}

void SessionRecorder::transit(double t_s, const TransitReport& fix) {
  nmea::Pltf p;
  p.time_of_day_s = utc_of(unix_us(fix.tca_s)).time_of_day_s;
  p.lat_deg = fix.lat_rad / deg;
  p.lon_deg = geodesy::wrap_lon_rad(fix.lon_rad) / deg;
  p.max_elevation_deg = fix.max_elevation_rad / deg;
  p.direction = fix.direction == transit::Direction::northbound ? nmea::PassDirection::northbound
                                                                : nmea::PassDirection::southbound;
  p.side = fix.side == transit::Side::east ? nmea::SubpointSide::east : nmea::SubpointSide::west;
  p.sigma_m = fix.sigma_m;
  write(nmea_, stamp(t_s) + nmea::encode(p));
  ++counts_.sentences;
  ++counts_.fixes;
}

void SessionRecorder::truth(double t_s, const geodesy::Position& position, double heading_rad,
                            double speed_mps) {
  // The receiver's clock: a ZDA every second, jammed or not (time comes from its own oscillator).
  const std::int64_t us = unix_us(t_s);
  const Utc utc = utc_of(us);
  nmea::Zda zda;
  zda.time_of_day_s = utc.time_of_day_s;
  zda.date = utc.date;
  zda.zone_hours = 0, zda.zone_minutes = 0;
  write(nmea_, stamp(t_s) + nmea::encode(zda));
  ++counts_.sentences;

  const std::string row = nmea::iso8601(static_cast<double>(us) / static_cast<double>(kMicro), 3) + ',' +
                          fixed(position.lat_rad / deg, 8) + ',' +
                          fixed(geodesy::wrap_lon_rad(position.lon_rad) / deg, 8) + ',' +
                          fixed(position.height_m, 2) + ',' + fixed(wrap_360(heading_rad / deg), 4) + ',' +
                          fixed(speed_mps, 3);
  write(truth_, row);
  ++counts_.truth_rows;
}

SessionCounts SessionRecorder::finish() {
  for (File* f : {&can_, &nmea_, &truth_}) {
    f->out.close();
    if (!f->out) throw std::runtime_error("cannot write '" + f->path.string() + "': close failed");
  }
  SessionCounts c = counts_;
  c.bytes = can_.bytes + nmea_.bytes + truth_.bytes;
  return c;
}

double start_height_m(const Scenario& scenario, const SensorModel& sensors, const Environment& env) {
  const auto h = env.map.height(scenario.lat_deg, scenario.lon_deg);
  if (!h) return 0.0;
  return std::max(h->height_msl_m, filter_config(scenario, sensors).map_floor_msl_m);
}

std::string session_toml(const Scenario& scenario, const SensorModel& sensors, const SessionInfo& info) {
  const nav::NavigatorConfig config = filter_config(scenario, sensors);
  char hours[32];
  std::snprintf(hours, sizeof hours, "%g", info.hours);
  const auto epoch = session_epoch(scenario.decimal_year);
  std::string t;
  t += "# plans-sim record: scenario " + scenario.name + ", seed " + std::to_string(info.seed) + ", " + hours +
       " h\n";
  t += "# session start " + nmea::iso8601(static_cast<double>(epoch.time_since_epoch().count()), 0) +
       " (UTC of simulation time 0)\n";
  t += "[filter]\n";
  t += std::string("initial_mode = \"") + mode_name(config.initial_mode) + "\"\n";
  t += "magnetic_model = \"" + scenario.magnetic_model + "\"\n";
  t += "[filter.start]\n";
  t += "lat_deg = " + toml_float(scenario.lat_deg, 7) + "\n";
  t += "lon_deg = " + toml_float(scenario.lon_deg, 7) + "\n";
  t += "height_m = " + toml_float(info.start_height_m, 1) + "\n";
  t += "[filter.dr]\n";
  t += "metres_per_pulse = " + toml_float(config.dr.metres_per_pulse, 6) + "\n";
  return t;
}

namespace {
// One whole file of the session beside the logs; throws std::runtime_error naming it.
void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw std::runtime_error("cannot write '" + path.string() + "': " + std::strerror(errno));
  f << text;
  f.close();
  if (!f) throw std::runtime_error("cannot write '" + path.string() + "': write failed");
}
}  // namespace

std::string calibration_truth_json(const Scenario& scenario, const SensorModel& sensors, const Environment& env) {
  if (!scenario.calibration) throw std::invalid_argument("scenario " + scenario.name + " is not a calibration session");
  const auto& c = *scenario.calibration;
  const double height_km = start_height_m(scenario, sensors, env) / 1000.0;
  const double d_deg = env.model.evaluate(scenario.lat_deg, scenario.lon_deg, height_km, scenario.decimal_year).declination_deg;
  // d(θ) = m4 + hard·sin(θ − D + φh) + soft·sin(2θ − 2D + φs): a·sin(x + α) = a·cos α·sin x + a·sin α·cos x.
  const double alpha = (c.hard_iron_phase_deg - d_deg) * deg, beta = (c.soft_iron_phase_deg - 2 * d_deg) * deg;
  const double mpp = filter_config(scenario, sensors).dr.metres_per_pulse;
  const auto epoch = session_epoch(scenario.decimal_year);
  auto utc = [&](double t_s) { return nmea::iso8601(static_cast<double>(epoch.time_since_epoch().count()) + t_s, 3); };
  auto num = [](double v) { return fixed(v, 9); };
  std::string j = "{\n";
  j += "  \"scenario\": \"" + scenario.name + "\",\n";
  j += "  \"session_epoch_unix_s\": " + std::to_string(epoch.time_since_epoch().count()) + ",\n";
  j += "  \"site\": {\"lat_deg\": " + num(scenario.lat_deg) + ", \"lon_deg\": " + num(scenario.lon_deg) +
       ", \"declination_deg\": " + num(d_deg) + ", \"magnetic_model\": \"" + scenario.magnetic_model +
       "\", \"decimal_year\": " + num(scenario.decimal_year) + "},\n";
  j += "  \"flux_valve\": {\"hard_iron_deg\": " + num(c.hard_iron_deg) + ", \"hard_iron_phase_deg\": " +
       num(c.hard_iron_phase_deg) + ", \"soft_iron_deg\": " + num(c.soft_iron_deg) + ", \"soft_iron_phase_deg\": " +
       num(c.soft_iron_phase_deg) + ", \"misalignment_deg\": " + num(c.flux_misalignment_deg) +
       ", \"model\": \"raw = tm + hard sin(tm + hard_phase) + soft sin(2 tm + soft_phase) + misalignment, "
       "tm = true - declination\"},\n";
  j += "  \"deviation_deg\": {\"c0\": " + num(c.flux_misalignment_deg) + ", \"a1\": " +
       num(c.hard_iron_deg * std::cos(alpha)) + ", \"b1\": " + num(c.hard_iron_deg * std::sin(alpha)) +
       ", \"a2\": " + num(c.soft_iron_deg * std::cos(beta)) + ", \"b2\": " + num(c.soft_iron_deg * std::sin(beta)) +
       ", \"site_declination_deg\": " + num(d_deg) + "},\n";
  j += "  \"gyro_misalignment_deg\": " + num(c.gyro_misalignment_deg) + ",\n";
  j += "  \"odometer\": {\"scale_error\": " + num(c.odometer_scale_error) + ", \"nominal_metres_per_pulse\": " +
       num(mpp) + ", \"true_metres_per_pulse\": " + num(mpp / (1.0 + c.odometer_scale_error)) + "},\n";
  j += "  \"survey\": {\"start_s\": " + num(c.survey_start_s) + ", \"end_s\": " + num(c.survey_end_s) +
       ", \"start_utc\": \"" + utc(c.survey_start_s) + "\", \"end_utc\": \"" + utc(c.survey_end_s) + "\"},\n";
  j += "  \"swing\": {\"start_s\": " + num(c.swing_start_s) + ", \"end_s\": " + num(c.swing_end_s) +
       ", \"start_utc\": \"" + utc(c.swing_start_s) + "\", \"end_utc\": \"" + utc(c.swing_end_s) + "\"}\n";
  j += "}\n";
  return j;
}

RecordResult record_session(const Scenario& scenario, const SensorModel& sensors, const Environment& env,
                            const RecordOptions& options) {
  std::error_code ec;
  std::filesystem::create_directories(options.dir, ec);
  if (ec) throw std::runtime_error("cannot create '" + options.dir.string() + "': " + ec.message());
  SessionRecorder recorder(options.dir, session_epoch(scenario.decimal_year));
  RunOptions run;
  run.hours = options.hours;
  run.seed = options.seed;
  run.sink = &recorder;
  RecordResult result;
  result.run = simulate(scenario, sensors, env, run);
  result.counts = recorder.finish();

  const std::string toml =
      session_toml(scenario, sensors, {options.seed, options.hours, start_height_m(scenario, sensors, env)});
  write_text(options.dir / "session.toml", toml);
  result.counts.bytes += static_cast<long long>(toml.size());
  if (scenario.calibration) {
    const std::string truth = calibration_truth_json(scenario, sensors, env);
    write_text(options.dir / "calibration_truth.json", truth);
    result.counts.bytes += static_cast<long long>(truth.size());
  }
  return result;
}

}  // namespace plans::sim
