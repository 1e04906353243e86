#include "bridges/can/codec.hpp"

#include "bridges/can/crc8.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>

namespace plans::can {
namespace {

using ::testing::HasSubstr;

RawFrame make_frame(std::uint32_t id, std::array<std::uint8_t, 8> bytes) {
  RawFrame f;
  f.id = id;
  f.len = 8;
  f.data = bytes;
  return f;
}

// A frame with bytes 0–6 as given and a correct CRC, computed here from crc8 directly (not through
// the codec), so the tests also pin which bytes the CRC covers and in what order.
RawFrame signed_frame(std::uint32_t id, std::array<std::uint8_t, 7> payload) {
  std::array<std::uint8_t, 9> covered{static_cast<std::uint8_t>(id & 0xFF), static_cast<std::uint8_t>(id >> 8)};
  for (std::size_t i = 0; i < 7; ++i) covered[2 + i] = payload[i];
  RawFrame f;
  f.id = id;
  f.len = 8;
  for (std::size_t i = 0; i < 7; ++i) f.data[i] = payload[i];
  f.data[7] = crc8_sae_j1850(covered);
  return f;
}

template <typename T>
T decode_as(const Layout& layout, const RawFrame& frame) {
  const DecodeResult r = decode(layout, frame);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.rejection().message);
  if (!r.ok()) return T{};
  EXPECT_TRUE(std::holds_alternative<T>(r.message()));
  return std::get<T>(r.message());
}

Rejection reject(const Layout& layout, const RawFrame& frame) {
  const DecodeResult r = decode(layout, frame);
  EXPECT_FALSE(r.ok());
  return r.ok() ? Rejection{} : r.rejection();
}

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

// --- round trips with the edges -----------------------------------------------------------------

template <typename T>
T round_trip(const T& message, std::uint8_t counter, const Layout& layout = Layout{}) {
  return decode_as<T>(layout, encode(layout, message, counter));
}

TEST(RoundTrip, OdometerWrapsAndFlags) {
  for (const std::uint32_t pulses : {0U, 1U, 0x7FFFFFFFU, 0x80000000U, 0xFFFFFFFEU, 0xFFFFFFFFU}) {
    for (const std::uint16_t ms : {std::uint16_t{0}, std::uint16_t{1}, std::uint16_t{65535}}) {
      for (const bool reverse : {false, true}) {
        for (const bool fault : {false, true}) {
          Odometer m{pulses, ms, reverse, fault, 0};
          const Odometer back = round_trip(m, 3);
          m.counter = 3;
          EXPECT_EQ(back, m) << pulses << " " << ms;
        }
      }
    }
  }
  // Across the 2³² wrap the difference is still the distance travelled.
  const Odometer before = round_trip(Odometer{0xFFFFFF00U, 65000, false, false, 0}, 0);
  const Odometer after = round_trip(Odometer{0x00000100U, 464, false, false, 0}, 1);
  EXPECT_EQ(pulses_between(before, after), 0x200U);
  EXPECT_EQ(sensor_ms_between(before, after), 1000);
}

TEST(RoundTrip, GyroHeadingRateModeEdges) {
  for (const double heading : {0.0, 0.01, 90.0, 180.0, 359.99}) {
    for (const double rate : {0.0, 0.01, -0.01, -327.67, 327.67, 12.5, -99.99}) {
      for (const auto mode : {GyroMode::off, GyroMode::settling, GyroMode::gyrocompass, GyroMode::directional}) {
        Gyro m;
        m.heading_deg = heading;
        m.turn_rate_dps = rate;
        m.mode = mode;
        m.settled = mode == GyroMode::gyrocompass;
        const Gyro back = round_trip(m, 12);
        EXPECT_DOUBLE_EQ(back.heading_deg, heading);
        ASSERT_TRUE(back.turn_rate_dps);
        EXPECT_DOUBLE_EQ(*back.turn_rate_dps, rate);
        EXPECT_EQ(back.mode, mode);
        EXPECT_EQ(back.settled, m.settled);
        EXPECT_EQ(back.counter, 12);
      }
    }
  }
}

TEST(RoundTrip, GyroTurnRateNoneIs0x8000) {
  Gyro m;
  m.heading_deg = 45.0;
  const RawFrame f = encode(Layout{}, m, 0);
  EXPECT_EQ(f.data[2], 0x00);
  EXPECT_EQ(f.data[3], 0x80);
  EXPECT_FALSE(round_trip(m, 0).turn_rate_dps);
  // −327.67 is the most negative rate; one step further would be the "none" code and must not be sent.
  m.turn_rate_dps = -327.68;
  EXPECT_THROW(encode(Layout{}, m, 0), std::invalid_argument);
}

TEST(RoundTrip, GyroHeadingIsNormalisedIntoZeroTo360) {
  const auto sent = [](double heading) {
    Gyro m;
    m.heading_deg = heading;
    return round_trip(m, 0).heading_deg;
  };
  EXPECT_DOUBLE_EQ(sent(360.0), 0.0);
  EXPECT_DOUBLE_EQ(sent(359.996), 0.0);  // rounds to 360.00 = 0.00
  EXPECT_DOUBLE_EQ(sent(359.994), 359.99);
  EXPECT_DOUBLE_EQ(sent(-0.01), 359.99);
  EXPECT_DOUBLE_EQ(sent(-90.0), 270.0);
  EXPECT_DOUBLE_EQ(sent(720.5), 0.5);
  EXPECT_DOUBLE_EQ(sent(123.456), 123.46);
}

TEST(RoundTrip, FluxvalveExtremes) {
  for (const std::int16_t s : {std::int16_t{-32768}, std::int16_t{-1}, std::int16_t{0}, std::int16_t{1},
                               std::int16_t{32767}}) {
    for (const std::int16_t c : {std::int16_t{-32768}, std::int16_t{-1}, std::int16_t{1}, std::int16_t{32767}}) {
      Fluxvalve m{s, c, true, 0};
      const Fluxvalve back = round_trip(m, 7);
      m.counter = 7;
      EXPECT_EQ(back, m);
      EXPECT_GE(back.heading_deg(), 0.0);
      EXPECT_LT(back.heading_deg(), 360.0);
    }
  }
}

TEST(RoundTrip, Mag3FullRangeAndRounding) {
  Mag3 m{-327680.0, 327670.0, 0.0, false, 0};
  Mag3 back = round_trip(m, 1);
  EXPECT_DOUBLE_EQ(back.bx_nt, -327680.0);
  EXPECT_DOUBLE_EQ(back.by_nt, 327670.0);
  EXPECT_DOUBLE_EQ(back.bz_nt, 0.0);
  // Values between the 10 nT steps round to the nearest step.
  back = round_trip(Mag3{12344.0, -12346.0, 55555.1, false, 0}, 1);
  EXPECT_DOUBLE_EQ(back.bx_nt, 12340.0);
  EXPECT_DOUBLE_EQ(back.by_nt, -12350.0);
  EXPECT_DOUBLE_EQ(back.bz_nt, 55560.0);
  EXPECT_THROW(encode(Layout{}, Mag3{327680.0, 0, 0, false, 0}, 0), std::invalid_argument);
  EXPECT_THROW(encode(Layout{}, Mag3{0, -327690.0, 0, false, 0}, 0), std::invalid_argument);
}

TEST(RoundTrip, AttitudeLimits) {
  for (const double pitch : {-90.0, -0.01, 0.0, 12.34, 90.0}) {
    for (const double roll : {-180.0, -45.67, 0.0, 179.99, 180.0}) {
      const Attitude back = round_trip(Attitude{pitch, roll, false, 0}, 4);
      EXPECT_DOUBLE_EQ(back.pitch_deg, pitch);
      EXPECT_DOUBLE_EQ(back.roll_deg, roll);
    }
  }
}

TEST(RoundTrip, BaroPressureAndTemperature) {
  for (const double p : {0.0, 0.1, 101325.0, 22632.1, 110000.5, 429496729.5}) {
    for (const double t : {-327.68, -40.5, 0.0, 15.0, 327.67}) {
      const Baro back = round_trip(Baro{p, t, false, 0}, 2);
      EXPECT_DOUBLE_EQ(back.pressure_pa, p);
      EXPECT_DOUBLE_EQ(back.temperature_c, t);
    }
  }
}

TEST(RoundTrip, RandomMessagesAllKinds) {
  std::mt19937 rng(948);
  std::uniform_int_distribution<int> i16(-32768, 32767);
  std::uniform_int_distribution<std::uint32_t> u32(0, 0xFFFFFFFFU);
  std::uniform_int_distribution<int> counter(0, 255);
  const Layout layout(0x123);
  for (int trial = 0; trial < 500; ++trial) {
    const auto c = static_cast<std::uint8_t>(counter(rng));
    const bool flag = (trial & 1) != 0;
    Odometer odo{u32(rng), static_cast<std::uint16_t>(u32(rng)), !flag, flag, 0};
    EXPECT_EQ(round_trip(odo, c, layout).pulse_count, odo.pulse_count);
    EXPECT_EQ(round_trip(odo, c, layout).counter, c % 16);
    Baro baro{u32(rng) / 10.0, i16(rng) / 100.0, flag, 0};
    const Baro b = round_trip(baro, c, layout);
    EXPECT_DOUBLE_EQ(b.pressure_pa, baro.pressure_pa);
    EXPECT_DOUBLE_EQ(b.temperature_c, baro.temperature_c);
    Mag3 mag{i16(rng) * 10.0, i16(rng) * 10.0, i16(rng) * 10.0, flag, 0};
    const Mag3 mb = round_trip(mag, c, layout);
    EXPECT_DOUBLE_EQ(mb.bx_nt, mag.bx_nt);
    EXPECT_DOUBLE_EQ(mb.by_nt, mag.by_nt);
    EXPECT_DOUBLE_EQ(mb.bz_nt, mag.bz_nt);
    EXPECT_EQ(mb.fault, flag);
  }
}

TEST(Encode, CounterIsTakenModulo16) {
  const Layout layout;
  for (int c = 0; c < 256; ++c) {
    const RawFrame f = encode(layout, Odometer{}, static_cast<std::uint8_t>(c));
    EXPECT_EQ(f.data[6] & 0x0F, c % 16);
    EXPECT_EQ(f.data[6] & 0xF0, 0);
  }
}

TEST(Encode, StructCounterFieldIsIgnored) {
  Attitude m{1.0, 2.0, false, 9};
  EXPECT_EQ(encode(Layout{}, m, 3).data[6], 3);
}

TEST(Encode, MessageVariantDispatches) {
  const Layout layout(0x700);
  const Message m = Baro{100000.0, 20.0, false, 0};
  const RawFrame f = encode(layout, m, 6);
  EXPECT_EQ(f.id, 0x705U);
  EXPECT_EQ(f.data, encode(layout, Baro{100000.0, 20.0, false, 0}, 6).data);
}

TEST(Encode, RejectsWhatTheWireCannotCarry) {
  const Layout layout;
  const auto message_of = [&](auto m) -> std::string {
    try {
      encode(layout, m, 0);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no exception";
  };
  Gyro gyro;
  gyro.turn_rate_dps = 400.0;
  EXPECT_THAT(message_of(gyro), HasSubstr("turn_rate_dps"));
  EXPECT_THAT(message_of(gyro), HasSubstr("400"));
  gyro.turn_rate_dps = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(message_of(gyro), HasSubstr("turn_rate_dps"));
  gyro.turn_rate_dps.reset();
  gyro.heading_deg = std::numeric_limits<double>::infinity();
  EXPECT_THAT(message_of(gyro), HasSubstr("heading_deg"));
  gyro.heading_deg = 0.0;
  gyro.mode = static_cast<GyroMode>(4);
  EXPECT_THAT(message_of(gyro), HasSubstr("mode"));
  EXPECT_THAT(message_of(Attitude{90.01, 0.0, false, 0}), HasSubstr("pitch_deg"));
  EXPECT_THAT(message_of(Attitude{0.0, -180.01, false, 0}), HasSubstr("roll_deg"));
  EXPECT_THAT(message_of(Baro{-1.0, 0.0, false, 0}), HasSubstr("pressure_pa"));
  EXPECT_THAT(message_of(Baro{429496729.6, 0.0, false, 0}), HasSubstr("pressure_pa"));
  EXPECT_THAT(message_of(Baro{1.0, 400.0, false, 0}), HasSubstr("temperature_c"));
  EXPECT_THAT(message_of(Fluxvalve{0, 0, false, 0}), HasSubstr("sin_raw and cos_raw"));
  EXPECT_THAT(message_of(Attitude{90.004, 0.0, false, 0}), HasSubstr("no exception"));  // rounds to 90.00
}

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
