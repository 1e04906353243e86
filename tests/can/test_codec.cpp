// bridges/can/codec: the layout of the IDs and the golden frames, every byte written out by hand.
#include "bridges/can/codec.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>

#include "tests/can/test_codec_fixtures.hpp"

namespace plans::can {
namespace {

using ::testing::HasSubstr;
using test::decode_as;
using test::make_frame;
using test::reject;
using test::signed_frame;

// --- the layout ---------------------------------------------------------------------------------

TEST(Layout, DefaultBaseAndIds) {
  const Layout layout;
  EXPECT_EQ(layout.base_id(), 0x300U);
  EXPECT_EQ(layout.id(MessageKind::odometer), 0x300U);
  EXPECT_EQ(layout.id(MessageKind::gyro), 0x301U);
  EXPECT_EQ(layout.id(MessageKind::fluxvalve), 0x302U);
  EXPECT_EQ(layout.id(MessageKind::mag3), 0x303U);
  EXPECT_EQ(layout.id(MessageKind::attitude), 0x304U);
  EXPECT_EQ(layout.id(MessageKind::baro), 0x305U);
  EXPECT_EQ(layout.kind(0x303), MessageKind::mag3);
  EXPECT_FALSE(layout.kind(0x2FF));
  EXPECT_FALSE(layout.kind(0x306));
}

TEST(Layout, ConfigurableBaseWithinElevenBits) {
  EXPECT_EQ(Layout(0x000).id(MessageKind::baro), 0x005U);
  EXPECT_EQ(Layout(0x7FA).id(MessageKind::baro), 0x7FFU);
  EXPECT_EQ(Layout(0x7FA).kind(0x7FF), MessageKind::baro);
  try {
    Layout bad(0x7FB);
    FAIL() << "base 0x7FB accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("0x7FB"));
    EXPECT_THAT(e.what(), HasSubstr("0x7FA"));
  }
  EXPECT_THROW(Layout(0x800), std::invalid_argument);
  EXPECT_THROW(Layout(0xFFFFFFFF), std::invalid_argument);
}

// --- golden frames: the byte layout of every message, written out by hand ----------------------

TEST(Decode, GoldenOdometer) {
  const auto m = decode_as<Odometer>(Layout{}, make_frame(0x300, {0x78, 0x56, 0x34, 0x12, 0xCD, 0xAB, 0x15, 0xA1}));
  EXPECT_EQ(m.pulse_count, 0x12345678U);
  EXPECT_EQ(m.sensor_time_ms, 0xABCD);
  EXPECT_TRUE(m.reverse);
  EXPECT_FALSE(m.fault);
  EXPECT_EQ(m.counter, 5);
}

TEST(Decode, GoldenGyro) {
  const auto m = decode_as<Gyro>(Layout{}, make_frame(0x301, {0x9F, 0x8C, 0x2E, 0xFB, 0x03, 0x01, 0x2A, 0xB9}));
  EXPECT_DOUBLE_EQ(m.heading_deg, 359.99);
  ASSERT_TRUE(m.turn_rate_dps);
  EXPECT_DOUBLE_EQ(*m.turn_rate_dps, -12.34);
  EXPECT_EQ(m.mode, GyroMode::directional);
  EXPECT_TRUE(m.settled);
  EXPECT_TRUE(m.fault);
  EXPECT_EQ(m.counter, 10);
}

TEST(Decode, GoldenFluxvalve) {
  const auto m = decode_as<Fluxvalve>(Layout{}, make_frame(0x302, {0x18, 0xFC, 0xD0, 0x07, 0x00, 0x00, 0x2F, 0x65}));
  EXPECT_EQ(m.sin_raw, -1000);
  EXPECT_EQ(m.cos_raw, 2000);
  EXPECT_NEAR(m.heading_deg(), 360.0 - std::atan2(1000.0, 2000.0) * 180.0 / std::numbers::pi, 1e-12);
  EXPECT_TRUE(m.fault);
  EXPECT_EQ(m.counter, 15);
}

TEST(Decode, GoldenMag3) {
  const auto m = decode_as<Mag3>(Layout{}, make_frame(0x303, {0xD2, 0x04, 0xC9, 0xFD, 0xFF, 0x7F, 0x00, 0xED}));
  EXPECT_DOUBLE_EQ(m.bx_nt, 12340.0);
  EXPECT_DOUBLE_EQ(m.by_nt, -5670.0);
  EXPECT_DOUBLE_EQ(m.bz_nt, 327670.0);
  EXPECT_FALSE(m.fault);
  EXPECT_EQ(m.counter, 0);
}

TEST(Decode, GoldenAttitude) {
  const auto m = decode_as<Attitude>(Layout{}, make_frame(0x304, {0xD8, 0xDC, 0x50, 0x46, 0x00, 0x00, 0x09, 0x92}));
  EXPECT_DOUBLE_EQ(m.pitch_deg, -90.0);
  EXPECT_DOUBLE_EQ(m.roll_deg, 180.0);
  EXPECT_FALSE(m.fault);
  EXPECT_EQ(m.counter, 9);
}

TEST(Decode, GoldenBaro) {
  const auto m = decode_as<Baro>(Layout{}, make_frame(0x305, {0x02, 0x76, 0x0F, 0x00, 0x2E, 0xF0, 0x2E, 0xA8}));
  EXPECT_DOUBLE_EQ(m.pressure_pa, 101325.0);
  EXPECT_DOUBLE_EQ(m.temperature_c, -40.5);
  EXPECT_TRUE(m.fault);
  EXPECT_EQ(m.counter, 14);
}

TEST(Encode, GoldenFramesByteForByte) {
  const Layout layout;
  Odometer odo;
  odo.pulse_count = 0x12345678;
  odo.sensor_time_ms = 0xABCD;
  odo.reverse = true;
  RawFrame f = encode(layout, odo, 5);
  EXPECT_EQ(f.id, 0x300U);
  EXPECT_EQ(f.len, 8);
  EXPECT_FALSE(f.extended);
  EXPECT_FALSE(f.rtr);
  EXPECT_EQ(f.data, (std::array<std::uint8_t, 8>{0x78, 0x56, 0x34, 0x12, 0xCD, 0xAB, 0x15, 0xA1}));

  Gyro gyro;
  gyro.heading_deg = 359.99;
  gyro.turn_rate_dps = -12.34;
  gyro.mode = GyroMode::directional;
  gyro.settled = true;
  gyro.fault = true;
  EXPECT_EQ(encode(layout, gyro, 10).data,
            (std::array<std::uint8_t, 8>{0x9F, 0x8C, 0x2E, 0xFB, 0x03, 0x01, 0x2A, 0xB9}));

  Fluxvalve flux;
  flux.sin_raw = -1000;
  flux.cos_raw = 2000;
  flux.fault = true;
  EXPECT_EQ(encode(layout, flux, 15).data,
            (std::array<std::uint8_t, 8>{0x18, 0xFC, 0xD0, 0x07, 0x00, 0x00, 0x2F, 0x65}));

  EXPECT_EQ(encode(layout, Mag3{12340.0, -5670.0, 327670.0, false, 0}, 0).data,
            (std::array<std::uint8_t, 8>{0xD2, 0x04, 0xC9, 0xFD, 0xFF, 0x7F, 0x00, 0xED}));
  EXPECT_EQ(encode(layout, Attitude{-90.0, 180.0, false, 0}, 9).data,
            (std::array<std::uint8_t, 8>{0xD8, 0xDC, 0x50, 0x46, 0x00, 0x00, 0x09, 0x92}));
  EXPECT_EQ(encode(layout, Baro{101325.0, -40.5, true, 0}, 14).data,
            (std::array<std::uint8_t, 8>{0x02, 0x76, 0x0F, 0x00, 0x2E, 0xF0, 0x2E, 0xA8}));
}

TEST(Encode, FrameCrcCoversIdLowByteThenHighByteThenBytes0To6) {
  const std::array<std::uint8_t, 7> payload{1, 2, 3, 4, 5, 6, 7};
  const std::array<std::uint8_t, 9> covered{0x05, 0x03, 1, 2, 3, 4, 5, 6, 7};
  EXPECT_EQ(frame_crc(0x305, payload), crc8_sae_j1850(covered));
  EXPECT_NE(frame_crc(0x305, payload), frame_crc(0x503, payload));  // byte order of the ID matters
}

}  // namespace
}  // namespace plans::can
