// plans-sim record: the session's epoch, and the recorder alone, fed known values: each file says
// exactly what it was told, read back with the project's own parsers (bridges/can, bridges/nmea).
#include "sim/record.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "bridges/can/candump_log.hpp"
#include "bridges/can/codec.hpp"
#include "bridges/nmea/parser.hpp"
#include "filter/geomag.hpp"

#include "tests/sim/test_record_fixtures.hpp"

namespace plans::sim {
namespace {

namespace fs = std::filesystem;
using geodesy::deg;
using test::TempDir;
using test::lines_of;
using test::split;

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

}  // namespace
}  // namespace plans::sim
