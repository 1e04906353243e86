#include "filter/smoother.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <random>
#include <vector>

namespace plans::nav {
namespace {

StateMatrix initial_p() {
  StateVector sd;
  sd << 30, 60, 0.02, 3e-6, 0.03, 0.01, 150, 150;
  return sd.cwiseAbs2().asDiagonal();
}

// A linear-Gaussian closed-loop run: the true (absolute) state a follows a_{k+1} = Φ·a_k + w with the
// Φ the filter used, measurements z = h·a + v. The filter estimates a − r, r being its reference
// (the DR solution): r follows Φ too, and every fold moves r by what it takes out of the estimate.
// Alongside, a is written as an affine function of the unknowns θ = (a₀, every w), which a batch
// least-squares solution over the whole run estimates at once.
class ClosedLoopRun {
 public:
  explicit ClosedLoopRun(std::uint64_t seed) : rng_(seed), ekf_(GyroMode::gyrocompass, StateVector::Zero(), initial_p()) {
    model_.map_height = {600.0, 40.0 * 40.0};
    model_.mag_heading = {900.0, 0.01 * 0.01};
    model_.gyro_heading = {1200.0, 0.02 * 0.02};
    model_.speed_factor = {1800.0, 0.01 * 0.01};
    model_.position_walk_m2_per_s = 2.0;
    const StateMatrix p0 = initial_p();
    for (int i = 0; i < kStates; ++i) {
      if (i == kGyroDrift) continue;  // pinned in GC mode
      a_(i) = std::sqrt(p0(i, i)) * n01();
      add_unknown(i, p0(i, i));
    }
    recorder_.start(0.0, ekf_, {});
    epoch();
  }

  void predict(double dt, double speed, double heading) {
    close_if_due();
    const StateMatrix phi = ekf_.transition(dt, {speed, heading}, model_);
    const StateVector q = ekf_.process_noise(dt, model_);
    const StateMatrix used = ekf_.predict(dt, {speed, heading}, model_);
    ASSERT_EQ(used, phi);
    recorder_.transition(used, ekf_);
    a_ = phi * a_;
    r_ = phi * r_;
    m_ = phi * m_;
    c_ = phi * c_;
    for (int i = 0; i < kStates; ++i) {
      if (q(i) <= 0) continue;
      const double w = std::sqrt(q(i)) * n01();
      a_(i) += w;
      add_unknown(i, q(i));
    }
    t_ += dt;
  }

  // Gyro mode changes and a fresh start of x5: transitions with a zero on the diagonal or new noise.
  void enter_dg(double drift_variance) {
    close_if_due();
    ekf_.set_mode(GyroMode::directional, drift_variance);
    recorder_.transition(StateMatrix::Identity(), ekf_);
    a_(kGyroDrift) = std::sqrt(drift_variance) * n01();
    add_unknown(kGyroDrift, drift_variance);
  }
  void leave_dg() {
    close_if_due();
    StateMatrix a = StateMatrix::Identity();
    a(kGyroDrift, kGyroDrift) = 0;
    ekf_.set_mode(GyroMode::gyrocompass, 0.0);
    recorder_.transition(a, ekf_);
    a_(kGyroDrift) = 0;
    m_.row(kGyroDrift).setZero();
    c_(kGyroDrift) = 0;
  }
  void reinitialise_heading(double variance) {
    close_if_due();
    ekf_.reinitialise(kGyroHeading, variance);
    StateMatrix a = StateMatrix::Identity();
    a(kGyroHeading, kGyroHeading) = 0;
    recorder_.transition(a, ekf_);
    // The filter now says a5 − r5 ~ N(0, variance): the truth is drawn so, r5 a known input.
    const double w = std::sqrt(variance) * n01();
    a_(kGyroHeading) = r_(kGyroHeading) + w;
    m_.row(kGyroHeading).setZero();
    c_(kGyroHeading) = r_(kGyroHeading);
    add_unknown(kGyroHeading, variance);
  }

  void measure(const MeasurementRow& h, double r) {
    const double z = h.dot(a_) + std::sqrt(r) * n01();
    ASSERT_TRUE(ekf_.update(z - h.dot(r_), h, r, 0.0).accepted);
    recorder_.updated();
    rows_.push_back({h * m_, z - h.dot(c_), r});
  }
  void fold(StateIndex i) {
    const double v = ekf_.take(i);
    r_(i) += v;
    recorder_.folded(i, v, ekf_);
  }
  void finish() {
    recorder_.close(t_, ekf_, {});
    epoch();
  }

  std::vector<SmootherStep> steps() { return recorder_.take_steps(); }

  struct Batch {
    std::vector<StateVector> x;
    std::vector<StateMatrix> p;
  };
  // The batch least-squares estimate of every epoch's absolute state and its covariance.
  Batch batch() const {
    const Eigen::Index n = static_cast<Eigen::Index>(prior_.size());
    Eigen::MatrixXd info = Eigen::MatrixXd::Zero(n, n);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
    for (Eigen::Index j = 0; j < n; ++j) info(j, j) = 1.0 / prior_[static_cast<std::size_t>(j)];
    for (const auto& row : rows_) {
      const Eigen::RowVectorXd h = row.h.leftCols(n);
      info += h.transpose() * h / row.r;
      rhs += h.transpose() * row.y / row.r;
    }
    const Eigen::MatrixXd cov = info.inverse();
    const Eigen::VectorXd theta = cov * rhs;
    Batch b;
    for (std::size_t k = 0; k < epoch_m_.size(); ++k) {
      const Eigen::MatrixXd mk = epoch_m_[k].leftCols(n);
      b.x.push_back(mk * theta + epoch_c_[k]);
      b.p.push_back(mk * cov * mk.transpose());
    }
    return b;
  }
  // The reference at each epoch (to turn the smoother's error states into absolute states).
  const std::vector<StateVector>& references() const { return epoch_r_; }

 private:
  static constexpr int kMaxUnknowns = 800;
  double n01() { return std::normal_distribution<double>(0.0, 1.0)(rng_); }
  void add_unknown(int state, double variance) {
    ASSERT_LT(prior_.size(), static_cast<std::size_t>(kMaxUnknowns));
    m_(state, static_cast<Eigen::Index>(prior_.size())) += 1.0;
    prior_.push_back(variance);
  }
  void close_if_due() {
    if (!recorder_.due(t_)) return;
    recorder_.close(t_, ekf_, {});
    epoch();
  }
  void epoch() {
    epoch_m_.push_back(m_);
    epoch_c_.push_back(c_);
    epoch_r_.push_back(r_);
  }

  std::mt19937_64 rng_;
  ErrorStateEkf ekf_;
  ProcessModel model_;
  StepRecorder recorder_{3.0};
  double t_ = 0;
  StateVector a_ = StateVector::Zero(), r_ = StateVector::Zero(), c_ = StateVector::Zero();
  Eigen::Matrix<double, kStates, Eigen::Dynamic> m_ = Eigen::Matrix<double, kStates, Eigen::Dynamic>::Zero(kStates, kMaxUnknowns);
  std::vector<double> prior_;
  struct Row {
    Eigen::RowVectorXd h;
    double y, r;
  };
  std::vector<Row> rows_;
  std::vector<Eigen::Matrix<double, kStates, Eigen::Dynamic>> epoch_m_;
  std::vector<StateVector> epoch_c_, epoch_r_;
};

MeasurementRow row(std::initializer_list<std::pair<StateIndex, double>> entries) {
  MeasurementRow h = MeasurementRow::Zero();
  for (const auto& [i, v] : entries) h(i) = v;
  return h;
}

// Drives the run through everything the navigator does to the EKF: predictions at speed with turns,
// position fixes and heading measurements followed by folds, a DG reset (a fold between
// predictions), gyro mode changes and a fresh start of the heading state.
void drive(ClosedLoopRun& run) {
  for (int k = 0; k < 60; ++k) {
    const double heading = 0.3 + 0.05 * k;
    run.predict(1.0, 8.0 + 0.1 * k, heading);
    if (k == 10) run.enter_dg(1e-10);
    if (k == 25) run.fold(kGyroHeading);  // a DG reset right after a prediction
    if (k == 35) run.leave_dg();
    if (k == 45) run.reinitialise_heading(0.015 * 0.015);
    if (k % 7 == 3) {
      run.measure(row({{kNorth, 1.0}}), 40.0 * 40.0);
      run.measure(row({{kEast, 1.0}, {kGyroHeading, 30.0}}), 40.0 * 40.0);
      run.fold(kNorth), run.fold(kEast), run.fold(kSpeedFactor);
    }
    if (k % 5 == 1) {
      run.measure(row({{kMagHeading, -1.0}, {kGyroHeading, 1.0}}), 0.01 * 0.01);
      run.measure(row({{kMapHeight, 1.0}, {kBaroHeight, -1.0}}), 20.0 * 20.0);
    }
    if (k % 11 == 6) {  // two sets at one time, a fold between them
      run.measure(row({{kNorth, 1.0}, {kEast, 0.5}}), 30.0 * 30.0);
      run.fold(kNorth), run.fold(kEast), run.fold(kSpeedFactor);
      run.measure(row({{kSpeedFactor, 800.0}, {kGyroHeading, 5.0}}), 1.0);
      run.fold(kSpeedFactor);
    }
  }
  run.finish();
}

TEST(Smoother, AgreesWithBatchLeastSquaresOnALinearGaussianClosedLoopRun) {
  ClosedLoopRun run(11);
  drive(run);
  const auto steps = run.steps();
  const auto chained = chains(steps);
  ASSERT_EQ(chained.size(), 1u);
  const auto smoothed = smooth(chained[0]);
  const auto batch = run.batch();
  ASSERT_EQ(smoothed.size(), batch.x.size());
  ASSERT_GT(smoothed.size(), 30u);
  for (std::size_t k = 0; k < smoothed.size(); ++k) {
    const StateVector absolute = smoothed[k].x_smoothed + run.references()[k];
    for (int i = 0; i < kStates; ++i) {
      const double sigma = std::sqrt(batch.p[k](i, i));
      // 1e-6 of the state's own σ (absolute 1e-12 for the pinned x4, whose σ is 0).
      EXPECT_NEAR(absolute(i), batch.x[k](i), 1e-6 * sigma + 1e-12) << "epoch " << k << " state " << i;
      for (int j = 0; j < kStates; ++j) {
        const double scale = sigma * std::sqrt(batch.p[k](j, j));
        EXPECT_NEAR(smoothed[k].p_smoothed(i, j), batch.p[k](i, j), 1e-6 * scale + 1e-18)
            << "epoch " << k << " P(" << i << "," << j << ")";
      }
    }
  }
  // The last epoch is the filter's own; the first is smoothed by everything after it.
  EXPECT_EQ(smoothed.back().x_smoothed, smoothed.back().x_filtered);
  EXPECT_LT(smoothed.front().p_smoothed(kNorth, kNorth), 0.5 * smoothed.front().p_filtered(kNorth, kNorth));
}

TEST(Smoother, CovarianceIsNeverLargerThanTheFilters) {
  ClosedLoopRun run(12);
  drive(run);
  const auto steps = run.steps();
  for (const auto& e : smooth(chains(steps)[0])) {
    const Eigen::SelfAdjointEigenSolver<StateMatrix> eig(e.p_filtered - e.p_smoothed);
    EXPECT_GE(eig.eigenvalues().minCoeff(), -1e-9 * e.p_filtered.norm()) << "at " << e.t_s;
  }
}

TEST(StepRecorder, ClosesOnWholeIntervalsAndBeforeATransitionThatFollowsAnUpdate) {
  ErrorStateEkf ekf(GyroMode::gyrocompass, StateVector::Zero(), initial_p());
  StepRecorder rec(1.0);
  EXPECT_FALSE(rec.due(5.0));  // not started
  rec.start(0.0, ekf, {});
  EXPECT_FALSE(rec.due(0.0));
  EXPECT_FALSE(rec.due(0.75));
  EXPECT_TRUE(rec.due(1.0));
  ASSERT_TRUE(ekf.update(3.0, row({{kNorth, 1.0}}), 100.0, 0.0).accepted);
  rec.updated();
  EXPECT_TRUE(rec.due(0.25));
  const double v = ekf.take(kNorth);
  rec.folded(kNorth, v, ekf);
  rec.close(0.25, ekf, {});
  const auto steps = rec.take_steps();
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_TRUE(steps[0].start);
  EXPECT_EQ(steps[1].sequence, 1);
  EXPECT_TRUE(steps[1].updated);
  EXPECT_DOUBLE_EQ(steps[1].x_post(kNorth), v);
  EXPECT_DOUBLE_EQ(steps[1].x(kNorth), 0.0);
  EXPECT_DOUBLE_EQ(steps[1].t_start_s, 0.0);
  EXPECT_DOUBLE_EQ(steps[1].t_s, 0.25);
  EXPECT_TRUE(rec.take_steps().empty());
}

SmootherStep numbered(std::int64_t sequence, double t, bool start = false) {
  SmootherStep s;
  s.sequence = sequence;
  s.start = start;
  s.t_s = t;
  return s;
}

TEST(Chains, AReplayReplacesTheIntervalsFromItsFirstOnAndAStartBeginsANewChain) {
  const std::vector<SmootherStep> stored{numbered(0, 0, true), numbered(1, 1), numbered(2, 2), numbered(3, 3),
                                         numbered(2, 2.5),     numbered(3, 3.5), numbered(4, 4),
                                         numbered(0, 10, true), numbered(1, 11), numbered(5, 15)};
  const auto c = chains(stored);
  ASSERT_EQ(c.size(), 3u);
  ASSERT_EQ(c[0].size(), 5u);
  EXPECT_DOUBLE_EQ(c[0][2].t_s, 2.5);
  EXPECT_DOUBLE_EQ(c[0][3].t_s, 3.5);
  EXPECT_DOUBLE_EQ(c[0][4].t_s, 4);
  EXPECT_EQ(c[1].size(), 2u);
  ASSERT_EQ(c[2].size(), 1u);  // its predecessor is missing: an epoch 0 of its own
  EXPECT_DOUBLE_EQ(c[2][0].t_s, 15);
}

TEST(SmoothedSolution, MovesTheFiltersSolutionByTheSmoothedCorrection) {
  EpochSolution f{60.0 * M_PI / 180, 10.0 * M_PI / 180, 100, 6.2, 10.0, GyroMode::gyrocompass};
  SmoothedEpoch e;
  e.x_filtered = StateVector::Zero();
  e.x_smoothed = StateVector::Zero();
  e.x_smoothed(kNorth) = 100.0;
  e.x_smoothed(kGyroHeading) = 0.2;
  e.x_smoothed(kSpeedFactor) = 0.01;
  const auto s = smoothed_solution(f, e);
  EXPECT_NEAR((s.lat_rad - f.lat_rad) * 6.36e6, 100.0, 0.5);
  EXPECT_NEAR(s.lon_rad, f.lon_rad, 1e-14);
  EXPECT_NEAR(s.heading_rad, 6.4 - 2 * M_PI, 1e-12);
  EXPECT_NEAR(s.speed_mps, 10.1, 1e-12);
  EXPECT_DOUBLE_EQ(s.height_m, 100);
}

}  // namespace
}  // namespace plans::nav
