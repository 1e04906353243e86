// The navigator on synthetic drives: a truth trajectory, sensors made from it with known errors, and
// the observability cases of the report: GNSS velocity fixes heading and odometer scale while moving,
// stationary DG measures drift, a Transit fix taken while moving corrects heading in DG mode.
#include "filter/navigator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <random>

#include "filter/grid.hpp"
#include "tests/filter/synthetic_drive.hpp"

#include <fstream>

namespace plans::nav {
namespace {

using geodesy::deg;
using geodesy::pi;

using synthetic::Drive;

TEST(Navigator, GnssVelocityFixesHeadingAndOdometerScaleWhileMoving) {
  Drive d({}, {65 * deg, -100 * deg, 0}, 45 * deg, 10.0, GyroMode::gyrocompass);
  d.gyro_error_rad = 2.0 * deg;
  d.odometer_over_read = 0.01;
  std::mt19937_64 rng(65);
  std::normal_distribution<double> n01;
  d.run(1200.0, [&] {
    const double vn = d.speed_mps * std::cos(d.heading_rad) + 0.05 * n01(rng);
    const double ve = d.speed_mps * std::sin(d.heading_rad) + 0.05 * n01(rng);
    d.nav.on_gnss_velocity(d.t, vn, ve);
    d.nav.on_gnss_position(d.t, d.truth.lat_rad + 3.0 * n01(rng) / 6.4e6, d.truth.lon_rad, std::nullopt, 1.0, 1.0);
  });
  EXPECT_LT(std::abs(d.heading_error_deg()), 0.2) << d.heading_error_deg();
  // The scale error is folded into metres/pulse: 1 % over-read → 1/1.01 of nominal.
  EXPECT_NEAR(d.nav.dead_reckoner().metres_per_pulse() / d.config.dr.metres_per_pulse, 1 / 1.01, 0.001);
  EXPECT_LT(d.position_error_m(), 15.0);
  const auto& st = d.nav.status().fusion[static_cast<int>(Fusion::gnss_velocity)];
  EXPECT_EQ(st.rejected, 0);
  EXPECT_GE(st.accepted, 78);
}

TEST(Navigator, DeadReckoningAloneDriftsWithTheHeadingError) {
  Drive d({}, {65 * deg, -100 * deg, 0}, 45 * deg, 10.0, GyroMode::gyrocompass);
  d.gyro_error_rad = 2.0 * deg;
  d.run(1200.0);
  // 12 km at 2° off: about 420 m, and the filter's own 1σ has grown to cover it.
  EXPECT_NEAR(d.position_error_m(), 12000 * 2 * deg, 20.0);
  EXPECT_NEAR(std::abs(d.heading_error_deg()), 2.0, 1e-6);
}

TEST(Navigator, StationaryDirectionalGyroMeasuresItsDrift) {
  NavigatorConfig c;
  c.initial_drift_sigma_rad_per_s = 2 * 4.848e-6;
  Drive d(c, {75 * deg, -99 * deg, 0}, 10 * deg, 0.0, GyroMode::directional);
  d.gyro_drift_rad_per_s = 1.0 * deg / 3600;  // 1°/h clockwise
  d.run(1800.0);
  const auto& st = d.nav.status().fusion[static_cast<int>(Fusion::drift)];
  EXPECT_GE(st.accepted, 28);
  // x4 = dx5/dt = −(gyro drift).
  EXPECT_NEAR(d.nav.ekf().x()(kGyroDrift), -d.gyro_drift_rad_per_s, 0.1 * d.gyro_drift_rad_per_s);
}

// The fix a receiver reports for a pass whose closest approach is at `truth`, told `supplied`: its
// error is that of the supplied velocity and height.
std::pair<double, double> receiver_fix(const Drive& d, const geodesy::Position& truth,
                                       const Navigator::Aiding& supplied) {
  transit::TransitPass pass;
  pass.fix = {truth.lat_rad, truth.lon_rad, 0.0};
  pass.max_elevation_rad = 40 * deg;
  const auto g = transit::reconstruct_pass(pass);
  EXPECT_TRUE(g.usable());
  transit::ReceiverTrack track;
  track.vn_mps = d.speed_mps * std::cos(d.heading_rad);
  track.ve_mps = d.speed_mps * std::sin(d.heading_rad);
  const auto counts = transit::simulate_counts(g, track, 0.0);
  const auto fix = transit::solve_fix(g, counts, supplied.height_msl_m, supplied.vn_mps, supplied.ve_mps);
  EXPECT_TRUE(fix.converged());
  const auto& ell = d.config.dr.ellipsoid;
  return {truth.lat_rad + fix.north_m / ell.meridional_radius_m(truth.lat_rad),
          truth.lon_rad + fix.east_m / (ell.prime_vertical_radius_m(truth.lat_rad) * std::cos(truth.lat_rad))};
}

Drive dg_drive_with_heading_error() {
  NavigatorConfig c;
  c.initial_heading_sigma_rad = 4.0 * deg;
  Drive d(c, {65 * deg, -100 * deg, 0}, 45 * deg, 10.0, GyroMode::directional);
  d.gyro_error_rad = 3.0 * deg;
  return d;
}

TEST(Navigator, ATransitFixTakenWhileMovingCorrectsHeadingInDirectionalGyroMode) {
  Drive d = dg_drive_with_heading_error();
  d.run(2400.0);
  const double before = d.heading_error_deg();
  ASSERT_NEAR(std::abs(before), 3.0, 0.01);
  const double position_before = d.position_error_m();
  const auto [lat, lon] = receiver_fix(d, d.truth, d.nav.aiding());
  d.nav.on_transit_fix(d.t, lat, lon, 40 * deg, transit::Direction::northbound, transit::Side::east);
  const auto& st = d.nav.status().fusion[static_cast<int>(Fusion::transit)];
  EXPECT_EQ(st.accepted, 2);
  std::printf("heading error %.3f -> %.3f deg, position error %.1f -> %.1f m\n", before,
              d.heading_error_deg(), position_before, d.position_error_m());
  // Measured: 3.0° → 0.03° and 1 253 m → 19 m from this one fix.
  EXPECT_LT(std::abs(d.heading_error_deg()), 0.3) << d.heading_error_deg();
  EXPECT_LT(d.position_error_m(), 100.0);
}

// The receiver reports the fix ten minutes after closest approach; meanwhile the vehicle drove 6 km.
TEST(Navigator, ADelayedTransitFixIsComparedWithTheDrSolutionOfItsTime) {
  Drive d = dg_drive_with_heading_error();
  d.run(2400.0);
  const double t_ca = d.t;
  const auto truth_ca = d.truth;
  const auto supplied = d.nav.aiding();
  d.run(600.0);
  const auto [lat, lon] = receiver_fix(d, truth_ca, supplied);
  const double position_before = d.position_error_m();
  d.nav.on_transit_fix(t_ca, lat, lon, 40 * deg, transit::Direction::northbound, transit::Side::east);
  EXPECT_EQ(d.nav.status().fusion[static_cast<int>(Fusion::transit)].accepted, 2);
  std::printf("delayed fix: heading error -> %.3f deg, position error %.1f -> %.1f m\n",
              d.heading_error_deg(), position_before, d.position_error_m());
  EXPECT_LT(std::abs(d.heading_error_deg()), 0.3) << d.heading_error_deg();
  EXPECT_LT(d.position_error_m(), 100.0);
  // A fix older than the history the navigator keeps is refused, not compared with the wrong place.
  d.nav.on_transit_fix(d.t - 2000.0, lat, lon, 40 * deg, transit::Direction::northbound, transit::Side::east);
  EXPECT_EQ(d.nav.status().fusion[static_cast<int>(Fusion::transit)].rejected, 1);
}

TEST(Navigator, FallsBackToDirectionalGyroAboveTheConfiguredLatitude) {
  Drive d({}, {80.5 * deg, 20 * deg, 0}, 0.0, 5.0, GyroMode::gyrocompass);
  d.run(10.0);
  EXPECT_TRUE(d.nav.status().dg_fallback);
  EXPECT_EQ(d.nav.status().mode, GyroMode::directional);
  EXPECT_TRUE(d.nav.ekf().drift_state_active());
  Drive s({}, {79.5 * deg, 20 * deg, 0}, 0.0, 5.0, GyroMode::gyrocompass);
  s.run(10.0);
  EXPECT_FALSE(s.nav.status().dg_fallback);
  EXPECT_EQ(s.nav.status().mode, GyroMode::gyrocompass);
}

TEST(Navigator, DirectionalGyroResetFoldsHeadingIntoTheAdjustmentHourly) {
  Drive d({}, {65 * deg, -100 * deg, 0}, 45 * deg, 10.0, GyroMode::directional);
  d.gyro_error_rad = 2.0 * deg;
  d.run(3700.0, [&] {
    d.nav.on_gnss_velocity(d.t, d.speed_mps * std::cos(d.heading_rad), d.speed_mps * std::sin(d.heading_rad));
  });
  EXPECT_EQ(d.nav.status().dg_resets, 1);
  EXPECT_NEAR(d.nav.dead_reckoner().heading_adjustment_rad() / deg, 2.0, 0.2);
  EXPECT_LT(std::abs(d.nav.ekf().x()(kGyroHeading)) / deg, 0.2);
  EXPECT_LT(std::abs(d.heading_error_deg()), 0.2);
}

TEST(Navigator, GnssSigmaFromGstWeighsTheFix) {
  // A tight (GST 1 m) fix pulls the solution almost all the way; a loose (GST 100 m) one barely.
  for (const double sigma : {1.0, 100.0}) {
    Drive d({}, {65 * deg, -100 * deg, 0}, 45 * deg, 10.0, GyroMode::gyrocompass);
    d.run(60.0);
    const double rn = d.config.dr.ellipsoid.meridional_radius_m(d.truth.lat_rad);
    const double offset_m = 80.0;  // the DR solution is 80 m south of where the receiver says
    const auto before = d.nav.solution().position;
    d.nav.on_gnss_position(d.t, before.lat_rad + offset_m / rn, before.lon_rad, std::nullopt,
                           Navigator::GnssSigma{sigma, sigma, 2 * sigma});
    const double moved = (d.nav.solution().position.lat_rad - before.lat_rad) * rn;
    const double p0 = 100.0 * 100.0;  // the initial position variance, barely grown in a minute
    EXPECT_NEAR(moved / offset_m, p0 / (p0 + sigma * sigma), 0.05) << sigma;
  }
}

TEST(Navigator, GatedOutlierIsCountedAndIgnored) {
  Drive d({}, {65 * deg, -100 * deg, 0}, 45 * deg, 10.0, GyroMode::gyrocompass);
  d.run(60.0);
  const auto before = d.nav.solution().position;
  // A GNSS position 5 km off with HDOP 1: far outside the 5σ gate.
  d.nav.on_gnss_position(d.t, d.truth.lat_rad + 5000.0 / 6.36e6, d.truth.lon_rad, std::nullopt, 1.0, 1.0);
  const auto& st = d.nav.status().fusion[static_cast<int>(Fusion::gnss_position)];
  EXPECT_EQ(st.rejected, 1);
  EXPECT_EQ(st.accepted, 1);  // the east component agreed
  // The north jump was not taken: the solution moved by centimetres (the east update's correlations).
  EXPECT_NEAR(d.nav.solution().position.lat_rad, before.lat_rad, 1.0 / 6.36e6);
}

geomag::MagneticModel wmm2025() {
  std::ifstream in(PLANS_SOURCE_DATA_DIR "/geomag/WMM2025.COF");
  return geomag::MagneticModel::from_wmm_cof(in, "WMM2025.COF");
}

// Drive with a flux valve at 1 Hz: magnetic heading = true heading − declination + bias + white noise.
void drive_with_flux_valve(Drive& d, const geomag::MagneticModel& model, double seconds, double noise_deg,
                           std::mt19937_64& rng, double bias_deg = 0.0) {
  std::normal_distribution<double> n01;
  const int steps = static_cast<int>(seconds / 0.25);
  for (int i = 0; i < steps; ++i) {
    d.step();
    if (i % 4 == 3) {
      const auto f = model.evaluate(d.truth.lat_rad / deg, d.truth.lon_rad / deg, 0.0, d.config.decimal_year);
      d.nav.on_magnetic_heading(d.t, d.heading_rad - f.declination_deg * deg + (bias_deg + noise_deg * n01(rng)) * deg);
    }
  }
}

TEST(Navigator, MagneticHeadingBoundsTheGyrocompassError) {
  const auto model = wmm2025();
  Drive d({}, {65 * deg, -100 * deg, 0}, 45 * deg, 10.0, GyroMode::gyrocompass);
  d.gyro_error_rad = 2.0 * deg;
  d.nav = Navigator(d.config, d.truth, 0.0, &model, nullptr);
  std::mt19937_64 rng(3);
  drive_with_flux_valve(d, model, 2400.0, 1.0, rng);
  const auto& st = d.nav.status().fusion[static_cast<int>(Fusion::magnetic)];
  EXPECT_GE(st.accepted, 38);
  EXPECT_EQ(st.rejected, 0);
  EXPECT_FALSE(d.nav.status().magnetic_deweighted);
  EXPECT_LT(std::abs(d.heading_error_deg()), 0.7) << d.heading_error_deg();
}

// A flux valve whose calibration left a 1° bias, where the field is strong (30°N: variation / H ≈ 0.2°).
// Not told of the residual the filter pulls its heading to the flux valve's and trusts it; told, it
// still leans on the flux valve but knows by how much it may be wrong.
TEST(Navigator, ACalibrationResidualTheFilterIsToldOfKeepsItsHeadingHonest) {
  const auto model = wmm2025();
  const auto ratio = [&](double residual_deg) {
    NavigatorConfig c;
    c.deviation_residual_rad = residual_deg * deg;
    Drive d(c, {30 * deg, -100 * deg, 0}, 45 * deg, 10.0, GyroMode::gyrocompass);
    d.nav = Navigator(d.config, d.truth, 0.0, &model, nullptr);
    std::mt19937_64 rng(5);
    drive_with_flux_valve(d, model, 3600.0, 0.5, rng, 1.0);
    return std::abs(d.heading_error_deg()) / (d.nav.solution().sigma_heading_rad / deg);
  };
  const double untold = ratio(0.0), told = ratio(1.0);
  std::printf("heading error / sigma: %.1f untold, %.1f told\n", untold, told);
  EXPECT_GT(untold, 2.5);  // 2.5σ: a 1 % event for an honest filter
  EXPECT_LT(told, 1.5);
}

TEST(Navigator, MagneticHeadingIsDeweightedWhereTheFieldIsWeak) {
  const auto model = wmm2025();
  NavigatorConfig c;
  c.min_horizontal_field_nt = 1e6;  // nowhere is the field this strong
  Drive d(c, {65 * deg, -100 * deg, 0}, 45 * deg, 10.0, GyroMode::gyrocompass);
  d.nav = Navigator(d.config, d.truth, 0.0, &model, nullptr);
  std::mt19937_64 rng(3);
  drive_with_flux_valve(d, model, 300.0, 1.0, rng);
  EXPECT_TRUE(d.nav.status().magnetic_deweighted);
  EXPECT_EQ(d.nav.status().fusion[static_cast<int>(Fusion::magnetic)].accepted, 0);
}

TEST(Navigator, DirectionalGyroStartWithoutHeadingTakesItFromTheMagneticHeading) {
  const auto model = wmm2025();
  NavigatorConfig c;
  c.heading_known_at_start = false;
  Drive d(c, {65 * deg, -100 * deg, 0}, 45 * deg, 10.0, GyroMode::directional);
  d.gyro_error_rad = 30.0 * deg;  // the DG's heading is arbitrary at start
  d.nav = Navigator(d.config, d.truth, 0.0, &model, nullptr);
  EXPECT_FALSE(d.nav.status().heading_initialised);
  std::mt19937_64 rng(4);
  drive_with_flux_valve(d, model, 61.0, 1.0, rng);
  EXPECT_TRUE(d.nav.status().heading_initialised);
  EXPECT_LT(std::abs(d.heading_error_deg()), 1.0) << d.heading_error_deg();
  EXPECT_NEAR(d.nav.dead_reckoner().heading_adjustment_rad() / deg, 30.0, 1.0);
  EXPECT_EQ(d.nav.status().fusion[static_cast<int>(Fusion::magnetic)].accepted, 0);  // it set, not updated
}

TEST(Navigator, SettlingGyrocompassGetsNoMagneticFusionUntilSettled) {
  const auto model = wmm2025();
  NavigatorConfig c;
  c.settle_window_s = 300.0;
  Drive d(c, {65 * deg, -100 * deg, 0}, 45 * deg, 0.0, GyroMode::settling);
  d.nav = Navigator(d.config, d.truth, 0.0, &model, nullptr);
  std::mt19937_64 rng(5);
  // The settling gyro swings by ±1°: not settled.
  d.gyro_drift_rad_per_s = 0.0;
  for (int k = 0; k < 4; ++k) {
    d.gyro_error_rad = (k % 2 ? 1.0 : -1.0) * deg;
    drive_with_flux_valve(d, model, 150.0, 0.5, rng);
  }
  EXPECT_FALSE(d.nav.status().gyro_settled);
  EXPECT_EQ(d.nav.status().mode, GyroMode::settling);
  EXPECT_EQ(d.nav.status().fusion[static_cast<int>(Fusion::magnetic)].accepted, 0);
  // Then it holds still for longer than the window: settled, and the magnetic heading is fused.
  drive_with_flux_valve(d, model, 600.0, 0.5, rng);
  EXPECT_TRUE(d.nav.status().gyro_settled);
  EXPECT_EQ(d.nav.status().mode, GyroMode::gyrocompass);
  EXPECT_GE(d.nav.status().fusion[static_cast<int>(Fusion::magnetic)].accepted, 3);
}

TEST(Navigator, MapAndBarometerBlendIntoTheHeight) {
  // A flat 300 m plateau, and a barometer that reads 250 m (a 50 m weather offset).
  const terrain::ElevationMap map({{"plateau", Grid({-110, 70, 20, 10, 1, 1}, {300.0f})}});
  Drive d({}, {65 * deg, -100 * deg, 0}, 45 * deg, 10.0, GyroMode::gyrocompass);
  d.nav = Navigator(d.config, d.truth, 0.0, nullptr, &map);
  const double p250 = atmosphere::StandardAtmosphere::icao().pressure_pa(250.0);
  for (int i = 0; i < 4 * 1800; ++i) {
    d.step();
    if (i % 4 == 0) d.nav.on_baro(d.t, p250);
  }
  const auto& st = d.nav.status().fusion[static_cast<int>(Fusion::map_baro)];
  EXPECT_GE(st.accepted, 29);
  EXPECT_FALSE(d.nav.status().no_map);
  EXPECT_NEAR(d.nav.solution().position.height_m, 300.0, 15.0);
  EXPECT_NEAR(d.nav.ekf().x()(kBaroHeight) - d.nav.ekf().x()(kMapHeight), 50.0, 1.0);
  // Off the map there is no map measurement, and the status says so.
  const terrain::ElevationMap elsewhere({{"far", Grid({0, 10, 1, 1, 1, 1}, {5.0f})}});
  Drive e({}, {65 * deg, -100 * deg, 0}, 45 * deg, 10.0, GyroMode::gyrocompass);
  e.nav = Navigator(e.config, e.truth, 0.0, nullptr, &elsewhere);
  for (int i = 0; i < 4 * 130; ++i) {
    e.step();
    if (i % 4 == 0) e.nav.on_baro(e.t, p250);
  }
  EXPECT_TRUE(e.nav.status().no_map);
  EXPECT_EQ(e.nav.status().fusion[static_cast<int>(Fusion::map_baro)].accepted, 0);
}

TEST(Navigator, OdometerInvalidModeLetsFixesCarryThePosition) {
  // On drifting ice: the odometer reads nothing while the floe carries the vehicle north at 0.3 m/s.
  Drive d({}, {80 * deg, 0, 0}, 0.0, 0.0, GyroMode::directional);
  d.nav.set_odometer_valid(false);
  EXPECT_TRUE(d.nav.status().odometer_invalid);
  std::mt19937_64 rng(6);
  std::normal_distribution<double> n01;
  const auto& ell = d.config.dr.ellipsoid;
  double max_error = 0;
  for (int i = 0; i < 4 * 3600; ++i) {
    d.truth.lat_rad += 0.3 * 0.25 / ell.meridional_radius_m(d.truth.lat_rad);
    d.step();
    if (i % 120 == 119) {
      const double rn = ell.meridional_radius_m(d.truth.lat_rad);
      d.nav.on_gnss_position(d.t, d.truth.lat_rad + 5.0 * n01(rng) / rn, d.truth.lon_rad, std::nullopt, 1.0, 1.0);
      max_error = std::max(max_error, d.position_error_m());
    }
  }
  EXPECT_LT(max_error, 20.0);  // 1 080 m of drift in the hour, followed
  // Without fixes the uncertainty grows as the walk: σ² += 1 m²/s.
  const double s0 = d.nav.solution().sigma_north_m;
  d.nav.on_time(d.t + 900.0);
  EXPECT_NEAR(d.nav.solution().sigma_north_m * d.nav.solution().sigma_north_m, s0 * s0 + 900.0, 1.0);
}

TEST(Navigator, SilentSensorsAreReportedStale) {
  Drive d({}, {65 * deg, -100 * deg, 0}, 45 * deg, 10.0, GyroMode::gyrocompass);
  d.run(10.0);
  const auto& sensors = d.nav.status().sensors;
  EXPECT_FALSE(sensors[static_cast<int>(Sensor::odometer)].stale);
  EXPECT_FALSE(sensors[static_cast<int>(Sensor::gyro)].stale);
  EXPECT_TRUE(sensors[static_cast<int>(Sensor::magnetic)].stale);  // never heard
  EXPECT_FALSE(sensors[static_cast<int>(Sensor::magnetic)].last_s);
  d.nav.on_time(d.t + 2.0);  // everything falls silent for 2 s
  EXPECT_TRUE(sensors[static_cast<int>(Sensor::odometer)].stale);
  EXPECT_TRUE(sensors[static_cast<int>(Sensor::gyro)].stale);
  EXPECT_NEAR(*sensors[static_cast<int>(Sensor::gyro)].last_s, d.t, 1e-9);
  d.run(1.0);  // and they come back
  EXPECT_FALSE(sensors[static_cast<int>(Sensor::gyro)].stale);
}

}  // namespace
}  // namespace plans::nav
