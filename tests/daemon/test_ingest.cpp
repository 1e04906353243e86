#include "daemon/core/ingest.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "bridges/nmea/encoder.hpp"

namespace plans::daemon {
namespace {

using geodesy::deg;
const bus::BusTime t0 = bus::bus_time(100.0);

TEST(CanIngest, EveryMessageBecomesItsSample) {
  const can::Layout layout;
  CanIngest in(layout);
  std::vector<bus::Measurement> out;
  in.frame(t0, can::encode(layout, can::Odometer{1234, 500, true, false, 0}, 0), out);
  can::Gyro g;
  g.heading_deg = 123.45;
  g.mode = can::GyroMode::directional;
  g.settled = true;
  in.frame(t0, can::encode(layout, g, 0), out);
  can::Fluxvalve f;
  f.sin_raw = 10000, f.cos_raw = 0;  // 90° magnetic
  in.frame(t0, can::encode(layout, f, 0), out);
  in.frame(t0, can::encode(layout, can::Baro{95000.0, -20.0, false, 0}, 0), out);
  can::Attitude a;
  a.pitch_deg = 5, a.roll_deg = -2;
  in.frame(t0, can::encode(layout, a, 0), out);
  ASSERT_EQ(out.size(), 5u);
  const auto& o = std::get<bus::OdometerSample>(out[0].payload);
  EXPECT_EQ(o.reading.pulse_count, 1234u);
  EXPECT_EQ(o.reading.sensor_time_ms, 500);
  EXPECT_TRUE(o.reading.reverse);
  const auto& gs = std::get<bus::GyroSample>(out[1].payload);
  EXPECT_NEAR(gs.heading_rad / deg, 123.45, 1e-9);
  EXPECT_EQ(gs.mode, nav::GyroMode::directional);
  EXPECT_TRUE(gs.settled);
  EXPECT_NEAR(std::get<bus::MagneticHeadingSample>(out[2].payload).magnetic_heading_rad / deg, 90.0, 1e-9);
  EXPECT_NEAR(std::get<bus::BaroSample>(out[3].payload).pressure_pa, 95000.0, 0.05);
  EXPECT_NEAR(std::get<bus::AttitudeSample>(out[4].payload).pitch_rad / deg, 5.0, 1e-9);
  EXPECT_EQ(out[0].time, t0);
}

TEST(CanIngest, BadFramesBecomeRejectionsAndCounterJumpsAreFlaggedButDelivered) {
  const can::Layout layout;
  CanIngest in(layout);
  std::vector<bus::Measurement> out;
  auto f = can::encode(layout, can::Odometer{1, 0, false, false, 0}, 0);
  f.data[7] ^= 0x01;  // CRC broken
  in.frame(t0, f, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(std::get<bus::Rejected>(out[0].payload).sensor, bus::SensorId::odometer);
  EXPECT_FALSE(std::get<bus::Rejected>(out[0].payload).counter_only);
  out.clear();
  in.frame(t0, can::encode(layout, can::Odometer{1, 0, false, false, 0}, 3), out);
  in.frame(t0, can::encode(layout, can::Odometer{2, 250, false, false, 0}, 6), out);  // skipped 4, 5
  ASSERT_EQ(out.size(), 3u);
  EXPECT_TRUE(std::holds_alternative<bus::OdometerSample>(out[1].payload));
  EXPECT_TRUE(std::get<bus::Rejected>(out[2].payload).counter_only);
  can::RawFrame unknown;
  unknown.id = 0x123, unknown.len = 8;
  out.clear();
  in.frame(t0, unknown, out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(in.stats().unknown_id, 1u);
}

TEST(NmeaIngest, GnssPositionVelocityAndUtcFromAReceiversCycle) {
  NmeaIngest in;
  std::vector<bus::Measurement> out;
  nmea::Zda z;
  z.time_of_day_s = 3600.0, z.date = nmea::Date{2026, 12, 14};
  in.line(t0, nmea::encode(z), out);
  nmea::Gst gst;
  gst.time_of_day_s = 3601.0, gst.sigma_lat_m = 2.0, gst.sigma_lon_m = 3.0, gst.sigma_alt_m = 5.0;
  in.line(t0, nmea::encode(gst), out);
  nmea::Gga g;
  g.time_of_day_s = 3601.0, g.lat_deg = 74.7, g.lon_deg = -95.0, g.fix_quality = 1, g.satellites = 9,
  g.hdop = 1.2, g.alt_msl_m = 60.0, g.geoid_sep_m = -20.0;
  in.line(t0, nmea::encode(g), out);
  nmea::Rmc r;
  r.time_of_day_s = 3601.0, r.valid = true, r.lat_deg = 74.7, r.lon_deg = -95.0, r.speed_mps = 10.0,
  r.track_deg = 90.0, r.date = nmea::Date{2026, 12, 14};
  in.line(t0, nmea::encode(r), out);
  std::vector<const bus::Measurement*> ticks, pos, vel;
  for (const auto& m : out) {
    if (std::holds_alternative<bus::UtcTick>(m.payload)) ticks.push_back(&m);
    if (std::holds_alternative<bus::GnssPosition>(m.payload)) pos.push_back(&m);
    if (std::holds_alternative<bus::GnssVelocity>(m.payload)) vel.push_back(&m);
  }
  ASSERT_EQ(ticks.size(), 3u);  // ZDA, GGA (dated by then), RMC
  const auto& gp = std::get<bus::GnssPosition>(pos.at(0)->payload);
  EXPECT_NEAR(gp.lat_rad / deg, 74.7, 1e-7);
  EXPECT_NEAR(*gp.height_msl_m, 60.0, 1e-9);
  ASSERT_TRUE(gp.sigma);
  EXPECT_DOUBLE_EQ(gp.sigma->north_m, 2.0);
  EXPECT_DOUBLE_EQ(gp.sigma->east_m, 3.0);
  const auto& v = std::get<bus::GnssVelocity>(vel.at(0)->payload);
  EXPECT_NEAR(v.vn_mps, 0.0, 1e-3);
  EXPECT_NEAR(v.ve_mps, 10.0, 1e-3);
  // 2026-12-14T01:00:01Z
  const auto& last = std::get<bus::UtcTick>(ticks.back()->payload).utc;
  EXPECT_EQ(std::chrono::floor<std::chrono::seconds>(last).time_since_epoch().count(), 1797210001);
}

TEST(NmeaIngest, TransitFixNeedsADateAndCarriesThePass) {
  NmeaIngest in;
  std::vector<bus::Measurement> out;
  nmea::Pltf p;
  p.time_of_day_s = 3000.0, p.lat_deg = 65.1, p.lon_deg = -99.9, p.max_elevation_deg = 35.0;
  p.direction = nmea::PassDirection::southbound, p.side = nmea::SubpointSide::west, p.sigma_m = 80.0;
  in.line(t0, nmea::encode(p), out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_TRUE(std::holds_alternative<bus::Rejected>(out[0].payload));  // no date yet
  out.clear();
  nmea::Zda z;
  z.time_of_day_s = 3600.0, z.date = nmea::Date{1985, 7, 2};
  in.line(t0, nmea::encode(z), out);
  in.line(t0, nmea::encode(p), out);
  ASSERT_EQ(out.size(), 2u);
  const auto& f = std::get<bus::TransitFix>(out[1].payload);
  EXPECT_NEAR(f.max_elevation_rad / deg, 35.0, 1e-9);
  EXPECT_EQ(f.direction, transit::Direction::southbound);
  EXPECT_EQ(f.side, transit::Side::west);
  EXPECT_EQ(f.static_sigma_m, 80.0);
  EXPECT_LT(f.closest_approach, std::get<bus::UtcTick>(out[0].payload).utc);  // 10 min earlier
}

TEST(NmeaIngest, GarbageAndBadChecksumsAreRejectedOthersIgnored) {
  NmeaIngest in;
  std::vector<bus::Measurement> out;
  in.bytes(t0, "\x01\x02garbage$GPGGA,1,2*00\r\n$GPGSV,1,1,00*79\r\n", out);
  ASSERT_EQ(out.size(), 1u);  // the bad checksum; GSV is unsupported, not an error
  EXPECT_EQ(std::get<bus::Rejected>(out[0].payload).sensor, bus::SensorId::receiver);
  EXPECT_GT(in.counters().garbage_bytes, 0u);
}

}  // namespace
}  // namespace plans::daemon
