#include "filter/dead_reckoning.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "filter/gridref.hpp"

namespace plans::nav {
namespace {

using geodesy::deg;
using geodesy::pi;

DeadReckoningConfig config(double mpp = 0.25) {
  DeadReckoningConfig c;
  c.metres_per_pulse = mpp;
  return c;
}

// Geodesic distance in metres between two DR positions.
double metres_between(const geodesy::Position& a, const geodesy::Position& b) {
  return gridref::geodesic_inverse(a.lat_rad / deg, a.lon_rad / deg, b.lat_rad / deg, b.lon_rad / deg)
      .distance_m;
}

TEST(DeadReckoning, PulsesTimesScaleOverTheSensorInterval) {
  DeadReckoner dr(config(0.25), {65 * deg, -100 * deg, 0});
  EXPECT_EQ(dr.on_odometer({1000, 0}, 0.0).outcome, DrOutcome::baseline);
  const auto r = dr.on_odometer({1010, 250}, 0.0);  // 10 pulses in 250 ms
  EXPECT_EQ(r.outcome, DrOutcome::integrated);
  EXPECT_DOUBLE_EQ(r.dt_s, 0.25);
  EXPECT_DOUBLE_EQ(r.distance_m, 2.5);
  EXPECT_DOUBLE_EQ(r.speed_mps, 10.0);
  EXPECT_NEAR(metres_between({65 * deg, -100 * deg, 0}, dr.position()), 2.5, 1e-6);
  EXPECT_GT(dr.position().lat_rad, 65 * deg);  // heading 0: north
}

TEST(DeadReckoning, CountersWrapWithoutAJump) {
  DeadReckoner dr(config(0.25), {0, 0, 0});
  dr.on_odometer({0xFFFFFFF8u, 65400}, pi / 2);
  const auto r = dr.on_odometer({0x00000002u, 114}, pi / 2);  // 10 pulses, 250 ms, both wrapped
  EXPECT_EQ(r.outcome, DrOutcome::integrated);
  EXPECT_DOUBLE_EQ(r.dt_s, 0.25);
  EXPECT_DOUBLE_EQ(r.distance_m, 2.5);
  EXPECT_GT(dr.position().lon_rad, 0.0);  // heading 90°: east
}

TEST(DeadReckoning, HeadingIsGyroPlusAdjustmentAndPitchShortensTheStep) {
  DeadReckoner dr(config(1.0), {45 * deg, 10 * deg, 0}, 0.1);
  EXPECT_NEAR(dr.dr_heading_rad(0.5), 0.6, 1e-15);
  EXPECT_NEAR(dr.dr_heading_rad(2 * pi - 0.05), 0.05, 1e-12);  // wrapped to [0, 2π)
  dr.on_odometer({0, 0}, 0.0);
  const auto r = dr.on_odometer({50, 1000}, 0.0, 16 * deg);
  EXPECT_EQ(r.outcome, DrOutcome::integrated);
  EXPECT_NEAR(r.distance_m, 50 * std::cos(16 * deg), 1e-9);  // the report's 4 % at 16°
  EXPECT_NEAR(r.heading_rad, 0.1, 1e-15);
  const auto g = gridref::geodesic_inverse(45, 10, dr.position().lat_rad / deg, dr.position().lon_rad / deg);
  EXPECT_NEAR(g.initial_azimuth_deg, 0.1 / deg, 0.01);
}

TEST(DeadReckoning, ReverseDrivesBackwards) {
  DeadReckoner dr(config(1.0), {60 * deg, 0, 0});
  dr.on_odometer({0, 0, true}, 0.0);
  const auto r = dr.on_odometer({10, 1000, true}, 0.0);  // facing north, moving backwards
  EXPECT_DOUBLE_EQ(r.speed_mps, -10.0);
  EXPECT_LT(dr.position().lat_rad, 60 * deg);
}

TEST(DeadReckoning, FaultStopsIntegrationUntilANewBaseline) {
  DeadReckoner dr(config(1.0), {60 * deg, 0, 0});
  dr.on_odometer({0, 0}, 0.0);
  EXPECT_EQ(dr.on_odometer({10, 1000, false, true}, 0.0).outcome, DrOutcome::fault);
  const auto before = dr.position();
  EXPECT_EQ(dr.on_odometer({500, 2000}, 0.0).outcome, DrOutcome::baseline);  // the 490 pulses are not trusted
  EXPECT_EQ(dr.position().lat_rad, before.lat_rad);
  EXPECT_EQ(dr.on_odometer({510, 3000}, 0.0).outcome, DrOutcome::integrated);
}

TEST(DeadReckoning, GapAndGlitchesAreNotIntegrated) {
  DeadReckoner dr(config(1.0), {60 * deg, 0, 0});
  dr.on_odometer({0, 0}, 0.0);
  EXPECT_EQ(dr.on_odometer({60, 6000}, 0.0).outcome, DrOutcome::gap);  // 6 s > 5 s
  EXPECT_EQ(dr.on_odometer({70, 7000}, 0.0).outcome, DrOutcome::integrated);
  // One spike (1e6 pulses in a second) is skipped; the next good reading spans both intervals.
  EXPECT_EQ(dr.on_odometer({1000070, 8000}, 0.0).outcome, DrOutcome::implausible);
  const auto r = dr.on_odometer({90, 9000}, 0.0);
  EXPECT_EQ(r.outcome, DrOutcome::integrated);
  EXPECT_DOUBLE_EQ(r.distance_m, 20.0);
  EXPECT_DOUBLE_EQ(r.dt_s, 2.0);
  // Zero interval with pulses is implausible too.
  EXPECT_EQ(dr.on_odometer({95, 9000}, 0.0).outcome, DrOutcome::implausible);
  // A counter reset (to 0) gives two implausible readings, then integration resumes.
  EXPECT_EQ(dr.on_odometer({0, 10000}, 0.0).outcome, DrOutcome::implausible);
  EXPECT_EQ(dr.on_odometer({10, 11000}, 0.0).outcome, DrOutcome::integrated);
}

TEST(DeadReckoning, ClosedLoopCorrections) {
  DeadReckoner dr(config(0.2094), {75 * deg, -99 * deg, 0}, 0.0);
  const auto p0 = dr.position();
  dr.correct_position(300.0, -400.0);
  // One first-order step (the east part at the starting latitude): 3 cm in 500 m at 75°N.
  EXPECT_NEAR(metres_between(p0, dr.position()), 500.0, 0.05);
  const auto g = gridref::geodesic_inverse(75, -99, dr.position().lat_rad / deg, dr.position().lon_rad / deg);
  EXPECT_NEAR(g.initial_azimuth_deg, std::atan2(-400.0, 300.0) / deg, 0.01);
  dr.correct_heading(0.02);
  dr.correct_heading(-0.005);
  EXPECT_NEAR(dr.heading_adjustment_rad(), 0.015, 1e-15);
  dr.correct_scale(0.01);
  EXPECT_NEAR(dr.metres_per_pulse(), 0.2094 * 1.01, 1e-15);
  // A position correction at the pole goes through the tangent plane, not 1/cos lat.
  DeadReckoner polar(config(), {90 * deg, 0, 0});
  polar.correct_position(-100.0, 0.0);
  EXPECT_NEAR(metres_between({90 * deg, 0, 0}, polar.position()), 100.0, 1e-3);
}

// A square drive with a 1 % scale error closes short by 1 %: the odometer scale is what x6 corrects.
TEST(DeadReckoning, ScaleErrorShowsAsDistanceError) {
  DeadReckoner dr(config(0.25 * 0.99), {65 * deg, -100 * deg, 0});
  std::uint32_t count = 0;
  std::uint16_t ms = 0;
  dr.on_odometer({count, ms}, 0.0);
  for (int i = 0; i < 4000; ++i) {  // 1000 s at 10 m/s due east
    count += 10;
    ms = static_cast<std::uint16_t>(ms + 250);
    dr.on_odometer({count, ms}, pi / 2);
  }
  EXPECT_NEAR(metres_between({65 * deg, -100 * deg, 0}, dr.position()), 9900.0, 1.0);
}

}  // namespace
}  // namespace plans::nav
