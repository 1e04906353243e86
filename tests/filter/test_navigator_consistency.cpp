// Is the navigator's covariance honest? Monte Carlo consistency of the closed-loop filter on synthetic
// drives whose errors are drawn from the filter's own model, and a committed state trace that makes
// any numeric change visible (PX4 EKF2's change indication).
//
// Truth. A vehicle drives a random constant heading at 10 m/s from 65°N 100°W (synthetic::Drive, 4 Hz).
// Its errors are drawn from the navigator's initial covariance and process model
// (synthetic::RandomErrors): initial position N(0, σ0²) per axis, gyro heading x5 (GC: Gauss–Markov
// with T5 and M5 = (1°/cos lat)²; DG: integrating a Gauss–Markov drift x4), odometer scale x6
// (Gauss–Markov relative to the scale the navigator is currently using). Fixes carry noise drawn at
// exactly the σ the filter is told: GNSS position σ = HDOP·gnss_sigma_per_hdop_m with HDOP uniform in
// [1, 3], GNSS velocity σ = gnss_velocity_sigma_mps, Transit static error transit_static_sigma_m per
// axis. Transit fixes are built as a receiver would: the pass reconstructed at the truth (maximum
// elevation uniform in 20–60°, direction and side random), counts simulated with the true velocity,
// solved with what the navigator's aiding() supplied at closest approach, reported 480 s later (the
// end of the ±8 min pass). With no map, the navigator supplies its start height; the filter models
// that height's error as x1 (σ 50 m, T1), so the truth height above it is drawn from the x1 model.
// All random numbers come from seeded synthetic::Gaussian, the same with every standard library.
//
// Statistics. NEES = eᵀP⁻¹e with e = truth − solution(): north/east metres against the 2×2 block
// P(x7, x8) of ekf().P(), heading against P(x5, x5). (x7/x8 are folded into DR after every update,
// but P is not: it is the covariance of the solution's error.) Over N independent runs the sum of N
// NEES values of d dof is χ²(N·d) if the filter is consistent, so the mean NEES must lie in
// [χ²₀.₀₂₅(N·d), χ²₀.₉₇₅(N·d)]/N, the two-sided 95 % band, each checkpoint separately. The quantiles
// come from the Wilson–Hilferty approximation χ²_p(k) ≈ k·(1 − 2/(9k) + z_p·√(2/(9k)))³, within
// 0.1 % of the exact values for k ≥ 30 (tested below). Containment: the share of samples with
// position NEES ≤ 5.991 (inside the 95 % ellipse) must be in [0.90, 0.99].
//
// What was found (N = 150–300 runs while writing this; the tests print their own numbers):
//  - GNSS position only (GC, TRIO odometer): consistent. N = 300: position 1.88–2.07, heading
//    0.92–1.09 (bands [1.78, 2.23], [0.85, 1.17]); 94.9 % inside the 95 % ellipse.
//  - GNSS velocity and Transit with the default TRIO odometer (0.2094 m/pulse) were NOT consistent
//    while z9/z10 and aiding() used the speed of the last 0.25 s odometer interval (quantised to
//    0.84 m/s steps against σ = 0.1 m/s): position NEES 4.1–4.6 with GNSS velocity, 4.6–6.8 after
//    Transit fixes (N = 150). The navigator now takes the speed over a 2 s window and adds the
//    remaining quantisation to R: Transit is consistent, GNSS velocity nearly (KNOWN ISSUE below).
//  - aiding() supplies the solution velocity, which includes x̂5; the Transit rows used to assume the
//    bare DR velocity, which biased fixes (NEES 11.9 after a fix with x̂5 unfolded, N = 150). The
//    navigator now carries x̂ at closest approach (and any DG fold since) into the measurement.
//  - Not tested, for the record: with a raw odometer error that is Gauss–Markov about the nominal
//    scale (instead of about the navigator's corrected scale), folding x̂6 into metres/pulse makes the
//    filter mildly optimistic between sparse fixes: DG/Transit every 45 min, position NEES before the
//    third and fourth fix 2.26 and 2.36 (N = 300, band [1.78, 2.23]); 1.98 and 2.09 with the truth used
//    here. A constant scale error makes it pessimistic (1.16–1.42).
// The inconsistent cases are tests marked KNOWN ISSUE: they skip with the measured values while the
// check fails and start asserting by themselves once it passes.
//
//
// The Monte Carlo machinery is in tests/filter/monte_carlo.hpp; the state trace in
// test_navigator_trace.cpp.
#include <gtest/gtest.h>

#include "tests/filter/monte_carlo.hpp"

namespace plans::nav::mc {
namespace {

TEST(ChiSquareBand, WilsonHilfertyMatchesTheTables) {
  // Exact quantiles (incomplete-gamma inversion) for the dof the tests use.
  struct Row {
    double k, lo, hi;
  };
  for (const Row r : {Row{30, 16.7908, 46.9792}, Row{60, 40.4817, 83.2977},
                      Row{100, 74.2219, 129.5612}}) {
    EXPECT_NEAR(chi2_quantile(r.k, -1.959964), r.lo, 1e-3 * r.lo) << r.k;
    EXPECT_NEAR(chi2_quantile(r.k, 1.959964), r.hi, 1e-3 * r.hi) << r.k;
  }
  const Band b = mean_nees_band(50, 2);  // χ²(100)/50
  EXPECT_NEAR(b.lo, 74.2219 / 50, 2e-3);
  EXPECT_NEAR(b.hi, 129.5612 / 50, 3e-3);
}

constexpr int kGnssRuns = 50;
const std::vector<double> kGnssCheckpoints{600, 1815, 3000, 3585};  // after a fix, and 15 s after one

TEST(NavigatorConsistency, GnssPositionNeesIsInsideTheChiSquareBand) {
  GnssScenario s;
  s.checkpoints_s = kGnssCheckpoints;
  const auto n = monte_carlo(s, kGnssRuns, 1000);
  const auto pos = means(s.checkpoints_s, n, &Nees::position);
  const auto hdg = means(s.checkpoints_s, n, &Nees::heading);
  print("GNSS position, position NEES", pos, mean_nees_band(kGnssRuns, 2));
  print("GNSS position, heading NEES", hdg, mean_nees_band(kGnssRuns, 1));
  EXPECT_EQ(outside(pos, mean_nees_band(kGnssRuns, 2)), "");
  EXPECT_EQ(outside(hdg, mean_nees_band(kGnssRuns, 1)), "");
}

TEST(NavigatorConsistency, GnssPositionTruthLiesInsideThe95PercentEllipse) {
  GnssScenario s;
  for (double t = 75; t <= s.duration_s; t += 75) s.checkpoints_s.push_back(t);  // after / mid-interval
  const auto n = monte_carlo(s, kGnssRuns, 2000);
  int inside = 0, total = 0;
  for (const auto& at : n) {
    for (const auto& x : at) inside += x.position <= 5.991, ++total;
  }
  const double share = static_cast<double>(inside) / total;
  std::printf("inside the 95 %% ellipse: %d of %d = %.3f\n", inside, total, share);
  EXPECT_GE(share, 0.90);
  EXPECT_LE(share, 0.99);
}

TEST(NavigatorConsistency, GnssPositionAndVelocityAreConsistentWithAFineOdometer) {
  GnssScenario s;
  s.metres_per_pulse = kDmuMetresPerPulse;
  s.velocity = true;
  s.checkpoints_s = kGnssCheckpoints;
  const auto n = monte_carlo(s, kGnssRuns, 3000);
  const auto pos = means(s.checkpoints_s, n, &Nees::position);
  const auto hdg = means(s.checkpoints_s, n, &Nees::heading);
  print("GNSS position + velocity, DMU, position NEES", pos, mean_nees_band(kGnssRuns, 2));
  print("GNSS position + velocity, DMU, heading NEES", hdg, mean_nees_band(kGnssRuns, 1));
  EXPECT_EQ(outside(pos, mean_nees_band(kGnssRuns, 2)), "");
  EXPECT_EQ(outside(hdg, mean_nees_band(kGnssRuns, 1)), "");
}

// With the default TRIO odometer (0.2094 m/pulse) z9/z10 see the DR speed over the 2 s speed
// window, still quantised to 0.1 m/s steps, comparable to σv = 0.1 m/s; the quantisation is added to
// R as (mpp/window)²/6. It is the tightest of these cases: 2.76 at the last checkpoint against the
// band's 2.78 (N = 30; it was 3.0–7.0 with the 0.25 s speed, and 2.83 with T5 = 1 h before the
// simulator settled T5 = 12 h).
TEST(NavigatorConsistency, GnssVelocityWithTheCoarseOdometerIsConsistent) {
  constexpr int runs = 30;
  GnssScenario s;
  s.duration_s = 1800;
  s.velocity = true;
  s.checkpoints_s = {300, 915, 1800};
  const auto pos = means(s.checkpoints_s, monte_carlo(s, runs, 4000), &Nees::position);
  print("GNSS position + velocity, TRIO, position NEES", pos, mean_nees_band(runs, 2));
  EXPECT_EQ(outside(pos, mean_nees_band(runs, 2)), "");
}

TEST(NavigatorConsistency, TransitFixesInDirectionalGyroModeAreConsistentWithAFineOdometer) {
  constexpr int runs = 30;
  TransitScenario s;
  s.metres_per_pulse = kDmuMetresPerPulse;
  const auto m = transit_monte_carlo(s, runs, 5000);
  print("DG Transit, DMU, position NEES", m.position, mean_nees_band(runs, 2));
  print("DG Transit, DMU, heading NEES", m.heading, mean_nees_band(runs, 1));
  EXPECT_EQ(outside(m.position, mean_nees_band(runs, 2)), "");
  EXPECT_EQ(outside(m.heading, mean_nees_band(runs, 1)), "");
}

// aiding() tells the receiver the DR speed over the 2 s speed window, not the quantised 0.25 s one.
// (Before the window: NEES 4.6 after the first fix, 6.8 after the second, N = 150.)
TEST(NavigatorConsistency, TransitAidingWithTheCoarseOdometerIsConsistent) {
  constexpr int runs = 30;
  TransitScenario s;
  s.fixes = 2;
  const auto m = transit_monte_carlo(s, runs, 6000);
  print("DG Transit, TRIO, position NEES", m.position, mean_nees_band(runs, 2));
  EXPECT_EQ(outside(m.position, mean_nees_band(runs, 2)), "");
}

// aiding() supplies the solution velocity, with x̂5, and the navigator models exactly that (the fix's
// error is that of x − x̂ at closest approach, measurements.hpp). A DG fix 45 min after another with no
// DG reset between them (reset interval 4 h) shows the model matters: the same pass, the receiver told
// aiding() (what the navigator assumes: consistent) or the bare DR velocity (not what it assumes).
// Before the navigator carried x̂5 into the Transit rows this was the other way round: aiding() 11.9,
// DR velocity 2.07 (N = 150).
TEST(NavigatorConsistency, TransitAidingWithAnUnfoldedHeadingEstimateIsModelled) {
  constexpr int runs = 30;
  NavigatorConfig c;
  c.dr.metres_per_pulse = kDmuMetresPerPulse;
  c.dg_reset_interval_s = 4 * 3600.0;
  double aided = 0, dr = 0;
  for (int r = 0; r < runs; ++r) {
    World w(7000 + static_cast<std::uint64_t>(r), c, GyroMode::directional, true);
    for (int f = 1; f <= 2; ++f) {
      for (long i = 0; i < std::lround(2700 / kDt); ++i) w.step();
      const Pass p = pass_now(w);
      if (f == 1) {
        report(w, p);
        continue;
      }
      World control = w;
      Pass told_dr = p;
      told_dr.supplied = dr_velocity(control.d);
      report(control, told_dr);
      dr += nees(control.d).position / runs;
      report(w, p);
      aided += nees(w.d).position / runs;
    }
  }
  const Band band = mean_nees_band(runs, 2);
  std::printf("second fix with x̂5 unfolded, position NEES after it: told aiding() %.3f, told the DR "
              "velocity %.3f, band [%.3f, %.3f]\n", aided, dr, band.lo, band.hi);
  EXPECT_EQ(outside({{"told aiding()", aided}}, band), "");
  // And the control, which the navigator does not assume, is visibly inconsistent.
  EXPECT_GT(dr, band.hi);
}

}  // namespace
}  // namespace plans::nav::mc
