#include "filter/measurements.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "filter/transit.hpp"

namespace plans::nav {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Central-difference gradient of a nonlinear measurement function of the true error state.
MeasurementRow numerical_row(const std::function<double(const StateVector&)>& f, const StateVector& at) {
  MeasurementRow row;
  for (int i = 0; i < kStates; ++i) {
    const double step = i == kGyroDrift ? 1e-9 : (i == kGyroHeading || i == kMagHeading || i == kSpeedFactor) ? 1e-6 : 1e-3;
    StateVector a = at, b = at;
    a(i) += step;
    b(i) -= step;
    row(i) = (f(a) - f(b)) / (2 * step);
  }
  return row;
}

void expect_rows_near(const MeasurementRow& a, const MeasurementRow& b, double tol) {
  for (int i = 0; i < kStates; ++i) EXPECT_NEAR(a(i), b(i), tol * (1 + std::abs(b(i)))) << state_names[i];
}

// Sensor readings made from a truth and an error state, by the definitions of nav_state.hpp.
constexpr double kTrueHeight = 420.0, kTrueHeading = 0.9;

TEST(HeightMeasurements, MapMinusBaroAndMapMinusGnss) {
  auto z1 = [](const StateVector& x) {
    const double map = kTrueHeight - x(kMapHeight), baro = kTrueHeight - x(kBaroHeight);
    return map_minus_baro(map, baro, 15.0).z;
  };
  const auto m1 = map_minus_baro(400.0, 380.0, 15.0);
  EXPECT_DOUBLE_EQ(m1.z, 20.0);
  EXPECT_DOUBLE_EQ(m1.r, 225.0);
  expect_rows_near(m1.h, numerical_row(z1, StateVector::Zero()), 1e-9);
  EXPECT_EQ(m1.h(kMapHeight), -1.0);
  EXPECT_EQ(m1.h(kBaroHeight), 1.0);

  auto z2 = [](const StateVector& x) {
    return map_minus_gnss_height(kTrueHeight - x(kMapHeight), kTrueHeight, 1.5, 10.0, 15.0).z;
  };
  const auto m2 = map_minus_gnss_height(400.0, 430.0, 1.5, 10.0, 15.0);
  EXPECT_DOUBLE_EQ(m2.z, -30.0);
  EXPECT_DOUBLE_EQ(m2.r, 15.0 * 15.0 + 15.0 * 15.0);
  expect_rows_near(m2.h, numerical_row(z2, StateVector::Zero()), 1e-9);
}

TEST(MagneticMeasurement, RowIsMinusX3PlusX5) {
  auto z3 = [](const StateVector& x) {
    const double magnetic = kTrueHeading - x(kMagHeading), gyro = kTrueHeading - x(kGyroHeading);
    return magnetic_minus_gyro(magnetic - gyro, 1e-4).z;
  };
  StateVector at = StateVector::Zero();
  at(kMagHeading) = 0.1;
  at(kGyroHeading) = -0.05;
  const auto m = magnetic_minus_gyro(0.2, 1e-4);
  expect_rows_near(m.h, numerical_row(z3, at), 1e-9);
  EXPECT_NEAR(magnetic_minus_gyro(2 * M_PI + 0.1, 1e-4).z, 0.1, 1e-12);  // wrapped
}

TEST(MagneticMeasurement, NoiseFollowsEquations39To41) {
  const MagneticNoise n;  // F·R = 140 nT
  // Resolute, H ≈ 522 nT, N = 60: about 0.03 rad (1.8°) — the report's example.
  EXPECT_NEAR(std::sqrt(magnetic_noise_variance(n, 522.0, 0.0, 60)), 0.0319, 0.0005);
  EXPECT_NEAR(std::sqrt(magnetic_noise_variance(n, 522.0, 0.0, 60)) / kDeg, 1.83, 0.03);
  // Low latitude (H = 60 000 nT, F): R/√N.
  EXPECT_NEAR(std::sqrt(magnetic_noise_variance(n, 60000.0, 0.0, 60)),
              (140.0 / 60000.0) / std::sqrt(60.0) / (1 + 140.0 / (M_PI * 60000.0)), 1e-12);
  // No field at all: the static noise tends to π/√N, never beyond.
  EXPECT_NEAR(std::sqrt(magnetic_noise_variance(n, 0.0, 0.0, 1)), M_PI, 1e-12);
  // Dynamic term: U·S/(H·√N) adds in quadrature.
  MagneticNoise u = n;
  u.gimbal_coefficient_nt_s_per_m = 50.0;
  const double rs2 = magnetic_noise_variance(n, 3000.0, 10.0, 60);
  const double rd = 50.0 * 10.0 / (3000.0 * std::sqrt(60.0));
  EXPECT_NEAR(magnetic_noise_variance(u, 3000.0, 10.0, 60), rs2 + rd * rd, 1e-15);
  EXPECT_EQ(magnetic_noise_variance(u, 3000.0, 0.0, 60), rs2);
  EXPECT_THROW(magnetic_noise_variance(n, -1.0, 0.0, 60), std::invalid_argument);
  EXPECT_THROW(magnetic_noise_variance(n, 100.0, 0.0, 0), std::invalid_argument);
}

TEST(HeadingPrefilter, AveragesNDifferencesAcrossTheWrap) {
  HeadingPrefilter pf(4);
  // magnetic − gyro = +179°, −179°, +178°, −178°: the mean is 180°, not 0°.
  EXPECT_FALSE(pf.add(179 * kDeg, 0.0));
  EXPECT_FALSE(pf.add(-179 * kDeg, 0.0));
  EXPECT_FALSE(pf.add(178 * kDeg, 0.0));
  const auto mean = pf.add(-178 * kDeg, 0.0);
  ASSERT_TRUE(mean);
  EXPECT_NEAR(std::abs(*mean), M_PI, 1e-12);
  EXPECT_EQ(pf.count(), 0);  // started over
  // The vehicle's turning cancels: both headings turn together.
  for (int i = 0; i < 3; ++i) EXPECT_FALSE(pf.add(0.3 + i * 0.5 + 0.05, 0.3 + i * 0.5));
  EXPECT_NEAR(*pf.add(0.3 + 1.5 + 0.05, 0.3 + 1.5), 0.05, 1e-12);
  EXPECT_THROW(HeadingPrefilter(0), std::invalid_argument);
}

TEST(DriftMeasurement, StationaryGyroRateIsMinusX4) {
  // x4 = dx5/dt; x5 = true − gyro, true heading constant: gyro rate = −x4.
  const double x4 = 3e-6, dt = 60.0;
  auto z4 = [&](const StateVector& x) {
    const double gyro_then = kTrueHeading, gyro_now = kTrueHeading - x(kGyroDrift) * dt;
    return stationary_drift(gyro_then, gyro_now, dt, 1e-6).z;
  };
  StateVector at = StateVector::Zero();
  at(kGyroDrift) = x4;
  const auto m = stationary_drift(0.0, -x4 * dt, dt, 1e-6);
  EXPECT_NEAR(m.z, -x4, 1e-18);
  expect_rows_near(m.h, numerical_row(z4, at), 1e-6);
  // Across the wrap.
  EXPECT_NEAR(stationary_drift(M_PI - 1e-4, -M_PI + 1e-4, 60.0, 1e-6).z, 2e-4 / 60.0, 1e-15);
}

TEST(GnssMeasurements, PositionAndVelocityRowsMatchNumericalJacobians) {
  const auto p = gnss_position(12.0, -7.0, 5.0, 6.0);
  EXPECT_EQ(p.north.h(kNorth), 1.0);
  EXPECT_EQ(p.east.h(kEast), 1.0);
  EXPECT_DOUBLE_EQ(p.east.r, 36.0);

  const double s = 10.0, th = 0.7;
  // True velocity S(1 + x6) along θ + x5; DR velocity S along θ; GNSS measures the truth.
  auto z9 = [&](const StateVector& x) {
    const double vn = s * (1 + x(kSpeedFactor)) * std::cos(th + x(kGyroHeading));
    const double ve = s * (1 + x(kSpeedFactor)) * std::sin(th + x(kGyroHeading));
    return gnss_velocity(vn, ve, s, th, 0.1).north.z;
  };
  auto z10 = [&](const StateVector& x) {
    const double vn = s * (1 + x(kSpeedFactor)) * std::cos(th + x(kGyroHeading));
    const double ve = s * (1 + x(kSpeedFactor)) * std::sin(th + x(kGyroHeading));
    return gnss_velocity(vn, ve, s, th, 0.1).east.z;
  };
  const auto v = gnss_velocity(0, 0, s, th, 0.1);
  expect_rows_near(v.north.h, numerical_row(z9, StateVector::Zero()), 1e-6);
  expect_rows_near(v.east.h, numerical_row(z10, StateVector::Zero()), 1e-6);
  EXPECT_DOUBLE_EQ(v.north.r, 0.01);
}

// The Transit rows against a fix solved from simulated Doppler counts: the receiver was told the DR
// velocity and the filter's height while the vehicle truly moved with heading and speed errors.
TEST(TransitMeasurement, RowsPredictASolvedFixTakenWhileMoving) {
  transit::TransitPass pass;
  pass.fix = {65 * kDeg, -100 * kDeg, 300.0};
  pass.max_elevation_rad = 40 * kDeg;
  const auto g = transit::reconstruct_pass(pass);
  ASSERT_TRUE(g.usable());
  const double s = 10.0, th = 45 * kDeg;  // DR speed and heading supplied to the receiver
  // The sensitivity depends on the motion itself: evaluate it at the supplied velocity (at rest it
  // differs by about 1 % here, which leaves a first-order residual).
  const auto rows = transit::filter_rows(transit::sensitivity(g, {s * std::cos(th), s * std::sin(th), 0.0}));

  StateVector x0 = StateVector::Zero();    // the true errors
  x0(kMapHeight) = 25.0;
  x0(kGyroHeading) = 0.5 * kDeg;
  x0(kSpeedFactor) = 0.01;
  x0(kNorth) = 150.0;
  x0(kEast) = -80.0;

  // Transit − DR as the receiver would report it, and what the rows predict; returns the residual.
  auto residual = [&](const StateVector& x, double x1_supplied, TransitMeasurement* out,
                      double x5_supplied = 0.0, bool model_x5_supplied = true) {
    transit::ReceiverTrack truth;
    truth.height_m = pass.fix.height_m;
    truth.vn_mps = s * (1 + x(kSpeedFactor)) * std::cos(th + x(kGyroHeading));
    truth.ve_mps = s * (1 + x(kSpeedFactor)) * std::sin(th + x(kGyroHeading));
    const auto counts = transit::simulate_counts(g, truth, 0.0);
    // map = true − x1, supplied height = map + x̂1.
    const double supplied_height = truth.height_m - x(kMapHeight) + x1_supplied;
    // The supplied velocity is the DR velocity corrected by the filter's x̂5.
    const auto fix = transit::solve_fix(g, counts, supplied_height, s * std::cos(th + x5_supplied),
                                        s * std::sin(th + x5_supplied));
    EXPECT_TRUE(fix.converged());
    // DR position = true − (x7, x8); the true position at t = 0 is the frame's origin.
    const auto m = transit_fix(fix.north_m + x(kNorth), fix.east_m + x(kEast), rows, s, th, 50.0,
                               {x1_supplied, model_x5_supplied ? x5_supplied : 0.0, 0.0});
    if (out) *out = m;
    return Eigen::Vector2d(m.north.z - m.north.h.dot(x), m.east.z - m.east.h.dot(x));
  };
  TransitMeasurement m;
  const Eigen::Vector2d full = residual(x0, 5.0, &m);
  const Eigen::Vector2d half = residual(x0 / 2, 2.5, nullptr);
  EXPECT_LT(full.norm(), 2.0);
  // What is left is second order in the errors: a quarter of it at half the errors.
  EXPECT_LT(half.norm(), 0.3 * full.norm());
  // The dynamic part is far from negligible: without it the prediction misses by tens of metres.
  EXPECT_GT(std::abs(m.north.z - x0(kNorth)) + std::abs(m.east.z - x0(kEast)), 30.0);
  // A supplied velocity that carried the filter's heading estimate x̂5 = 0.3°: modelled, the residual
  // stays second order; ignored, it is the dynamic error of x̂5 itself.
  EXPECT_LT(residual(x0, 5.0, nullptr, 0.3 * kDeg).norm(), 2.0);
  EXPECT_GT(residual(x0, 5.0, nullptr, 0.3 * kDeg, false).norm(), 15.0);
  EXPECT_DOUBLE_EQ(m.north.r, 2500.0);
  EXPECT_EQ(m.north.h(kNorth), 1.0);
  EXPECT_EQ(m.east.h(kEast), 1.0);
  EXPECT_EQ(m.north.h(kEast), 0.0);
}

}  // namespace
}  // namespace plans::nav
