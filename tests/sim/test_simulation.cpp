#include "sim/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sim/monte_carlo.hpp"

namespace plans::sim {
namespace {

using geodesy::deg;

const Environment& env() {
  static const Environment e = Environment::load(*find_scenario("paper-gc-65n"));
  return e;
}

// Counts what the sensors emit and checks the times are increasing.
struct CountingSink : SensorSink {
  int odometer_n = 0, gyro_n = 0, flux_n = 0, baro_n = 0, gnss_n = 0, transit_n = 0, truth_n = 0;
  double last_transit_tca = -1, last_report = -1, max_report_delay = 0;
  std::uint32_t last_pulses = 0;
  double last_speed = 0;
  void odometer(double, const nav::OdometerReading& r) override {
    EXPECT_GE(r.pulse_count, last_pulses);
    last_pulses = r.pulse_count;
    ++odometer_n;
  }
  void gyro(double, double h, nav::GyroMode, bool) override {
    EXPECT_GE(h, 0);
    EXPECT_LT(h, 2 * geodesy::pi);
    ++gyro_n;
  }
  void fluxvalve(double, double) override { ++flux_n; }
  void baro(double, double p, double) override {
    EXPECT_GT(p, 80000);
    EXPECT_LT(p, 110000);
    ++baro_n;
  }
  void gnss(double, const GnssReading& g) override {
    EXPECT_GE(g.hdop, 0.8);
    ++gnss_n;
  }
  void transit(double t, const TransitReport& f) override {
    EXPECT_LT(f.tca_s, t);
    max_report_delay = std::max(max_report_delay, t - f.tca_s);
    EXPECT_GE(f.max_elevation_rad, 10 * deg - 1e-9);
    EXPECT_LE(f.max_elevation_rad, 75 * deg + 1e-9);
    ++transit_n;
  }
  void truth(double, const geodesy::Position&, double, double speed) override {
    last_speed = speed;
    ++truth_n;
  }
};

TEST(Simulation, SensorsRunAtTheirRatesAndFixesArriveAfterTheirPass) {
  auto s = *find_scenario("gnss-windows-gc-65n");
  CountingSink sink;
  RunOptions o;
  o.hours = 2;
  o.sink = &sink;
  const Environment e = Environment::load(s);
  const auto r = simulate(s, sensor_model(s), e, o);
  EXPECT_EQ(sink.odometer_n, 2 * 3600 * 4);
  EXPECT_EQ(sink.gyro_n, 2 * 3600 * 4);
  EXPECT_EQ(sink.flux_n, 2 * 3600);
  EXPECT_EQ(sink.truth_n, 2 * 3600);
  EXPECT_EQ(sink.baro_n, 2 * 360);
  EXPECT_EQ(sink.gnss_n, 3600 / 30);  // the first hour of every six
  EXPECT_EQ(sink.transit_n, r.fixes_reported);
  EXPECT_GE(r.fixes_reported, 2);  // a fix every 30–50 min (report Fig. 9), each 10 min late
  EXPECT_NEAR(sink.max_report_delay, 600, 1.0);
  EXPECT_DOUBLE_EQ(sink.last_speed, 10.0);
  EXPECT_EQ(r.samples.size(), 120u);
  // 10 m/s over 2 h at the TRIO's 0.2094 m/pulse, 1 % error at most.
  EXPECT_NEAR(sink.last_pulses * 0.2094, 72000, 0.03 * 72000);
}

TEST(Simulation, TheSameSeedGivesTheSameNumbersAndAnotherSeedOthers) {
  const auto s = *find_scenario("paper-dg-65n");
  RunOptions o;
  o.hours = 3;
  o.seed = 42;
  const auto a = simulate(s, sensor_model(s), env(), o);
  const auto b = simulate(s, sensor_model(s), env(), o);
  o.seed = 43;
  const auto c = simulate(s, sensor_model(s), env(), o);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    EXPECT_EQ(a.samples[i].north_m, b.samples[i].north_m);
    EXPECT_EQ(a.samples[i].heading_rad, b.samples[i].heading_rad);
    EXPECT_EQ(a.samples[i].dr_error_m, b.samples[i].dr_error_m);
  }
  EXPECT_NE(a.samples.back().north_m, c.samples.back().north_m);
}

TEST(Simulation, PerfectSensorsGiveAlmostNoError) {
  auto s = *find_scenario("paper-gc-65n");
  s.transit = false;
  SensorModel m;
  m.odometer = {0, 0, 3600, 0};
  m.gyro.gc_sigma_equator_deg = 1e-6;
  m.gyro.misalignment_sigma_deg = 0;
  m.gyro.resolution_deg = 1e-6;
  RunOptions o;
  o.hours = 1;
  const auto r = simulate(s, m, env(), o);
  // The only error left: the filter's start (100 m 1σ) and the pulse quantisation.
  const auto& last = r.samples.back();
  EXPECT_LT(std::abs(last.dr_error_m - r.samples.front().dr_error_m), 2.0);
  EXPECT_LT(std::abs(last.gyro_heading_rad), 1e-6);
  EXPECT_EQ(last.fix_error_m, -1.0);  // no fixes
}

TEST(Simulation, GyroAndOdometerErrorsMakeDeadReckoningDrift) {
  const auto s = *find_scenario("paper-dg-65n");
  MonteCarloOptions o;
  o.runs = 4;
  o.hours = 4;
  const auto r = monte_carlo(s, sensor_model(s), env(), o);
  // DG drift ≈ 1°/h: after 4 h the raw gyro heading is off by degrees, and DR by kilometres.
  EXPECT_GT(r.summary.gyro_heading_deg, 1.0);
  EXPECT_GT(r.summary.dr_position_m, 1000.0);
  // The filter with Transit fixes does far better than DR.
  EXPECT_LT(r.summary.plans_position_m, 0.2 * r.summary.dr_position_m);
}

// The report's Fig. 9 and §6.3: Transit fixes come "about once every 90 minutes at low latitudes and more
// frequently at higher latitudes"; in the arctic "about once every 30 to 50 minutes" (test_report_bar).
TEST(Simulation, FixesComeAboutEveryNinetyMinutesAtLowLatitude) {
  const auto s = *find_scenario("transit-30n");
  const Environment e = Environment::load(s);
  MonteCarloOptions o;
  o.runs = 4;
  const auto r = monte_carlo(s, sensor_model(s), e, o);
  std::printf("transit-30n: a fix every %.1f min\n", r.summary.fix_interval_min);
  EXPECT_GE(r.summary.fix_interval_min, 75.0);
  EXPECT_LE(r.summary.fix_interval_min, 105.0);
  // Where the field is strong the flux valve's calibration residual, not the field's variation, is its
  // error: told of it, the filter stays honest (containment 0.81 and NEES 9 without it).
  std::printf("containment95 %.3f, NEES %.2f, position %.0f m\n", r.summary.containment95, r.summary.nees,
              r.summary.plans_position_m);
  EXPECT_GE(r.summary.containment95, 0.90);
  EXPECT_LE(r.summary.nees, 3.0);
}

TEST(Sample, NeesIsTheMahalanobisDistanceOfThePositionError) {
  Sample x;
  x.north_m = 30, x.east_m = 40;
  x.p_nn = 100, x.p_ee = 400, x.p_ne = 0;
  EXPECT_DOUBLE_EQ(x.nees(), 9.0 + 4.0);
  x.p_ne = 100;  // correlated: (e'P⁻¹e) with det 30 000
  EXPECT_NEAR(x.nees(), (400 * 900 - 2 * 100 * 1200 + 100 * 1600) / 30000.0, 1e-12);
  x.p_nn = x.p_ee = x.p_ne = 0;
  EXPECT_TRUE(std::isinf(x.nees()));
}

TEST(FilterConfig, TheFilterIsToldItsSensors) {
  const auto s = *find_scenario("paper-gc-65n");
  const auto m = sensor_model(s);
  const auto c = filter_config(s, m);
  EXPECT_EQ(c.initial_mode, nav::GyroMode::gyrocompass);
  EXPECT_DOUBLE_EQ(c.decimal_year, 1985.5);
  EXPECT_DOUBLE_EQ(c.dr.metres_per_pulse, 0.2094);
  EXPECT_DOUBLE_EQ(c.magnetic_noise.gimbal_coefficient_nt_s_per_m, m.flux.gimbal_nt_s_per_m);
  EXPECT_DOUBLE_EQ(c.process.gyro_heading.tau_s, m.gyro.gc_tau_s);
  EXPECT_NEAR(c.gyrocompass_error_rad / std::cos(65 * deg) / deg, 1.0, 1e-9);
  // It starts with the truth's x5 statistics: the gyrocompass's own error and the misalignment.
  EXPECT_NEAR(c.initial_heading_sigma_rad / deg, std::hypot(1.0, m.gyro.misalignment_sigma_deg), 1e-9);
  const auto dg = *find_scenario("paper-dg-65n");
  EXPECT_DOUBLE_EQ(filter_config(dg, sensor_model(dg)).initial_heading_sigma_rad,
                   nav::NavigatorConfig{}.initial_heading_sigma_rad);
  EXPECT_DOUBLE_EQ(c.transit_static_sigma_m, m.fixes.transit_static_sigma_m);
  // Hard iron 0.5° and soft iron 0.3° amplitudes (rms a/√2) and the 0.3° misalignment.
  EXPECT_NEAR(c.deviation_residual_rad / deg, std::sqrt(0.125 + 0.045 + 0.09), 1e-9);
  // The report's "rms position errors of about 50 metres" is radial: 50/√2 per axis.
  EXPECT_NEAR(std::hypot(m.fixes.transit_static_sigma_m, m.fixes.transit_static_sigma_m), 50.0, 1e-9);
}

}  // namespace
}  // namespace plans::sim
