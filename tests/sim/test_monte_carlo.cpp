#include "sim/monte_carlo.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace plans::sim {
namespace {

using geodesy::deg;

Sample sample(double t, double n, double e, double var) {
  Sample x;
  x.t_s = t;
  x.north_m = n, x.east_m = e;
  x.p_nn = x.p_ee = var;
  x.dr_error_m = 10 * n;
  x.heading_rad = n * 0.001;
  x.sigma_heading_rad = 0.002;
  x.gyro_heading_rad = 2 * deg;
  x.flux_heading_rad = -3 * deg;
  return x;
}

TEST(Summarise, IsTheRmsOverRunsAndTimeAndCountsTheEllipse) {
  RunResult a, b;
  a.samples = {sample(60, 3, 4, 25), sample(120, 0, 0, 25)};
  b.samples = {sample(60, 30, 40, 25), sample(120, 6, 8, 25)};
  a.samples[1].fix_error_m = 10;
  b.samples[1].fix_error_m = 20;
  a.fix_times_s = {0, 1200, 3600};
  b.fix_times_s = {100};
  const auto s = summarise({a, b});
  EXPECT_EQ(s.samples, 4);
  EXPECT_DOUBLE_EQ(s.plans_position_m, std::sqrt((25 + 0 + 2500 + 100) / 4.0));
  EXPECT_DOUBLE_EQ(s.fix_position_m, std::sqrt((100 + 400) / 2.0));  // only samples after a fix
  EXPECT_NEAR(s.gyro_heading_deg, 2.0, 1e-12);
  EXPECT_NEAR(s.flux_heading_deg, 3.0, 1e-12);
  // NEES: 1, 0, 100, 4 → inside χ²₂(95 %) = 5.99: three of four.
  EXPECT_DOUBLE_EQ(s.nees, (1 + 0 + 100 + 4) / 4.0);
  EXPECT_DOUBLE_EQ(s.containment95, 0.75);
  EXPECT_DOUBLE_EQ(s.fix_interval_min, (1200 + 2400) / 2.0 / 60.0);
}

TEST(Summarise, TheSmoothedFiguresAreOverTheSamplesTheSmootherCoveredAndCountALargerVariance) {
  RunResult a;
  a.samples = {sample(60, 3, 4, 25), sample(120, 30, 40, 25), sample(180, 0, 0, 25)};
  a.samples[0].smoothed = a.samples[1].smoothed = true;
  a.samples[0].smoothed_north_m = 1, a.samples[0].smoothed_east_m = 1;
  a.samples[1].smoothed_north_m = 3, a.samples[1].smoothed_east_m = 4;
  a.samples[0].smoothed_heading_rad = 0.001;
  a.samples[0].sp_nn = a.samples[0].sp_ee = 4;    // below the filter's 25
  a.samples[1].sp_nn = 30, a.samples[1].sp_ee = 4;  // above it: counted
  const auto s = summarise({a});
  EXPECT_EQ(s.smoothed_samples, 2);
  EXPECT_DOUBLE_EQ(s.smoothed_position_m, std::sqrt((2 + 25) / 2.0));
  EXPECT_NEAR(s.smoothed_heading_deg, std::sqrt(1e-6 / 2) / deg, 1e-12);
  EXPECT_EQ(s.smoothed_larger, 1);
  EXPECT_DOUBLE_EQ(s.smoothed_nees, (2.0 / 4 + (9.0 / 30 + 16.0 / 4)) / 2);
  const auto t = series({a});
  EXPECT_DOUBLE_EQ(t[1].smoothed_position_m, 5.0);
  EXPECT_DOUBLE_EQ(t[2].smoothed_position_m, 0.0);  // not covered
}

TEST(Series, IsTheRmsOverRunsAtEachTimeWithThe95PercentBound) {
  RunResult a, b;
  a.samples = {sample(60, 3, 4, 25)};
  b.samples = {sample(60, 6, 8, 100)};
  const auto s = series({a, b});
  ASSERT_EQ(s.size(), 1u);
  EXPECT_DOUBLE_EQ(s[0].plans_position_m, std::sqrt((25 + 100) / 2.0));
  EXPECT_DOUBLE_EQ(s[0].position_bound95_m, 2.4477 * std::sqrt((25 + 100) / 2.0));
  EXPECT_NEAR(s[0].heading_bound95_deg, 1.96 * 0.002 / deg, 1e-12);
}

TEST(MonteCarlo, TheResultDoesNotDependOnTheNumberOfThreads) {
  const auto s = *find_scenario("paper-gc-pole");
  const auto env = Environment::load(s);
  MonteCarloOptions o;
  o.runs = 3;
  o.hours = 2;
  o.threads = 1;
  const auto one = monte_carlo(s, sensor_model(s), env, o);
  o.threads = 3;
  const auto three = monte_carlo(s, sensor_model(s), env, o);
  EXPECT_EQ(one.summary.plans_position_m, three.summary.plans_position_m);
  EXPECT_EQ(one.summary.nees, three.summary.nees);
  EXPECT_GT(one.wall_s, 0);
}

TEST(MonteCarlo, RefusesNonsense) {
  const auto s = *find_scenario("paper-gc-pole");
  const auto env = Environment::load(s);
  MonteCarloOptions o;
  o.runs = 0;
  EXPECT_THROW(monte_carlo(s, sensor_model(s), env, o), std::invalid_argument);
  o.runs = 1;
  o.hours = 0;
  EXPECT_THROW(monte_carlo(s, sensor_model(s), env, o), std::invalid_argument);
}

}  // namespace
}  // namespace plans::sim
