#include "filter/ekf.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <random>

namespace plans::nav {
namespace {

constexpr double kDeg = M_PI / 180.0;

StateMatrix initial_p() {
  StateVector sd;
  sd << 50, 100, 0.05, 5e-6, 0.03, 0.01, 200, 200;
  return sd.cwiseAbs2().asDiagonal();
}

// The exact growth of the DR position error over dt: the true velocity is S(1 + x6) along θ + x5, the
// DR velocity S along θ.
Eigen::Vector2d exact_position_growth(double dt, double s, double th, double x5, double x6) {
  return {dt * s * ((1 + x6) * std::cos(th + x5) - std::cos(th)),
          dt * s * ((1 + x6) * std::sin(th + x5) - std::sin(th))};
}

TEST(Transition, MarkovAndGyroBlocksFollowEquations25To27) {
  const ProcessModel m;
  const double dt = 0.25;
  ErrorStateEkf gc(GyroMode::gyrocompass, StateVector::Zero(), initial_p());
  const auto phi = gc.transition(dt, {10.0, 0.7}, m);
  EXPECT_DOUBLE_EQ(phi(kMapHeight, kMapHeight), std::exp(-dt / m.map_height.tau_s));
  EXPECT_DOUBLE_EQ(phi(kBaroHeight, kBaroHeight), std::exp(-dt / m.baro_height.tau_s));
  EXPECT_DOUBLE_EQ(phi(kMagHeading, kMagHeading), std::exp(-dt / m.mag_heading.tau_s));
  EXPECT_DOUBLE_EQ(phi(kSpeedFactor, kSpeedFactor), std::exp(-dt / m.speed_factor.tau_s));
  EXPECT_DOUBLE_EQ(phi(kGyroHeading, kGyroHeading), std::exp(-dt / m.gyro_heading.tau_s));
  EXPECT_DOUBLE_EQ(phi(kGyroDrift, kGyroDrift), 0.0);  // x4 deleted in GC mode
  EXPECT_DOUBLE_EQ(phi(kGyroHeading, kGyroDrift), 0.0);

  ErrorStateEkf dg(GyroMode::directional, StateVector::Zero(), initial_p());
  const auto pd = dg.transition(dt, {10.0, 0.7}, m);
  const double e4 = std::exp(-dt / m.gyro_drift.tau_s);
  EXPECT_DOUBLE_EQ(pd(kGyroDrift, kGyroDrift), e4);
  EXPECT_DOUBLE_EQ(pd(kGyroHeading, kGyroDrift), m.gyro_drift.tau_s * (1 - e4));
  EXPECT_NEAR(pd(kGyroHeading, kGyroDrift), dt, dt * dt / m.gyro_drift.tau_s);  // ≈ dt: dx5/dt = x4
  EXPECT_DOUBLE_EQ(pd(kGyroHeading, kGyroHeading), 1.0);
  EXPECT_DOUBLE_EQ(pd(kNorth, kNorth), 1.0);
  EXPECT_DOUBLE_EQ(pd(kEast, kEast), 1.0);
}

TEST(Transition, PositionRowsAreTheReportsStateDependentSecant) {
  const ProcessModel m;
  const double dt = 1.0, s = 10.0, th = 0.7;
  StateVector x = StateVector::Zero();
  x(kGyroHeading) = 0.2;  // a large DG heading error
  x(kSpeedFactor) = 0.02;
  ErrorStateEkf f(GyroMode::directional, x, initial_p());
  const auto phi = f.transition(dt, {s, th}, m);
  EXPECT_DOUBLE_EQ(phi(kNorth, kGyroHeading), -dt * s * std::sin(th + 0.1));
  EXPECT_DOUBLE_EQ(phi(kNorth, kSpeedFactor), dt * s * std::cos(th + 0.2));
  EXPECT_DOUBLE_EQ(phi(kEast, kGyroHeading), dt * s * std::cos(th + 0.1));
  EXPECT_DOUBLE_EQ(phi(kEast, kSpeedFactor), dt * s * std::sin(th + 0.2));
  // PHI·x reproduces the exact nonlinear growth up to dt·S·x5³/24 (x5 − 2 sin(x5/2)).
  const StateVector next = phi * x;
  const auto exact = exact_position_growth(dt, s, th, 0.2, 0.02);
  const double bound = dt * s * std::pow(0.2, 3) / 24 * 1.01;
  EXPECT_NEAR(next(kNorth), exact(0), bound);
  EXPECT_NEAR(next(kEast), exact(1), bound);
  EXPECT_GT(std::abs(next(kNorth) - exact(0)), bound / 100);  // and the bound is not vacuous
}

// At the linearisation point x5 = x6 = 0, PHI's position rows are the Jacobian of the exact growth.
TEST(Transition, EqualsTheNumericalJacobianAtZeroError) {
  const ProcessModel m;
  ErrorStateEkf f(GyroMode::directional, StateVector::Zero(), initial_p());
  for (double th : {0.0, 0.7, 2.5, -1.9}) {
    const double dt = 0.25, s = 12.0, e = 1e-6;
    const auto phi = f.transition(dt, {s, th}, m);
    const Eigen::Vector2d d5 = (exact_position_growth(dt, s, th, e, 0) - exact_position_growth(dt, s, th, -e, 0)) / (2 * e);
    const Eigen::Vector2d d6 = (exact_position_growth(dt, s, th, 0, e) - exact_position_growth(dt, s, th, 0, -e)) / (2 * e);
    EXPECT_NEAR(phi(kNorth, kGyroHeading), d5(0), 1e-7);
    EXPECT_NEAR(phi(kEast, kGyroHeading), d5(1), 1e-7);
    EXPECT_NEAR(phi(kNorth, kSpeedFactor), d6(0), 1e-7);
    EXPECT_NEAR(phi(kEast, kSpeedFactor), d6(1), 1e-7);
  }
}

TEST(ProcessNoise, IsEquation29AndReachesTheSteadyStateVariance) {
  const ProcessModel m;
  ErrorStateEkf f(GyroMode::gyrocompass, StateVector::Zero(), StateMatrix::Zero());
  const auto q = f.process_noise(60.0, m);
  EXPECT_DOUBLE_EQ(q(kMapHeight), m.map_height.variance * (1 - std::exp(-120.0 / m.map_height.tau_s)));
  EXPECT_DOUBLE_EQ(q(kGyroDrift), 0.0);
  EXPECT_GT(q(kGyroHeading), 0.0);
  // Propagate from zero uncertainty for twelve of the longest of these correlation times: P → M.
  const double longest = std::max({m.map_height.tau_s, m.speed_factor.tau_s, m.gyro_heading.tau_s});
  for (int i = 0; i < static_cast<int>(12 * longest / 60.0); ++i) f.predict(60.0, {0.0, 0.0}, m);
  EXPECT_NEAR(f.P()(kMapHeight, kMapHeight), m.map_height.variance, 1e-6 * m.map_height.variance);
  EXPECT_NEAR(f.P()(kSpeedFactor, kSpeedFactor), m.speed_factor.variance, 1e-6 * m.speed_factor.variance);
  EXPECT_NEAR(f.P()(kGyroHeading, kGyroHeading), m.gyro_heading.variance, 1e-6 * m.gyro_heading.variance);
}

TEST(Update, JosephFormEqualsTheStandardFormAndStaysSymmetric) {
  ErrorStateEkf f(GyroMode::directional, StateVector::Zero(), initial_p());
  MeasurementRow h = MeasurementRow::Zero();
  h(kNorth) = 1.0;
  h(kGyroHeading) = 300.0;
  const StateMatrix p0 = f.P();
  const double r = 2500.0;
  const auto out = f.update(120.0, h, r, 0.0);
  ASSERT_TRUE(out.accepted);
  const StateVector k = p0 * h.transpose() / (h * p0 * h.transpose() + r);
  const StateMatrix standard = (StateMatrix::Identity() - k * h) * p0;
  EXPECT_LT((f.P() - standard).cwiseAbs().maxCoeff(), 1e-9 * p0.cwiseAbs().maxCoeff());
  EXPECT_EQ(f.P(), f.P().transpose());
  EXPECT_NEAR(out.innovation, 120.0, 1e-12);
  EXPECT_NEAR(out.innovation_variance, h * p0 * h.transpose() + r, 1e-6);
}

TEST(Update, SequentialScalarUpdatesEqualTheBatchUpdateWithDiagonalR) {
  ErrorStateEkf f(GyroMode::directional, StateVector::Zero(), initial_p());
  Eigen::Matrix<double, 2, kStates> h = Eigen::Matrix<double, 2, kStates>::Zero();
  h(0, kNorth) = 1;
  h(0, kMapHeight) = 0.5;
  h(1, kEast) = 1;
  h(1, kGyroHeading) = -400;
  const Eigen::Vector2d z(80, -40), r(2500, 2500);
  const StateMatrix p0 = f.P();
  const Eigen::Matrix2d s = h * p0 * h.transpose() + Eigen::Matrix2d(r.asDiagonal());
  const Eigen::Matrix<double, kStates, 2> k = p0 * h.transpose() * s.inverse();
  const StateVector x_batch = k * z;
  const StateMatrix p_batch = (StateMatrix::Identity() - k * h) * p0;
  f.update(z(0), h.row(0), r(0), 0.0);
  f.update(z(1), h.row(1), r(1), 0.0);
  EXPECT_LT((f.x() - x_batch).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((f.P() - p_batch).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(Update, GateRejectsAnOutlierAndLeavesTheStateAlone) {
  ErrorStateEkf f(GyroMode::gyrocompass, StateVector::Zero(), initial_p());
  MeasurementRow h = MeasurementRow::Zero();
  h(kNorth) = 1.0;
  const double sigma = std::sqrt(200.0 * 200.0 + 50.0 * 50.0);
  const StateMatrix p0 = f.P();
  auto out = f.update(5 * sigma, h, 2500.0, 3.0);
  EXPECT_FALSE(out.accepted);
  EXPECT_NEAR(out.test_ratio, 25.0 / 9.0, 1e-9);
  EXPECT_EQ(f.x(), StateVector::Zero());
  EXPECT_EQ(f.P(), p0);
  out = f.update(2.9 * sigma, h, 2500.0, 3.0);
  EXPECT_TRUE(out.accepted);
  EXPECT_NEAR(out.test_ratio, 2.9 * 2.9 / 9.0, 1e-9);
}

// Thousands of random predicts and updates keep P symmetric positive definite.
TEST(Update, CovarianceStaysPositiveDefiniteUnderRandomUse) {
  std::mt19937_64 rng(1948);
  std::normal_distribution<double> n01;
  ErrorStateEkf f(GyroMode::directional, StateVector::Zero(), initial_p());
  const ProcessModel m;
  for (int i = 0; i < 5000; ++i) {
    f.predict(1.0, {10.0 + n01(rng), n01(rng)}, m);
    if (i % 7 == 0) {
      MeasurementRow h = MeasurementRow::Zero();
      const int a = static_cast<int>(rng() % kStates);
      h(a) = 1.0;
      h(kGyroHeading) += 100 * n01(rng);
      f.update(n01(rng), h, 1e-3 + std::abs(n01(rng)), 0.0);
    }
  }
  const Eigen::SelfAdjointEigenSolver<StateMatrix> eig(f.P());
  EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
  EXPECT_EQ(f.P(), f.P().transpose());
}

// GC mode as a pinned 8-state filter equals the report's 7-state filter with x4 deleted.
TEST(GyroMode, PinnedDriftStateEqualsTheSevenStateFilter) {
  const ProcessModel m;
  ErrorStateEkf eight(GyroMode::gyrocompass, StateVector::Zero(), initial_p());
  // The 7-state filter: states {x1, x2, x3, x5, x6, x7, x8}.
  const int keep[7] = {kMapHeight, kBaroHeight, kMagHeading, kGyroHeading, kSpeedFactor, kNorth, kEast};
  auto shrink_matrix = [&](const StateMatrix& a) {
    Eigen::Matrix<double, 7, 7> b;
    for (int i = 0; i < 7; ++i)
      for (int j = 0; j < 7; ++j) b(i, j) = a(keep[i], keep[j]);
    return b;
  };
  Eigen::Matrix<double, 7, 1> x7 = Eigen::Matrix<double, 7, 1>::Zero();
  Eigen::Matrix<double, 7, 7> p7 = shrink_matrix(eight.P());
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n01;
  for (int step = 0; step < 400; ++step) {
    const DrMotion motion{10.0, 0.3 + 0.01 * step};
    const StateMatrix phi8 = eight.transition(1.0, motion, m);
    const auto phi7 = shrink_matrix(phi8);
    Eigen::Matrix<double, 7, 1> q7;
    const StateVector q8 = eight.process_noise(1.0, m);
    for (int i = 0; i < 7; ++i) q7(i) = q8(keep[i]);
    eight.predict(1.0, motion, m);
    x7 = phi7 * x7;
    p7 = phi7 * p7 * phi7.transpose();
    p7.diagonal() += q7;
    if (step % 30 == 29) {
      MeasurementRow h = MeasurementRow::Zero();
      h(kNorth) = 1;
      h(kGyroHeading) = -250;
      h(kSpeedFactor) = 300;
      h(kGyroDrift) = 1e4;  // must have no effect: x4 does not exist in GC mode
      const double z = 30 * n01(rng), r = 900;
      eight.update(z, h, r, 0.0);
      Eigen::Matrix<double, 1, 7> h7;
      for (int i = 0; i < 7; ++i) h7(i) = h(keep[i]);
      const Eigen::Matrix<double, 7, 1> k = p7 * h7.transpose() / (h7 * p7 * h7.transpose() + r);
      x7 += k * (z - h7 * x7);
      const Eigen::Matrix<double, 7, 7> a = Eigen::Matrix<double, 7, 7>::Identity() - k * h7;
      p7 = a * p7 * a.transpose() + r * k * k.transpose();
    }
  }
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(eight.x()(keep[i]), x7(i), 1e-9 * (1 + std::abs(x7(i))));
  EXPECT_LT((shrink_matrix(eight.P()) - p7).cwiseAbs().maxCoeff(), 1e-7 * p7.cwiseAbs().maxCoeff());
  EXPECT_EQ(eight.x()(kGyroDrift), 0.0);
  EXPECT_EQ(eight.P().row(kGyroDrift).cwiseAbs().sum(), 0.0);
}

TEST(GyroMode, SwitchingPinsAndUnpinsTheDriftState) {
  ErrorStateEkf f(GyroMode::gyrocompass, StateVector::Zero(), initial_p());
  EXPECT_EQ(f.P()(kGyroDrift, kGyroDrift), 0.0);
  f.set_mode(GyroMode::directional, 1e-10);
  EXPECT_TRUE(f.drift_state_active());
  EXPECT_EQ(f.P()(kGyroDrift, kGyroDrift), 1e-10);
  // A stationary drift measurement z4 = −x4 now moves x4.
  MeasurementRow h = MeasurementRow::Zero();
  h(kGyroDrift) = -1;
  f.update(-3e-6, h, 1e-12, 0.0);
  EXPECT_GT(f.x()(kGyroDrift), 1e-6);
  f.set_mode(GyroMode::gyrocompass, 0.0);
  EXPECT_EQ(f.x()(kGyroDrift), 0.0);
  EXPECT_EQ(f.P().col(kGyroDrift).cwiseAbs().sum(), 0.0);
}

TEST(Feedback, TakeReturnsTheEstimateAndZeroesIt) {
  StateVector x = StateVector::Zero();
  x(kNorth) = 42.0;
  ErrorStateEkf f(GyroMode::gyrocompass, x, initial_p());
  const StateMatrix p0 = f.P();
  EXPECT_EQ(f.take(kNorth), 42.0);
  EXPECT_EQ(f.x()(kNorth), 0.0);
  EXPECT_EQ(f.P(), p0);
}

}  // namespace
}  // namespace plans::nav

namespace plans::nav {
namespace {

TEST(Reinitialise, ClearsCorrelationsAndSetsTheVariance) {
  ErrorStateEkf f(GyroMode::directional, StateVector::Zero(), initial_p());
  MeasurementRow h = MeasurementRow::Zero();
  h(kNorth) = 1;
  h(kGyroHeading) = 500;
  f.predict(100.0, {10.0, 0.3}, ProcessModel{});
  f.update(50.0, h, 100.0, 0.0);
  ASSERT_NE(f.P()(kNorth, kGyroHeading), 0.0);
  f.reinitialise(kGyroHeading, 0.01);
  EXPECT_EQ(f.x()(kGyroHeading), 0.0);
  EXPECT_EQ(f.P()(kGyroHeading, kGyroHeading), 0.01);
  EXPECT_EQ(f.P()(kNorth, kGyroHeading), 0.0);
  EXPECT_EQ(f.P()(kGyroHeading, kNorth), 0.0);
  const double pn = f.P()(kNorth, kNorth);
  f.add_position_noise(4.0);
  EXPECT_EQ(f.P()(kNorth, kNorth), pn + 4.0);
}

}  // namespace
}  // namespace plans::nav

namespace plans::nav {
namespace {

// The robustness comparison of docs/filter-tuning.md: position σ of 100 km (a cold start) against
// 1 cm measurements, 200 times, with the heading coupled in. In double precision neither form loses
// positive definiteness here (measured: smallest correlation eigenvalue 2e-12 for both); the short
// form (I − KH)P drifts from symmetry (2.9e-7 m² here) where Joseph's symmetrised form does not.
// Joseph is kept for the guarantee that holds for any gain, at a cost that does not matter.
TEST(Update, UnderExtremeDynamicRangeJosephStaysSymmetricAndPositiveDefinite) {
  StateVector sd;
  sd << 50, 100, 0.05, 5e-6, 0.5, 0.01, 1e5, 1e5;
  StateMatrix p0 = sd.cwiseAbs2().asDiagonal();
  p0(kNorth, kGyroHeading) = p0(kGyroHeading, kNorth) = 0.999 * sd(kNorth) * sd(kGyroHeading);
  ErrorStateEkf joseph(GyroMode::directional, StateVector::Zero(), p0);
  StateMatrix short_form = p0;
  const ProcessModel model;
  double short_min = 1e300, joseph_min = 1e300, short_asym = 0;
  for (int i = 0; i < 200; ++i) {
    MeasurementRow h = MeasurementRow::Zero();
    h(i % 2 == 0 ? kNorth : kEast) = 1.0;
    h(kGyroHeading) = 1e4;  // a velocity-like coupling, S·dt = 10 km
    const double r = 1e-4;
    const auto k = (short_form * h.transpose() / (h * short_form * h.transpose() + r)).eval();
    short_form = (StateMatrix::Identity() - k * h) * short_form;
    joseph.update(0.0, h, r, 0.0);
    // Scale-free: the smallest eigenvalue of the correlation matrix (1 for independent states, 0 for
    // a singular covariance, negative when it is no longer a covariance at all).
    const auto correlation = [](const StateMatrix& m) {
      const StateVector d = m.diagonal().cwiseAbs().cwiseSqrt().cwiseInverse();
      return StateMatrix(d.asDiagonal() * (0.5 * (m + m.transpose())) * d.asDiagonal());
    };
    const Eigen::SelfAdjointEigenSolver<StateMatrix> es(correlation(short_form));
    const Eigen::SelfAdjointEigenSolver<StateMatrix> ej(correlation(joseph.P()));
    short_min = std::min({short_min, es.eigenvalues().minCoeff(), short_form.diagonal().minCoeff()});
    joseph_min = std::min({joseph_min, ej.eigenvalues().minCoeff(), joseph.P().diagonal().minCoeff()});
    short_asym = std::max(short_asym, (short_form - short_form.transpose()).cwiseAbs().maxCoeff());
    joseph.predict(1.0, {10.0, 0.3}, model);
    short_form = joseph.transition(1.0, {10.0, 0.3}, model) * short_form *
                     joseph.transition(1.0, {10.0, 0.3}, model).transpose() +
                 StateMatrix(joseph.process_noise(1.0, model).asDiagonal());
  }
  std::printf("smallest eigenvalue: short form %.3g, Joseph %.3g; short-form asymmetry %.3g\n", short_min,
              joseph_min, short_asym);
  EXPECT_GT(joseph_min, 0.0);
  // Joseph's asymmetry is what one prediction's rounding leaves (2e-12), five orders below the short form's.
  EXPECT_LT((joseph.P() - joseph.P().transpose()).cwiseAbs().maxCoeff(), 1e-4 * short_asym);
}

}  // namespace
}  // namespace plans::nav
