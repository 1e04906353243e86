#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "filter/calibration.hpp"

namespace plans::calibration {
namespace {

using geodesy::deg;
using geodesy::pi;
using ::testing::HasSubstr;

// Ottawa, 1985: the report subtracts a 13.5° variation from magnetic − gyro, i.e. D = 13.5° W.
constexpr double kOttawa = -13.5 * deg;

double wrap_pi(double a) {
  const double r = std::remainder(a, 2 * pi);
  return r <= -pi ? r + 2 * pi : r;
}

MagneticDeviation from_terms(double c0_deg, Sinusoid hard, Sinusoid soft, double site_decl) {
  MagneticDeviation m;
  m.c0_rad = c0_deg * deg;
  m.a1_rad = hard.amplitude_rad * std::cos(hard.phase_rad);
  m.b1_rad = hard.amplitude_rad * std::sin(hard.phase_rad);
  m.a2_rad = soft.amplitude_rad * std::cos(soft.phase_rad);
  m.b2_rad = soft.amplitude_rad * std::sin(soft.phase_rad);
  m.site_declination_rad = site_decl;
  return m;
}

// The report's example (§3.2.2, eq. 10–11): m4 = 3.5°, m3 = 20° sin(θ + 20°), m2 = 4° sin(2θ −
// 50°).
MagneticDeviation report_curve() {
  return from_terms(3.5, {20 * deg, 20 * deg}, {4 * deg, -50 * deg}, kOttawa);
}

// Samples of a steady turn through sweep_deg starting at start_deg (true heading), n samples, the
// flux valve reading `truth` at declination decl plus white noise of sigma noise_deg.
std::vector<MagneticSample> drive(const MagneticDeviation& truth, double decl, double start_deg,
                                  double sweep_deg, int n, double noise_deg, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_deg * deg);
  std::vector<MagneticSample> out;
  for (int i = 0; i < n; ++i) {
    const double theta = (start_deg + sweep_deg * i / n) * deg;
    out.push_back({theta, truth.raw_magnetic_heading_rad(theta, decl) + noise(rng)});
  }
  return out;
}

MagneticCalibrationOptions at(double decl) {
  MagneticCalibrationOptions o;
  o.declination_rad = decl;
  return o;
}

void expect_same_curve(const MagneticDeviation& a, const MagneticDeviation& b, double tol) {
  EXPECT_NEAR(wrap_pi(a.c0_rad - b.c0_rad), 0, tol);
  EXPECT_NEAR(a.a1_rad, b.a1_rad, tol);
  EXPECT_NEAR(a.b1_rad, b.b1_rad, tol);
  EXPECT_NEAR(a.a2_rad, b.a2_rad, tol);
  EXPECT_NEAR(a.b2_rad, b.b2_rad, tol);
}

// Three circles at 4 Hz, three minutes each, 1° of gimbal noise (report: "several degrees" at 1 Hz
// on roads; a slow circle on a smooth surface is quieter).
TEST(MagneticCalibration, RecoversTheReportsExampleFromThreeNoisyCircles) {
  const auto samples = drive(report_curve(), kOttawa, 0, 3 * 360, 3 * 720, 1.0, 948);
  const auto cal = calibrate_magnetic(samples, at(kOttawa));
  ASSERT_TRUE(cal.accepted()) << cal.error;
  ASSERT_TRUE(cal.deviation);
  const auto& m = *cal.deviation;
  EXPECT_NEAR(m.misalignment_rad() / deg, 3.5, 0.3);
  EXPECT_NEAR(m.hard_iron().amplitude_rad / deg, 20.0, 0.3);
  EXPECT_NEAR(m.hard_iron().phase_rad / deg, 20.0, 2.0);
  EXPECT_NEAR(m.soft_iron().amplitude_rad / deg, 4.0, 0.3);
  EXPECT_NEAR(m.soft_iron().phase_rad / deg, -50.0, 2.0);
  EXPECT_DOUBLE_EQ(m.site_declination_rad, kOttawa);

  EXPECT_EQ(cal.sample_count, 2160u);
  EXPECT_DOUBLE_EQ(cal.bin_fraction, 1.0);
  EXPECT_EQ(cal.empty_sectors, 0u);
  EXPECT_NEAR(cal.largest_gap_rad / deg, 0.5, 1e-9);
  EXPECT_NEAR(cal.residual_rms_rad / deg, 1.0, 0.05);  // the noise, nothing of the curve left
  EXPECT_LT(cal.max_abs_residual_rad / deg, 5.0);
  // σ/√N for the constant, σ·√(2/N) for the sinusoids (sin² averages to 1/2).
  EXPECT_NEAR(cal.coefficient_sigma_rad[0] / deg, 1.0 / std::sqrt(2160.0), 0.002);
  for (std::size_t k = 1; k < 5; ++k) {
    EXPECT_NEAR(cal.coefficient_sigma_rad[k] / deg, 1.0 / std::sqrt(1080.0), 0.002);
  }
  EXPECT_GT(cal.min_heading_slope, 0.5);

  RecordProperty("c0_deg", std::to_string(m.misalignment_rad() / deg));
  RecordProperty("hard_amplitude_deg", std::to_string(m.hard_iron().amplitude_rad / deg));
  RecordProperty("hard_phase_deg", std::to_string(m.hard_iron().phase_rad / deg));
  RecordProperty("soft_amplitude_deg", std::to_string(m.soft_iron().amplitude_rad / deg));
  RecordProperty("soft_phase_deg", std::to_string(m.soft_iron().phase_rad / deg));
  RecordProperty("rms_deg", std::to_string(cal.residual_rms_rad / deg));
}

TEST(MagneticCalibration, NoiselessCircleIsFittedExactly) {
  const auto truth = from_terms(-7.25, {12 * deg, -135 * deg}, {2.5 * deg, 170 * deg}, 31 * deg);
  const auto cal = calibrate_magnetic(drive(truth, 31 * deg, 5, 360, 360, 0, 1), at(31 * deg));
  ASSERT_TRUE(cal.accepted()) << cal.error;
  expect_same_curve(*cal.deviation, truth, 1e-12);
  EXPECT_LT(cal.residual_rms_rad, 1e-12);
}

// Gyro headings in (−π, π], in [0, 2π) or accumulated over several turns, and magnetic headings
// wrapped or not: the same fit, with no 360° jump when a heading crosses north or south.
TEST(MagneticCalibration, HeadingRangeAndWrapDoNotMatter) {
  const auto base = drive(report_curve(), kOttawa, 170, 2 * 360, 720, 1.0, 7);  // crosses ±180°
  const auto reference = calibrate_magnetic(base, at(kOttawa));
  ASSERT_TRUE(reference.accepted()) << reference.error;
  EXPECT_LT(reference.max_abs_residual_rad / deg, 5.0);

  auto symmetric = base, accumulated = base, unwrapped_valve = base;
  for (std::size_t i = 0; i < base.size(); ++i) {
    symmetric[i].gyro_heading_rad = wrap_pi(base[i].gyro_heading_rad);
    symmetric[i].magnetic_heading_rad = wrap_pi(base[i].magnetic_heading_rad);
    accumulated[i].gyro_heading_rad = base[i].gyro_heading_rad + 4 * pi;
    unwrapped_valve[i].magnetic_heading_rad = base[i].magnetic_heading_rad - 6 * pi;
  }
  for (const auto* s : {&symmetric, &accumulated, &unwrapped_valve}) {
    const auto cal = calibrate_magnetic(*s, at(kOttawa));
    ASSERT_TRUE(cal.accepted()) << cal.error;
    expect_same_curve(*cal.deviation, *reference.deviation, 1e-9);
    EXPECT_NEAR(cal.residual_rms_rad, reference.residual_rms_rad, 1e-9);
  }
}

// A flux valve mounted backwards: its deviation straddles ±180°, which a naive wrap would split.
TEST(MagneticCalibration, DeviationCentredOnTheWrapIsFitted) {
  const auto truth = from_terms(178, {5 * deg, 60 * deg}, {1 * deg, 0}, 0);
  const auto cal = calibrate_magnetic(drive(truth, 0, 0, 720, 720, 0.5, 11), at(0));
  ASSERT_TRUE(cal.accepted()) << cal.error;
  EXPECT_NEAR(cal.deviation->c0_rad / deg, 178, 0.1);
  EXPECT_NEAR(cal.deviation->hard_iron().amplitude_rad / deg, 5, 0.1);
  EXPECT_NEAR(cal.residual_rms_rad / deg, 0.5, 0.05);
}

TEST(MagneticCalibration, HalfCircleIsRefusedNamingTheCoverage) {
  const auto cal = calibrate_magnetic(drive(report_curve(), kOttawa, 0, 180, 540, 1.0, 3),
                                      at(kOttawa));
  EXPECT_FALSE(cal.accepted());
  EXPECT_FALSE(cal.deviation);
  EXPECT_THAT(cal.error, HasSubstr("coverage"));
  EXPECT_THAT(cal.error, HasSubstr("18 of 36 10° bins"));
  EXPECT_THAT(cal.error, HasSubstr("6 of 12 sectors are empty (first 180°–210°)"));
  EXPECT_DOUBLE_EQ(cal.bin_fraction, 0.5);
  EXPECT_NEAR(cal.largest_gap_rad / deg, 180 + 1.0 / 3, 1e-9);
}

// 33 of 36 bins (92%) pass the bin test, but the 60°–90° sector is empty.
TEST(MagneticCalibration, AnEmptySectorIsRefusedEvenWithEnoughBins) {
  std::vector<MagneticSample> samples;
  for (const auto& s : drive(report_curve(), kOttawa, 0, 360, 720, 1.0, 5)) {
    const double h = s.gyro_heading_rad / deg;
    if (h < 58 || h >= 95) samples.push_back(s);
  }
  const auto cal = calibrate_magnetic(samples, at(kOttawa));
  EXPECT_FALSE(cal.accepted());
  EXPECT_NEAR(cal.bin_fraction, 33.0 / 36, 1e-12);
  EXPECT_EQ(cal.empty_sectors, 1u);
  EXPECT_THAT(cal.error, HasSubstr("1 of 12 sectors are empty (first 60°–90°)"));
  EXPECT_THAT(cal.error, HasSubstr("largest gap 37.5°"));
}

TEST(MagneticCalibration, TooFewSamplesAreRefused) {
  const auto cal = calibrate_magnetic(drive(report_curve(), kOttawa, 0, 360, 40, 1.0, 5),
                                      at(kOttawa));
  EXPECT_FALSE(cal.accepted());
  EXPECT_THAT(cal.error, HasSubstr("has 40 samples; at least 72 are needed"));
  EXPECT_EQ(cal.sample_count, 40u);
  EXPECT_FALSE(calibrate_magnetic({}, at(kOttawa)).accepted());
}

TEST(MagneticCalibration, RoughDriveIsRefusedOnTheResidual) {
  const auto cal = calibrate_magnetic(drive(report_curve(), kOttawa, 0, 1080, 2160, 5.0, 9),
                                      at(kOttawa));
  EXPECT_FALSE(cal.accepted());
  EXPECT_THAT(cal.error, HasSubstr("residual RMS "));
  EXPECT_THAT(cal.error, HasSubstr("3.00° limit"));
  EXPECT_NEAR(cal.residual_rms_rad / deg, 5.0, 0.25);

  auto relaxed = at(kOttawa);
  relaxed.max_residual_rms_rad = 6 * deg;
  EXPECT_TRUE(calibrate_magnetic(drive(report_curve(), kOttawa, 0, 1080, 2160, 5.0, 9), relaxed)
                  .accepted());
}

// 60° of hard iron: the raw heading runs backwards through part of the circle.
TEST(MagneticCalibration, CurveWithoutAUniqueInverseIsRefused) {
  const auto truth = from_terms(0, {60 * deg, 0}, {0, 0}, 0);
  const auto cal = calibrate_magnetic(drive(truth, 0, 0, 720, 720, 0.2, 2), at(0));
  EXPECT_FALSE(cal.accepted());
  EXPECT_THAT(cal.error, HasSubstr("too steep"));
  EXPECT_NEAR(cal.min_heading_slope, 1 - 60 * deg, 0.01);
}

TEST(MagneticCalibration, LimitsAreConfigurable) {
  auto options = at(kOttawa);
  options.min_bin_fraction = 0.5;
  options.sector_count = 2;
  options.min_samples = 400;
  const auto half = drive(report_curve(), kOttawa, 0, 180, 360, 0, 3);
  EXPECT_THAT(calibrate_magnetic(half, options).error, HasSubstr("at least 400"));
  options.min_samples = 72;
  EXPECT_THAT(calibrate_magnetic(half, options).error, HasSubstr("1 of 2 sectors are empty"));
  options.sector_count = 1;
  const auto cal = calibrate_magnetic(half, options);
  ASSERT_TRUE(cal.accepted()) << cal.error;  // noiseless: even half a circle determines 5 terms
  expect_same_curve(*cal.deviation, report_curve(), 1e-9);
}

TEST(MagneticCalibration, BadInputIsRefusedNamingIt) {
  auto samples = drive(report_curve(), kOttawa, 0, 360, 360, 0, 1);
  samples[7].magnetic_heading_rad = std::nan("");
  EXPECT_THAT(calibrate_magnetic(samples, at(kOttawa)).error,
              HasSubstr("sample 7 is not a finite"));
  auto options = at(kOttawa);
  options.min_bin_fraction = 1.5;
  EXPECT_THAT(calibrate_magnetic(samples, options).error, HasSubstr("options: min_bin_fraction"));
  options = at(kOttawa);
  options.sector_count = 0;
  EXPECT_THAT(calibrate_magnetic(samples, options).error, HasSubstr("sector_count 0"));
}

// Samples with the declination already added give the same curve as raw ones with D given.
TEST(MagneticCalibration, DeclinationAlreadyRemovedIsEquivalent) {
  auto samples = drive(report_curve(), kOttawa, 0, 720, 720, 1.0, 4);
  const auto raw = calibrate_magnetic(samples, at(kOttawa));
  for (auto& s : samples) s.magnetic_heading_rad += kOttawa;
  auto options = at(kOttawa);
  options.declination_already_removed = true;
  const auto removed = calibrate_magnetic(samples, options);
  ASSERT_TRUE(raw.accepted() && removed.accepted());
  expect_same_curve(*raw.deviation, *removed.deviation, 1e-12);
  EXPECT_DOUBLE_EQ(removed.deviation->site_declination_rad, kOttawa);
}

// A·sin(nθ + δ) must equal the a·sin + b·cos terms; the phase is in (−π, π].
TEST(MagneticDeviation, PhysicalTermsReproduceTheSeries) {
  const auto m = report_curve();
  for (double t = -400; t <= 400; t += 13) {
    const double th = t * deg;
    const auto h = m.hard_iron(), s = m.soft_iron();
    EXPECT_NEAR(m.deviation_rad(th, kOttawa),
                m.c0_rad + h.amplitude_rad * std::sin(th + h.phase_rad) +
                    s.amplitude_rad * std::sin(2 * th + s.phase_rad),
                1e-14);
  }
  MagneticDeviation edge;
  edge.b1_rad = 1;  // pure cosine: +90°
  EXPECT_NEAR(edge.hard_iron().phase_rad, pi / 2, 1e-15);
  edge.a2_rad = -1;  // −sin: π, not −π
  EXPECT_DOUBLE_EQ(edge.soft_iron().phase_rad, pi);
  EXPECT_DOUBLE_EQ(edge.soft_iron().amplitude_rad, 1);
}

TEST(MagneticDeviation, CorrectionInvertsTheForwardModel) {
  const auto m = report_curve();
  for (double decl_deg : {-13.5, 0.0, 25.0, -60.0, 179.0}) {
    for (double t = -720; t <= 720; t += 7) {
      const double raw = m.raw_magnetic_heading_rad(t * deg, decl_deg * deg);
      ASSERT_GE(raw, 0);
      ASSERT_LT(raw, 2 * pi);
      const double corrected = m.corrected_heading_rad(raw, decl_deg * deg);
      ASSERT_GE(corrected, 0);
      ASSERT_LT(corrected, 2 * pi);
      EXPECT_NEAR(wrap_pi(corrected - t * deg), 0, 1e-12) << t << " " << decl_deg;
    }
  }
  // Without the correction the flux valve is up to 27° off at the site.
  double worst = 0;
  for (double t = 0; t < 360; t += 1) {
    worst = std::max(worst, std::abs(wrap_pi(m.raw_magnetic_heading_rad(t * deg, kOttawa) +
                                             kOttawa - t * deg)));
  }
  EXPECT_GT(worst / deg, 25);
}

// The fitted correction applied to the calibration's own samples and to clean readings.
TEST(MagneticDeviation, FittedCorrectionRecoversTheTrueHeading) {
  const auto truth = report_curve();
  const auto samples = drive(truth, kOttawa, 0, 1080, 2160, 1.0, 948);
  const auto cal = calibrate_magnetic(samples, at(kOttawa));
  ASSERT_TRUE(cal.accepted()) << cal.error;
  double sum = 0, sum2 = 0;
  for (const auto& s : samples) {
    const double e = wrap_pi(cal.deviation->corrected_heading_rad(s.magnetic_heading_rad, kOttawa) -
                             s.gyro_heading_rad);
    sum += e;
    sum2 += e * e;
  }
  const double n = static_cast<double>(samples.size());
  EXPECT_NEAR(sum / n / deg, 0, 0.1);
  EXPECT_LT(std::sqrt(sum2 / n) / deg, 1.3);  // 1° noise through 1/(1 + d′)
  for (double t = 0; t < 360; t += 2) {
    const double raw = truth.raw_magnetic_heading_rad(t * deg, kOttawa);
    EXPECT_NEAR(wrap_pi(cal.deviation->corrected_heading_rad(raw, kOttawa) - t * deg) / deg, 0,
                0.2);
  }
}

// The curve follows the heading from magnetic north: a model fitted at Ottawa and one fitted at a
// site 30° further west, of the same vehicle, agree everywhere.
TEST(MagneticDeviation, TransportsToAnotherDeclination) {
  const auto ottawa = report_curve();
  constexpr double west = kOttawa - 30 * deg;
  for (double t = 0; t < 360; t += 15) {
    EXPECT_NEAR(ottawa.deviation_rad(t * deg, west),
                ottawa.deviation_rad(t * deg - (west - kOttawa), kOttawa), 1e-14);
  }
  const auto there = calibrate_magnetic(drive(ottawa, west, 0, 360, 720, 0, 1), at(west));
  ASSERT_TRUE(there.accepted()) << there.error;
  EXPECT_NEAR(there.deviation->hard_iron().phase_rad / deg, 20 + 30, 1e-9);
  EXPECT_NEAR(there.deviation->soft_iron().phase_rad / deg, -50 + 60, 1e-9);
  for (double decl_deg : {-80.0, -13.5, 10.0}) {
    for (double t = 0; t < 360; t += 15) {
      EXPECT_NEAR(there.deviation->deviation_rad(t * deg, decl_deg * deg),
                  ottawa.deviation_rad(t * deg, decl_deg * deg), 1e-12);
    }
  }
}

}  // namespace
}  // namespace plans::calibration
