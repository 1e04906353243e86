// plans-sim record: sessions read back with the project's own parsers (bridges/can, bridges/nmea),
// the recorder's value mapping, determinism, the epoch helper and the CLI as a process.
#include "sim/record.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "bridges/can/candump_log.hpp"
#include "bridges/can/codec.hpp"
#include "bridges/can/counter.hpp"
#include "bridges/nmea/clock.hpp"
#include "bridges/nmea/parser.hpp"
#include "filter/geomag.hpp"

namespace plans::sim {
namespace {

namespace fs = std::filesystem;
using geodesy::deg;

// A fresh directory under the system's temp dir, removed at the end of the test.
struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& tag)
      : path(fs::temp_directory_path() / ("plans-record-" + tag + "-" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> lines_of(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

RecordResult record(const std::string& scenario, double hours, std::uint64_t seed, const fs::path& dir) {
  const Scenario s = *find_scenario(scenario);
  const Environment env = Environment::load(s);
  return record_session(s, sensor_model(s), env, {dir, hours, seed});
}

// "(0489110400.250000) $GPGGA,..." → µs since 1970 and the sentence.
struct NmeaLine {
  std::int64_t us = -1;
  std::string sentence;
};
NmeaLine split(const std::string& line) {
  NmeaLine out;
  const auto dot = line.find('.'), close = line.find(") ");
  if (line.size() < 4 || line[0] != '(' || dot == std::string::npos || close == std::string::npos ||
      close != dot + 7) {
    return out;
  }
  std::int64_t s = 0, us = 0;
  const char* b = line.data();
  if (std::from_chars(b + 1, b + dot, s).ptr != b + dot) return out;
  if (std::from_chars(b + dot + 1, b + close, us).ptr != b + close) return out;
  out.us = s * 1'000'000 + us;
  out.sentence = line.substr(close + 2);
  return out;
}

struct TruthRow {
  double unix_s, lat_deg, lon_deg, height_m, heading_deg, speed_mps;
};
// Rows by whole second since 1970.
std::map<long long, TruthRow> read_truth(const fs::path& p) {
  const auto lines = lines_of(p);
  std::map<long long, TruthRow> out;
  EXPECT_FALSE(lines.empty());
  if (lines.empty()) return out;
  EXPECT_EQ(lines[0], "time,lat_deg,lon_deg,height_m,heading_deg,speed_mps");
  for (std::size_t i = 1; i < lines.size(); ++i) {
    nmea::Date d;
    int hh = 0, mm = 0, ss = 0, ms = 0;
    TruthRow r{};
    const int n = std::sscanf(lines[i].c_str(), "%4d-%2d-%2dT%2d:%2d:%2d.%3dZ,%lf,%lf,%lf,%lf,%lf", &d.year, &d.month,
                              &d.day, &hh, &mm, &ss, &ms, &r.lat_deg, &r.lon_deg, &r.height_m, &r.heading_deg,
                              &r.speed_mps);
    EXPECT_EQ(n, 12) << "truth.csv line " << i + 1 << ": " << lines[i];
    r.unix_s = nmea::unix_time_s(d, hh * 3600.0 + mm * 60.0 + ss + ms / 1000.0);
    out[std::llround(r.unix_s)] = r;
  }
  return out;
}

// Horizontal distance, m (a sphere of the mean radius: plenty for a 50 m tolerance).
double distance_m(double lat1_deg, double lon1_deg, double lat2_deg, double lon2_deg) {
  constexpr double r = 6371000.0;
  const double dn = (lat2_deg - lat1_deg) * deg * r;
  const double de = (lon2_deg - lon1_deg) * deg * r * std::cos(lat1_deg * deg);
  return std::hypot(dn, de);
}

double angle_diff_deg(double a, double b) { return std::abs(std::remainder(a - b, 360.0)); }

TEST(SessionEpoch, DecimalYearToTheDayAtMidnightUtc) {
  using namespace std::chrono;
  EXPECT_EQ(session_epoch(1985.5), sys_days{year{1985} / July / 2});
  EXPECT_EQ(session_epoch(1985.5).time_since_epoch().count(), 489110400);
  EXPECT_EQ(session_epoch(2026.5), sys_days{year{2026} / July / 2});
  EXPECT_EQ(session_epoch(2024.5), sys_days{year{2024} / July / 2});  // leap: 183 of 366 days
  EXPECT_EQ(session_epoch(2024.0), sys_days{year{2024} / January / 1});
  EXPECT_EQ(session_epoch(2023.9999), sys_days{year{2023} / December / 31});
}

TEST(SessionEpoch, InvertsGeomagDecimalYearForEveryDay) {
  using namespace std::chrono;
  for (const int y : {1985, 2024, 2026}) {
    for (sys_days d{year{y} / January / 1}; d < sys_days{year{y + 1} / January / 1}; d += days{1}) {
      const year_month_day ymd{d};
      const double dy = geomag::decimal_year(y, static_cast<int>(static_cast<unsigned>(ymd.month())),
                                             static_cast<int>(static_cast<unsigned>(ymd.day())));
      EXPECT_EQ(session_epoch(dy), d) << "decimal year " << dy;
    }
  }
}

TEST(SessionEpoch, RejectsYearsAnRmcCannotCarry) {
  EXPECT_THROW(session_epoch(1979.99), std::invalid_argument);
  EXPECT_THROW(session_epoch(2080.0), std::invalid_argument);
  EXPECT_THROW(session_epoch(std::nan("")), std::invalid_argument);
}

// The recorder alone, fed known values: each file says exactly what it was told.
TEST(SessionRecorder, WritesWhatItIsToldOnTheWire) {
  TempDir dir("direct");
  const auto epoch = session_epoch(1985.5);  // 489110400
  SessionRecorder rec(dir.path, epoch);
  rec.gyro(0.25, 123.45 * deg, nav::GyroMode::directional, true);
  rec.odometer(0.25, {4'000'000'000u, 65'500, false, false});
  rec.gyro(0.5, 359.999 * deg, nav::GyroMode::directional, true);
  rec.odometer(0.5, {4'000'000'012u, 214, true, false});
  rec.truth(1.0, {74.5 * deg, -95.25 * deg, 12.345}, 271.5 * deg, 3.25);
  rec.fluxvalve(1.0, 100.0 * deg);
  rec.baro(10.0, 101325.04, 15.0);
  GnssReading g;
  g.lat_rad = 74.51 * deg, g.lon_rad = -95.26 * deg, g.height_msl_m = 20.5;
  g.hdop = 1.2, g.vdop = 1.8, g.vn_mps = 0.0, g.ve_mps = -3.0;
  g.sigma_north_m = 6.0, g.sigma_east_m = 4.0, g.sigma_up_m = 9.0;
  rec.gnss(30.25, g);
  TransitReport t;
  t.tca_s = -5.5;  // closest approach before the session's first midnight: the previous day's time
  t.lat_rad = 74.49 * deg, t.lon_rad = -95.2 * deg, t.max_elevation_rad = 33.3 * deg;
  t.direction = transit::Direction::southbound, t.side = transit::Side::west, t.sigma_m = 50.0;
  rec.transit(594.5, t);
  const SessionCounts c = rec.finish();
  EXPECT_EQ(c.frames, 6);
  EXPECT_EQ(c.sentences, 6);  // ZDA, GGA, RMC, GST, GSA, PLTF
  EXPECT_EQ(c.fixes, 1);
  EXPECT_EQ(c.truth_rows, 1);
  EXPECT_EQ(c.bytes, static_cast<long long>(fs::file_size(dir.path / "can.log") +
                                            fs::file_size(dir.path / "nmea.log") +
                                            fs::file_size(dir.path / "truth.csv")));

  const auto can_lines = lines_of(dir.path / "can.log");
  ASSERT_EQ(can_lines.size(), 6u);
  EXPECT_EQ(can_lines[0].substr(0, 25), "(0489110400.250000) can0 ");
  std::vector<can::Message> m;
  for (const auto& l : can_lines) {
    const auto p = can::parse_candump_line(l);
    ASSERT_TRUE(p.ok()) << l;
    const auto d = can::decode(can::Layout{}, p.record().frame);
    ASSERT_TRUE(d.ok()) << l << ": " << d.rejection().message;
    m.push_back(d.message());
  }
  const auto& g0 = std::get<can::Gyro>(m[0]);
  EXPECT_DOUBLE_EQ(g0.heading_deg, 123.45);
  EXPECT_EQ(g0.mode, can::GyroMode::directional);
  EXPECT_TRUE(g0.settled);
  EXPECT_FALSE(g0.turn_rate_dps.has_value());
  EXPECT_EQ(g0.counter, 0);
  const auto& o0 = std::get<can::Odometer>(m[1]);
  EXPECT_EQ(o0.pulse_count, 4'000'000'000u);
  EXPECT_EQ(o0.sensor_time_ms, 65'500);
  EXPECT_EQ(o0.counter, 0);  // its own counter, not the gyro's
  EXPECT_DOUBLE_EQ(std::get<can::Gyro>(m[2]).heading_deg, 0.0);  // 359.999° rounds to 360.00° = 0
  EXPECT_EQ(std::get<can::Gyro>(m[2]).counter, 1);
  const auto& o1 = std::get<can::Odometer>(m[3]);
  EXPECT_EQ(o1.pulse_count, 4'000'000'012u);
  EXPECT_TRUE(o1.reverse);
  EXPECT_EQ(o1.counter, 1);
  const auto& f = std::get<can::Fluxvalve>(m[4]);
  EXPECT_NEAR(f.heading_deg(), 100.0, 0.01);
  EXPECT_NEAR(std::hypot(f.sin_raw, f.cos_raw), 30000.0, 1.0);
  const auto& b = std::get<can::Baro>(m[5]);
  EXPECT_NEAR(b.pressure_pa, 101325.0, 0.05);
  EXPECT_DOUBLE_EQ(b.temperature_c, 15.0);

  const auto nmea_lines = lines_of(dir.path / "nmea.log");
  ASSERT_EQ(nmea_lines.size(), 6u);
  EXPECT_EQ(nmea_lines[0], "(0489110401.000000) $GPZDA,000001.00,02,07,1985,00,00*67");
  std::vector<nmea::Sentence> s;
  for (const auto& l : nmea_lines) {
    const auto p = nmea::parse(split(l).sentence);
    ASSERT_TRUE(p.ok()) << l << ": " << p.message;
    s.push_back(*p.sentence);
  }
  const auto& gga = std::get<nmea::Gga>(s[1].payload);
  EXPECT_EQ(s[1].talker, "GP");
  EXPECT_NEAR(*gga.time_of_day_s, 30.25, 1e-9);
  EXPECT_NEAR(*gga.lat_deg, 74.51, 1e-6);
  EXPECT_NEAR(*gga.lon_deg, -95.26, 1e-6);
  EXPECT_EQ(gga.fix_quality, 1);
  EXPECT_EQ(gga.satellites, 8);
  EXPECT_DOUBLE_EQ(*gga.hdop, 1.2);
  EXPECT_DOUBLE_EQ(*gga.alt_msl_m, 20.5);
  EXPECT_DOUBLE_EQ(*gga.geoid_sep_m, 0.0);
  const auto& rmc = std::get<nmea::Rmc>(s[2].payload);
  EXPECT_TRUE(*rmc.valid);
  EXPECT_NEAR(*rmc.speed_mps, 3.0, 0.001);
  EXPECT_NEAR(*rmc.track_deg, 270.0, 0.01);  // due west
  EXPECT_EQ(*rmc.date, (nmea::Date{1985, 7, 2}));
  const auto& gst = std::get<nmea::Gst>(s[3].payload);
  EXPECT_DOUBLE_EQ(*gst.sigma_lat_m, 6.0);
  EXPECT_DOUBLE_EQ(*gst.sigma_lon_m, 4.0);
  EXPECT_DOUBLE_EQ(*gst.sigma_alt_m, 9.0);
  EXPECT_DOUBLE_EQ(*gst.sigma_major_m, 6.0);
  EXPECT_DOUBLE_EQ(*gst.sigma_minor_m, 4.0);
  const auto& gsa = std::get<nmea::Gsa>(s[4].payload);
  EXPECT_EQ(gsa.satellite_ids.size(), 8u);
  EXPECT_NEAR(*gsa.pdop, std::hypot(1.2, 1.8), 0.005);
  EXPECT_DOUBLE_EQ(*gsa.hdop, 1.2);
  EXPECT_DOUBLE_EQ(*gsa.vdop, 1.8);
  EXPECT_EQ(split(nmea_lines[5]).us, 489110400LL * 1'000'000 + 594'500'000);
  const auto& pltf = std::get<nmea::Pltf>(s[5].payload);
  EXPECT_NEAR(pltf.time_of_day_s, 86400.0 - 5.5, 1e-9);  // 23:59:54.50 of July 1st
  EXPECT_NEAR(pltf.lat_deg, 74.49, 1e-5);
  EXPECT_NEAR(pltf.lon_deg, -95.2, 1e-5);
  EXPECT_NEAR(pltf.max_elevation_deg, 33.3, 0.05);
  EXPECT_EQ(pltf.direction, nmea::PassDirection::southbound);
  EXPECT_EQ(pltf.side, nmea::SubpointSide::west);
  EXPECT_EQ(pltf.sigma_m, 50.0);

  EXPECT_EQ(lines_of(dir.path / "truth.csv"),
            (std::vector<std::string>{"time,lat_deg,lon_deg,height_m,heading_deg,speed_mps",
                                      "1985-07-02T00:00:01.000Z,74.50000000,-95.25000000,12.35,271.5000,3.250"}));
}

// 0.25 h of the gyrocompass drive with GNSS, read back with the bridges' parsers.
class GnssSession : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("gnss");
    result_ = new RecordResult(record("gnss-windows-gc-65n", 0.25, 7, dir_->path));
  }
  static void TearDownTestSuite() {
    delete result_;
    delete dir_;
  }
  static const fs::path& dir() { return dir_->path; }
  static const RecordResult& result() { return *result_; }
  static inline TempDir* dir_ = nullptr;
  static inline RecordResult* result_ = nullptr;
};

TEST_F(GnssSession, EveryCanLineParsesAndDecodesWithCountersInStep) {
  const can::Layout layout;
  const auto lines = lines_of(dir() / "can.log");
  ASSERT_EQ(static_cast<long>(lines.size()), result().counts.frames);
  can::CounterChecker counters;
  std::map<can::MessageKind, long> count;
  std::map<can::MessageKind, int> last_counter;
  std::map<can::MessageKind, std::int64_t> last_us;
  std::int64_t previous_us = 0;
  std::uint32_t last_pulses = 0;
  long rejected = 0;
  const std::int64_t epoch_us = session_epoch(2026.5).time_since_epoch().count() * 1'000'000LL;
  for (const auto& l : lines) {
    const auto p = can::parse_candump_line(l);
    ASSERT_TRUE(p.ok()) << l << ": " << p.error();
    EXPECT_EQ(p.record().interface, "can0");
    const std::int64_t us = p.record().time.time_since_epoch().count();
    EXPECT_GE(us, previous_us) << l;
    previous_us = us;
    const auto d = can::decode(layout, p.record().frame);
    if (!d.ok()) {
      ++rejected;
      ADD_FAILURE() << l << ": " << d.rejection().message;
      continue;
    }
    const auto kind = can::kind_of(d.message());
    const int c = can::counter_of(d.message());
    if (count[kind] > 0) {
      EXPECT_EQ(c, (last_counter[kind] + 1) % 16) << l;
    } else {
      EXPECT_EQ(c, 0) << l;
    }
    last_counter[kind] = c;
    EXPECT_EQ(counters.check(p.record().frame.id, static_cast<std::uint8_t>(c)).status, can::CounterStatus::ok);
    ++count[kind];
    if (kind == can::MessageKind::odometer || kind == can::MessageKind::gyro) {
      if (last_us.contains(kind)) EXPECT_EQ(us - last_us[kind], 250'000) << l;  // 4 Hz
      else EXPECT_EQ(us, epoch_us + 250'000) << l;
    }
    last_us[kind] = us;
    if (const auto* o = std::get_if<can::Odometer>(&d.message())) {
      EXPECT_GE(o->pulse_count, last_pulses) << l;
      last_pulses = o->pulse_count;
    }
    if (const auto* g = std::get_if<can::Gyro>(&d.message())) {
      EXPECT_EQ(g->mode, can::GyroMode::gyrocompass);
      EXPECT_TRUE(g->settled);
    }
    if (const auto* b = std::get_if<can::Baro>(&d.message())) {
      EXPECT_GT(b->pressure_pa, 90000.0);
      EXPECT_LT(b->pressure_pa, 110000.0);
      EXPECT_DOUBLE_EQ(b->temperature_c, 15.0);
    }
  }
  EXPECT_EQ(rejected, 0);
  EXPECT_EQ(counters.totals().repeated + counters.totals().skipped, 0u);
  // 900 s: 4 Hz, 1 Hz and every 10 s; nothing of MAG3 or ATTITUDE, which the sim does not model.
  EXPECT_EQ(count[can::MessageKind::odometer], 3600);
  EXPECT_EQ(count[can::MessageKind::gyro], 3600);
  EXPECT_EQ(count[can::MessageKind::fluxvalve], 900);
  EXPECT_EQ(count[can::MessageKind::baro], 90);
  EXPECT_EQ(count.size(), 4u);
  // 9 km at 10 m/s over 0.2094 m pulses, within the odometer's few percent of error.
  EXPECT_NEAR(last_pulses * 0.2094, 9000.0, 0.05 * 9000.0);
}

TEST_F(GnssSession, EveryNmeaLineParsesWithChecksumAndZdaEverySecond) {
  const auto lines = lines_of(dir() / "nmea.log");
  ASSERT_EQ(static_cast<long>(lines.size()), result().counts.sentences);
  const std::int64_t epoch_us = session_epoch(2026.5).time_since_epoch().count() * 1'000'000LL;
  std::int64_t previous_us = 0, last_zda_us = epoch_us;
  std::map<std::string, int> types;
  nmea::DateTracker dates;
  for (const auto& l : lines) {
    const auto nl = split(l);
    ASSERT_GE(nl.us, 0) << "no timestamp: " << l;
    EXPECT_GE(nl.us, previous_us) << l;
    previous_us = nl.us;
    const auto p = nmea::parse(nl.sentence);
    ASSERT_TRUE(p.ok()) << l << ": " << p.message;
    EXPECT_TRUE(p.checksum_present) << l;
    const std::string type(nmea::type_name(*p.sentence));
    ++types[type];
    // A sentence's own UTC is its line's timestamp.
    if (const auto full = dates.update(*p.sentence)) {
      EXPECT_NEAR(*full, static_cast<double>(nl.us) / 1e6, 1e-3) << l;
    }
    if (type == "ZDA") {
      EXPECT_EQ(nl.us - last_zda_us, 1'000'000) << l;
      last_zda_us = nl.us;
    }
  }
  EXPECT_EQ(types["ZDA"], 900);
  EXPECT_EQ(last_zda_us, epoch_us + 900'000'000);
  // GNSS every 30 s from 0.25 s on: 30 fixes in the first window, four sentences each.
  for (const char* t : {"GGA", "RMC", "GST", "GSA"}) EXPECT_EQ(types[t], 30) << t;
  EXPECT_EQ(types.size(), 5u);
}

TEST_F(GnssSession, GnssSentencesAgreeWithTheTruthOfTheirSecond) {
  const auto truth = read_truth(dir() / "truth.csv");
  ASSERT_EQ(static_cast<long>(truth.size()), 900);
  EXPECT_EQ(result().counts.truth_rows, 900);
  const auto lines = lines_of(dir() / "nmea.log");
  int gga_n = 0;
  std::optional<double> last_hdop;
  for (const auto& l : lines) {
    const auto nl = split(l);
    const auto p = nmea::parse(nl.sentence);
    ASSERT_TRUE(p.ok()) << l;
    const long long second = nl.us / 1'000'000;
    // Truth is written at whole seconds from 1 s on: the GNSS fix at x.25 s is compared with second x,
    // the very first (0.25 s) with second 1.
    auto it = truth.find(second);
    if (it == truth.end()) it = truth.find(second + 1);
    ASSERT_NE(it, truth.end()) << l;
    const TruthRow& t = it->second;
    if (const auto* gga = std::get_if<nmea::Gga>(&p.sentence->payload)) {
      ++gga_n;
      EXPECT_LT(distance_m(t.lat_deg, t.lon_deg, *gga->lat_deg, *gga->lon_deg), 50.0) << l;
      EXPECT_NEAR(*gga->alt_msl_m, t.height_m, 150.0) << l;  // σ_up ≤ 30 m: a wrong datum is off by far more
      EXPECT_EQ(gga->fix_quality, 1);
      EXPECT_EQ(gga->satellites, 8);
      last_hdop = gga->hdop;
    } else if (const auto* rmc = std::get_if<nmea::Rmc>(&p.sentence->payload)) {
      EXPECT_NEAR(*rmc->speed_mps, t.speed_mps, 0.5) << l;
      EXPECT_LT(angle_diff_deg(*rmc->track_deg, t.heading_deg), 3.0) << l;
      EXPECT_TRUE(*rmc->valid);
    } else if (const auto* gst = std::get_if<nmea::Gst>(&p.sentence->payload)) {
      ASSERT_TRUE(last_hdop);
      // gnss_sigma_per_hdop_m · HDOP, the HDOP as GGA rounded it to 0.01
      EXPECT_NEAR(*gst->sigma_lat_m, 5.0 * *last_hdop, 0.026) << l;
      EXPECT_NEAR(*gst->sigma_lon_m, 5.0 * *last_hdop, 0.026) << l;
    } else if (const auto* gsa = std::get_if<nmea::Gsa>(&p.sentence->payload)) {
      EXPECT_NEAR(*gsa->hdop, *last_hdop, 1e-9) << l;
      EXPECT_NEAR(*gsa->pdop, std::hypot(*gsa->hdop, *gsa->vdop), 0.011) << l;  // three roundings to 0.01
    }
  }
  EXPECT_EQ(gga_n, 30);
  // The first truth row: one second along the start heading from the scenario's start.
  const auto& first = truth.begin()->second;
  EXPECT_NEAR(first.unix_s, static_cast<double>(session_epoch(2026.5).time_since_epoch().count()) + 1.0, 1e-6);
  EXPECT_LT(distance_m(65.0, -100.0, first.lat_deg, first.lon_deg), 10.5);
  EXPECT_NEAR(first.heading_deg, 45.0, 1e-9);
  EXPECT_NEAR(first.speed_mps, 10.0, 1e-9);
}

TEST_F(GnssSession, SessionTomlIsWhatTheOperatorWouldEnter) {
  const std::string toml = slurp(dir() / "session.toml");
  const Scenario s = *find_scenario("gnss-windows-gc-65n");
  const Environment env = Environment::load(s);
  EXPECT_EQ(toml, session_toml(s, sensor_model(s), {7, 0.25, start_height_m(s, sensor_model(s), env)}));
  EXPECT_EQ(toml.rfind("# plans-sim record: scenario gnss-windows-gc-65n, seed 7, 0.25 h\n", 0), 0u) << toml;
  for (const char* line : {"\n[filter]\n", "\ninitial_mode = \"gyrocompass\"\n", "\nmagnetic_model = \"wmm2025\"\n",
                           "\n[filter.start]\n", "\nlat_deg = 65.0\n", "\nlon_deg = -100.0\n",
                           "\n[filter.dr]\n", "\nmetres_per_pulse = 0.2094\n"}) {
    EXPECT_NE(toml.find(line), std::string::npos) << line << " not in\n" << toml;
  }
  EXPECT_NE(toml.find("\nheight_m = "), std::string::npos) << toml;
  EXPECT_EQ(result().counts.bytes,
            static_cast<long long>(fs::file_size(dir() / "can.log") + fs::file_size(dir() / "nmea.log") +
                                   fs::file_size(dir() / "truth.csv") + fs::file_size(dir() / "session.toml")));
}

TEST(SessionToml, NamesTheDirectionalGyroAndThe1985Model) {
  const Scenario s = *find_scenario("paper-dg-pole");
  const std::string toml = session_toml(s, sensor_model(s), {3, 1.5, 12.34});
  EXPECT_EQ(toml,
            "# plans-sim record: scenario paper-dg-pole, seed 3, 1.5 h\n"
            "# session start 1985-07-02T00:00:00Z (UTC of simulation time 0)\n"
            "[filter]\n"
            "initial_mode = \"directional\"\n"
            "magnetic_model = \"igrf14\"\n"
            "[filter.start]\n"
            "lat_deg = 74.7\n"
            "lon_deg = -95.0\n"
            "height_m = 12.3\n"
            "[filter.dr]\n"
            "metres_per_pulse = 0.2094\n");
}

TEST(RecordPole, TransitFixesAreReportedAfterTheirClosestApproach) {
  TempDir dir("pole");
  const auto r = record("paper-dg-pole", 1.0, 1, dir.path);
  const auto truth = read_truth(dir.path / "truth.csv");
  int pltf_n = 0;
  nmea::DateTracker dates;
  for (const auto& l : lines_of(dir.path / "nmea.log")) {
    const auto nl = split(l);
    const auto p = nmea::parse(nl.sentence);
    ASSERT_TRUE(p.ok()) << l << ": " << p.message;
    ASSERT_TRUE(p.checksum_present);
    dates.update(*p.sentence);
    const auto* f = std::get_if<nmea::Pltf>(&p.sentence->payload);
    if (!f) continue;
    ++pltf_n;
    const auto tca = dates.resolve(f->time_of_day_s);
    ASSERT_TRUE(tca) << "no date before " << l;
    const double reported = static_cast<double>(nl.us) / 1e6;
    EXPECT_LT(*tca, reported) << l;
    EXPECT_NEAR(reported - *tca, SensorModel{}.fixes.transit_report_delay_s, 1.0) << l;
    // The fix is where the vehicle was at closest approach, within the Doppler fix's error.
    const auto it = truth.find(std::llround(*tca));
    ASSERT_NE(it, truth.end()) << l;
    EXPECT_LT(distance_m(it->second.lat_deg, it->second.lon_deg, f->lat_deg, f->lon_deg), 500.0) << l;  // 10σ of the static error
    EXPECT_EQ(f->sigma_m, SensorModel{}.fixes.transit_static_sigma_m);
  }
  EXPECT_GE(pltf_n, 1);
  EXPECT_EQ(pltf_n, r.counts.fixes);
  EXPECT_EQ(pltf_n, r.run.fixes_reported);
}

TEST(RecordDeterminism, SameScenarioSeedAndHoursGiveTheSameBytes) {
  TempDir a("det-a"), b("det-b"), c("det-c");
  record("gnss-windows-gc-65n", 0.1, 42, a.path);
  record("gnss-windows-gc-65n", 0.1, 42, b.path);
  record("gnss-windows-gc-65n", 0.1, 43, c.path);
  for (const char* f : {"can.log", "nmea.log", "truth.csv", "session.toml"}) {
    const std::string first = slurp(a.path / f);
    EXPECT_FALSE(first.empty()) << f;
    EXPECT_TRUE(first == slurp(b.path / f)) << f << " differs between two runs of the same seed";
  }
  // The seed matters: the sensor errors (and so the frames) differ.
  EXPECT_FALSE(slurp(a.path / "can.log") == slurp(c.path / "can.log"));
}

// ---- the CLI, as a process ----

struct Process {
  int status = -1;
  std::string out, err;
};

Process plans_sim(const std::vector<std::string>& args, const fs::path& scratch) {
  const fs::path exe = fs::path(PLANS_BINARY_DIR) / "plans-sim";
  std::string cmd = "'" + exe.string() + "'";
  for (const auto& a : args) cmd += " '" + a + "'";
  cmd += " >'" + (scratch / "stdout").string() + "' 2>'" + (scratch / "stderr").string() + "' </dev/null";
  const int rc = std::system(cmd.c_str());
  Process p;
  p.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  p.out = slurp(scratch / "stdout");
  p.err = slurp(scratch / "stderr");
  return p;
}

class RecordCli : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(fs::exists(fs::path(PLANS_BINARY_DIR) / "plans-sim"))
        << "build the plans-sim target first: this test runs the program";
  }
  TempDir scratch_{"cli"};
};

TEST_F(RecordCli, RefusesAMissingOut) {
  const auto p = plans_sim({"record", "--scenario", "paper-gc-65n", "--hours", "0.01"}, scratch_.path);
  EXPECT_EQ(p.status, 2) << p.err;
  EXPECT_NE(p.err.find("--out is required"), std::string::npos) << p.err;
  EXPECT_TRUE(p.out.empty());
}

TEST_F(RecordCli, RefusesAnUnknownScenarioAndWritesNothing) {
  const auto out = scratch_.path / "session";
  const auto p = plans_sim({"record", "--scenario", "paper-gc-66n", "--hours", "0.01", "--out", out.string()},
                           scratch_.path);
  EXPECT_EQ(p.status, 2);
  EXPECT_NE(p.err.find("unknown scenario 'paper-gc-66n'"), std::string::npos) << p.err;
  EXPECT_NE(p.err.find("paper-gc-65n"), std::string::npos) << "the known scenarios are listed: " << p.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(RecordCli, RefusesHoursOutOfRange) {
  const auto out = scratch_.path / "session";
  for (const char* h : {"0", "240.5", "ten"}) {
    const auto p =
        plans_sim({"record", "--scenario", "paper-gc-65n", "--hours", h, "--out", out.string()}, scratch_.path);
    EXPECT_EQ(p.status, 2) << h;
    EXPECT_NE(p.err.find("--hours"), std::string::npos) << p.err;
  }
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(RecordCli, RefusesADirectoryWithCanLogUnlessForced) {
  const auto out = scratch_.path / "session";
  fs::create_directories(out);
  { std::ofstream(out / "can.log") << "(0000000001.000000) can0 123#\n"; }
  const auto p = plans_sim({"record", "--scenario", "paper-gc-65n", "--hours", "0.01", "--out", out.string()},
                           scratch_.path);
  EXPECT_EQ(p.status, 2);
  EXPECT_NE(p.err.find("already holds can.log"), std::string::npos) << p.err;
  EXPECT_NE(p.err.find("--force"), std::string::npos) << p.err;
  EXPECT_EQ(slurp(out / "can.log"), "(0000000001.000000) can0 123#\n");
  EXPECT_FALSE(fs::exists(out / "nmea.log"));

  const auto forced = plans_sim(
      {"record", "--scenario", "paper-gc-65n", "--hours", "0.01", "--out", out.string(), "--force", "--seed", "5"},
      scratch_.path);
  ASSERT_EQ(forced.status, 0) << forced.err;
  // 36 s: 144 odometer + 144 gyro + 36 flux-valve + 3 baro frames; 36 ZDA; no GNSS in a paper scenario.
  EXPECT_NE(forced.out.find("327 CAN frames, 36 NMEA sentences, 0 Transit-type fixes"), std::string::npos)
      << forced.out;
  EXPECT_EQ(lines_of(out / "can.log").size(), 327u);
  EXPECT_EQ(slurp(out / "session.toml").rfind("# plans-sim record: scenario paper-gc-65n, seed 5, 0.01 h\n", 0), 0u);
}

TEST_F(RecordCli, CreatesAMissingOutDirectory) {
  const auto out = scratch_.path / "a" / "b";
  const auto p = plans_sim({"record", "--scenario", "paper-dg-65n", "--hours", "0.01", "--out", out.string()},
                           scratch_.path);
  ASSERT_EQ(p.status, 0) << p.err;
  for (const char* f : {"can.log", "nmea.log", "truth.csv", "session.toml"}) EXPECT_TRUE(fs::exists(out / f)) << f;
}

}  // namespace
}  // namespace plans::sim
