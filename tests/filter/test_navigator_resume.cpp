// Navigator::state and Navigator::resume: what storage keeps and the restart gets back.
#include <gtest/gtest.h>

#include <cmath>

#include "filter/late_fix.hpp"
#include "tests/filter/synthetic_drive.hpp"

namespace plans::nav {
namespace {

using geodesy::deg;
using synthetic::Drive;

Drive driven(GyroMode mode) {
  NavigatorConfig c;
  Drive d(c, {65 * deg, -100 * deg, 0}, 30 * deg, 10.0, mode);
  d.gyro_error_rad = 1 * deg;
  d.odometer_over_read = 0.01;
  d.run(1800, [&] { d.nav.on_gnss_velocity(d.t, 10 * std::cos(30 * deg), 10 * std::sin(30 * deg)); });
  return d;
}

TEST(NavigatorResume, WithNoGapTheStateComesBackExactly) {
  Drive d = driven(GyroMode::gyrocompass);
  const auto s = d.nav.state();
  auto r = Navigator::resume(d.config, s, s.time_s, nullptr, nullptr);
  const auto back = r.state();
  EXPECT_EQ(back.x, s.x);
  EXPECT_EQ(back.P, s.P);
  EXPECT_EQ(back.position.lat_rad, s.position.lat_rad);
  EXPECT_EQ(back.heading_adjustment_rad, s.heading_adjustment_rad);
  EXPECT_EQ(back.metres_per_pulse, s.metres_per_pulse);
  EXPECT_NE(s.metres_per_pulse, d.config.dr.metres_per_pulse);  // the scale was corrected: kept
  r.on_gyro(s.time_s, d.gyro_heading(), GyroMode::gyrocompass);  // the gyro speaks again
  EXPECT_EQ(r.solution().heading_rad, d.nav.solution().heading_rad);
}

TEST(NavigatorResume, AGapGrowsTheUncertaintyByTheProcessNoise) {
  Drive d = driven(GyroMode::directional);
  const auto s = d.nav.state();
  const auto r = Navigator::resume(d.config, s, s.time_s + 3 * 3600.0, nullptr, nullptr);
  const auto& p0 = s.P;
  const auto& p1 = r.ekf().P();
  // DG: the heading error keeps integrating the drift while the daemon is down.
  EXPECT_GT(p1(kGyroHeading, kGyroHeading), 2 * p0(kGyroHeading, kGyroHeading));
  // The Markov states stay at (or move towards) their steady state.
  EXPECT_NEAR(p1(kBaroHeight, kBaroHeight), d.config.process.baro_height.variance, 1e-6);
  // At rest the position does not move, and neither does its variance.
  EXPECT_NEAR(p1(kNorth, kNorth), p0(kNorth, kNorth), 1e-6 * p0(kNorth, kNorth));
  EXPECT_EQ(r.solution().position.lat_rad, d.nav.solution().position.lat_rad);
}

TEST(NavigatorResume, TheResumedNavigatorDrivesOnLikeTheOriginal) {
  Drive d = driven(GyroMode::gyrocompass);
  LateFixNavigator r = LateFixNavigator::resume(d.config, d.nav.state(), d.t, nullptr, nullptr);
  // The same inputs into both for ten minutes: the same solution (the odometer baseline is new in
  // the resumed one, so one 0.25 s step of distance differs).
  for (int i = 0; i < 2400; ++i) {
    d.step();
    r.on_gyro(d.t, d.gyro_heading(), GyroMode::gyrocompass);
    r.on_odometer(d.t, {d.pulses, d.sensor_ms});
  }
  const auto a = d.nav.solution(), b = r.solution();
  EXPECT_NEAR((a.position.lat_rad - b.position.lat_rad) * 6.4e6, 0.0, 3.0);
  EXPECT_NEAR(a.heading_rad, b.heading_rad, 1e-9);
}

}  // namespace
}  // namespace plans::nav
