// The calibrations the navigator applies to its raw inputs (gyro misalignment, the flux valve's
// deviation curve), and the report it gives of every position fix (storage's record of fixes).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "filter/late_fix.hpp"
#include "filter/navigator.hpp"
#include "tests/filter/synthetic_drive.hpp"

namespace plans::nav {
namespace {

using geodesy::deg;
using synthetic::Drive;

TEST(NavigatorCalibration, GyroMisalignmentIsAddedToEveryGyroHeading) {
  // The gyro reads 2° anticlockwise of the truth (μ = true − gyro = +2°): DR alone drifts 420 m in
  // 12 km (Navigator.DeadReckoningAloneDriftsWithTheHeadingError); calibrated, it does not.
  NavigatorConfig c;
  c.gyro_misalignment_rad = 2.0 * deg;
  Drive d(c, {65 * deg, -100 * deg, 0}, 45 * deg, 10.0, GyroMode::gyrocompass);
  d.gyro_error_rad = 2.0 * deg;
  d.run(1200.0);
  EXPECT_LT(std::abs(d.heading_error_deg()), 1e-6);
  EXPECT_LT(d.position_error_m(), 5.0);  // odometer pulse quantisation; 420 m uncalibrated
}

TEST(NavigatorCalibration, AMisalignmentAndAScaleSetWhileRunningApplyFromTheNextInputOn) {
  // Uncalibrated for 10 minutes (the DR drifts), then the survey drive's results are applied: from
  // then on the DR runs true, and the held gyro heading moves at once.
  NavigatorConfig c;
  Drive d(c, {65 * deg, -100 * deg, 0}, 45 * deg, 10.0, GyroMode::gyrocompass);
  d.gyro_error_rad = 2.0 * deg;
  d.run(600.0);
  EXPECT_NEAR(d.heading_error_deg(), 2.0, 1e-6);
  const double before = d.nav.gyro_heading_rad();
  d.nav.set_gyro_misalignment(2.0 * deg);
  EXPECT_NEAR(std::remainder(d.nav.gyro_heading_rad() - before, 2 * geodesy::pi) / deg, 2.0, 1e-9);
  EXPECT_LT(std::abs(d.heading_error_deg()), 1e-6);
  d.nav.set_metres_per_pulse(0.2);
  EXPECT_DOUBLE_EQ(d.nav.dead_reckoner().metres_per_pulse(), 0.2);
  EXPECT_DOUBLE_EQ(d.nav.config().dr.metres_per_pulse, 0.2);
  EXPECT_DOUBLE_EQ(d.nav.config().gyro_misalignment_rad, 2.0 * deg);
}

TEST(NavigatorCalibration, ALateFixReplayKeepsACalibrationSetWhileRunning) {
  // A calibration is an input of the late-fix log: a replay from a checkpoint before it applies it
  // again, so a late Transit fix cannot undo a calibration made since its closest approach.
  NavigatorConfig c;
  LateFixNavigator n(c, {65 * deg, -100 * deg, 0}, 0.0, nullptr, nullptr);
  for (int i = 1; i <= 400; ++i) n.on_gyro(i * 0.25, 45 * deg, GyroMode::gyrocompass);
  n.set_gyro_misalignment(1.0 * deg);
  n.set_metres_per_pulse(0.2);
  calibration::MagneticDeviation dev;
  dev.c0_rad = 0.5 * deg;
  n.set_magnetic_deviation(dev);
  for (int i = 401; i <= 480; ++i) n.on_gyro(i * 0.25, 45 * deg, GyroMode::gyrocompass);
  n.on_transit_fix(50.0, 65 * deg, -100 * deg, 40 * deg, transit::Direction::northbound, transit::Side::east, 50.0);
  EXPECT_EQ(n.replays(), 1);
  EXPECT_DOUBLE_EQ(n.navigator().config().gyro_misalignment_rad, 1.0 * deg);
  EXPECT_NEAR(n.navigator().gyro_heading_rad() / deg, 46.0, 1e-9);
  EXPECT_DOUBLE_EQ(n.navigator().dead_reckoner().metres_per_pulse(), 0.2);
  ASSERT_TRUE(n.navigator().config().magnetic_deviation);
}

geomag::MagneticModel wmm2025() {
  std::ifstream in(PLANS_SOURCE_DATA_DIR "/geomag/WMM2025.COF");
  return geomag::MagneticModel::from_wmm_cof(in, "WMM2025.COF");
}

// A flux valve with deviation: at heading 45° this curve reads 4.6° clockwise of the truth.
calibration::MagneticDeviation flux_deviation(double site_declination_rad) {
  return {3.0 * deg, 1.5 * deg, 0.8 * deg, 0.4 * deg, -0.3 * deg, site_declination_rad};
}

// GC heading error after 40 min with a flux valve with that deviation, the filter told or not.
double heading_error_with_deviated_flux_valve(bool calibrated) {
  const auto model = wmm2025();
  const geodesy::Position start{65 * deg, -100 * deg, 0};
  const double site_d = model.evaluate(65.0, -100.0, 0.0, 2026.0).declination_deg * deg;
  const auto curve = flux_deviation(site_d);
  NavigatorConfig c;
  if (calibrated) c.magnetic_deviation = curve;
  Drive d(c, start, 45 * deg, 10.0, GyroMode::gyrocompass);
  d.nav = Navigator(d.config, d.truth, 0.0, &model, nullptr);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n01;
  for (int i = 0; i < 2400 * 4; ++i) {
    d.step();
    if (i % 4 == 3) {
      const auto f = model.evaluate(d.truth.lat_rad / deg, d.truth.lon_rad / deg, 0.0, d.config.decimal_year);
      const double raw = curve.raw_magnetic_heading_rad(d.heading_rad, f.declination_deg * deg);
      d.nav.on_magnetic_heading(d.t, raw + 0.5 * deg * n01(rng));
    }
  }
  return d.heading_error_deg();
}

TEST(NavigatorCalibration, TheFluxValvesDeviationCurveCorrectsTheMagneticHeading) {
  const double raw = heading_error_with_deviated_flux_valve(false);
  const double corrected = heading_error_with_deviated_flux_valve(true);
  // Uncalibrated, the deviation pulls the heading off by degrees; calibrated, the perfect gyro stays.
  EXPECT_GT(std::abs(raw), 1.5) << raw;
  EXPECT_LT(std::abs(corrected), 0.2) << corrected;
}

TEST(NavigatorFixReport, AnAcceptedGnssFixReportsItsInnovationAndSigma) {
  Drive d({}, {65 * deg, -100 * deg, 0}, 45 * deg, 10.0, GyroMode::gyrocompass);
  d.run(60.0);
  EXPECT_FALSE(d.nav.last_fix());
  // 30 m north of the truth with HDOP 2 (σ 10 m per axis at 5 m per HDOP).
  const double lat = d.truth.lat_rad + 30.0 / 6.3735e6;
  d.nav.on_gnss_position(d.t, lat, d.truth.lon_rad, std::nullopt, 2.0, 2.0);
  ASSERT_TRUE(d.nav.last_fix());
  const FixReport& r = *d.nav.last_fix();
  EXPECT_EQ(r.sequence, 1);
  EXPECT_EQ(r.type, Fusion::gnss_position);
  EXPECT_DOUBLE_EQ(r.t_s, d.t);
  EXPECT_DOUBLE_EQ(r.lat_rad, lat);
  EXPECT_NEAR(r.sigma_m, 10.0, 1e-9);
  EXPECT_NEAR(r.innovation_north_m, 30.0, 4.0);  // the DR after 60 s is metres off (quantisation)
  EXPECT_NEAR(r.innovation_east_m, 0.0, 4.0);
  EXPECT_TRUE(r.accepted);
  EXPECT_TRUE(r.reason.empty()) << r.reason;
  EXPECT_GT(r.test_ratio, 0.0);
  EXPECT_LT(r.test_ratio, 1.0);
  d.nav.on_gnss_position(d.t, d.truth.lat_rad, d.truth.lon_rad, std::nullopt, 2.0, 2.0);
  EXPECT_EQ(d.nav.last_fix()->sequence, 2);
}

TEST(NavigatorFixReport, AFixOutsideTheGateIsReportedRejectedWithWhy) {
  Drive d({}, {65 * deg, -100 * deg, 0}, 45 * deg, 10.0, GyroMode::gyrocompass);
  d.run(60.0);
  // 5 km off north and east with HDOP 1: both far outside the 5σ gate.
  d.nav.on_gnss_position(d.t, d.truth.lat_rad + 5000.0 / 6.37e6, d.truth.lon_rad + 5000.0 / 2.7e6, std::nullopt,
                         1.0, 1.0);
  const FixReport& r = *d.nav.last_fix();
  EXPECT_FALSE(r.accepted);
  EXPECT_GT(r.test_ratio, 1.0);
  EXPECT_NE(r.reason.find("gate"), std::string::npos) << r.reason;
  EXPECT_NEAR(r.innovation_north_m, 5000.0, 50.0);
  // Only the north component off: used in part, and the report says which part was not.
  d.nav.on_gnss_position(d.t, d.truth.lat_rad + 5000.0 / 6.37e6, d.truth.lon_rad, std::nullopt, 1.0, 1.0);
  EXPECT_TRUE(d.nav.last_fix()->accepted);
  EXPECT_NE(d.nav.last_fix()->reason.find("north"), std::string::npos) << d.nav.last_fix()->reason;
}

TEST(NavigatorFixReport, ATransitFixOlderThanTheHistoryIsReportedRefused) {
  Drive d({}, {65 * deg, -100 * deg, 0}, 45 * deg, 10.0, GyroMode::directional);
  d.run(600.0);
  d.nav.on_transit_fix(d.t - 5000.0, d.truth.lat_rad, d.truth.lon_rad, 40 * deg, transit::Direction::northbound,
                       transit::Side::east);
  const FixReport& r = *d.nav.last_fix();
  EXPECT_EQ(r.type, Fusion::transit);
  EXPECT_FALSE(r.accepted);
  EXPECT_TRUE(std::isnan(r.innovation_north_m));
  EXPECT_NE(r.reason.find("older"), std::string::npos) << r.reason;
}

TEST(NavigatorFixReport, ALateTransitFixIsReportedFromItsReplayAndNumberedInOrder) {
  NavigatorConfig c;
  c.initial_mode = GyroMode::directional;
  const geodesy::Position start{65 * deg, -100 * deg, 0};
  LateFixNavigator late(c, start, 0.0, nullptr, nullptr);
  geodesy::Position truth = start;
  std::uint32_t pulses = 0;
  std::uint16_t ms = 0;
  double carry = 0, t = 0;
  std::optional<geodesy::Position> at_tca;
  double tca = 0;
  for (int i = 0; i < 1800 * 4; ++i) {
    t += 0.25;
    truth = geodesy::dr_step(c.dr.ellipsoid, truth, 10.0 * std::cos(0.5), 10.0 * std::sin(0.5), 0.25);
    carry += 2.5 / c.dr.metres_per_pulse;
    pulses += static_cast<std::uint32_t>(carry);
    carry -= std::floor(carry);
    ms = static_cast<std::uint16_t>(ms + 250);
    late.on_gyro(t, 0.5, GyroMode::directional);
    late.on_odometer(t, {pulses, ms});
    if (i == 900 * 4) at_tca = truth, tca = t;
    if (i % 400 == 0) late.on_gnss_position(t, truth.lat_rad, truth.lon_rad, std::nullopt, 1.0, 1.0);
  }
  const long before = late.last_fix()->sequence;
  EXPECT_EQ(before, 18);
  // Reported 15 minutes after its closest approach, 40 m north of the truth of that time.
  late.on_transit_fix(tca, at_tca->lat_rad + 40.0 / 6.37e6, at_tca->lon_rad, 40 * deg, transit::Direction::northbound,
                      transit::Side::east);
  ASSERT_EQ(late.replays(), 1);
  const FixReport& r = *late.last_fix();
  EXPECT_EQ(r.sequence, before + 1);
  EXPECT_EQ(r.type, Fusion::transit);  // not the GNSS fixes replayed after it
  EXPECT_DOUBLE_EQ(r.t_s, tca);
  EXPECT_TRUE(r.accepted) << r.reason;
  EXPECT_NEAR(r.innovation_north_m, 40.0, 25.0);
}

}  // namespace
}  // namespace plans::nav
