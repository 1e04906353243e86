// The accuracy bar (issue: simulator and Monte Carlo): for each of the report's four scenarios,
// 20 runs × 24 h as the report did,
//  - the simulated sensors are at least as hard as the report's (DR position, gyro heading and
//    flux-valve heading RMS ≥ 0.65 × the report's),
//  - PLANS's RMS position and heading errors are at most the report's,
//  - the filter's 95 % ellipse holds the truth 90–99 % of the time,
//  - at the report's difficulty: a Transit fix every 30–50 min on average ("in the Canadian arctic
//    (latitude greater than 60 degrees), Transit fixes should occur on average about once every 30 to
//    50 minutes", report §3.4, Fig. 9), and at 65°N the "Transit position" (the fixes dead-reckoned with
//    the filter's velocity) within ±25 % of the report's. Near the pole it is not: there it follows the
//    filter's velocity, and PLANS is 2.5 × better than the report's filter (docs/accuracy.md).
// docs/accuracy.md has the same numbers (plans-sim accuracy).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sim/monte_carlo.hpp"

namespace plans::sim {
namespace {

class ReportBar : public ::testing::TestWithParam<const char*> {};

// The fraction of sample times at which the smoothed position NEES averaged over the 20 runs lies in
// its two-sided 95 % χ² band: 2 degrees of freedom per run, χ²₄₀ 2.5 % and 97.5 % quantiles / 20.
double smoothed_nees_in_band(const std::vector<RunResult>& runs) {
  if (runs.size() != 20) return 0;
  const double lo = 24.433 / 20, hi = 59.342 / 20;
  long in = 0, n = 0;
  for (std::size_t i = 0; i < runs.front().samples.size(); ++i, ++n) {
    double sum = 0;
    for (const auto& r : runs) sum += r.samples[i].smoothed_nees();
    in += sum / 20 >= lo && sum / 20 <= hi;
  }
  return n ? static_cast<double>(in) / static_cast<double>(n) : 0;
}

TEST_P(ReportBar, SensorsAsHardPlansAsGoodUncertaintyHonest) {
  const auto s = *find_scenario(GetParam());
  ASSERT_TRUE(s.report);
  const auto& rep = *s.report;
  MonteCarloOptions o;  // 20 × 24 h, seed 1
#ifdef PLANS_SANITIZE_BUILD
  // Under ASan+UBSan the same code runs on a short Monte Carlo (the full one would take a quarter of
  // an hour there); the bar itself is asserted by the release build's run of this test.
  o.runs = 2;
  o.hours = 3;
#endif
  const auto r = monte_carlo(s, sensor_model(s), Environment::load(s), o);
  const auto& m = r.summary;
  std::printf("%s: position %.0f (report %.0f) m, heading %.2f (%.2f) deg, DR %.0f (%.0f) m, gyro %.2f (%.2f), "
              "flux %.2f (%.2f) deg, Transit %.0f (%.0f) m, containment95 %.3f, NEES %.2f, fix interval %.1f min, "
              "%.1f s\n",
              s.name.c_str(), m.plans_position_m, rep.plans_position_m, m.plans_heading_deg, rep.plans_heading_deg,
              m.dr_position_m, rep.dr_position_m, m.gyro_heading_deg, rep.gyro_heading_deg, m.flux_heading_deg,
              rep.flux_heading_deg, m.fix_position_m, rep.fix_position_m, m.containment95, m.nees, m.fix_interval_min,
              r.wall_s);
#ifdef PLANS_SANITIZE_BUILD
  EXPECT_GT(m.samples, 0);
  EXPECT_TRUE(std::isfinite(m.plans_position_m) && std::isfinite(m.nees));
  EXPECT_LT(m.plans_position_m, m.dr_position_m + 1000.0);
  return;
#endif
  EXPECT_GE(m.dr_position_m, 0.65 * rep.dr_position_m);
  EXPECT_GE(m.gyro_heading_deg, 0.65 * rep.gyro_heading_deg);
  EXPECT_GE(m.flux_heading_deg, 0.65 * rep.flux_heading_deg);
  EXPECT_LE(m.plans_position_m, rep.plans_position_m);
  EXPECT_LE(m.plans_heading_deg, rep.plans_heading_deg);
  EXPECT_GE(m.containment95, 0.90);
  EXPECT_LE(m.containment95, 0.99);
  EXPECT_GE(m.fix_interval_min, 30.0);
  EXPECT_LE(m.fix_interval_min, 50.0);
  if (s.lat_deg < 70) {
    EXPECT_GE(m.fix_position_m, 0.75 * rep.fix_position_m);
    EXPECT_LE(m.fix_position_m, 1.25 * rep.fix_position_m);
  }
  // The fixed-interval smoother (issue 11): ≤ 0.7 × the filter's position RMS, its variance never
  // above the filter's, and consistent: the filter's containment bar, the mean NEES inside the 95 %
  // band of a 20-run average, and that band holding the 20-run average at ≥ 70 % of the sample times
  // (measured 0.74–0.92; the samples a minute apart are strongly correlated).
  const double band = smoothed_nees_in_band(r.runs);
  std::printf("%s: smoothed position %.0f m, heading %.2f deg, NEES %.2f, in the chi2 band %.3f\n", s.name.c_str(),
              m.smoothed_position_m, m.smoothed_heading_deg, m.smoothed_nees, band);
  EXPECT_EQ(m.smoothed_samples, m.samples);
  EXPECT_LE(m.smoothed_position_m, 0.7 * m.plans_position_m);
  EXPECT_EQ(m.smoothed_larger, 0);
  EXPECT_GE(m.smoothed_containment95, 0.90);
  EXPECT_LE(m.smoothed_containment95, 0.99);
  EXPECT_GE(m.smoothed_nees, 24.433 / 20);
  EXPECT_LE(m.smoothed_nees, 59.342 / 20);
  EXPECT_GE(band, 0.70);
}

INSTANTIATE_TEST_SUITE_P(PaperScenarios, ReportBar,
                         ::testing::Values("paper-gc-65n", "paper-gc-pole", "paper-dg-65n", "paper-dg-pole"),
                         [](const ::testing::TestParamInfo<const char*>& p) {
                           std::string n = p.param;
                           for (auto& c : n) c = c == '-' ? '_' : c;
                           return n;
                         });

}  // namespace
}  // namespace plans::sim
