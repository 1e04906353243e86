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
