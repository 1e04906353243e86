// plans-sim record: whole simulated sessions read back with the project's own parsers (bridges/can,
// bridges/nmea) and compared with their truth.csv, the session.toml an operator would enter, Transit
// fixes reported after their closest approach, and determinism.
#include "sim/record.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "bridges/can/candump_log.hpp"
#include "bridges/can/codec.hpp"
#include "bridges/can/counter.hpp"
#include "bridges/nmea/clock.hpp"
#include "bridges/nmea/parser.hpp"

#include "tests/sim/test_record_fixtures.hpp"

namespace plans::sim {
namespace {

namespace fs = std::filesystem;
using geodesy::deg;
using test::TempDir;
using test::TruthRow;
using test::angle_diff_deg;
using test::distance_m;
using test::lines_of;
using test::read_truth;
using test::record;
using test::slurp;
using test::split;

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
    ASSERT_TRUE(f->sigma_m) << l;
    EXPECT_NEAR(*f->sigma_m, SensorModel{}.fixes.transit_static_sigma_m, 0.05) << l;  // $PPLTF: 0.1 m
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

}  // namespace
}  // namespace plans::sim
