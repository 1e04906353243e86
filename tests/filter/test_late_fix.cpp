// LateFixNavigator: a fix reported minutes after its closest approach gives exactly the state the
// navigator would have had with the fix on time.
#include "filter/late_fix.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/random.hpp"

namespace plans::nav {
namespace {

using geodesy::deg;

constexpr double kDt = 0.25;

// A vehicle at 10 m/s heading 60° with a Markov gyro error and a 1 % odometer over-read; both
// navigators get the same inputs.
struct Feed {
  NavigatorConfig config;
  geodesy::Position truth{65 * deg, -100 * deg, 0};
  sim::Gaussian n01{7};
  sim::GaussMarkov gyro{3600.0, 0.5 * deg};
  double t = 0, carry = 0;
  std::uint32_t pulses = 0;
  std::uint16_t ms = 0;

  explicit Feed(GyroMode mode) { config.initial_mode = mode; }
};

template <class A, class B>
void step(Feed& f, A& a, B& b) {
  f.t += kDt;
  const double heading = 60 * deg, speed = 10.0;
  f.truth = geodesy::dr_step(f.config.dr.ellipsoid, f.truth, speed * std::cos(heading), speed * std::sin(heading), kDt);
  f.carry += speed * kDt * 1.01 / f.config.dr.metres_per_pulse;
  const auto whole = static_cast<std::uint32_t>(f.carry);
  f.carry -= whole;
  f.pulses += whole;
  f.ms = static_cast<std::uint16_t>(f.ms + 250);
  const double gyro = heading - f.gyro.step(kDt, std::pow(0.5 * deg, 2), f.n01);
  a.on_gyro(f.t, gyro, f.config.initial_mode);
  b.on_gyro(f.t, gyro, f.config.initial_mode);
  a.on_odometer(f.t, {f.pulses, f.ms});
  b.on_odometer(f.t, {f.pulses, f.ms});
}

struct Fix {
  double tca_s, lat_rad, lon_rad;
};
// A fix 40 m north and 30 m east of the truth, from a 35° pass.
Fix fix_now(const Feed& f) {
  const auto p = geodesy::dr_step(f.config.dr.ellipsoid, f.truth, 40.0, 30.0, 1.0);
  return {f.t, p.lat_rad, p.lon_rad};
}
template <class N>
void give(N& n, const Fix& x) {
  n.on_transit_fix(x.tca_s, x.lat_rad, x.lon_rad, 35 * deg, transit::Direction::northbound, transit::Side::east);
}

double max_state_difference(const Navigator& a, const Navigator& b) {
  double d = (a.ekf().x() - b.ekf().x()).cwiseAbs().maxCoeff();
  d = std::max(d, (a.ekf().P() - b.ekf().P()).cwiseAbs().maxCoeff());
  const auto sa = a.solution(), sb = b.solution();
  d = std::max(d, std::abs(sa.position.lat_rad - sb.position.lat_rad) * 6.4e6);
  d = std::max(d, std::abs(sa.position.lon_rad - sb.position.lon_rad) * 6.4e6);
  return std::max(d, std::abs(sa.heading_rad - sb.heading_rad));
}

// On time into one navigator, ten minutes late into the other: the same state afterwards.
void late_equals_on_time(GyroMode mode, double delay_s, double dg_reset_s) {
  Feed f(mode);
  f.config.dg_reset_interval_s = dg_reset_s;
  const geodesy::Position start = f.truth;
  Navigator on_time(f.config, start, 0.0, nullptr, nullptr);
  LateFixNavigator late(f.config, start, 0.0, nullptr, nullptr);
  for (int i = 0; i < 1200 * 4; ++i) step(f, on_time, late);  // 20 min
  const Fix x = fix_now(f);
  give(on_time, x);
  for (int i = 0; i < std::lround(delay_s / kDt); ++i) step(f, on_time, late);
  give(late, x);
  EXPECT_EQ(late.replays(), 1);
  EXPECT_EQ(late.status().fusion[static_cast<int>(Fusion::transit)].accepted, 2);
  EXPECT_LT(max_state_difference(on_time, late.navigator()), 1e-9);
  // And afterwards they stay together.
  for (int i = 0; i < 600 * 4; ++i) step(f, on_time, late);
  EXPECT_LT(max_state_difference(on_time, late.navigator()), 1e-9);
  // The smoother's record: the replay's intervals replace the ones first recorded, which gives the
  // record of the navigator that had the fix on time.
  const auto expected = on_time.take_steps();
  const auto got = chains(late.take_steps());
  ASSERT_EQ(got.size(), 1u);
  ASSERT_EQ(got[0].size(), expected.size());
  double worst = 0;
  for (std::size_t k = 0; k < expected.size(); ++k) {
    const auto& e = expected[k];
    const auto& g = got[0][k];
    ASSERT_EQ(g.sequence, e.sequence);
    ASSERT_EQ(g.t_s, e.t_s);
    ASSERT_EQ(g.updated, e.updated) << "at " << e.t_s;
    for (const double d : {(g.phi - e.phi).cwiseAbs().maxCoeff(), (g.x_pred - e.x_pred).cwiseAbs().maxCoeff(),
                           (g.p_pred - e.p_pred).cwiseAbs().maxCoeff(), (g.x_post - e.x_post).cwiseAbs().maxCoeff(),
                           (g.p_post - e.p_post).cwiseAbs().maxCoeff(), (g.x - e.x).cwiseAbs().maxCoeff()}) {
      worst = std::max(worst, d);
    }
  }
  EXPECT_LT(worst, 1e-9);
}

TEST(LateFix, TenMinutesLateInGyrocompassModeEqualsOnTime) { late_equals_on_time(GyroMode::gyrocompass, 600, 3600); }

TEST(LateFix, ADgResetBetweenClosestApproachAndReportIsReplayedToo) {
  // DG resets every 5 min: two happen during the 10-minute delay.
  late_equals_on_time(GyroMode::directional, 600, 300);
}

TEST(LateFix, ThePlainNavigatorsApproximationDiffersWhereTheReplayDoesNot) {
  // The same late fix given to a plain Navigator (its DR-displacement model) lands elsewhere: the
  // replay is doing work.
  Feed f(GyroMode::gyrocompass);
  Navigator on_time(f.config, f.truth, 0.0, nullptr, nullptr);
  Navigator approx(f.config, f.truth, 0.0, nullptr, nullptr);
  for (int i = 0; i < 1200 * 4; ++i) step(f, on_time, approx);
  const Fix x = fix_now(f);
  give(on_time, x);
  for (int i = 0; i < 600 * 4; ++i) step(f, on_time, approx);
  give(approx, x);
  EXPECT_EQ(approx.status().fusion[static_cast<int>(Fusion::transit)].accepted, 2);
  EXPECT_GT(max_state_difference(on_time, approx), 1e-6);
}

TEST(LateFix, AFixOlderThanTheMaximumAgeIsRefusedAndCounted) {
  Feed f(GyroMode::gyrocompass);
  f.config.transit_max_age_s = 300;
  Navigator plain(f.config, f.truth, 0.0, nullptr, nullptr);
  LateFixNavigator late(f.config, f.truth, 0.0, nullptr, nullptr);
  for (int i = 0; i < 60 * 4; ++i) step(f, plain, late);
  const Fix x = fix_now(f);
  for (int i = 0; i < 400 * 4; ++i) step(f, plain, late);
  give(late, x);
  EXPECT_EQ(late.replays(), 0);
  EXPECT_EQ(late.status().fusion[static_cast<int>(Fusion::transit)].rejected, 1);
  EXPECT_EQ(late.status().fusion[static_cast<int>(Fusion::transit)].accepted, 0);
}

TEST(LateFix, TheLogAndCheckpointsStayBounded) {
  Feed f(GyroMode::gyrocompass);
  f.config.transit_max_age_s = 600;
  Navigator plain(f.config, f.truth, 0.0, nullptr, nullptr);
  LateFixNavigator late(f.config, f.truth, 0.0, nullptr, nullptr);
  for (int i = 0; i < 3600 * 4; ++i) step(f, plain, late);
  // Two inputs a step, kept for the maximum age plus one checkpoint interval.
  EXPECT_LE(late.log_size(), static_cast<std::size_t>(2 * 4 * (600 + 30) + 2));
  EXPECT_GE(late.log_size(), static_cast<std::size_t>(2 * 4 * 600));
}

}  // namespace
}  // namespace plans::nav
