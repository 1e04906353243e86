// bridges/can/codec: the frames decode refuses (not ours, bad length, bad CRC, bad value) and why.
#include "bridges/can/codec.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <cstdint>

#include "tests/can/test_codec_fixtures.hpp"

namespace plans::can {
namespace {

using ::testing::HasSubstr;
using test::decode_as;
using test::make_frame;
using test::reject;
using test::signed_frame;

// --- rejections ---------------------------------------------------------------------------------

TEST(Decode, UnknownIdsAreNotOurs) {
  const Layout layout;
  RawFrame f = encode(layout, Odometer{}, 0);
  for (const std::uint32_t id : {0x000U, 0x2FFU, 0x306U, 0x7FFU}) {
    f.id = id;
    const Rejection r = reject(layout, f);
    EXPECT_EQ(r.cause, RejectCause::unknown_id) << id;
    EXPECT_FALSE(r.kind);
  }
  f.id = 0x2FF;
  EXPECT_THAT(reject(layout, f).message, HasSubstr("0x2FF"));
}

TEST(Decode, ExtendedAndRemoteFramesAreNotOurs) {
  const Layout layout;
  RawFrame f = encode(layout, Gyro{}, 0);
  f.extended = true;
  Rejection r = reject(layout, f);
  EXPECT_EQ(r.cause, RejectCause::unknown_id);
  EXPECT_THAT(r.message, HasSubstr("extended"));
  f.extended = false;
  f.rtr = true;
  r = reject(layout, f);
  EXPECT_EQ(r.cause, RejectCause::unknown_id);
  EXPECT_FALSE(r.kind);
  EXPECT_THAT(r.message, HasSubstr("remote"));
}

TEST(Decode, WrongLengthIsBadLength) {
  const Layout layout;
  RawFrame f = encode(layout, Mag3{}, 0);
  for (const std::uint8_t len : {0, 1, 7, 9}) {
    f.len = len;
    const Rejection r = reject(layout, f);
    EXPECT_EQ(r.cause, RejectCause::bad_length) << int{len};
    EXPECT_EQ(r.kind, MessageKind::mag3);
    EXPECT_THAT(r.message, HasSubstr("length " + std::to_string(len) + ", expected 8"));
    EXPECT_THAT(r.message, HasSubstr("mag3 frame 0x303"));
  }
}

TEST(Decode, EverySingleBitErrorIsBadCrc) {
  const Layout layout;
  Gyro gyro;
  gyro.heading_deg = 123.45;
  gyro.turn_rate_dps = -3.5;
  gyro.mode = GyroMode::gyrocompass;
  const RawFrame good = encode(layout, gyro, 11);
  ASSERT_TRUE(decode(layout, good).ok());
  for (std::size_t byte = 0; byte < 8; ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      RawFrame f = good;
      f.data[byte] ^= static_cast<std::uint8_t>(1U << bit);
      const Rejection r = reject(layout, f);
      EXPECT_EQ(r.cause, RejectCause::bad_crc) << "byte " << byte << " bit " << bit;
      EXPECT_EQ(r.kind, MessageKind::gyro);
    }
  }
  RawFrame f = good;
  f.data[7] ^= 0xFF;
  EXPECT_THAT(reject(layout, f).message, HasSubstr("CRC"));
}

// The ID is inside the CRC: a frame moved to a neighbouring ID (or a different base) fails.
TEST(Decode, CrcBindsTheFrameToItsId) {
  const Layout layout;
  RawFrame f = encode(layout, Attitude{1.0, 2.0, false, 0}, 0);
  f.id = 0x305;
  EXPECT_EQ(reject(layout, f).cause, RejectCause::bad_crc);
  const Layout moved(0x400);
  RawFrame g = encode(moved, Attitude{1.0, 2.0, false, 0}, 0);
  EXPECT_EQ(g.id, 0x404U);
  EXPECT_TRUE(decode(moved, g).ok());
  g.id = 0x304;
  EXPECT_EQ(reject(layout, g).cause, RejectCause::bad_crc);
}

TEST(Decode, OutOfRangeFieldsAreBadValue) {
  const Layout layout;
  struct Case {
    std::uint32_t id;
    std::array<std::uint8_t, 7> payload;
    const char* expect;
  };
  const Case cases[] = {
      {0x301, {0xA0, 0x8C, 0, 0, 2, 0, 0}, "heading 36000"},     // 36000 = 360.00°
      {0x301, {0xFF, 0xFF, 0, 0, 2, 0, 0}, "heading 65535"},
      {0x301, {0x00, 0x00, 0, 0, 4, 0, 0}, "mode 4"},
      {0x301, {0x00, 0x00, 0, 0, 255, 0, 0}, "mode 255"},
      {0x302, {0, 0, 0, 0, 0, 0, 0}, "sine and cosine are both 0"},
      {0x304, {0x29, 0x23, 0, 0, 0, 0, 0}, "pitch 9001"},  // 0x2329
      {0x304, {0xD7, 0xDC, 0, 0, 0, 0, 0}, "pitch -9001"},
      {0x304, {0, 0, 0x51, 0x46, 0, 0, 0}, "roll 18001"},
      {0x304, {0, 0, 0x00, 0x80, 0, 0, 0}, "roll -32768"},
  };
  for (const Case& c : cases) {
    const Rejection r = reject(layout, signed_frame(c.id, c.payload));
    EXPECT_EQ(r.cause, RejectCause::bad_value) << c.expect;
    EXPECT_EQ(r.kind, layout.kind(c.id));
    EXPECT_THAT(r.message, HasSubstr(c.expect));
  }
  // The largest valid values just inside the limits decode.
  EXPECT_TRUE(decode(layout, signed_frame(0x301, {0x9F, 0x8C, 0, 0, 3, 0, 0})).ok());
  EXPECT_TRUE(decode(layout, signed_frame(0x304, {0x28, 0x23, 0x50, 0x46, 0, 0, 0})).ok());
  EXPECT_TRUE(decode(layout, signed_frame(0x302, {0, 0, 1, 0, 0, 0, 0})).ok());
}

TEST(Decode, ReservedBitsAndBytesAreIgnored) {
  const Layout layout;
  // Gyro with status bits 1–7, byte 6 bits 4, 6 and 7 set: same values as with them clear.
  const auto gyro = decode_as<Gyro>(layout, signed_frame(0x301, {0x10, 0x27, 0x2C, 0x01, 2, 0xFE, 0xD3}));
  EXPECT_DOUBLE_EQ(gyro.heading_deg, 100.0);
  EXPECT_DOUBLE_EQ(*gyro.turn_rate_dps, 3.0);
  EXPECT_FALSE(gyro.settled);
  EXPECT_FALSE(gyro.fault);
  EXPECT_EQ(gyro.counter, 3);
  // Flux valve with nonzero reserved bytes 4–5.
  const auto flux = decode_as<Fluxvalve>(layout, signed_frame(0x302, {0x01, 0x00, 0x02, 0x00, 0xAB, 0xCD, 0x20}));
  EXPECT_EQ(flux.sin_raw, 1);
  EXPECT_EQ(flux.cos_raw, 2);
  EXPECT_TRUE(flux.fault);
  // Odometer bits 6–7 reserved.
  const auto odo = decode_as<Odometer>(layout, signed_frame(0x300, {1, 0, 0, 0, 2, 0, 0xC4}));
  EXPECT_FALSE(odo.reverse);
  EXPECT_FALSE(odo.fault);
  EXPECT_EQ(odo.counter, 4);
  // Reserved bits are sent as zero.
  Attitude att{1.0, 1.0, true, 0};
  const RawFrame f = encode(layout, att, 15);
  EXPECT_EQ(f.data[4], 0);
  EXPECT_EQ(f.data[5], 0);
  EXPECT_EQ(f.data[6], 0x2F);
}

TEST(Decode, ChecksOrderIdThenLengthThenCrcThenValue) {
  const Layout layout;
  // A short frame with garbage: length is reported, not CRC.
  RawFrame f = signed_frame(0x301, {0xFF, 0xFF, 0, 0, 9, 0, 0});
  f.len = 6;
  EXPECT_EQ(reject(layout, f).cause, RejectCause::bad_length);
  // Bad value with a bad CRC: the CRC is reported (the value is not trustworthy).
  f.len = 8;
  f.data[7] ^= 1;
  EXPECT_EQ(reject(layout, f).cause, RejectCause::bad_crc);
}

TEST(Decode, RejectCauseNames) {
  EXPECT_EQ(to_string(RejectCause::unknown_id), "unknown_id");
  EXPECT_EQ(to_string(RejectCause::bad_length), "bad_length");
  EXPECT_EQ(to_string(RejectCause::bad_crc), "bad_crc");
  EXPECT_EQ(to_string(RejectCause::bad_value), "bad_value");
}

TEST(Decode, ResultKindForAcceptedAndRejected) {
  const Layout layout;
  EXPECT_EQ(decode(layout, encode(layout, Baro{1.0, 2.0, false, 0}, 0)).kind(), MessageKind::baro);
  RawFrame f = encode(layout, Baro{1.0, 2.0, false, 0}, 0);
  f.data[0] ^= 1;
  EXPECT_EQ(decode(layout, f).kind(), MessageKind::baro);
  f.id = 0x100;
  EXPECT_FALSE(decode(layout, f).kind());
}


}  // namespace
}  // namespace plans::can
