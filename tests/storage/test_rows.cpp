#include "storage/rows.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>

#include "tests/storage/fixtures.hpp"

namespace plans::storage {
namespace {

TEST(Doubles, EncodeDecodeIsBitExactAndLittleEndian) {
  const std::vector<double> values{0.1, -0.0, 1e-310 /* subnormal */, std::numeric_limits<double>::infinity(),
                                   std::bit_cast<double>(0x7ff8dead00000001ull) /* NaN with payload */, -3.5};
  const auto blob = encode_doubles(values);
  ASSERT_EQ(blob.size(), values.size() * 8);
  // 1.0 is 0x3ff0000000000000: its last byte in a little-endian encoding is 0x3f.
  const auto one = encode_doubles(std::vector<double>{1.0});
  EXPECT_EQ(one[7], std::byte{0x3f});
  EXPECT_EQ(one[6], std::byte{0xf0});
  EXPECT_EQ(one[0], std::byte{0});
  const auto back = decode_doubles(blob);
  ASSERT_EQ(back.size(), values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(back[i]), std::bit_cast<std::uint64_t>(values[i])) << i;
  }
  EXPECT_THROW(decode_doubles(std::vector<std::byte>(7)), std::invalid_argument);
}

TEST(Names, EveryEnumRoundTripsThroughItsText) {
  for (auto k : {CalibrationKind::magnetic, CalibrationKind::odometer_scale, CalibrationKind::gyro_misalignment}) {
    EXPECT_EQ(parse_calibration_kind(name(k)), k);
  }
  for (auto s : {FixSource::transit, FixSource::gnss, FixSource::manual}) EXPECT_EQ(parse_fix_source(name(s)), s);
  for (auto k : {EventKind::mode_change, EventKind::dg_reset, EventKind::sensor_fault, EventKind::sensor_recovery,
                 EventKind::calibration, EventKind::restart, EventKind::resume, EventKind::cold_start,
                 EventKind::storage_fault, EventKind::storage_recovery, EventKind::retention, EventKind::waypoint_arrival,
                 EventKind::odometer_invalid, EventKind::start_position}) {
    EXPECT_EQ(parse_event_kind(name(k)), k) << name(k);
  }
  for (auto m : {nav::GyroMode::off, nav::GyroMode::settling, nav::GyroMode::gyrocompass, nav::GyroMode::directional}) {
    EXPECT_EQ(parse_gyro_mode(gyro_mode_name(m)), m);
  }
  EXPECT_EQ(gyro_mode_name(nav::GyroMode::directional), "directional");
  EXPECT_EQ(name(EventKind::dg_reset), "dg_reset");
  EXPECT_FALSE(parse_event_kind("DG_RESET"));
  EXPECT_FALSE(parse_calibration_kind(""));
  EXPECT_FALSE(parse_gyro_mode("gyro"));
}

TEST(Checks, CalibrationValueCountsAndOneOfEachKindInUse) {
  EXPECT_EQ(value_count(CalibrationKind::magnetic), 6u);
  EXPECT_EQ(value_count(CalibrationKind::odometer_scale), 1u);
  EXPECT_NO_THROW(check(CalibrationRow{CalibrationKind::gyro_misalignment, {0.01}, {}, "survey"}));
  try {
    check(CalibrationRow{CalibrationKind::magnetic, {1, 2, 3}, {}, "circle"});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'magnetic' needs 6 values, got 3"), std::string::npos) << e.what();
  }
  SnapshotRow s = test::snapshot_row(test::utc_s(0));
  EXPECT_NO_THROW(check(s));
  s.calibration.push_back(s.calibration.front());
  EXPECT_THROW(check(s), std::invalid_argument);
}

TEST(SnapshotEquality, ComparesTheStateBitForBit) {
  const SnapshotRow a = test::snapshot_row(test::utc_s(10));
  SnapshotRow b = a;
  EXPECT_EQ(a, b);
  b.state.P(3, 4) = std::nextafter(b.state.P(3, 4), 1.0);
  EXPECT_FALSE(a == b);
  b = a;
  b.state.x(7) = -b.state.x(7);
  EXPECT_FALSE(a == b);
  b = a;
  b.calibration.pop_back();
  EXPECT_FALSE(a == b);
}

TEST(Iso8601, MicrosecondsAndZ) {
  EXPECT_EQ(iso8601(test::utc_s(0)), "2026-01-01T00:00:00.000000Z");
  EXPECT_EQ(iso8601(test::utc_s(86400 + 3723.000125)), "2026-01-02T01:02:03.000125Z");
  EXPECT_EQ(to_us(from_us(-5)), -5);
}

}  // namespace
}  // namespace plans::storage
