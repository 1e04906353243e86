// The synthetic traffic of bench/can_flood and the ingest benchmark (plans_traffic.hpp): every frame
// valid for the decoder, counters in step, rates as configured, sensors consistent with the motion.
#include "tests/socketcan/plans_traffic.hpp"

#include "bridges/can/codec.hpp"
#include "bridges/can/counter.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace plans::socketcan::testing {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

constexpr double kRad = std::numbers::pi / 180.0;

double angle_diff_deg(double a, double b) { return std::remainder(a - b, 360.0); }

TEST(PlansTraffic, RatesShareTheTotalAndCapTheOdometer) {
  const TrafficRates r = traffic_rates(8000.0);
  EXPECT_DOUBLE_EQ(r[0], 250.0);   // odometer
  EXPECT_DOUBLE_EQ(r[1], 2000.0);  // gyro
  EXPECT_DOUBLE_EQ(r[2], 1750.0);  // flux valve
  EXPECT_DOUBLE_EQ(r[3], 1750.0);  // MAG3
  EXPECT_DOUBLE_EQ(r[4], 2000.0);  // attitude
  EXPECT_DOUBLE_EQ(r[5], 250.0);   // baro
  const TrafficRates fast = traffic_rates(16000.0);
  EXPECT_DOUBLE_EQ(fast[0], kMaxOdometerHz);
  double sum = 0;
  for (double x : fast) sum += x;
  EXPECT_NEAR(sum, 16000.0, 1e-9);
}

TEST(PlansTraffic, EveryFrameDecodesWithItsCounterInStepAndTimesInOrder) {
  TrafficConfig c;
  c.frames_per_s = 8000.0;
  PlansTraffic traffic(c);
  const can::Layout layout(c.base_id);
  can::CounterChecker counters;
  std::array<std::uint64_t, can::kMessageCount> seen{};
  double last_t = -1.0;
  constexpr int kFrames = 80'000;  // 10 s
  for (int i = 0; i < kFrames; ++i) {
    const TimedFrame f = traffic.next();
    ASSERT_GE(f.t_s, last_t);
    last_t = f.t_s;
    const can::DecodeResult r = can::decode(layout, f.frame);
    ASSERT_TRUE(r.ok()) << "frame " << i << ": " << r.rejection().message;
    ASSERT_EQ(can::kind_of(r.message()), f.kind);
    ASSERT_EQ(counters.check(f.frame.id, can::counter_of(r.message())).status, can::CounterStatus::ok) << i;
    ++seen[static_cast<std::size_t>(f.kind)];
  }
  EXPECT_NEAR(last_t, 10.0, 0.001);
  EXPECT_EQ(seen, traffic.counts());
  const TrafficRates rates = traffic.rates();
  for (std::size_t k = 0; k < can::kMessageCount; ++k)
    EXPECT_NEAR(static_cast<double>(seen[k]), rates[k] * 10.0, 1.0) << can::to_string(static_cast<can::MessageKind>(k));
}

TEST(PlansTraffic, SensorsAgreeWithTheMotion) {
  TrafficConfig c;
  c.frames_per_s = 2000.0;
  c.speed_mps = 12.0;
  PlansTraffic traffic(c);
  const can::Layout layout(c.base_id);
  std::optional<can::Odometer> first_odometer, last_odometer;
  double first_t = 0, last_t = 0;
  std::optional<can::Attitude> attitude;
  for (int i = 0; i < 2000 * 30; ++i) {  // 30 s: the heading swings through the slalom
    const TimedFrame f = traffic.next();
    const can::Message m = can::decode(layout, f.frame).message();
    if (const auto* o = std::get_if<can::Odometer>(&m)) {
      if (!first_odometer) first_odometer = *o, first_t = f.t_s;
      if (last_odometer) {
        ASSERT_GT(can::sensor_ms_between(*last_odometer, *o), 0) << "the sensor clock must advance";
        // Never more than one 0.2 m pulse per frame at 12 m/s and 1/32 of 2 000 frames/s.
        ASSERT_LE(can::pulses_between(*last_odometer, *o), 1u);
      }
      last_odometer = *o, last_t = f.t_s;
    } else if (const auto* g = std::get_if<can::Gyro>(&m)) {
      ASSERT_NEAR(angle_diff_deg(g->heading_deg, traffic.heading_deg(f.t_s)), 0.0, 0.006);
      ASSERT_TRUE(g->turn_rate_dps.has_value());
      ASSERT_NEAR(*g->turn_rate_dps, traffic.turn_rate_dps(f.t_s), 0.006);
      EXPECT_EQ(g->mode, can::GyroMode::gyrocompass);
    } else if (const auto* v = std::get_if<can::Fluxvalve>(&m)) {
      ASSERT_NEAR(angle_diff_deg(v->heading_deg(), traffic.magnetic_heading_deg(f.t_s)), 0.0, 0.01);
    } else if (const auto* a = std::get_if<can::Attitude>(&m)) {
      attitude = *a;
    } else if (const auto* b = std::get_if<can::Mag3>(&m)) {
      if (!attitude) continue;
      // The filter's tilt compensation (daemon/core/filter_core.cpp) gives the magnetic heading.
      const double cp = std::cos(attitude->pitch_deg * kRad), sp = std::sin(attitude->pitch_deg * kRad);
      const double cr = std::cos(attitude->roll_deg * kRad), sr = std::sin(attitude->roll_deg * kRad);
      const double xh = b->bx_nt * cp + b->by_nt * sr * sp + b->bz_nt * cr * sp;
      const double yh = b->by_nt * cr - b->bz_nt * sr;
      const double heading = std::atan2(-yh, xh) / kRad;
      // 10 nT steps of a 58 000 nT vertical field, and the attitude of the frame before: 0.3°.
      ASSERT_NEAR(angle_diff_deg(heading, traffic.magnetic_heading_deg(f.t_s)), 0.0, 0.3) << f.t_s;
    } else if (const auto* p = std::get_if<can::Baro>(&m)) {
      ASSERT_NEAR(p->pressure_pa, 99'536.0, 1.0);  // 150 m in the standard atmosphere
    }
  }
  ASSERT_TRUE(first_odometer && last_odometer);
  const double metres = can::pulses_between(*first_odometer, *last_odometer) * c.metres_per_pulse;
  EXPECT_NEAR(metres / (last_t - first_t), 12.0, 0.1);
  EXPECT_NEAR(can::sensor_ms_between(*first_odometer, *last_odometer) / 1000.0, last_t - first_t, 0.002);
  // The magnetic heading is the true one less the field's declination (about +7° here).
  EXPECT_NEAR(angle_diff_deg(traffic.heading_deg(3.0), traffic.magnetic_heading_deg(3.0)),
              std::atan2(c.field.east_nt, c.field.north_nt) / kRad, 1e-9);
}

TEST(PlansTraffic, RejectsBadConfigurationNamingTheField) {
  TrafficConfig c;
  c.frames_per_s = 0.0;
  EXPECT_THAT([&] { PlansTraffic t(c); }, ThrowsMessage<std::invalid_argument>(HasSubstr("frames_per_s")));
  c.frames_per_s = 30'000.0;
  EXPECT_THAT([&] { PlansTraffic t(c); }, ThrowsMessage<std::invalid_argument>(HasSubstr("(0, 20000]")));
  c = {};
  c.speed_mps = -1.0;
  EXPECT_THAT([&] { PlansTraffic t(c); }, ThrowsMessage<std::invalid_argument>(HasSubstr("speed_mps")));
  c = {};
  c.base_id = 0x7FB;
  EXPECT_THROW(PlansTraffic t(c), std::invalid_argument);
}

}  // namespace
}  // namespace plans::socketcan::testing
