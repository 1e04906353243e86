#include "bridges/can/frames.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

namespace plans::can {
namespace {

TEST(Frames, MessageNamesAreTheHealthApiKeys) {
  EXPECT_EQ(to_string(MessageKind::odometer), "odometer");
  EXPECT_EQ(to_string(MessageKind::gyro), "gyro");
  EXPECT_EQ(to_string(MessageKind::fluxvalve), "fluxvalve");
  EXPECT_EQ(to_string(MessageKind::mag3), "mag3");
  EXPECT_EQ(to_string(MessageKind::attitude), "attitude");
  EXPECT_EQ(to_string(MessageKind::baro), "baro");
  EXPECT_EQ(to_string(GyroMode::off), "off");
  EXPECT_EQ(to_string(GyroMode::settling), "settling");
  EXPECT_EQ(to_string(GyroMode::gyrocompass), "gyrocompass");
  EXPECT_EQ(to_string(GyroMode::directional), "directional");
}

// Heading = atan2(sin, cos), clockwise from magnetic north: sin > 0 is east of north.
TEST(Frames, FluxvalveHeadingInEveryQuadrant) {
  const auto heading = [](int s, int c) {
    Fluxvalve f;
    f.sin_raw = static_cast<std::int16_t>(s);
    f.cos_raw = static_cast<std::int16_t>(c);
    return f.heading_deg();
  };
  EXPECT_DOUBLE_EQ(heading(0, 1000), 0.0);
  EXPECT_DOUBLE_EQ(heading(1000, 0), 90.0);
  EXPECT_DOUBLE_EQ(heading(0, -1000), 180.0);
  EXPECT_DOUBLE_EQ(heading(-1000, 0), 270.0);
  EXPECT_NEAR(heading(1000, 1000), 45.0, 1e-12);
  EXPECT_NEAR(heading(1000, -1000), 135.0, 1e-12);
  EXPECT_NEAR(heading(-1000, -1000), 225.0, 1e-12);
  EXPECT_NEAR(heading(-1000, 1000), 315.0, 1e-12);
  // Just west of north stays in [0, 360): never negative, never 360.
  const double nearly_north = heading(-1, 32767);
  EXPECT_LT(nearly_north, 360.0);
  EXPECT_GT(nearly_north, 359.99);
  // The scale does not matter, only the ratio.
  EXPECT_NEAR(heading(30, 40), heading(3000, 4000), 1e-9);
  EXPECT_NEAR(heading(3000, 4000), 36.869897645844021, 1e-9);
  // Extremes of the int16 range.
  EXPECT_NEAR(heading(std::numeric_limits<std::int16_t>::min(), 0), 270.0, 1e-12);
  EXPECT_NEAR(heading(std::numeric_limits<std::int16_t>::min(), std::numeric_limits<std::int16_t>::min()), 225.0,
              1e-12);
}

TEST(Frames, PulseAndSensorTimeDifferencesWrap) {
  Odometer a;
  Odometer b;
  a.pulse_count = 0xFFFFFFF0U;
  b.pulse_count = 0x00000010U;
  EXPECT_EQ(pulses_between(a, b), 0x20U);
  a.pulse_count = 100;
  b.pulse_count = 350;
  EXPECT_EQ(pulses_between(a, b), 250U);
  a.sensor_time_ms = 65500;
  b.sensor_time_ms = 214;
  EXPECT_EQ(sensor_ms_between(a, b), 250);
  a.sensor_time_ms = 1000;
  b.sensor_time_ms = 1250;
  EXPECT_EQ(sensor_ms_between(a, b), 250);
}

TEST(Frames, VariantIndexIsTheMessageKind) {
  Gyro g;
  g.counter = 7;
  g.fault = true;
  const Message m = g;
  EXPECT_EQ(kind_of(m), MessageKind::gyro);
  EXPECT_EQ(counter_of(m), 7);
  EXPECT_TRUE(fault_of(m));
  EXPECT_EQ(kind_of(Message(Baro{})), MessageKind::baro);
  EXPECT_EQ(kind_of(Message(Odometer{})), MessageKind::odometer);
  EXPECT_EQ(kind_of(Message(Fluxvalve{})), MessageKind::fluxvalve);
  EXPECT_EQ(kind_of(Message(Mag3{})), MessageKind::mag3);
  EXPECT_EQ(kind_of(Message(Attitude{})), MessageKind::attitude);
  EXPECT_EQ(std::variant_size_v<Message>, kMessageCount);
}

}  // namespace
}  // namespace plans::can
