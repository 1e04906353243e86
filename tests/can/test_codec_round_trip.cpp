// bridges/can/codec: encode → decode round trips at the edges of every field, and what encode refuses.
#include "bridges/can/codec.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>

#include "tests/can/test_codec_fixtures.hpp"

namespace plans::can {
namespace {

using ::testing::HasSubstr;
using test::decode_as;
using test::make_frame;
using test::reject;
using test::signed_frame;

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

}  // namespace
}  // namespace plans::can
